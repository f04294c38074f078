"""TextSegNet (Text2Grasp, sec. 3.3): per-point binary segmentation of the part a prompt names.

The same point and text encoders and fusion as TextGraspDiff; the fused
centroid features are propagated back to every input point (PointNet++
feature propagation) and an MLP head gives two logits per point
(0 = elsewhere, 1 = the named part), trained with NLL on log-softmax.

The head's last layer is generated from the prompt: an MLP maps every
point to an embedding e_i, the mean text token to a query q, and the logit
of "named part" is <e_i, q> / sqrt(W) + b (elsewhere: 0), a dot-product head
as in language-driven segmentation (LSeg). Whether a point is the named part
is an XOR of geometry and prompt, which additive conditioning learns slowly
(training sits on the 50 % plateau); a multiplicative head leaves it soon.

With ``canonical_frame`` the network sees each cloud in its principal-axis
frame (``t2g_core.models.canonical``); labels are per point, so nothing needs
turning back. The frame's axis signs follow the cloud's third moment, which
is close to zero for near-symmetric shapes (a bottle, a flashlight), so a
view may arrive with its ends swapped. ``axis_flips`` trains with every axis
sign drawn at random, so that the network tells the parts apart by their
local shape rather than by which end of the frame they lie at.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import torch
from torch import nn

from t2g_core.models.canonical import principal_axes
from t2g_core.models.condition import ConditionConfig, ConditionEncoder
from t2g_core.models.fusion import masked_mean
from t2g_core.models.text_encoder import TextBatch


@dataclass
class TextSegNetConfig:
    condition: ConditionConfig = field(default_factory=ConditionConfig)
    head_width: int = 64
    canonical_frame: bool = False  # a config without the field means False; checkpoint.default_config sets True
    axis_flips: bool = False  # in training: random signs of the canonical axes


class TextSegNet(nn.Module):
    kind = "segnet"

    def __init__(self, cfg: TextSegNetConfig):
        super().__init__()
        self.cfg = cfg
        self.condition = ConditionEncoder(cfg.condition, with_propagation=True)
        c = cfg.condition.point.fp_widths[-1]
        w = cfg.head_width
        self.head = nn.Sequential(nn.Linear(c, w), nn.ReLU(inplace=True), nn.Linear(w, w))
        self.text_query = nn.Linear(cfg.condition.text_dim, w)
        self.bias = nn.Parameter(torch.zeros(1))

    def forward(self, points: torch.Tensor, text: TextBatch, *, normals: torch.Tensor | None = None,
                axes: torch.Tensor | None = None) -> torch.Tensor:
        """points: (B, N, 3) m, centred; one prompt per cloud -> logits (B, N, 2) (elsewhere, named part).

        axes: (B, 3, 3) canonical frames to use instead of ``principal_axes(points)`` (e.g. those of
        the whole cloud the points were drawn from: steadier than a subsample's).
        """
        if self.cfg.canonical_frame:
            axes = principal_axes(points) if axes is None else axes
            if self.training and self.cfg.axis_flips:
                signs = torch.randint(0, 2, (axes.shape[0], 1, 3), device=axes.device).to(axes.dtype) * 2 - 1
                axes = axes * signs
            points = points @ axes
            normals = None if normals is None else normals @ axes
        fused, levels = self.condition(points, text, normals=normals)
        h = self.head(self.condition.points.propagate(levels, fused))  # (B, N, W)
        q = self.text_query(masked_mean(text.tokens, text.mask)).unsqueeze(-1)  # (B, W, 1)
        z = (h @ q).squeeze(-1) / h.shape[-1] ** 0.5 + self.bias  # (B, N) logit of "named part"
        return torch.stack([torch.zeros_like(z), z], dim=-1)

