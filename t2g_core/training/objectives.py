"""Losses of the three models, each an ``nn.Module`` around its model so DistributedDataParallel
wraps the whole forward pass (condition encoding included).

Batches come from ``t2g_core.data.dataset`` collates; ``prepare_*`` moves them
to the device and encodes the prompts with the frozen text encoder. Grasps
sharing a cloud and a prompt share one condition (``pair_conditions``).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from t2g_core.models.diffusion.model import NULL_PROMPT
from t2g_core.models.diffusion.schedule import DiffusionSchedule
from t2g_core.models.grasp_codec import unpack
from t2g_core.models.text_encoder import TextBatch, TextEncoder


@dataclass
class GraspBatch:
    """points/normals (C, N, 3); grasps (B, 66) raw; text: P (cloud, prompt) pairs;
    pair_cloud (P,) cloud of each pair; grasp_pair (B,) pair of each grasp."""

    points: torch.Tensor
    normals: torch.Tensor
    grasps: torch.Tensor
    text: TextBatch
    pair_cloud: torch.Tensor
    grasp_pair: torch.Tensor


@dataclass
class PartBatch:
    """points/normals (B, N, 3); masks (B, N) bool; text: B prompts."""

    points: torch.Tensor
    normals: torch.Tensor
    masks: torch.Tensor
    text: TextBatch


def pair_conditions(cloud_index: torch.Tensor, prompts: list[str]) -> tuple[torch.Tensor, list[str], torch.Tensor]:
    """Distinct (cloud, prompt) pairs of a batch: (pair_cloud (P,), pair_prompts [P], grasp_pair (B,))."""
    keys = list(zip(cloud_index.tolist(), prompts))
    order = {k: i for i, k in enumerate(dict.fromkeys(keys))}
    pair_cloud = torch.tensor([c for c, _ in order], dtype=torch.long)
    grasp_pair = torch.tensor([order[k] for k in keys], dtype=torch.long)
    return pair_cloud, [p for _, p in order], grasp_pair


def prepare_grasps(batch: dict, text_encoder: TextEncoder, device: torch.device,
                   text_dropout: float = 0.0) -> GraspBatch:
    """The batch on ``device`` with its prompts encoded; ``text_dropout``: the share of (cloud, prompt)
    pairs whose prompt becomes ``NULL_PROMPT`` (drawn from torch's global generator)."""
    pair_cloud, prompts, grasp_pair = pair_conditions(batch["cloud_index"], batch["prompts"])
    if text_dropout > 0:
        drop = (torch.rand(len(prompts)) < text_dropout).tolist()
        prompts = [NULL_PROMPT if d else p for p, d in zip(prompts, drop)]
    return GraspBatch(
        batch["points"].to(device), batch["normals"].to(device), batch["grasps"].to(device),
        text_encoder.encode(prompts).to(device), pair_cloud.to(device), grasp_pair.to(device),
    )


def prepare_parts(batch: dict, text_encoder: TextEncoder, device: torch.device) -> PartBatch:
    return PartBatch(
        batch["points"].to(device), batch["normals"].to(device), batch["masks"].to(device),
        text_encoder.encode(batch["prompts"]).to(device),
    )


def _normals(model, normals: torch.Tensor) -> torch.Tensor | None:
    return normals if model.cfg.condition.point.use_normals else None


def _randn(shape, like: torch.Tensor, generator: torch.Generator | None) -> torch.Tensor:
    return torch.randn(shape, generator=generator).to(like)


class DiffusionObjective(nn.Module):
    """Text2Grasp's DDPM loss: || g0 - f(g_t, t, c) ||^2 on normalised grasps, t uniform.

    With a ``hand`` and ``joint_weight`` > 0 it adds ``joint_weight`` times the squared
    distance (cm^2, mean over the 21 joints and fingertips) between the hand posed by
    the predicted and the true grasp, weighted by the signal level abar_t: the
    parameter loss weighs a centimetre of wrist offset like any other normalised
    unit, while contacts need the fingers placed to a centimetre.
    """

    def __init__(self, model, hand: nn.Module | None = None, joint_weight: float = 0.0):
        super().__init__()
        if joint_weight < 0 or (joint_weight > 0 and hand is None):
            raise ValueError("joint_weight must be >= 0, and > 0 needs a hand model")
        self.model = model
        self.hand = hand if joint_weight > 0 else None
        self.joint_weight = joint_weight
        self.schedule = DiffusionSchedule.from_config(model.cfg.schedule)

    def _joint_error_cm2(self, pred_norm: torch.Tensor, grasps: torch.Tensor) -> torch.Tensor:
        """(B,) mean squared joint distance (cm^2) between predicted (normalised) and true (raw) grasps."""
        both = torch.cat([self.model.normalizer.denormalize(pred_norm), grasps])
        parts = unpack(both)
        joints = self.hand(parts["pose"], parts["betas"], parts["transl"]).joints
        pred_j, true_j = joints.chunk(2)
        return ((pred_j - true_j) * 100.0).square().sum(-1).mean(-1)

    def forward(self, b: GraspBatch, generator: torch.Generator | None = None) -> tuple[torch.Tensor, dict]:
        m = self.model
        g0 = m.normalizer.normalize(b.grasps)
        i = torch.randint(0, len(self.schedule), (g0.shape[0],), generator=generator)
        g_t = self.schedule.add_noise(g0, _randn(g0.shape, g0, generator), i)
        cond = m.encode(b.points, b.text, normals=_normals(m, b.normals), cloud_index=b.pair_cloud)
        pred = m(g_t, self.schedule.timesteps[i].to(g0.device), cond, b.grasp_pair)
        param = (pred - g0).square().mean()
        if self.hand is None:
            return param, {"loss": param.item()}
        signal = self.schedule.alphas_cumprod[i].to(g0)
        joints = (signal * self._joint_error_cm2(pred, b.grasps)).mean()
        loss = param + self.joint_weight * joints
        return loss, {"loss": loss.item(), "param": param.item(), "joints_cm2": joints.item()}


class VAEObjective(nn.Module):
    """CVAE loss: summed squared error of the normalised grasp + kl_weight * KL(q(z|g,c) || N(0, I))."""

    def __init__(self, model):
        super().__init__()
        self.model = model

    def forward(self, b: GraspBatch, generator: torch.Generator | None = None) -> tuple[torch.Tensor, dict]:
        m = self.model
        g0 = m.normalizer.normalize(b.grasps)
        cond = m.encode(b.points, b.text, normals=_normals(m, b.normals), cloud_index=b.pair_cloud)
        mu, logvar = m.posterior(g0, cond, b.grasp_pair)
        z = mu + _randn(mu.shape, mu, generator) * (0.5 * logvar).exp()
        recon = (m.decode(z, cond, b.grasp_pair) - g0).square().sum(-1).mean()
        kl = (0.5 * (mu.square() + logvar.exp() - 1.0 - logvar)).sum(-1).mean()
        loss = recon + m.cfg.kl_weight * kl
        return loss, {"loss": loss.item(), "recon": recon.item(), "kl": kl.item()}


class SegNetObjective(nn.Module):
    """TextSegNet loss: per-point NLL of log-softmax over {elsewhere, named part}, plus
    ``dice_weight`` times the soft Dice loss of the named part per cloud.

    The NLL averages over all points, so a part with 2 % of them (a bottle's neck, a
    flashlight's head) weighs 2 % of a cloud's loss; the Dice term weighs every part alike.
    """

    def __init__(self, model, dice_weight: float = 0.0):
        super().__init__()
        if dice_weight < 0:
            raise ValueError("dice_weight must be >= 0")
        self.model = model
        self.dice_weight = dice_weight

    def forward(self, b: PartBatch, generator: torch.Generator | None = None) -> tuple[torch.Tensor, dict]:
        """(loss, {"loss": float}) of a batch; ``generator`` is unused here (the trainer hands every
        objective one; the grasp objectives draw noise from it)."""
        logits = self.model(b.points, b.text, normals=_normals(self.model, b.normals))
        nll = nn.functional.nll_loss(logits.log_softmax(-1).flatten(0, 1), b.masks.flatten().long())
        if self.dice_weight == 0:
            return nll, {"loss": nll.item()}
        loss = nll + self.dice_weight * soft_dice_loss(logits.softmax(-1)[..., 1], b.masks)
        return loss, {"loss": loss.item()}

    @torch.no_grad()
    def iou(self, b: PartBatch) -> torch.Tensor:
        """(B,) IoU of the predicted part mask against the labels (1 when both are empty)."""
        pred = self.model(b.points, b.text, normals=_normals(self.model, b.normals)).argmax(-1).bool()
        inter = (pred & b.masks).sum(-1).double()
        union = (pred | b.masks).sum(-1).double()
        return torch.where(union > 0, inter / union.clamp_min(1), torch.ones_like(union))


def soft_dice_loss(prob: torch.Tensor, masks: torch.Tensor, eps: float = 1.0) -> torch.Tensor:
    """Mean over clouds of 1 - soft Dice between part probabilities (B, N) and masks (B, N) bool.

    ``eps`` (in points) keeps a cloud without the part (a partial view) near zero loss
    when the network marks nothing there.
    """
    m = masks.to(prob.dtype)
    dice = (2.0 * (prob * m).sum(-1) + eps) / (prob.sum(-1) + m.sum(-1) + eps)
    return (1.0 - dice).mean()


OBJECTIVES = {"diffusion": DiffusionObjective, "vae": VAEObjective, "segnet": SegNetObjective}
