"""TextGraspDiff: condition encoder + denoiser + grasp normalisation, one config."""
from __future__ import annotations

from dataclasses import dataclass, field

import torch

from t2g_core.domain.schema import GRASP_DIM
from t2g_core.models.blocks import TransformerConfig
from t2g_core.models.condition import ConditionConfig, ConditionEncoder, Conditioned
from t2g_core.models.diffusion.denoiser import Denoiser
from t2g_core.models.diffusion.schedule import ScheduleConfig
from t2g_core.models.grasp_codec import GraspNormalizer


# The part-free prompt: training with text dropout puts it in place of a share of the prompts, and
# classifier-free guidance steers samples from its prediction towards the named part's.
NULL_PROMPT = "grasp the object"


def default_denoiser() -> TransformerConfig:
    """The shipped denoiser's size: 4 grasp tokens and 3 layers (the model card gives its cost and accuracy)."""
    return TransformerConfig(num_tokens=4, layers=3)


@dataclass
class TextGraspDiffConfig:
    condition: ConditionConfig = field(default_factory=ConditionConfig)
    denoiser: TransformerConfig = field(default_factory=default_denoiser)
    schedule: ScheduleConfig = field(default_factory=ScheduleConfig)
    canonical_frame: bool = False  # cloud and grasps in the cloud's canonical frame (models.canonical)
    # classifier-free guidance scale sampling uses by default (1: none; > 1 needs training with text dropout)
    guidance: float = 1.0


class TextGraspDiff(Conditioned):
    """The conditional DDPM's network. Grasps are normalised (``normalizer``) inside the model's space."""

    kind = "diffusion"

    def __init__(self, cfg: TextGraspDiffConfig, normalizer: GraspNormalizer | None = None):
        super().__init__()
        self.cfg = cfg
        self.condition = ConditionEncoder(cfg.condition)
        self.denoiser = Denoiser(cfg.denoiser, GRASP_DIM)
        self.normalizer = normalizer or GraspNormalizer()

    def forward(
        self, g_t: torch.Tensor, t: torch.Tensor, cond: torch.Tensor, cond_index: torch.Tensor | None = None
    ) -> torch.Tensor:
        """Predicted normalised g0 (B, 66) from noisy normalised g_t (B, 66) at timesteps t (B,);
        cond (P, M, C) shared through cond_index (B,) (None: P == B)."""
        return self.denoiser(g_t, t, cond, cond_index)

    def prepare_denoiser(self, cond: torch.Tensor, timesteps: torch.Tensor, cond_index: torch.Tensor | None = None):
        """A function (g_t (B, 66), step) -> predicted g0 (B, 66): ``forward`` at ``timesteps[step]`` for every
        row, with what stays fixed over a sampling run (condition keys/values, timestep embeddings) precomputed."""
        prepared = self.denoiser.prepare(cond, timesteps, cond_index)
        return lambda g_t, step: self.denoiser.denoise(g_t, step, prepared)
