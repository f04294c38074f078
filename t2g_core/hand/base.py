"""The one interface every hand model offers.

Frames and units: metres; the hand's own rest frame is documented by each
backend (the open hand documents its convention in ``openhand.py``). Pose is
MANO's 48-d axis-angle: global orientation (3) then 15 joints x 3, in MANO's
joint order (index 1-3, middle 1-3, little 1-3, ring 1-3, thumb 1-3).
Joints out are the 16 MANO joints followed by the five fingertips in the order
thumb, index, middle, ring, little (21 in all).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch

NUM_POSE = 48
NUM_BETAS = 10
NUM_JOINTS = 21
FINGERS = ("thumb", "index", "middle", "ring", "little")

# MANO's kinematic tree: parent of each of the 16 joints (wrist first).
PARENTS = (-1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14)
# The three joints of each digit, proximal first, in FINGERS order
# (thumb: CMC, MCP, IP; fingers: MCP, PIP, DIP).
DIGIT_JOINTS = {
    "thumb": (13, 14, 15),
    "index": (1, 2, 3),
    "middle": (4, 5, 6),
    "ring": (10, 11, 12),
    "little": (7, 8, 9),
}
# Index of each fingertip in the 21 output joints, FINGERS order.
TIP_JOINTS = {name: 16 + i for i, name in enumerate(FINGERS)}


@dataclass(frozen=True)
class HandOutput:
    """Result of a forward pass. vertices: (B, V, 3) m; joints: (B, 21, 3) m."""

    vertices: torch.Tensor
    joints: torch.Tensor


@dataclass(frozen=True)
class CollisionProxies:
    """Spheres along the finger segments, for the self-collision loss.

    centres: (B, K, 3) m; radii: (K,) m; segment: (K,) int, id of the finger
    segment each sphere belongs to; pairs: (P, 2) sphere index pairs that may
    not overlap (spheres of the same or adjacent segments are excluded).
    """

    centres: torch.Tensor
    radii: torch.Tensor
    segment: torch.Tensor
    pairs: torch.Tensor
