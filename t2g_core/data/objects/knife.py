"""Kitchen knife: a flat blade and an oval handle; families by blade design.

Frame: handle butt at z = 0, tip at the top (+z); the blade lies in the x-z
plane with its spine towards +x and its edge towards -x; thickness along y.
Families (overall length; blade height):

- ``chef``: chef, santoku and utility outlines, 22-36 cm; 3-5.5 cm.
- ``paring``: short pointed blades, 15-22 cm; 1.6-2.6 cm.
- ``bread``: long straight blades with a scalloped edge, 28-38 cm; 2.5-3.6 cm.
- ``cleaver``: a tall rectangular blade, often with a hanging hole, 24-33 cm; 7-10 cm.

Each draws a straight or a contoured handle (palm swell, finger guard). The
blade is 2-3 mm thick over its whole face: real edges are thinner, but a
uniform >= 2 mm keeps signed distances and contact tests well behaved.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import extrude_xz, pchip, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("chef", "paring", "bread", "cleaver")
EXTENTS = {"z": (0.15, 0.38)}  # overall length

# outline -> (tip height as a share of blade height from the edge, where the spine starts to drop,
#             where the edge starts to rise), each a (low, high) range; positions are shares of the blade length.
OUTLINES = {
    "chef": ((0.55, 0.8), (0.75, 0.9), (0.45, 0.65)),
    "santoku": ((0.0, 0.15), (0.5, 0.7), (0.88, 0.95)),
    "utility": ((0.35, 0.6), (0.6, 0.8), (0.6, 0.8)),
    "paring": ((0.45, 0.7), (0.5, 0.75), (0.5, 0.7)),
    "bread": ((0.4, 0.6), (0.85, 0.92), (0.85, 0.92)),
    "cleaver": ((0.45, 0.65), (0.95, 0.97), (0.92, 0.96)),
}
# family -> (outlines, overall length, handle length, blade height), metres
SIZES = {
    "chef": (("chef", "santoku", "utility"), (0.22, 0.36), (0.10, 0.135), (0.03, 0.055)),
    "paring": (("paring",), (0.15, 0.22), (0.075, 0.10), (0.016, 0.026)),
    "bread": (("bread",), (0.28, 0.38), (0.11, 0.135), (0.025, 0.036)),
    "cleaver": (("cleaver",), (0.24, 0.33), (0.10, 0.13), (0.07, 0.10)),
}


def blade_outline(rng: np.random.Generator, outline: str, z_root: float, z_heel: float, z_tip: float,
                  spine_x: float, height: float, tang_w: float) -> np.ndarray:
    """(N, 2) ``(x, z)`` outline: tang from ``z_root`` (inside the handle), heel at ``z_heel``, tip at ``z_tip``."""
    tip_share, spine_drop, edge_rise = (rng.uniform(*r) for r in OUTLINES[outline])
    power = rng.uniform(1.6, 2.6)
    x_tip = spine_x - height * (1 - tip_share)
    u = np.linspace(0.0, 1.0, max(48, int((z_tip - z_heel) / 0.002)))
    ramp = lambda u0: np.clip((u - u0) / (1 - u0), 0, 1) ** power  # noqa: E731
    z = z_heel + u * (z_tip - z_heel)
    spine = spine_x + (x_tip - spine_x) * ramp(spine_drop)
    edge = (spine_x - height) + (x_tip - spine_x + height) * ramp(edge_rise)
    if outline == "bread":  # scallops along the straight part of the edge
        pitch = rng.uniform(0.004, 0.007)
        edge += rng.uniform(0.0008, 0.0013) * np.abs(np.sin(np.pi * (z - z_heel) / pitch)) * (u < edge_rise)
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
    """Oval handle along +z from 0 to ``length``: straight with a rounded butt, or contoured
    (palm swell, a waist and a finger guard at the blade end); optional bolster at the top."""
    if rng.random() < 0.5:
        knots = np.array([[0.0, 0.6], [0.015 / length, 0.93], [0.03 / length, 1.0], [1.0, rng.uniform(0.92, 1.0)]])
    else:
        waist = rng.uniform(0.78, 0.88)
        knots = np.array([[0.0, 0.55], [0.02 / length, 0.92], [rng.uniform(0.25, 0.4), 1.0], [0.72, waist],
                          [0.9, waist + rng.uniform(0.1, 0.2)], [1.0, waist + 0.05]])
    prof = pchip(knots, 40)
    if rng.random() < 0.5:  # bolster: a short collar at the blade end
        prof[prof[:, 0] > 1 - 0.012 / length, 1] = prof[:, 1].max() * 1.02
    prof[:, 0] *= length
    return revolve(prof).scale((width / 2, thick / 2, 1.0))


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random knife of ``family`` (metres, frame above)."""
    outlines, lengths, handles, heights = SIZES[family]
    total = rng.uniform(*lengths)
    handle_len = rng.uniform(handles[0], min(handles[1], 0.55 * total))
    scale = handle_len / 0.11  # shorter handles are slimmer
    width, thick = rng.uniform(0.018, 0.026) * min(1.0, scale), rng.uniform(0.012, 0.02) * min(1.0, scale)
    height = rng.uniform(*heights)
    spine_x = width / 2 - rng.uniform(0.002, 0.004)
    tang_w = min(height, 0.6 * width)
    outline = blade_outline(rng, str(rng.choice(outlines)), handle_len - 0.02,
                            handle_len + rng.uniform(0.0, 0.01), total, spine_x, height, tang_w)
    blade_t = rng.uniform(0.002, 0.003)
    blade = extrude_xz(outline, blade_t)
    if family == "cleaver" and rng.random() < 0.7:  # hanging hole near the spine at the front
        hole = Manifold.cylinder(0.1, rng.uniform(0.005, 0.008), -1.0, 24, True).rotate((90.0, 0.0, 0.0))
        blade = blade - hole.translate((spine_x - 0.015, 0.0, total - 0.022))

    asm = PartAssembler("knife")
    return asm.build(asm.tag("handle", handle_solid(rng, handle_len, width, thick)) + asm.tag("blade", blade))
