"""The CVAE baseline (Text2Grasp's "VAE instead of diffusion" row): same encoders and fusion, one-step sampling.

Encoder q(z | g, c): grasp tokens cross-attend to the condition, mean-pooled
to (mu, log var). Decoder p(g | z, c): learned query tokens, the latent
injected by a residual block per layer, cross-attention to the condition.
Grasps are in the normalised space of ``normalizer``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn

from t2g_core.domain.schema import GRASP_DIM
from t2g_core.models.blocks import GraspHead, GraspTokens, GraspTransformer, TransformerConfig, condition_index
from t2g_core.models.condition import ConditionConfig, ConditionEncoder, Conditioned
from t2g_core.models.grasp_codec import GraspNormalizer


@dataclass
class GraspCVAEConfig:
    """kl_weight multiplies the per-sample KL (summed over latent dims) against the summed squared error."""

    condition: ConditionConfig = field(default_factory=ConditionConfig)
    encoder: TransformerConfig = field(default_factory=lambda: TransformerConfig(layers=2))
    decoder: TransformerConfig = field(default_factory=TransformerConfig)
    latent_dim: int = 32
    kl_weight: float = 0.05
    canonical_frame: bool = False  # cloud and grasps in the cloud's canonical frame (models.canonical)


class GraspCVAE(Conditioned):
    kind = "vae"

    def __init__(self, cfg: GraspCVAEConfig, normalizer: GraspNormalizer | None = None):
        super().__init__()
        if cfg.encoder.dim != cfg.condition.dim or cfg.decoder.dim != cfg.condition.dim:
            raise ValueError("encoder/decoder width must equal the condition width")
        self.cfg = cfg
        self.condition = ConditionEncoder(cfg.condition)
        self.enc_tokens = GraspTokens(GRASP_DIM, cfg.encoder)
        self.enc = GraspTransformer(cfg.encoder, vec_dim=None)
        self.to_latent = nn.Linear(cfg.encoder.dim, 2 * cfg.latent_dim)
        self.queries = nn.Parameter(torch.randn(cfg.decoder.num_tokens, cfg.decoder.dim) * 0.02)
        self.dec = GraspTransformer(cfg.decoder, vec_dim=cfg.latent_dim)
        self.head = GraspHead(GRASP_DIM, cfg.decoder)
        self.normalizer = normalizer or GraspNormalizer()

    def posterior(
        self, g: torch.Tensor, cond: torch.Tensor, cond_index: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """(mu, logvar), each (B, latent), of q(z | g, c); g: (B, 66) normalised; cond (P, M, C)
        shared through cond_index (B,) (None: P == B)."""
        h = self.enc(self.enc_tokens(g), cond, None, cond_index).mean(1)
        mu, logvar = self.to_latent(h).chunk(2, dim=-1)
        return mu, logvar.clamp(-10.0, 10.0)

    def decode(self, z: torch.Tensor, cond: torch.Tensor, cond_index: torch.Tensor | None = None) -> torch.Tensor:
        """Normalised grasps (B, 66) from latents z (B, latent) and condition (P, M, C) via cond_index (B,)."""
        x = self.queries.expand(z.shape[0], -1, -1)
        return self.head(self.dec(x, cond, z, cond_index))

    def forward(
        self, g: torch.Tensor, cond: torch.Tensor, cond_index: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Reconstruction (B, 66), mu, logvar, with the reparameterised latent."""
        mu, logvar = self.posterior(g, cond, cond_index)
        z = mu + torch.randn_like(mu) * (0.5 * logvar).exp()
        return self.decode(z, cond, cond_index), mu, logvar

    @torch.no_grad()
    def sample(self, cond: torch.Tensor, num: int, *, generator: torch.Generator | None = None) -> torch.Tensor:
        """``num`` grasps for one condition (1, M, C): z ~ N(0, I), one decoder pass.
        -> (num, 66) raw (denormalised) grasp vectors in the encoded cloud's frame.
        """
        z = torch.randn(num, self.cfg.latent_dim, generator=generator, device=cond.device, dtype=cond.dtype)
        return self.normalizer.denormalize(self.decode(z, cond, condition_index(cond, num)))
