import numpy as np
import pytest
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.validate import check_mesh, check_points


def cloud(n=500, scale=0.03, seed=0):
    return np.random.default_rng(seed).normal(size=(n, 3)) * scale


def test_good_cloud_passes_as_float64():
    pts = cloud().astype(np.float32)
    out = check_points(pts)
    assert out.dtype == np.float64 and out.shape == (500, 3)


def test_nan_rows_dropped_when_enough_remain():
    pts = cloud()
    pts[:50] = np.nan
    pts[50, 1] = np.inf
    assert check_points(pts).shape == (449, 3)
    pts[:450] = np.nan
    with pytest.raises(InputError, match="450 of 500 points with NaN/Inf"):
        check_points(pts)


@pytest.mark.parametrize("pts,match", [
    (np.zeros((0, 3)), "empty"),
    (np.zeros((10, 2)), r"shape \(N, 3\)"),
    (cloud().T, "transposed"),
    (np.zeros((500, 6)), r"points\[:, :3\]"),
    (np.zeros((20, 25, 3)), "reshape"),
    (np.array([["a", "b", "c"]]), "numeric"),
    (cloud(50), "at least 100"),
    (np.ones((500, 3)) * 0.2, "within 0.00 mm"),
    (np.outer(np.linspace(0, 0.1, 500), [1, 2, 3]), "collinear"),
    (np.c_[cloud()[:, :2], np.zeros(500)], "planar"),
    (cloud() * 1000, r"looks like millimetres \(a \d+(\.\d)? cm object\): divide by 1000 to get metres"),
    (cloud() * 100, r"looks like centimetres \(a \d+(\.\d)? cm object\): divide by 100 to get metres"),
    (cloud() * 1e5, "too large for a hand-held object"),
])
def test_cloud_errors(pts, match):
    with pytest.raises(InputError, match=match):
        check_points(pts)


def test_too_many_points():
    with pytest.raises(InputError, match="downsample"):
        check_points(cloud(2000), max_points=1000)


def test_good_mesh(box_mesh):
    out = check_mesh(box_mesh)
    assert out.faces.dtype == np.int64 and out.part_names == ("body", "cap")


def _mesh(tm):
    return PartMesh(np.asarray(tm.vertices), np.asarray(tm.faces))


def test_mesh_errors(box_mesh):
    box = trimesh.creation.box((0.05, 0.05, 0.05))
    with pytest.raises(InputError, match="not watertight: 1 open edges|not watertight"):
        check_mesh(PartMesh(box.vertices, box.faces[1:]))
    check_mesh(PartMesh(box.vertices, box.faces[1:]), watertight=False)  # open meshes pass when allowed
    with pytest.raises(InputError, match="point inwards"):
        check_mesh(PartMesh(box.vertices, box.faces[:, ::-1]))
    flipped = box.faces.copy()
    flipped[0] = flipped[0, ::-1]
    with pytest.raises(InputError, match="consistently oriented"):
        check_mesh(PartMesh(box.vertices, flipped))
    fin = np.concatenate([box.faces, [[0, 1, 8]]])  # a third face on an edge
    with pytest.raises(InputError, match="non-manifold"):
        check_mesh(PartMesh(np.concatenate([box.vertices, [[0.1, 0.1, 0.1]]]), fin))
    with pytest.raises(InputError, match="millimetres"):
        check_mesh(PartMesh(box.vertices * 1000, box.faces))
    verts = box.vertices.copy()
    verts[0] = np.nan
    with pytest.raises(InputError, match="1 vertices with NaN"):
        check_mesh(PartMesh(verts, box.faces))
    with pytest.raises(InputError, match="non-empty"):
        check_mesh(PartMesh(np.zeros((0, 3)), box.faces))
    with pytest.raises(InputError, match="triangles"):
        check_mesh(PartMesh(box.vertices, np.zeros((0, 3), dtype=np.int64)))
    with pytest.raises(InputError, match="integer"):
        check_mesh(PartMesh(box.vertices, box.faces.astype(float)))
    with pytest.raises(InputError, match="index vertices"):
        check_mesh(PartMesh(box.vertices, box.faces + 5))
    with pytest.raises(InputError, match="face_labels has shape"):
        check_mesh(PartMesh(box.vertices, box.faces, np.zeros(3, dtype=np.int64), ("body",)))
    with pytest.raises(InputError, match="no part name"):
        check_mesh(PartMesh(box.vertices, box.faces, np.full(12, 2), ("body", "cap")))
    flat = trimesh.creation.box((0.05, 0.05, 0.001))
    with pytest.raises(InputError, match="planar"):
        check_mesh(_mesh(flat))
