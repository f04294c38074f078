"""Reverse diffusion: joins the schedule and the network to draw grasps for one condition.

Deterministic for a seeded ``torch.Generator`` on the device the model runs on
(CPU or CUDA). Fewer ``steps`` than the schedule's T respace it (x0-prediction
makes every kept step a posterior draw); the default is all T steps. Fewer
steps under-disperse: with an exact predictor on unit-Gaussian data the
samples' std is 0.96 / 0.86 / 0.72 of the data's at 100 / 25 / 10 steps
(eta = 0, DDIM: 0.98 / 0.93 / 0.81).
"""
from __future__ import annotations

import torch

from t2g_core.domain.schema import GRASP_DIM
from t2g_core.models.blocks import condition_index
from t2g_core.models.diffusion.model import TextGraspDiff
from t2g_core.models.diffusion.schedule import DiffusionSchedule


@torch.no_grad()
def sample(
    model: TextGraspDiff,
    cond: torch.Tensor,
    num: int,
    *,
    generator: torch.Generator | None = None,
    steps: int | None = None,
    eta: float = 1.0,
) -> torch.Tensor:
    """Draw ``num`` grasps for one condition.

    cond: (1, M, C) condition tokens (``model.encode``), or (num, M, C).
    steps: network calls (default: the schedule's T, as the paper).
    eta: 1 = DDPM posterior sampling, 0 = deterministic DDIM.
    -> (num, 66) grasp vectors in raw units (denormalised) in the frame of the
    encoded cloud; finger dims are continuous (threshold them with
    ``grasp_codec.binarize_fingers``).
    """
    if num < 1:
        raise ValueError(f"num must be >= 1, got {num}")
    schedule = DiffusionSchedule.from_config(model.cfg.schedule)
    if steps is not None and steps != len(schedule):
        schedule = schedule.respaced(steps)
    denoise = prepare_denoiser(model, cond, schedule.timesteps, condition_index(cond, num))
    g = torch.randn(num, GRASP_DIM, generator=generator, device=cond.device, dtype=cond.dtype)
    for i in reversed(range(len(schedule))):
        g = schedule.step(denoise(g, i), i, g, generator=generator, eta=eta)
    return model.normalizer.denormalize(g)


def prepare_denoiser(model, cond: torch.Tensor, timesteps: torch.Tensor, cond_index: torch.Tensor | None = None):
    """A function (g_t (B, 66), i) -> the model's predicted g0 at ``timesteps[i]`` for condition cond.

    Uses the model's ``prepare_denoiser`` (condition keys/values and timestep
    embeddings computed once per run) when it has one, else calls the model.
    """
    if hasattr(model, "prepare_denoiser"):
        return model.prepare_denoiser(cond, timesteps, cond_index)

    def call(g_t: torch.Tensor, i: int) -> torch.Tensor:
        return model(g_t, timesteps[i].to(cond.device).expand(g_t.shape[0]), cond, cond_index)

    return call
