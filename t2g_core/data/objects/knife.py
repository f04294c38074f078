"""Kitchen knife: a flat blade and an oval handle.

Frame: handle butt at z = 0, tip at the top (+z); the blade lies in the x-z
plane with its spine towards +x and its edge towards -x; thickness along y.
Sizes: overall length 18-33 cm, handle 8.5-13 cm, blade height 1.6-5 cm.
The blade is 2-3 mm thick over its whole face: real edges are thinner, but a
uniform >= 2 mm keeps signed distances and contact tests well behaved.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import extrude_xz, pchip, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.18, 0.33)}  # overall length

# style -> (tip height as a share of blade height from the edge, where the spine starts to drop,
#           where the edge starts to rise), each a (low, high) range; positions are shares of the blade length.
STYLES = {
    "chef": ((0.55, 0.8), (0.75, 0.9), (0.45, 0.65)),
    "santoku": ((0.0, 0.15), (0.5, 0.7), (0.88, 0.95)),
    "utility": ((0.35, 0.6), (0.6, 0.8), (0.6, 0.8)),
    "bread": ((0.4, 0.6), (0.85, 0.92), (0.85, 0.92)),
}


def blade_outline(rng: np.random.Generator, z_root: float, z_heel: float, z_tip: float, spine_x: float,
                  height: float, tang_w: float) -> np.ndarray:
    """(N, 2) ``(x, z)`` outline: tang from ``z_root`` (inside the handle), heel at ``z_heel``, tip at ``z_tip``."""
    tip_share, spine_drop, edge_rise = (rng.uniform(*r) for r in STYLES[rng.choice(list(STYLES))])
    power = rng.uniform(1.6, 2.6)
    x_tip = spine_x - height * (1 - tip_share)
    u = np.linspace(0.0, 1.0, 48)
    ramp = lambda u0: np.clip((u - u0) / (1 - u0), 0, 1) ** power  # noqa: E731
    z = z_heel + u * (z_tip - z_heel)
    spine = spine_x + (x_tip - spine_x) * ramp(spine_drop)
    edge = (spine_x - height) + (x_tip - spine_x + height) * ramp(edge_rise)
    choil = min(0.3 * (z_heel - z_root), 0.008)  # rounded step from the tang down to the edge
    heel = np.array([[spine_x - height + 0.25 * choil, z_heel - 0.5 * choil],
                     [spine_x - tang_w, z_heel - choil]])
    return np.concatenate([
        [[spine_x - tang_w, z_root], [spine_x, z_root]],
        np.stack([spine, z], axis=1)[:-1],
        [[x_tip, z_tip]],
        np.stack([edge, z], axis=1)[::-1][1:],
        heel,
    ])


def handle_solid(rng: np.random.Generator, length: float, width: float, thick: float) -> Manifold:
    """Oval handle along +z from 0 to ``length``: rounded butt, slight belly, optional bolster at the top."""
    knots = np.array([[0.0, 0.55], [0.02 / length, 0.92], [rng.uniform(0.25, 0.45), 1.0],
                      [0.85, rng.uniform(0.85, 0.95)], [1.0, rng.uniform(0.8, 0.95)]])
    prof = pchip(knots, 32)
    if rng.random() < 0.5:  # bolster: a short collar at the blade end
        prof[prof[:, 0] > 1 - 0.012 / length, 1] = 1.02
    prof[:, 0] *= length
    return revolve(prof).scale((width / 2, thick / 2, 1.0))


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random knife (metres, frame above)."""
    total = rng.uniform(*EXTENTS["z"])
    handle_len = rng.uniform(0.085, min(0.13, 0.5 * total))
    width, thick = rng.uniform(0.018, 0.026), rng.uniform(0.012, 0.02)
    blade_len = total - handle_len
    height = rng.uniform(0.016, 0.016 + 0.034 * min(1.0, (blade_len - 0.09) / 0.11))
    spine_x = width / 2 - rng.uniform(0.002, 0.004)
    tang_w = min(height, 0.6 * width)
    outline = blade_outline(rng, handle_len - 0.02, handle_len + rng.uniform(0.0, 0.01), total, spine_x,
                            height, tang_w)
    blade = extrude_xz(outline, rng.uniform(0.002, 0.003))

    asm = PartAssembler("knife")
    return asm.build(asm.tag("handle", handle_solid(rng, handle_len, width, thick)) + asm.tag("blade", blade))
