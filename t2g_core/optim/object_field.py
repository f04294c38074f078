"""Distance fields of an object known only as a point cloud, for the contact optimisation.

One grid per request, three channels, all in metres:
0. signed distance to the object (negative inside): each point is a small
   sphere of radius ``point_radius``, and the interior of closed shells
   (found by filling the voxelised cloud) counts as inside, as do grid points
   with cloud points on both sides of the surface at their nearest point
   (handles, walls and blades too thin for the filled voxels to have an
   interior), so thin parts and solid bodies both repel the hand;
1. distance to the points of the named part (from the segmenter's mask);
2. distance to the remaining points.
Queries interpolate trilinearly (the values of ``torch.nn.functional.grid_sample``
with ``align_corners=True`` and border padding) and are differentiable in the
query points; outside the grid the distance to the grid box is added so
gradients still point back. A query gathers each point's 8 corner values and
blends them per coordinate plane; its backward pass is written out (the
interpolant's closed-form gradient, computed alongside the values), since
the optimiser queries ~10^4 points per iteration and autograd's many small
nodes, or grid_sample's backward, cost several times more on a CPU.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import torch
from scipy import ndimage
from scipy.spatial import cKDTree

SDF, PART, REST = 0, 1, 2
# A grid point within SHEET_BAND_M of the cloud lies inside a thin part when at least SHEET_SHARE of
# its SHEET_NEIGHBOURS nearest points lie on either side of the surface at the nearest one. The band
# keeps a finger's room (a mug handle's opening of 2 cm and more) outside.
SHEET_BAND_M, SHEET_SHARE, SHEET_NEIGHBOURS = 0.008, 0.15, 16


@dataclass
class ObjectField:
    """grid: (1, 3, R, R, R) channels (sdf, d_part, d_rest), indexed [z, y, x];
    lo, hi: (3,) corners of the grid box in the cloud's frame (m)."""

    grid: torch.Tensor
    lo: torch.Tensor
    hi: torch.Tensor

    def __post_init__(self) -> None:
        r = self.grid.shape[-1]
        if self.grid.ndim != 5 or self.grid.shape[-3:] != (r, r, r) or r < 2:
            raise ValueError(f"the grid must be (1, C, R, R, R) with R >= 2, got {tuple(self.grid.shape)}")
        # per channel subset a (C, R^3) table, flat index (z * R + y) * R + x
        self._planes = {(SDF, PART, REST): self.grid.reshape(self.grid.shape[1], -1)}

    def to(self, device: torch.device | str) -> "ObjectField":
        return ObjectField(self.grid.to(device), self.lo.to(device), self.hi.to(device))

    def query(self, points: torch.Tensor, channels: tuple[int, ...] = (SDF, PART, REST)) -> torch.Tensor:
        """Field values at points (..., 3) m -> (..., len(channels)) m, by default sdf, d_part, d_rest.

        Differentiable (first order) in ``points``. Works on per-coordinate
        planes, so points that view a coordinate-major tensor (``VertexSubset``'s
        vertices) are never interleaved.
        """
        xyz = points.movedim(-1, 0).to(self.grid.dtype)
        planes = self._channel_planes(channels)
        if torch.is_grad_enabled() and xyz.requires_grad:
            return _Trilinear.apply(xyz, planes, self.lo, self.hi).movedim(0, -1)
        return _interpolate(xyz, planes, self.lo, self.hi, gradient=False)[0].movedim(0, -1)

    def values_and_gradients(self, xyz: torch.Tensor, channels: tuple[int, ...], *,
                             gradient: bool = True) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Values (C, ...) m and their gradients (C, 3, ...) in the points (None without ``gradient``) at
        points xyz (3, ...) m, coordinate first; no autograd: for callers that write their own backward."""
        return _interpolate(xyz.to(self.grid.dtype), self._channel_planes(channels), self.lo, self.hi,
                            gradient=gradient)

    def _channel_planes(self, channels: tuple[int, ...]) -> torch.Tensor:
        channels = tuple(channels)
        if channels not in self._planes:
            self._planes[channels] = self._planes[(SDF, PART, REST)][list(channels)].contiguous()
        return self._planes[channels]


def _interpolate(xyz: torch.Tensor, planes: torch.Tensor, lo: torch.Tensor, hi: torch.Tensor, *, gradient: bool):
    """Values (C, ...) at points xyz (3, ...) of (C, R^3) planes over the box [lo, hi] (m), plus the
    distance to the box; with ``gradient`` also their gradient (C, 3, ...) in the points (else None)."""
    r = round(planes.shape[1] ** (1.0 / 3.0))
    shape = xyz.shape[1:]
    lo, hi = lo.view(3, *[1] * len(shape)), hi.view(3, *[1] * len(shape))
    scale = (r - 1) / (hi - lo)                    # grid cells per metre, per axis
    inside = torch.minimum(torch.maximum(xyz, lo), hi)
    off = xyz - inside                             # (3, ...) displacement out of the box
    outside = bool(off.any())                      # rare: the box pads the cloud by ``padding``
    u = (inside - lo) * scale                      # continuous grid index in [0, R - 1]
    cell = u.floor().clamp_(max=r - 2)
    fx, fy, fz = (u - cell).unbind(0)
    # lower corner of each point's cell, then its 8 corners; int32 (exact in float below 2^24)
    flat = (cell * _strides(r, xyz.dtype, xyz.device).view(3, *[1] * len(shape))).sum(0).int().reshape(-1)
    v = planes.index_select(1, (_corner_offsets(r, flat.device) + flat).reshape(-1))
    v = v.view(-1, 2, 2, 2, *shape)                    # (C, dz, dy, dx, ...)
    vx = torch.lerp(v[:, :, :, 0], v[:, :, :, 1], fx)  # (C, dz, dy, ...)
    vy = torch.lerp(vx[:, :, 0], vx[:, :, 1], fy)      # (C, dz, ...)
    out = torch.lerp(vy[:, 0], vy[:, 1], fz)
    dist = off.square().sum(0).sqrt() if outside else None
    if dist is not None:
        out = out + dist
    if not gradient:
        return out, None
    # d value / d (fx, fy, fz), then per metre
    gx = v[:, :, :, 1] - v[:, :, :, 0]
    gx = torch.lerp(gx[:, :, 0], gx[:, :, 1], fy)
    gx = torch.lerp(gx[:, 0], gx[:, 1], fz)
    gy = vx[:, :, 1] - vx[:, :, 0]
    gy = torch.lerp(gy[:, 0], gy[:, 1], fz)
    grad = torch.stack([gx, gy, vy[:, 1] - vy[:, 0]], 1)
    if dist is None:
        return out, grad * scale
    # border padding: no slope along an axis outside the box; the box distance's gradient instead
    return out, grad * (scale * (off == 0)) + off / dist.clamp_min(1e-30)


@functools.lru_cache(maxsize=8)
def _corner_offsets(r: int, device: torch.device) -> torch.Tensor:
    """(8, 1) int32 flat offsets of a cell's corners in an R^3 grid, ordered (dz, dy, dx) as a (2, 2, 2) block."""
    return torch.tensor([[dz * r * r + dy * r + dx] for dz in (0, 1) for dy in (0, 1) for dx in (0, 1)],
                        dtype=torch.int32, device=device)


@functools.lru_cache(maxsize=8)
def _strides(r: int, dtype: torch.dtype, device: torch.device) -> torch.Tensor:
    """(3,) flat-index strides of x, y, z in an R^3 grid indexed [z, y, x]."""
    return torch.tensor([1.0, r, r * r], dtype=dtype, device=device)


class _Trilinear(torch.autograd.Function):
    """``_interpolate`` with its closed-form backward pass (first order)."""

    @staticmethod
    def forward(ctx, xyz: torch.Tensor, planes: torch.Tensor, lo: torch.Tensor, hi: torch.Tensor) -> torch.Tensor:
        out, grad = _interpolate(xyz, planes, lo, hi, gradient=True)
        ctx.save_for_backward(grad)
        return out

    @staticmethod
    @torch.autograd.function.once_differentiable
    def backward(ctx, grad_out: torch.Tensor):
        (grad,) = ctx.saved_tensors
        return (grad_out.unsqueeze(1) * grad).sum(0), None, None, None


def build_object_field(
    points: np.ndarray,
    part_mask: np.ndarray | None = None,
    *,
    resolution: int = 48,
    padding: float = 0.05,
    point_radius: float = 0.002,
    device: torch.device | str = "cpu",
) -> ObjectField:
    """Build the field of a cloud (N, 3) m; ``part_mask`` (N,) bool marks the named part.

    Without a mask (or an empty one, or one of every point) the part channel equals the whole
    object and the rest channel is 1 m everywhere (no other part).
    """
    pts = np.asarray(points, dtype=np.float64)
    lo = pts.min(0) - padding
    hi = pts.max(0) + padding
    axes = [np.linspace(lo[i], hi[i], resolution) for i in range(3)]
    zz, yy, xx = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    centres = np.stack([xx, yy, zz], -1).reshape(-1, 3)

    tree = cKDTree(pts)
    mask = np.zeros(len(pts), bool) if part_mask is None else np.asarray(part_mask, bool)
    if mask.any() and not mask.all():
        d_part, _ = cKDTree(pts[mask]).query(centres, workers=-1)
        d_rest, _ = cKDTree(pts[~mask]).query(centres, workers=-1)
        d_all = np.minimum(d_part, d_rest)  # the nearest point is the nearer of the two nearest: one query saved
    else:
        d_all, _ = tree.query(centres, workers=-1)
        # one channel is the whole object; the other part is nowhere (1 m away), so a term that
        # keeps the hand off it does nothing
        d_part, d_rest = d_all, np.full_like(d_all, 1.0)
    # every point's nearest cloud points, itself first: the shell's spacing and the sheets' normals
    self_d, self_nn = tree.query(pts, k=max(2, min(8, len(pts))), workers=-1)
    spacing = float(np.median(self_d[:, 1]))
    inside = (_inside(spacing, d_all, lo, hi, resolution).reshape(-1)
              | _between_sheets(pts, tree, self_nn, centres, d_all))
    sdf = np.where(inside, -d_all, d_all - point_radius)

    grid = np.stack([sdf, d_part, d_rest]).reshape(1, 3, resolution, resolution, resolution)
    return ObjectField(
        torch.as_tensor(grid, dtype=torch.float32, device=device),
        torch.as_tensor(lo, dtype=torch.float32, device=device),
        torch.as_tensor(hi, dtype=torch.float32, device=device),
    )


def _inside(spacing: float, d_all, lo, hi, resolution) -> np.ndarray:
    """(R, R, R) bool: grid points inside a closed shell of the cloud whose points lie ``spacing`` m
    apart (median nearest-neighbour distance); ``d_all`` (R^3,) m: each grid point's distance to it.

    The voxels near the points form a shell (thick enough to close the gaps
    between neighbouring points); the holes it encloses are filled; shell
    voxels nearer the filled interior than the exterior count as inside too.
    Open shells (partial views) enclose nothing, so only the point spheres repel.
    """
    pitch = float((hi - lo).max() / (resolution - 1))
    shell = (d_all <= 0.87 * pitch + 1.5 * spacing).reshape(resolution, resolution, resolution)
    filled = ndimage.binary_fill_holes(shell)
    interior = filled & ~shell
    if not interior.any():
        return interior
    to_interior = ndimage.distance_transform_edt(~interior)
    to_exterior = ndimage.distance_transform_edt(filled)
    return interior | (shell & filled & (to_interior < to_exterior))


def _between_sheets(pts: np.ndarray, tree: cKDTree, own: np.ndarray, centres: np.ndarray,
                    d_all: np.ndarray) -> np.ndarray:
    """(M,) bool: grid centres (M, 3) m within ``SHEET_BAND_M`` of the cloud ``pts`` (N, 3) m whose
    nearest points lie on both sides of the surface at the nearest one; ``d_all`` (M,) m: each
    centre's distance to the cloud. That surface's normal is the smallest principal axis of the
    nearest point's own neighbours ``own`` (N, <= 8) (indices, itself first), which lie on one sheet."""
    near = np.flatnonzero(d_all < SHEET_BAND_M)
    out = np.zeros(len(centres), bool)
    k = min(SHEET_NEIGHBOURS, len(pts))
    if len(near) == 0 or k < 4:
        return out
    spread = pts[own] - pts[own].mean(1, keepdims=True)
    normals = np.linalg.eigh(np.einsum("nki,nkj->nij", spread, spread))[1][:, :, 0]   # (N, 3)
    _, nn = tree.query(centres[near], k=k, workers=-1)                                 # (C, k), nearest first
    offset = np.einsum("cki,ci->ck", pts[nn] - centres[near, None], normals[nn[:, 0]])
    level = 0.3 * d_all[near, None]  # clearly off the centre's level: a third of its gap to the cloud
    share = np.minimum((offset > level).mean(1), (offset < -level).mean(1))
    out[near] = share >= SHEET_SHARE
    return out
