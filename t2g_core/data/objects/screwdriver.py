"""Screwdriver: a fluted handle and a thin steel shaft with a flat or cross tip.

Frame: handle butt at z = 0, tip at the top (+z), axis on z. Sizes: overall
length 15-25 cm, handle 8.5-12 cm long and 2.6-4 cm across, shaft 5-8 mm
across (the tip narrows to >= 2 mm).
"""
from __future__ import annotations

import numpy as np

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import pchip, radial_ribs, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.15, 0.25)}  # overall length


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random screwdriver (metres, frame above)."""
    total = rng.uniform(*EXTENTS["z"])
    handle_len = rng.uniform(0.085, min(0.12, total - 0.05))
    radius = rng.uniform(0.013, 0.02)
    # Handle: domed butt, grip with a belly, taper into a collar that holds the shaft.
    belly = rng.uniform(0.3, 0.6)
    knots = np.array([[0.0, 0.45], [0.03, 0.85], [0.09, 0.97], [belly, 1.0], [0.86, rng.uniform(0.75, 0.9)],
                      [0.93, rng.uniform(0.5, 0.62)], [1.0, rng.uniform(0.4, 0.5)]])
    prof = pchip(knots, 36)
    prof[:, 0] *= handle_len
    prof[:, 1] *= radius
    handle = revolve(prof, 96)
    if rng.random() < 0.75:  # finger flutes along the grip
        handle = radial_ribs(handle, int(rng.choice([6, 8])), rng.uniform(0.06, 0.12), 0.1 * handle_len,
                             0.85 * handle_len)

    shaft_r = rng.uniform(0.0025, 0.004)
    tip_len = rng.uniform(0.006, 0.012)
    z0, z_tip = handle_len - 0.02, total
    if rng.random() < 0.5:  # flat blade: flares slightly and flattens to a 2 mm edge
        shaft = revolve(np.array([[z0, shaft_r], [z_tip - tip_len, shaft_r], [z_tip, shaft_r]]), 32)

        def flatten(v: np.ndarray) -> np.ndarray:
            t = np.clip((v[:, 2] - (z_tip - tip_len)) / tip_len, 0.0, 1.0)
            out = v.copy()
            out[:, 0] *= 1.0 + 0.25 * t
            out[:, 1] *= 1.0 - (1.0 - 0.001 / shaft_r) * t  # y half-width ends at 1 mm
            return out

        shaft = shaft.warp_batch(flatten)
    else:  # cross tip: a cone to a blunt point
        shaft = revolve(np.array([[z0, shaft_r], [z_tip - tip_len, shaft_r], [z_tip, 0.001]]), 32)
        shaft = radial_ribs(shaft, 4, 0.35, z_tip - tip_len, z_tip + 0.2 * tip_len)

    asm = PartAssembler("screwdriver")
    return asm.build(asm.tag("handle", handle) + asm.tag("shaft", shaft))
