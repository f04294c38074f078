"""The shared condition encoder: PointNet++ on the cloud, projected text tokens, fusion.

One cloud may serve several grasps (``cloud_index``): the point encoder runs
once per cloud and the fusion once per (cloud, prompt), which is what makes
training affordable on a CPU and lets inference encode an object once for
many grasps.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn

from t2g_core.models.fusion import FusionConfig, build_fusion
from t2g_core.models.pointnet2 import PointLevels, PointNet2, PointNet2Config
from t2g_core.models.text_encoder import TextBatch


@dataclass
class ConditionConfig:
    """num_points: cloud size the model takes; xyz_scale: metres that map to 1 in the centroid
    position embedding (about an object's half-size); dim: width of the fused tokens; text_dim:
    width of the frozen text encoder's tokens (``text_encoder`` names it)."""

    num_points: int = 2048
    xyz_scale: float = 0.1
    point: PointNet2Config = field(default_factory=PointNet2Config)
    fusion: FusionConfig = field(default_factory=FusionConfig)
    text_encoder: str = "minilm"
    text_dim: int = 384
    dim: int = 128


class ConditionEncoder(nn.Module):
    """(cloud, prompt) -> fused condition tokens (B, M, dim), one token per PointNet++ centroid.

    Each token also carries an embedding of its centroid position, since the
    grasp's translation is absolute in the (centred) cloud frame.
    """

    def __init__(self, cfg: ConditionConfig, *, with_propagation: bool = False):
        super().__init__()
        self.cfg = cfg
        self.points = PointNet2(cfg.point, with_propagation=with_propagation, coarse_channels=cfg.dim)
        self.point_proj = nn.Linear(cfg.point.out_channels, cfg.dim)
        self.xyz_embed = nn.Sequential(nn.Linear(3, cfg.dim), nn.GELU(), nn.Linear(cfg.dim, cfg.dim))
        self.text_proj = nn.Sequential(nn.Linear(cfg.text_dim, cfg.dim), nn.LayerNorm(cfg.dim))
        self.fusion = build_fusion(cfg.dim, cfg.fusion)

    def forward(
        self,
        points: torch.Tensor,
        text: TextBatch,
        *,
        normals: torch.Tensor | None = None,
        cloud_index: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, PointLevels]:
        """points: (C, N, 3) m, centred; text: B prompts; cloud_index: (B,) long cloud of each
        prompt (default: prompt i on cloud i, so B == C). -> tokens (B, M, dim), point levels (per cloud).
        """
        levels = self.points(points, normals)
        feats = self.point_proj(levels.feats2) + self.xyz_embed(levels.xyz2 / self.cfg.xyz_scale)  # (C, M, dim)
        if cloud_index is not None:
            feats = feats[cloud_index]
        elif feats.shape[0] != text.tokens.shape[0]:
            raise ValueError(f"{feats.shape[0]} clouds for {text.tokens.shape[0]} prompts: pass cloud_index")
        return self.fusion(feats, self.text_proj(text.tokens), text.mask), levels


class Conditioned(nn.Module):
    """A grasp model conditioned on cloud-and-text tokens of its ``self.condition`` (a ConditionEncoder)."""

    condition: ConditionEncoder

    def encode(
        self,
        points: torch.Tensor,
        text: TextBatch,
        *,
        normals: torch.Tensor | None = None,
        cloud_index: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Condition tokens (P, M, C) for centred clouds (C, N, 3) m and P prompts (see ``ConditionEncoder``)."""
        return self.condition(points, text, normals=normals, cloud_index=cloud_index)[0]
