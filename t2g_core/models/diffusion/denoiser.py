"""The TextGraspDiff network: predicts the clean grasp g0 from a noisy grasp, its timestep and the condition.

A Transformer over grasp tokens with a timestep residual block per layer and
cross-attention from the noisy grasp to the fused (point, text) condition.
It knows nothing of the noise schedule; ``prepare`` takes the timesteps a
sampler will visit, so that what is fixed for a request (the condition's
keys/values per layer, every timestep's embedding per layer) is computed
once instead of at each of the T network calls.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from t2g_core.models.blocks import (ContextGroups, GraspHead, GraspTokens, GraspTransformer, TransformerConfig,
                                    context_rows, sinusoidal_embedding)


@dataclass
class PreparedCondition:
    """What ``Denoiser.denoise`` reuses across steps: per layer the condition's keys and values
    (P, h, M, C/h), per layer the projected timestep embeddings (S, C) (row i for timestep i of
    the prepared timesteps), and the condition row of each grasp (B,), those rows grouped per
    condition where there are few conditions (``blocks.context_rows``), or None."""

    cond_kv: list[tuple[torch.Tensor, torch.Tensor]]
    time: list[torch.Tensor]
    cond_index: torch.Tensor | ContextGroups | None


class Denoiser(nn.Module):
    """f(g_t, t, c) -> g0. g_t: (B, D) normalised; t: (B,) long; cond: (P, M, C) with
    cond_index (B,) naming each grasp's condition row (None: P == B) -> (B, D)."""

    def __init__(self, cfg: TransformerConfig, grasp_dim: int = 66):
        super().__init__()
        self.dim = cfg.dim
        self.tokens = GraspTokens(grasp_dim, cfg)
        self.time_mlp = nn.Sequential(nn.Linear(cfg.dim, cfg.dim), nn.SiLU(), nn.Linear(cfg.dim, cfg.dim))
        self.transformer = GraspTransformer(cfg, vec_dim=cfg.dim)
        self.head = GraspHead(grasp_dim, cfg)

    def forward(
        self, g_t: torch.Tensor, t: torch.Tensor, cond: torch.Tensor, cond_index: torch.Tensor | None = None
    ) -> torch.Tensor:
        temb = self.time_mlp(sinusoidal_embedding(t, self.dim))  # (B, C)
        return self.head(self.transformer(self.tokens(g_t), cond, temb, cond_index))

    def prepare(self, cond: torch.Tensor, timesteps: torch.Tensor,
                cond_index: torch.Tensor | None = None) -> PreparedCondition:
        """Precompute for denoising with condition cond (P, M, C) at any of ``timesteps`` (S,) long."""
        temb = self.time_mlp(sinusoidal_embedding(timesteps.to(cond.device), self.dim))  # (S, C)
        return PreparedCondition(self.transformer.project(cond), self.transformer.project_vector(temb),
                                 context_rows(cond_index, cond.shape[0]))

    def denoise(self, g_t: torch.Tensor, step: int, prepared: PreparedCondition) -> torch.Tensor:
        """``forward`` at the prepared timestep ``timesteps[step]``, shared by all B rows of g_t (B, D)."""
        time = [p[step:step + 1] for p in prepared.time]  # (1, C): the same timestep for every grasp
        return self.head(self.transformer.run(self.tokens(g_t), prepared.cond_kv, time, prepared.cond_index))
