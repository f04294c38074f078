"""Reverse diffusion: joins the schedule and the network to draw grasps for one condition.

The network predicts g0 (x0-prediction), so any subset of the trained T
timesteps is a valid sampling chain without retraining: ``steps`` < T
respaces the schedule (``DiffusionSchedule.respaced``) and every kept step
goes through the posterior given the predicted g0. ``eta`` picks the step's
noise (Song et al. 2021): 0, the default, is deterministic DDIM (the chain is
a fixed function of the initial noise); 1 with all T steps is the paper's
DDPM sampler. Fewer steps make the samples slightly less spread than the
data (tests/models/test_sampler.py measures it on Gaussian data).
Deterministic for a seeded ``torch.Generator`` on the device the model runs
on (CPU or CUDA).

Classifier-free guidance (Ho & Salimans 2022) with ``guidance`` w != 1 and a
part-free condition u (the cloud with ``NULL_PROMPT``): each step's g0 is
u's prediction + w (the prompt's - u's), both from one network call.
"""
from __future__ import annotations

import numpy as np
import torch

from t2g_core.domain.schema import GRASP_DIM
from t2g_core.errors import InputError
from t2g_core.models.blocks import condition_index
from t2g_core.models.diffusion.model import TextGraspDiff
from t2g_core.models.diffusion.schedule import DiffusionSchedule, ScheduleConfig


@torch.no_grad()
def sample(
    model: TextGraspDiff,
    cond: torch.Tensor,
    num: int,
    *,
    generator: torch.Generator | None = None,
    steps: int | None = None,
    eta: float = 0.0,
    guidance: float = 1.0,
    null_cond: torch.Tensor | None = None,
) -> torch.Tensor:
    """Draw ``num`` grasps for one condition.

    cond: (1, M, C) condition tokens (``model.encode``), or (num, M, C).
    steps: network calls, 1 .. T (default: the schedule's T).
    eta: 0 = deterministic DDIM (default), 1 = DDPM posterior sampling, in between DDIM's family.
    guidance: classifier-free guidance scale (1 = none); other values need ``null_cond``, the
    part-free condition shaped like ``cond``.
    -> (num, 66) grasp vectors in raw units (denormalised) in the frame of the
    encoded cloud; finger dims are continuous (threshold them with
    ``grasp_codec.binarize_fingers``). Bad ``steps`` or ``eta``: InputError.
    """
    if num < 1:
        raise ValueError(f"num must be >= 1, got {num}")
    schedule = sampling_schedule(model.cfg.schedule, steps, eta)
    check_guidance(guidance)
    index = condition_index(cond, num)
    if guidance != 1.0:
        if null_cond is None or null_cond.shape != cond.shape:
            raise ValueError("guidance != 1 needs null_cond shaped like cond")
        if index is None:
            index = torch.arange(num, device=cond.device)
        cond, index = torch.cat([cond, null_cond]), torch.cat([index, index + len(cond)])
    denoise = prepare_denoiser(model, cond, schedule.timesteps, index)
    g = torch.randn(num, GRASP_DIM, generator=generator, device=cond.device, dtype=cond.dtype)
    for i in reversed(range(len(schedule))):
        if guidance == 1.0:
            pred = denoise(g, i)
        else:
            with_text, part_free = denoise(torch.cat([g, g]), i).chunk(2)
            pred = torch.lerp(part_free, with_text, guidance)
        g = schedule.step(pred, i, g, generator=generator, eta=eta)
    return model.normalizer.denormalize(g)


def check_guidance(guidance: float) -> None:
    """InputError unless ``guidance`` is a number from 0 to 100 (1 = no guidance)."""
    if isinstance(guidance, bool) or not isinstance(guidance, (int, float, np.floating)) \
            or not 0.0 <= float(guidance) < 100.0:
        raise InputError(f"guidance must be a number from 0 to 100 (1 = none), got {guidance!r}")


def sampling_schedule(cfg: ScheduleConfig, steps: int | None = None, eta: float = 0.0) -> DiffusionSchedule:
    """The schedule a sampler with ``steps`` network calls walks (None: all T of ``cfg``), after checking
    ``steps`` (an integer in 1 .. T) and ``eta`` (a number in [0, 1]); InputError saying what to pass."""
    t = int(cfg.timesteps)
    if steps is not None and (isinstance(steps, bool) or not isinstance(steps, (int, np.integer))
                              or not 1 <= int(steps) <= t):
        raise InputError(f"diffusion steps must be an integer from 1 to {t} (the model's T), got {steps!r}")
    if isinstance(eta, bool) or not isinstance(eta, (int, float, np.floating)) or not 0.0 <= float(eta) <= 1.0:
        raise InputError(f"eta must be a number from 0 (deterministic DDIM) to 1 (DDPM), got {eta!r}")
    schedule = DiffusionSchedule.from_config(cfg)
    return schedule if steps is None or int(steps) == t else schedule.respaced(int(steps))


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
