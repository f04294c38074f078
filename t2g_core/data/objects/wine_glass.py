"""Wine glass: a hollow bowl on a thin stem standing on a round base (foot).

Frame: standing upright on z = 0, axis on +z, opening at the top. Families by
bowl (overall height): ``tulip`` (red and white wine, 16-23 cm), ``balloon``
(a wide round bowl, 17-24 cm), ``flute`` (a tall narrow bowl, 19-26 cm) and
``coupe`` (a wide shallow bowl, 12-17 cm). Each draws a straight, knopped or
tapering stem, 4-12 cm long and 7-12 mm across, on a flat or domed foot
6-9 cm across and 3-5 mm thick at its rim; bowl walls 2.5-3.5 mm.
"""
from __future__ import annotations

import numpy as np

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import hollow_revolve, pchip, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("tulip", "balloon", "flute", "coupe")
EXTENTS = {"z": (0.12, 0.26)}  # overall height

# family -> ranges of (rim radius, widest radius, height of the widest point as a share of the bowl,
#            bowl height, overall height), metres
BOWLS = {
    "tulip": ((0.028, 0.034), (0.036, 0.044), (0.35, 0.5), (0.08, 0.11), (0.16, 0.23)),
    "balloon": ((0.030, 0.036), (0.042, 0.050), (0.4, 0.5), (0.09, 0.12), (0.17, 0.24)),
    "flute": ((0.022, 0.026), (0.024, 0.029), (0.5, 0.7), (0.10, 0.13), (0.19, 0.26)),
    "coupe": ((0.045, 0.055), (0.046, 0.056), (0.75, 0.9), (0.04, 0.06), (0.12, 0.17)),
}


def bowl_profile(z0: float, height: float, rim: float, widest: float, at: float, stem_r: float) -> np.ndarray:
    """(N, 2) outer ``(z, r)`` of a bowl from its bottom at ``z0`` to the rim at ``z0 + height``.

    Below the widest point the side is a quarter ellipse (a round bottom); above it eases to the rim.
    """
    z_w = at * height
    a = np.linspace(np.arcsin(min(1.6 * stem_r / widest, 0.9)), np.pi / 2, 24)
    lower = np.stack([z_w * (1 - np.cos(a)), widest * np.sin(a)], axis=1)
    t = np.linspace(0.0, 1.0, 16)[1:]
    upper = np.stack([z_w + t * (height - z_w), rim + (widest - rim) * np.cos(0.5 * np.pi * t) ** 1.5], axis=1)
    prof = np.concatenate([lower, upper])
    prof[:, 0] = z0 + (prof[:, 0] - prof[0, 0]) * height / (prof[-1, 0] - prof[0, 0])  # bottom at z0, rim on top
    return prof


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random wine glass of ``family`` (metres, frame above)."""
    rim, widest, at, bowl_h, total = (rng.uniform(*r) for r in BOWLS[family])
    foot_r = float(np.clip(rng.uniform(0.75, 0.95) * max(widest, rim), 0.03, 0.045))
    foot_t = rng.uniform(0.003, 0.005)
    dome = rng.uniform(0.002, 0.012)
    stem_r = rng.uniform(0.0035, 0.006)
    foot_top = foot_t + dome
    stem_len = float(np.clip(total - foot_top - bowl_h, 0.04, 0.12))
    bowl_z0 = foot_top + stem_len
    wall = rng.uniform(0.0025, 0.0035)

    foot = revolve(np.array([[0.0, foot_r - 0.0015], [0.5 * foot_t, foot_r], [foot_t, foot_r - 0.0015],
                             [foot_t + 0.3 * dome, 0.45 * foot_r], [foot_top, 1.6 * stem_r]]), 64)
    style = rng.choice(["straight", "knop", "tapering"])
    knop = rng.uniform(1.2, 1.45) if style == "knop" else 1.0  # a swelling along the stem
    low, high = (1.25, 0.85) if style == "tapering" else (1.1, 1.1)
    stem = revolve(pchip(np.array([[foot_top - 0.002, stem_r * low],
                                   [foot_top + rng.uniform(0.3, 0.6) * stem_len, stem_r * knop],
                                   [bowl_z0 + 0.004, stem_r * high]]), 24), 32)
    prof = bowl_profile(bowl_z0, total - bowl_z0, rim, max(widest, rim), at, stem_r)
    outer, cavity = hollow_revolve(prof, wall,
                                   bottom=rng.uniform(0.006, 0.012), segments=64)

    asm = PartAssembler("wine_glass")
    solid = asm.tag("base", foot) + asm.tag("stem", stem) + asm.tag("bowl", outer) - asm.tag("bowl", cavity)
    return asm.build(solid)
