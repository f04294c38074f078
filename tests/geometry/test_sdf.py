import numpy as np
import pytest
import torch
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.sdf import SDFGrid


def box_sdf(p: np.ndarray, half: np.ndarray) -> np.ndarray:
    q = np.abs(p) - half
    return np.linalg.norm(np.maximum(q, 0), axis=-1) + np.minimum(q.max(axis=-1), 0)


@pytest.fixture(scope="module")
def sphere_grid():
    s = trimesh.creation.icosphere(subdivisions=5, radius=0.05)
    return SDFGrid.from_mesh(PartMesh(s.vertices, s.faces), resolution=64)


def test_sphere_against_analytic(sphere_grid):
    rng = np.random.default_rng(0)
    p = rng.uniform(-0.08, 0.08, size=(20000, 3))
    got = sphere_grid.query(torch.tensor(p)).numpy()
    err = np.abs(got - (np.linalg.norm(p, axis=1) - 0.05))
    assert err.max() < 1e-3
    assert err[np.abs(np.linalg.norm(p, axis=1) - 0.05) < 0.005].max() < 2e-4  # exact band


def test_box_against_analytic(box_mesh):
    grid = SDFGrid.from_mesh(box_mesh, resolution=64)
    half = np.array([0.03, 0.04, 0.05])
    lo, hi = grid.lo.double().numpy(), grid.hi.double().numpy()
    p = np.random.default_rng(1).uniform(lo, hi, size=(20000, 3))  # inside the grid: outside it is a bound
    err = np.abs(grid.query(torch.tensor(p)).numpy() - box_sdf(p, half))
    # Trilinear interpolation rounds the box's edges and corners within one cell; elsewhere it is exact.
    assert err.max() < 2e-3
    assert np.median(err) < 1e-4


def test_gradient_points_outward(sphere_grid):
    gen = torch.Generator().manual_seed(0)  # fixed points: the bound below holds for trilinear cells
    d = torch.nn.functional.normalize(torch.randn(500, 3, dtype=torch.float64, generator=gen), dim=1)
    r = torch.rand(500, 1, dtype=torch.float64, generator=gen) * 0.05 + 0.02
    g = sphere_grid.gradient(d * r)
    cos = torch.nn.functional.cosine_similarity(g, d, dim=1)
    assert cos.min() > 0.98
    # a trilinear field is piecewise: its gradient norm wanders around 1 by up to ~0.11 here
    assert torch.allclose(g.norm(dim=1), torch.ones(500, dtype=torch.float64), atol=0.15)


def test_outside_grid_stays_monotonic_with_outward_gradient(sphere_grid):
    lo, hi = sphere_grid.lo.double(), sphere_grid.hi.double()
    assert hi[0] < 0.1
    radii = torch.linspace(0.06, 0.5, 50, dtype=torch.float64)
    direction = torch.tensor([1.0, 0.3, -0.2], dtype=torch.float64)
    direction /= direction.norm()
    values = sphere_grid.query(radii[:, None] * direction)
    assert torch.all(values[1:] > values[:-1])
    assert torch.all(values >= radii - 0.05 - 2e-3)  # a lower bound-ish: never wildly below the truth
    g = sphere_grid.gradient(torch.tensor([[0.4, 0.0, 0.0]], dtype=torch.float64))
    assert g[0, 0] > 0.9


def test_batched_shapes_dtypes_and_autograd(sphere_grid):
    p = (torch.rand(4, 778, 3) - 0.5) * 0.2
    p.requires_grad_(True)
    v = sphere_grid(p)
    assert v.shape == (4, 778) and v.dtype == torch.float32
    v.clamp(max=0).sum().backward()
    assert p.grad.shape == p.shape
    assert sphere_grid.query(torch.zeros(3)).shape == ()
    assert sphere_grid.query(torch.zeros(2, 3, dtype=torch.float64)).dtype == torch.float64
    assert sphere_grid.gradient(p.detach()).shape == (4, 778, 3)
    with pytest.raises(InputError):
        sphere_grid.query(torch.zeros(5, 2))


def test_to_device_and_state_dict(sphere_grid):
    moved = sphere_grid.to(torch.float64)
    assert moved.values.dtype == torch.float64
    copy = SDFGrid(torch.zeros_like(sphere_grid.values), torch.zeros(3), sphere_grid.spacing)
    copy.load_state_dict(sphere_grid.state_dict())
    assert torch.equal(copy.values, sphere_grid.values.to(copy.values.dtype))


def test_builds_a_10k_face_mesh():
    # How fast: scripts/bench_sdf.py (a timed test fails on a loaded machine, not on slow code).
    mesh = trimesh.creation.cylinder(radius=0.04, height=0.12, sections=2500)
    assert len(mesh.faces) == 10000
    grid = SDFGrid.from_mesh(mesh, resolution=64)
    assert max(grid.values.shape) == 64


def test_errors(box_mesh):
    with pytest.raises(InputError):
        SDFGrid.from_mesh(box_mesh, resolution=2)
    with pytest.raises(InputError):
        SDFGrid.from_mesh(box_mesh, padding=-1)
    with pytest.raises(InputError):
        SDFGrid(torch.zeros(4, 4), torch.zeros(3), 0.01)
