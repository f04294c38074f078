"""PointNet++ (Qi et al., NeurIPS 2017) in plain PyTorch: no compiled extension.

Sampling, grouping and interpolation are batched tensor ops; the Python
loops are over the centroids of farthest point sampling (batched over B) and
over index chunks of the ball query (batched over every centre).
Coordinates are metres in whatever frame the caller uses (the models feed
clouds centred at their centroid).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn


def square_distance(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Squared distances between two batched point sets.

    a: (B, N, 3), b: (B, M, 3) -> (B, N, M), clamped at 0.
    """
    # Expanded form avoids the (B, N, M, 3) intermediate.
    d = (a * a).sum(-1, keepdim=True) + (b * b).sum(-1).unsqueeze(1) - 2.0 * a @ b.transpose(1, 2)
    return d.clamp_min_(0.0)


def gather_points(x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """Pick rows of ``x`` per batch: x (B, N, C), idx (B, *S) long -> (B, *S, C)."""
    b, _, c = x.shape
    flat = idx.reshape(b, -1)
    out = torch.gather(x, 1, flat.unsqueeze(-1).expand(-1, -1, c))
    return out.reshape(*idx.shape, c)


@torch.no_grad()
def farthest_point_sample(xyz: torch.Tensor, m: int) -> torch.Tensor:
    """Indices of ``m`` farthest-point samples per batch, starting at point 0.

    xyz: (B, N, 3) -> (B, m) long. Deterministic; callers that want a random
    start shuffle the points first (the datasets do). Squared distances are
    summed per axis in x, y, z order in the input dtype, so the CPU (NumPy) and
    device (torch) loops pick the same points.
    """
    b, n, _ = xyz.shape
    if m > n:
        raise ValueError(f"cannot sample {m} centroids from {n} points")
    if xyz.device.type == "cpu":
        # NumPy's per-call overhead is a fraction of torch's on (B, N) arrays: the loop is m calls long.
        return torch.from_numpy(_fps_numpy(xyz.detach().numpy(), m))
    coords = xyz.permute(2, 0, 1)  # (3, B, N): per-axis planes are much faster than a last dim of 3
    idx = torch.zeros(b, m, dtype=torch.long, device=xyz.device)
    nearest = torch.full((b, n), float("inf"), device=xyz.device, dtype=xyz.dtype)
    far = torch.zeros(b, 1, dtype=torch.long, device=xyz.device)
    for i in range(m):
        idx[:, i : i + 1] = far
        d = torch.zeros_like(nearest)
        for axis in coords:
            d += (axis - axis.gather(1, far)) ** 2
        torch.minimum(nearest, d, out=nearest)
        far = nearest.argmax(-1, keepdim=True)
    return idx


def _fps_numpy(xyz: np.ndarray, m: int) -> np.ndarray:
    """``farthest_point_sample`` on a (B, N, 3) array -> (B, m) int64, with preallocated buffers."""
    b, n, _ = xyz.shape
    coords = np.ascontiguousarray(xyz.transpose(2, 0, 1).reshape(3, b * n))
    idx = np.zeros((b, m), dtype=np.int64)
    nearest = np.full((b, n), np.inf, dtype=xyz.dtype)
    d, t = np.empty_like(nearest), np.empty_like(nearest)
    base = np.arange(b) * n
    far = np.zeros(b, dtype=np.int64)
    for i in range(m):
        idx[:, i] = far
        centre = coords[:, base + far]  # (3, B)
        np.subtract(coords[0].reshape(b, n), centre[0, :, None], out=d)
        np.multiply(d, d, out=d)
        for axis in (1, 2):
            np.subtract(coords[axis].reshape(b, n), centre[axis, :, None], out=t)
            np.multiply(t, t, out=t)
            d += t
        np.minimum(nearest, d, out=nearest)
        far = nearest.argmax(-1)
    return idx


def _axis_sq_dist(planes: torch.Tensor, centres: torch.Tensor) -> torch.Tensor:
    """Squared distances summed per axis in x, y, z order (elementwise, so any chunk of the points
    gives the same values): planes (3, *S, C) point coordinates, centres (*S', 3) broadcastable
    against them -> (*S, C)."""
    d = planes[0] - centres[..., 0:1]
    d.square_()
    for a in (1, 2):
        d += (planes[a] - centres[..., a : a + 1]).square_()
    return d


@torch.no_grad()
def ball_query(xyz: torch.Tensor, centres: torch.Tensor, radius: float, k: int, chunk: int = 256) -> torch.Tensor:
    """Up to ``k`` neighbours of each centre within ``radius`` (metres).

    PointNet++ semantics: the first ``k`` points in index order that lie
    within the ball, padded by repeating the first one found. A centre with
    no point in its ball gets its nearest point (so grouping never reads
    garbage). xyz: (B, N, 3), centres: (B, M, 3) -> (B, M, k) long.

    The points are scanned ``chunk`` indices at a time and a ball stops being
    searched once it holds ``k`` points, so a dense cloud costs about k / (its
    share in the ball) points per centre instead of N.
    """
    b, n, _ = xyz.shape
    m = centres.shape[1]
    dev = xyz.device
    r2 = radius * radius
    planes = xyz.permute(2, 0, 1)  # (3, B, N)
    flat = centres.reshape(b * m, 3)
    row_batch = torch.arange(b, device=dev).repeat_interleave(m)
    out = torch.full((b * m, k), n, dtype=torch.long, device=dev)
    count = torch.zeros(b * m, dtype=torch.long, device=dev)
    pending = None  # None: every ball (first chunk, broadcast over the batch without gathering)
    for start in range(0, n, chunk):
        part = planes[:, :, start : start + chunk]  # (3, B, C)
        if pending is None:
            inside = (_axis_sq_dist(part.unsqueeze(2), centres) < r2).view(b * m, -1)
            rows, before = torch.arange(b * m, device=dev), 0
        else:
            inside = _axis_sq_dist(part[:, row_batch[pending]], flat[pending]) < r2
            rows, before = pending, count[pending, None]
        rank = inside.cumsum(-1) + before  # 1-based rank of each point in its ball
        r, j = (inside & (rank <= k)).nonzero(as_tuple=True)
        out[rows[r], rank[r, j] - 1] = j + start
        count[rows] = rank[:, -1]
        pending = (count < k).nonzero().squeeze(1)
        if len(pending) == 0:
            break
    first = out[:, :1]
    empty = (first[:, 0] == n).nonzero().squeeze(1)
    if len(empty):
        first[empty, 0] = _axis_sq_dist(planes[:, row_batch[empty]], flat[empty]).argmin(-1)
    return torch.where(out < n, out, first).view(b, m, k)


def grouped_first_layer(
    layer: nn.Linear,
    xyz: torch.Tensor,
    feats: torch.Tensor | None,
    centres: torch.Tensor,
    idx: torch.Tensor,
    radius: float = 1.0,
) -> torch.Tensor:
    """First MLP layer over ball neighbourhoods, evaluated before grouping.

    Equals ``layer(cat([(xyz_j - centre_i) / radius, feats_j]))`` for every
    neighbour j of centre i (offsets scaled to the unit ball, so metre-sized
    offsets do not drown in the bias), but since the layer is linear it runs
    on the N points and M centres instead of the M*k neighbours (the dominant
    cost on a CPU). xyz: (B, N, 3); feats: (B, N, C) or None; centres:
    (B, M, 3); idx: (B, M, k) -> (B, M, k, out_features).
    """
    xyz, centres = xyz / radius, centres / radius
    per_point = layer(xyz if feats is None else torch.cat([xyz, feats], dim=-1))  # (B, N, W)
    per_centre = centres @ layer.weight[:, :3].T  # (B, M, W)
    return gather_points(per_point, idx) - per_centre.unsqueeze(2)


def three_nn_interpolate(fine_xyz: torch.Tensor, coarse_xyz: torch.Tensor, coarse_feats: torch.Tensor) -> torch.Tensor:
    """Inverse-distance interpolation from the 3 nearest coarse points.

    fine_xyz: (B, N, 3), coarse_xyz: (B, M, 3), coarse_feats: (B, M, C) -> (B, N, C).
    """
    d2 = square_distance(fine_xyz, coarse_xyz)
    k = min(3, coarse_xyz.shape[1])
    d2, idx = d2.topk(k, dim=-1, largest=False)
    w = 1.0 / (d2 + 1e-8)
    w = w / w.sum(-1, keepdim=True)
    return (gather_points(coarse_feats, idx) * w.unsqueeze(-1)).sum(2)


def mlp(widths: tuple[int, ...], *, last_act: bool = True) -> nn.Sequential:
    """Shared per-point MLP on the last dim: Linear + LayerNorm + ReLU per layer."""
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(widths[:-1], widths[1:])):
        layers.append(nn.Linear(a, b))
        if last_act or i < len(widths) - 2:
            layers += [nn.LayerNorm(b), nn.ReLU(inplace=True)]
    return nn.Sequential(*layers)


class SetAbstraction(nn.Module):
    """Sample centroids by FPS, group a ball around each, PointNet (MLP + max) per group.

    No normalisation inside the grouped MLP (it would run on M*k rows); a
    LayerNorm follows the max-pool instead.
    """

    def __init__(self, num_centroids: int, radius: float, k: int, in_channels: int, widths: tuple[int, ...]):
        super().__init__()
        self.num_centroids, self.radius, self.k = num_centroids, radius, k
        self.first = nn.Linear(in_channels + 3, widths[0])
        rest: list[nn.Module] = []
        for a, b in zip(widths[:-1], widths[1:]):
            rest += [nn.ReLU(inplace=True), nn.Linear(a, b)]
        self.rest = nn.Sequential(*rest)  # the last ReLU follows the max-pool
        self.norm = nn.LayerNorm(widths[-1])

    def forward(self, xyz: torch.Tensor, feats: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor]:
        """xyz: (B, N, 3), feats: (B, N, C) or None -> centroids (B, M, 3), features (B, M, C')."""
        centres = gather_points(xyz, farthest_point_sample(xyz, self.num_centroids))
        idx = ball_query(xyz, centres, self.radius, self.k)
        h = self.rest(grouped_first_layer(self.first, xyz, feats, centres, idx, self.radius))  # (B, M, k, C')
        # max_k ReLU(h) == ReLU(max_k h), with the same gradient: the last ReLU runs on M rows, not M*k.
        return centres, self.norm(torch.relu(h.amax(dim=2)))


class FeaturePropagation(nn.Module):
    """Interpolate coarse features onto finer points, concat the skip features, MLP."""

    def __init__(self, in_channels: int, widths: tuple[int, ...]):
        super().__init__()
        self.mlp = mlp((in_channels, *widths))

    def forward(self, fine_xyz, fine_feats, coarse_xyz, coarse_feats) -> torch.Tensor:
        """(B, N, 3), (B, N, C1) or None, (B, M, 3), (B, M, C2) -> (B, N, C')."""
        up = three_nn_interpolate(fine_xyz, coarse_xyz, coarse_feats)
        x = up if fine_feats is None else torch.cat([up, fine_feats], dim=-1)
        return self.mlp(x)


@dataclass
class PointNet2Config:
    """Widths and radii of the point encoder (radii in metres, for object-sized clouds)."""

    use_normals: bool = False
    sa1_centroids: int = 256
    sa1_radius: float = 0.04
    sa1_k: int = 16
    sa1_widths: tuple[int, ...] = (32, 64)
    sa2_centroids: int = 64
    sa2_radius: float = 0.08
    sa2_k: int = 16
    sa2_widths: tuple[int, ...] = (64, 128)
    fp_widths: tuple[int, ...] = (64, 64)  # segmentation path only

    @property
    def out_channels(self) -> int:
        return self.sa2_widths[-1]


@dataclass
class PointLevels:
    """Outputs of the encoder at each resolution (for feature propagation).

    xyz0/feats0: input points (B, N, 3) and their input features (normals) or None;
    xyz1/feats1: (B, M1, 3), (B, M1, C1); xyz2/feats2: (B, M2, 3), (B, M2, C2).
    """

    xyz0: torch.Tensor
    feats0: torch.Tensor | None
    xyz1: torch.Tensor
    feats1: torch.Tensor
    xyz2: torch.Tensor
    feats2: torch.Tensor


class PointNet2(nn.Module):
    """Two set-abstraction levels; ``propagate`` lifts coarse features back to every point."""

    def __init__(self, cfg: PointNet2Config, *, with_propagation: bool = False, coarse_channels: int | None = None):
        super().__init__()
        self.cfg = cfg
        c0 = 3 if cfg.use_normals else 0
        self.sa1 = SetAbstraction(cfg.sa1_centroids, cfg.sa1_radius, cfg.sa1_k, c0, cfg.sa1_widths)
        self.sa2 = SetAbstraction(cfg.sa2_centroids, cfg.sa2_radius, cfg.sa2_k, cfg.sa1_widths[-1], cfg.sa2_widths)
        if with_propagation:
            c2 = coarse_channels or cfg.sa2_widths[-1]
            self.fp2 = FeaturePropagation(c2 + cfg.sa1_widths[-1], cfg.fp_widths)
            self.fp1 = FeaturePropagation(cfg.fp_widths[-1] + c0, cfg.fp_widths)

    def forward(self, points: torch.Tensor, normals: torch.Tensor | None = None) -> PointLevels:
        """points: (B, N, 3) m; normals: (B, N, 3) unit, required iff ``use_normals``."""
        if self.cfg.use_normals and normals is None:
            raise ValueError("this point encoder was built with use_normals=True; pass normals")
        feats0 = normals if self.cfg.use_normals else None
        xyz1, feats1 = self.sa1(points, feats0)
        xyz2, feats2 = self.sa2(xyz1, feats1)
        return PointLevels(points, feats0, xyz1, feats1, xyz2, feats2)

    def propagate(self, levels: PointLevels, coarse_feats: torch.Tensor) -> torch.Tensor:
        """Per-point features (B, N, fp_widths[-1]) from coarse features (B, M2, C) at ``levels.xyz2``."""
        f1 = self.fp2(levels.xyz1, levels.feats1, levels.xyz2, coarse_feats)
        return self.fp1(levels.xyz0, levels.feats0, levels.xyz1, f1)
