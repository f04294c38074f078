"""A signed distance grid of a closed mesh, queried differentiably in torch (metres, negative inside).

Building (``SDFGrid.from_mesh``): the sign comes from exact Embree ray-parity
inside tests; the distance near the surface (``BAND_CELLS`` cells) from exact
point-triangle distances to the faces of the nearest dense surface samples,
and farther out from the closest surface point of a neighbouring grid point
(a distance transform, then jump flooding).
The grid values are near the exact distances (``scripts/bench_sdf.py``
measures how near). Queries interpolate trilinearly, which rounds
features smaller than a cell (``spacing`` = longest side / (resolution - 1),
about 2-4 mm at 64^3): a blade thinner than a cell may read as outside, so
raise ``resolution`` for thin parts. Points outside the grid get the value at
the nearest grid point plus their distance to the grid box, so the value keeps
growing away from the object and the gradient points outward.
"""
from __future__ import annotations

import numpy as np
import torch
import trimesh
from scipy import ndimage
from scipy.spatial import cKDTree

from t2g_core.errors import InputError
from t2g_core.geometry.inside import MeshLike, as_trimesh

BAND_CELLS = 2.0  # point-triangle distances within this many cells of the surface
NEIGHBOURS = 12  # candidate faces per grid point in the band (faces of the nearest samples)
MAX_SAMPLES = 400_000
PROPAGATION_STEPS = (4, 2, 1)


def _grid_distances(tm: trimesh.Trimesh, lo: np.ndarray, shape: tuple[int, int, int], spacing: float,
                    seed: int) -> np.ndarray:
    """Unsigned distance (X, Y, Z) m from the grid points to the surface (accuracy in the module docstring).

    Point-triangle distances in a band around the surface; every other grid
    point takes the closest surface point of its nearest band point (a
    Euclidean distance transform), refined by jump flooding. This avoids
    far-field KD queries, which crawl near the medial axis (a sphere's centre).
    """
    shape_a = np.asarray(shape)
    # Samples about spacing/2 apart
    count = int(np.clip(tm.area / (0.5 * spacing) ** 2, 20 * len(tm.faces) ** 0.5, MAX_SAMPLES))
    samples, face = trimesh.sample.sample_surface(tm, count, seed=np.random.default_rng(seed))
    # Plus every face's centroid, so that small faces always have a sample of their own.
    samples = np.concatenate([samples, tm.triangles_center])
    face = np.concatenate([face, np.arange(len(tm.faces))])
    # Band: grid points around every cell that holds a sample, grown by BAND_CELLS.
    cell = np.clip(np.floor((samples - lo) / spacing).astype(np.int64), 0, shape_a - 2)
    near = np.zeros(shape, dtype=bool)
    near[cell[:, 0], cell[:, 1], cell[:, 2]] = True
    near = ndimage.binary_dilation(near, structure=np.ones((3, 3, 3), bool), iterations=int(np.ceil(BAND_CELLS)))
    band = np.argwhere(near)
    band_pts = lo + spacing * band
    _, idx = cKDTree(samples).query(band_pts, k=min(NEIGHBOURS, len(samples)), workers=-1)
    cand = face[idx.reshape(len(band), -1)]  # (B, K) candidate faces: those of the nearest samples
    # Unique (band point, face) pairs: neighbouring samples often share a face.
    cand = np.sort(cand, axis=1)
    keep = np.ones(cand.shape, dtype=bool)
    keep[:, 1:] = cand[:, 1:] != cand[:, :-1]
    row = np.broadcast_to(np.arange(len(band))[:, None], cand.shape)[keep]
    col = cand[keep]
    closest = trimesh.triangles.closest_point(tm.triangles[col], band_pts[row])
    d2 = np.sum((closest - band_pts[row]) ** 2, axis=1)
    order = np.lexsort((d2, row))  # grouped by band point, its nearest candidate first
    first = order[np.r_[True, row[order][1:] != row[order][:-1]]]
    best = closest[first]  # (B, 3) closest surface point per band point, in band order
    closest_grid = np.zeros(shape + (3,))
    closest_grid[near] = best
    # Every other grid point starts from the closest surface point of its nearest band point ...
    _, nearest = ndimage.distance_transform_edt(~near, return_indices=True)
    src = closest_grid[nearest[0], nearest[1], nearest[2]].astype(np.float32)
    pts = (lo + spacing * np.stack(np.indices(shape), axis=-1)).astype(np.float32)
    diff = pts - src
    dist2 = np.einsum("...i,...i->...", diff, diff)
    # ... then adopts a neighbour's closest point when that one is nearer (jump flooding). Every
    # candidate is a true surface point, so this only tightens the distance, band included.
    for step in PROPAGATION_STEPS:
        for off in _OFFSETS * step:
            dst_sl, src_sl = _shifted(off, shape)
            theirs = src[src_sl].copy()  # src is updated in place below
            diff = pts[dst_sl] - theirs
            d2 = np.einsum("...i,...i->...", diff, diff)
            better = d2 < dist2[dst_sl]
            np.copyto(src[dst_sl], theirs, where=better[..., None])
            np.copyto(dist2[dst_sl], d2, where=better)
    return np.sqrt(dist2.astype(np.float64))


_OFFSETS = np.array([o for o in np.ndindex(3, 3, 3) if o != (1, 1, 1)]) - 1  # the 26 neighbour directions


def _shifted(off: np.ndarray, shape: tuple[int, int, int]) -> tuple[tuple[slice, ...], tuple[slice, ...]]:
    """Slices (dst, src) with src = dst + off, both inside the grid."""
    dst = tuple(slice(max(0, -o), n - max(0, o)) for o, n in zip(off, shape))
    src = tuple(slice(max(0, o), n - max(0, -o)) for o, n in zip(off, shape))
    return dst, src


class SDFGrid(torch.nn.Module):
    """Signed distances on a regular grid with cubic cells; ``.to(device)`` moves it.

    values: (X, Y, Z) buffer, metres, negative inside; lo: (3,) buffer, the
    position of grid point (0, 0, 0) in m; spacing: cell size in m.
    """

    values: torch.Tensor
    lo: torch.Tensor

    def __init__(self, values: torch.Tensor | np.ndarray, lo: torch.Tensor | np.ndarray, spacing: float):
        super().__init__()
        values = torch.as_tensor(values, dtype=torch.float32)
        if values.ndim != 3 or min(values.shape) < 2:
            raise InputError("SDF values must be an (X, Y, Z) grid with at least 2 points per axis, "
                             f"got {tuple(values.shape)}")
        self.register_buffer("values", values.contiguous())
        self.register_buffer("lo", torch.as_tensor(lo, dtype=torch.float32).reshape(3))
        self.spacing = float(spacing)

    @classmethod
    def from_mesh(cls, mesh: MeshLike, resolution: int = 64, padding: float = 0.03, seed: int = 0) -> "SDFGrid":
        """Grid over the mesh bounds grown by ``padding`` m, ``resolution`` points along the longest axis.

        The mesh must be closed (watertight) for the sign to mean anything.
        """
        if resolution < 4 or resolution > 512:
            raise InputError(f"SDF resolution must be within 4..512, got {resolution}")
        if padding < 0:
            raise InputError(f"SDF padding must be >= 0 m, got {padding}")
        tm = as_trimesh(mesh)
        if len(tm.faces) == 0:
            raise InputError("cannot build an SDF of a mesh without faces")
        lo = tm.bounds[0] - padding
        extent = tm.bounds[1] + padding - lo
        spacing = float(extent.max()) / (resolution - 1)
        if spacing <= 0:
            raise InputError("cannot build an SDF of a mesh with zero extent")
        shape = np.maximum(np.ceil(extent / spacing - 1e-9).astype(int) + 1, 2)
        shape = tuple(int(v) for v in shape)
        dist = _grid_distances(tm, lo, shape, spacing, seed)
        grid = (lo + spacing * np.stack(np.indices(shape), axis=-1)).reshape(-1, 3)
        inside = np.asarray(tm.contains(grid), dtype=bool).reshape(shape)
        values = np.where(inside, -dist, dist)
        return cls(values, lo, spacing)

    @property
    def hi(self) -> torch.Tensor:
        """(3,) position of the last grid point, m."""
        return self.lo + self.spacing * (torch.tensor(self.values.shape, device=self.lo.device) - 1)

    def query(self, points: torch.Tensor) -> torch.Tensor:
        """Signed distance (...) m at ``points`` (..., 3) m; differentiable w.r.t. ``points``."""
        if points.shape[-1] != 3:
            raise InputError(f"SDF query points must have shape (..., 3), got {tuple(points.shape)}")
        values = self.values.to(points.dtype)
        lo, hi = self.lo.to(points.dtype), self.hi.to(points.dtype)
        flat = points.reshape(-1, 3)
        inner = torch.minimum(torch.maximum(flat, lo), hi)
        outside = torch.linalg.vector_norm(flat - inner, dim=-1)
        # grid_sample wants coordinates in [-1, 1] ordered (W, H, D) = (z, y, x) for a (X, Y, Z) volume.
        norm = (2.0 * (inner - lo) / (hi - lo) - 1.0).flip(-1)
        sampled = torch.nn.functional.grid_sample(
            values[None, None], norm.view(1, -1, 1, 1, 3), mode="bilinear", padding_mode="border", align_corners=True
        ).view(-1)
        return (sampled + outside).view(points.shape[:-1])

    def forward(self, points: torch.Tensor) -> torch.Tensor:
        """Same as ``query``."""
        return self.query(points)

    def gradient(self, points: torch.Tensor) -> torch.Tensor:
        """d SDF / d point (..., 3) by autograd (unit length away from the medial axis; zero where flat)."""
        with torch.enable_grad():
            p = points.detach().requires_grad_(True)
            (grad,) = torch.autograd.grad(self.query(p).sum(), p)
        return grad

    def extra_repr(self) -> str:
        return f"shape={tuple(self.values.shape)}, spacing={self.spacing:.4g} m"
