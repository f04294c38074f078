"""Transformer pieces shared by the diffusion denoiser and the CVAE.

A grasp is a short sequence of tokens (a linear read-out of the 66-d
vector); each layer takes a conditioning vector (the timestep embedding of
the DDPM, the latent code of the CVAE decoder) through a residual block,
then self-attention among the grasp tokens, cross-attention from the grasp
tokens to the fused (point, text) condition, and an MLP.

For sampling, the keys/values of the condition (the same at every step of a
request) are projected once (``GraspTransformer.project``) and handed to
``GraspTransformer.run``; the conditioning vector can arrive already
projected by each layer (``VectorResBlock.project``), which lets a sampler
project all of its timesteps' embeddings at once.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import torch
from torch import nn

from t2g_core.models.fusion import feed_forward


@dataclass
class TransformerConfig:
    """Width of the grasp tokens, their count, depth, heads, MLP ratio."""

    dim: int = 128
    num_tokens: int = 8
    layers: int = 4
    heads: int = 4
    ff_mult: int = 2


def sinusoidal_embedding(t: torch.Tensor, dim: int, max_period: float = 10_000.0) -> torch.Tensor:
    """Transformer-style embedding of (B,) timesteps (int or float) -> (B, dim)."""
    half = dim // 2
    freqs = torch.exp(-math.log(max_period) * torch.arange(half, device=t.device, dtype=torch.float32) / half)
    args = t.float().unsqueeze(-1) * freqs
    emb = torch.cat([torch.cos(args), torch.sin(args)], dim=-1)
    return torch.nn.functional.pad(emb, (0, dim % 2))


class VectorResBlock(nn.Module):
    """Residual block injecting a per-sample vector: x + MLP(LN(x) + W v); x (B, K, C), v (B, Dv)."""

    def __init__(self, dim: int, vec_dim: int):
        super().__init__()
        self.norm = nn.LayerNorm(dim)
        self.vec = nn.Sequential(nn.SiLU(), nn.Linear(vec_dim, dim))
        self.mlp = nn.Sequential(nn.SiLU(), nn.Linear(dim, dim), nn.SiLU(), nn.Linear(dim, dim))

    def project(self, v: torch.Tensor) -> torch.Tensor:
        """The vector's contribution (N, C) for vectors v (N, Dv)."""
        return self.vec(v)

    def inject(self, x: torch.Tensor, projected: torch.Tensor) -> torch.Tensor:
        """x + MLP(LN(x) + projected); projected (B, C), or (1, C) shared by every row."""
        return x + self.mlp(self.norm(x) + projected.unsqueeze(1))

    def forward(self, x: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
        return self.inject(x, self.project(v))


def condition_index(cond: torch.Tensor, num: int) -> torch.Tensor | None:
    """Row of ``cond`` for each of ``num`` grasps: all row 0 for one condition, None for one row each."""
    if cond.shape[0] == 1:
        return torch.zeros(num, dtype=torch.long, device=cond.device)
    if cond.shape[0] == num:
        return None
    raise ValueError(f"cond has {cond.shape[0]} rows; expected 1 or {num}")


# Up to this many distinct contexts (a sampling run's prompt and its part-free twin) are attended
# one at a time instead of copying a context's keys and values for every query row; batches with
# more contexts (training's, one per cloud and prompt) gather them.
GROUPED_CONTEXTS = 4


@dataclass(frozen=True)
class ContextGroups:
    """The query rows of each of a few contexts, found once for a sampling run: finding them anew
    in every layer and step would cost a device sync each time on a GPU.

    rows: per context row p (in order), the long tensor of query rows that attend to it.
    """

    rows: tuple[torch.Tensor, ...]

    @property
    def size(self) -> int:
        """The number of query rows (B) in all."""
        return sum(len(r) for r in self.rows)

    @classmethod
    def of(cls, index: torch.Tensor, contexts: int) -> "ContextGroups":
        """Groups of ``index`` (B,) long over ``contexts`` rows; IndexError where it names another row."""
        groups = cls(tuple((index == row).nonzero().squeeze(1) for row in range(contexts)))
        if groups.size != len(index):  # as the gather would, refuse a row that is not there
            raise IndexError(f"index names context rows outside 0..{contexts - 1}")
        return groups


def context_rows(index: torch.Tensor | None, contexts: int) -> "torch.Tensor | ContextGroups | None":
    """What attention takes for query rows ``index`` (B,) of ``contexts`` context rows: their
    ``ContextGroups`` when there are few contexts, else the index itself (None stays None)."""
    if index is None or not 1 < contexts <= GROUPED_CONTEXTS:
        return index
    return ContextGroups.of(index, contexts)


class Attention(nn.Module):
    """Multi-head attention whose keys/values may be shared by several queries.

    x: (B, K, C) queries; context: (P, M, C) keys/values; index: (B,) long row
    of ``context`` for each query row (or those rows already grouped, ``ContextGroups``), or
    None when P == B. Keys and values are
    projected once per context row, so grasps that share a condition (one
    object, one prompt) share that cost; with a single context row the B
    query sequences are attended as one (the same result, one kernel call).
    """

    def __init__(self, dim: int, heads: int):
        super().__init__()
        if dim % heads:
            raise ValueError(f"width {dim} is not divisible by {heads} heads")
        self.heads = heads
        self.q = nn.Linear(dim, dim)
        self.kv = nn.Linear(dim, 2 * dim)
        self.out = nn.Linear(dim, dim)

    def _split(self, x: torch.Tensor) -> torch.Tensor:
        b, n, c = x.shape
        return x.view(b, n, self.heads, c // self.heads).transpose(1, 2)  # (B, h, n, c/h)

    def project(self, context: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Keys and values, each (P, h, M, C/h), of context (P, M, C)."""
        k, v = self.kv(context).chunk(2, dim=-1)
        return self._split(k), self._split(v)

    def attend(self, x: torch.Tensor, kv: tuple[torch.Tensor, torch.Tensor],
               index: "torch.Tensor | ContextGroups | None" = None) -> torch.Tensor:
        """Attention of queries x (B, K, C) to projected keys/values ``kv`` (``project``) -> (B, K, C)."""
        k, v = kv
        b, n, c = x.shape
        q = self.q(x)
        if k.shape[0] == 1:  # one shared condition: every query row attends to the same keys
            y = torch.nn.functional.scaled_dot_product_attention(self._split(q.reshape(1, b * n, c)), k, v)
        elif index is not None and k.shape[0] <= GROUPED_CONTEXTS:
            groups = index if isinstance(index, ContextGroups) else ContextGroups.of(index, k.shape[0])
            return self.out(self._grouped(q, k, v, groups))
        else:
            if index is not None:
                k, v = k[index], v[index]
            y = torch.nn.functional.scaled_dot_product_attention(self._split(q), k, v)
        return self.out(y.transpose(1, 2).reshape(b, n, c))

    def _grouped(self, q: torch.Tensor, k: torch.Tensor, v: torch.Tensor, groups: ContextGroups) -> torch.Tensor:
        """Attention (B, K, C) of projected queries q (B, K, C) whose rows share a few contexts: the
        rows of each context attend as one sequence, so its keys are not copied for every row."""
        b, n, c = q.shape
        if groups.size != b or len(groups.rows) != k.shape[0]:
            raise ValueError(f"context groups of {groups.size} rows over {len(groups.rows)} contexts; "
                             f"the queries have {b} rows and the keys {k.shape[0]} contexts")
        y = torch.empty_like(q)
        for row, sel in enumerate(groups.rows):
            if len(sel):
                part = torch.nn.functional.scaled_dot_product_attention(
                    self._split(q.index_select(0, sel).reshape(1, len(sel) * n, c)), k[row:row + 1], v[row:row + 1])
                y.index_copy_(0, sel, part.transpose(1, 2).reshape(len(sel), n, c))
        return y

    def forward(self, x: torch.Tensor, context: torch.Tensor, index: torch.Tensor | None = None) -> torch.Tensor:
        return self.attend(x, self.project(context), index)


class GraspLayer(nn.Module):
    """[vector res block] -> self-attention -> cross-attention to the condition -> MLP (pre-norm)."""

    def __init__(self, cfg: TransformerConfig, vec_dim: int | None):
        super().__init__()
        d = cfg.dim
        self.vec_block = VectorResBlock(d, vec_dim) if vec_dim else None
        self.self_norm = nn.LayerNorm(d)
        self.self_attn = Attention(d, cfg.heads)
        self.cross_norm = nn.LayerNorm(d)
        self.cross_attn = Attention(d, cfg.heads)
        self.ffn = feed_forward(d, cfg.ff_mult)

    def forward(
        self, x: torch.Tensor, cond: torch.Tensor, vec: torch.Tensor | None,
        cond_index: "torch.Tensor | ContextGroups | None"
    ) -> torch.Tensor:
        """x: (B, K, C) grasp tokens; cond: (P, M, C); vec: (B, Dv) or None; cond_index: (B,), its
        ``ContextGroups``, or None."""
        projected = None if self.vec_block is None else self.vec_block.project(vec)
        return self.step(x, self.cross_attn.project(cond), projected, cond_index)

    def step(self, x: torch.Tensor, cond_kv: tuple[torch.Tensor, torch.Tensor], projected: torch.Tensor | None,
             cond_index: "torch.Tensor | ContextGroups | None") -> torch.Tensor:
        """``forward`` with the condition's keys/values and the vector already projected by this layer."""
        if self.vec_block is not None:
            x = self.vec_block.inject(x, projected)
        h = self.self_norm(x)
        x = x + self.self_attn(h, h)
        x = x + self.cross_attn.attend(self.cross_norm(x), cond_kv, cond_index)
        return x + self.ffn(x)


class GraspTransformer(nn.Module):
    """A stack of ``GraspLayer``s with a final LayerNorm."""

    def __init__(self, cfg: TransformerConfig, vec_dim: int | None):
        super().__init__()
        self.layers = nn.ModuleList(GraspLayer(cfg, vec_dim) for _ in range(cfg.layers))
        self.norm = nn.LayerNorm(cfg.dim)

    def forward(
        self,
        x: torch.Tensor,
        cond: torch.Tensor,
        vec: torch.Tensor | None = None,
        cond_index: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """x: (B, K, C); cond: (P, M, C) shared by rows ``cond_index`` (B,) (None: P == B)."""
        cond_index = context_rows(cond_index, cond.shape[0])  # found once for all layers
        for layer in self.layers:
            x = layer(x, cond, vec, cond_index)
        return self.norm(x)

    def project(self, cond: torch.Tensor) -> list[tuple[torch.Tensor, torch.Tensor]]:
        """Each layer's keys/values of the condition (P, M, C): fixed for a request, so computed once."""
        return [layer.cross_attn.project(cond) for layer in self.layers]

    def project_vector(self, vec: torch.Tensor) -> list[torch.Tensor]:
        """Each layer's projection (N, C) of conditioning vectors (N, Dv)."""
        return [layer.vec_block.project(vec) for layer in self.layers]

    def run(self, x: torch.Tensor, cond_kv: list[tuple[torch.Tensor, torch.Tensor]],
            projected: list[torch.Tensor] | None,
            cond_index: "torch.Tensor | ContextGroups | None" = None) -> torch.Tensor:
        """``forward`` from ``project(cond)`` and per-layer projected vectors (B or 1, C) (None: no vector);
        cond_index as ``forward``'s, or its ``ContextGroups`` (``context_rows``) found once per run."""
        for i, layer in enumerate(self.layers):
            x = layer.step(x, cond_kv[i], None if projected is None else projected[i], cond_index)
        return self.norm(x)


class GraspTokens(nn.Module):
    """(B, D) vector -> (B, K, C) tokens: a linear read-out plus a learned position per token."""

    def __init__(self, in_dim: int, cfg: TransformerConfig):
        super().__init__()
        self.k, self.c = cfg.num_tokens, cfg.dim
        self.proj = nn.Linear(in_dim, cfg.num_tokens * cfg.dim)
        self.pos = nn.Parameter(torch.randn(cfg.num_tokens, cfg.dim) * 0.02)

    def forward(self, v: torch.Tensor) -> torch.Tensor:
        return self.proj(v).view(-1, self.k, self.c) + self.pos


class GraspHead(nn.Module):
    """(B, K, C) tokens -> (B, D) vector."""

    def __init__(self, out_dim: int, cfg: TransformerConfig):
        super().__init__()
        self.proj = nn.Linear(cfg.num_tokens * cfg.dim, out_dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.proj(x.flatten(1))
