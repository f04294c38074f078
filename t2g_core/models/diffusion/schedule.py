"""The DDPM noise schedule as a small object that is not a network (Ho et al. 2020; Text2Grasp eq. 1-4).

Indices ``i`` address the schedule's own steps; ``timesteps[i]`` is the
timestep the network is told. For the full schedule they coincide
(i = t = 0 .. T-1); a respaced schedule (Nichol & Dhariwal 2021, "improved
DDPM" respacing) keeps a subset of the steps with their cumulative alphas,
so fewer network calls sample the same model. The model predicts g0
(x0-prediction), so every step goes through the posterior
q(g_prev | g_t, g0).

Coefficients are float64 on the CPU and cast to the sample's dtype/device.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from t2g_core.errors import InputError


@dataclass
class ScheduleConfig:
    """Linear beta schedule over ``timesteps`` steps (the paper: T = 100, linear).

    beta_end is 0.2, the customary 0.02 scaled by 1000/T (as improved DDPM
    rescales for fewer steps), so that g_T is pure noise (abar_T ~ 5e-5).
    With 0.02 over 100 steps abar_T = 0.36: training never shows the network
    a noise-only input, it learns to read the grasp's mode from g_t and
    ignores the prompt, and sampling from N(0, I) picks the mode by chance.
    """

    timesteps: int = 100
    beta_start: float = 1e-4
    beta_end: float = 0.2


def linear_betas(timesteps: int, beta_start: float, beta_end: float) -> torch.Tensor:
    """(T,) float64 betas rising linearly from ``beta_start`` to ``beta_end``."""
    return torch.linspace(beta_start, beta_end, timesteps, dtype=torch.float64)


def _per_sample(coef: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
    """(B,) float64 coefficients -> (B, 1, ..., 1) in ``like``'s dtype/device for broadcasting."""
    return coef.to(device=like.device, dtype=like.dtype).view(-1, *([1] * (like.ndim - 1)))


class DiffusionSchedule:
    """Cumulative alphas of the kept steps and the posterior of each step.

    timesteps: (S,) long network timesteps; alphas_cumprod: (S,) float64.
    """

    def __init__(self, timesteps: torch.Tensor, alphas_cumprod: torch.Tensor):
        self.timesteps = timesteps.long()
        self.alphas_cumprod = alphas_cumprod.double()
        self.alphas_cumprod_prev = torch.cat([torch.ones(1, dtype=torch.float64), self.alphas_cumprod[:-1]])
        self.betas = 1.0 - self.alphas_cumprod / self.alphas_cumprod_prev
        # beta~_i = beta_i (1 - abar_{i-1}) / (1 - abar_i): variance of q(g_prev | g_t, g0)
        self.posterior_variance = self.betas * (1.0 - self.alphas_cumprod_prev) / (1.0 - self.alphas_cumprod)
        self._coefficients: dict[float, list[tuple[float, float, float]]] = {}

    @classmethod
    def from_config(cls, cfg: ScheduleConfig) -> "DiffusionSchedule":
        """The full linear schedule of ``cfg``."""
        betas = linear_betas(cfg.timesteps, cfg.beta_start, cfg.beta_end)
        return cls(torch.arange(cfg.timesteps), torch.cumprod(1.0 - betas, dim=0))

    def __len__(self) -> int:
        return int(self.timesteps.numel())

    def respaced(self, steps: int) -> "DiffusionSchedule":
        """A schedule keeping ``steps`` evenly spaced steps (always the first and the last)."""
        n = len(self)
        if not 1 <= steps <= n:
            raise InputError(f"steps must be an integer from 1 to {n}, got {steps}")
        keep = torch.linspace(0, n - 1, steps, dtype=torch.float64).round().long().unique()
        return DiffusionSchedule(self.timesteps[keep], self.alphas_cumprod[keep])

    def add_noise(self, g0: torch.Tensor, noise: torch.Tensor, i: torch.Tensor) -> torch.Tensor:
        """Sample q(g_t | g0) = N(sqrt(abar_i) g0, (1 - abar_i) I). g0, noise: (B, D); i: (B,) long."""
        abar = self.alphas_cumprod[i.cpu()]
        return _per_sample(abar.sqrt(), g0) * g0 + _per_sample((1.0 - abar).sqrt(), g0) * noise

    def posterior_coefficients(self, i: int, eta: float = 1.0) -> tuple[float, float, float]:
        """(a, b, var) of step i: the mean of g at step i-1 given g_t and g0 is a g0 + b g_t, its variance var.

        eta = 1: the DDPM posterior q(g_prev | g_t, g0), whose mean is
        (sqrt(abar_prev) beta_i / (1 - abar_i)) g0 + (sqrt(alpha_i) (1 - abar_prev) / (1 - abar_i)) g_t.
        eta = 0: deterministic DDIM (Song et al. 2021); in between, DDIM's eta family
        (variance eta^2 beta~_i, the same marginals). Tabulated once per eta, as plain floats,
        so a sampling step does no scalar tensor work.
        """
        table = self._coefficients.get(eta)
        if table is None:
            var = eta**2 * self.posterior_variance
            # mean = sqrt(abar_prev) g0 + sqrt(1 - abar_prev - var) eps, eps = (g_t - sqrt(abar) g0) / sqrt(1 - abar)
            b = (1.0 - self.alphas_cumprod_prev - var).clamp_min(0.0).sqrt() / (1.0 - self.alphas_cumprod).sqrt()
            a = self.alphas_cumprod_prev.sqrt() - b * self.alphas_cumprod.sqrt()
            table = self._coefficients[eta] = list(zip(a.tolist(), b.tolist(), var.tolist()))
        return table[i]

    def posterior_mean_var(
        self, g0: torch.Tensor, g_t: torch.Tensor, i: int, eta: float = 1.0
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Mean (B, D) and variance (scalar tensor) of g at step i-1 given g_t and g0 (``posterior_coefficients``)."""
        a, b, var = self.posterior_coefficients(i, eta)
        return torch.add(g_t * b, g0, alpha=a), torch.tensor(var, dtype=g_t.dtype)

    def step(
        self,
        pred_g0: torch.Tensor,
        i: int,
        g_t: torch.Tensor,
        generator: torch.Generator | None = None,
        eta: float = 1.0,
    ) -> torch.Tensor:
        """One reverse step from index i: a draw from the posterior given the predicted g0 (B, D)."""
        a, b, var = self.posterior_coefficients(i, eta)
        mean = torch.add(g_t * b, pred_g0, alpha=a)
        if i == 0 or var == 0.0:
            return mean
        noise = torch.randn(g_t.shape, generator=generator, device=g_t.device, dtype=g_t.dtype)
        return mean.add_(noise, alpha=math.sqrt(var))
