"""Screwdriver: a handle and a thin steel shaft with a flat or cross tip; families by handle.

Frame: handle butt at z = 0, tip at the top (+z), axis on z. Families
(overall length; handle):

- ``standard``: a fluted or smooth grip, 15-30 cm; 8.5-12 cm long, 2.6-4 cm across.
- ``stubby``: short and fat, 8-11.5 cm; 5-7 cm long, 3-3.8 cm across.
- ``precision``: slim, knurled, with a swivel cap, 14.5-19 cm; 8-10 cm long, 1.2-1.8 cm across.
- ``t_handle``: a bar across the butt, 15-25 cm; 7-10 cm wide, 2-2.6 cm thick.

Shafts 3.6-8 mm across (the tip narrows to >= 2 mm).
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import pchip, radial_ribs, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("standard", "stubby", "precision", "t_handle")
EXTENTS = {"z": (0.08, 0.30)}  # overall length
# family -> ranges of (overall length, handle length, handle radius, shaft radius), metres
SIZES = {
    "standard": ((0.15, 0.30), (0.085, 0.12), (0.013, 0.02), (0.0025, 0.004)),
    "stubby": ((0.08, 0.115), (0.05, 0.07), (0.015, 0.019), (0.003, 0.004)),
    "precision": ((0.145, 0.19), (0.08, 0.095), (0.006, 0.009), (0.0018, 0.0025)),
    "t_handle": ((0.15, 0.25), (0.02, 0.026), (0.035, 0.05), (0.0025, 0.004)),
}


def grip(rng: np.random.Generator, family: str, length: float, radius: float) -> Manifold:
    """Handle along +z from the butt at 0 to ``length``: domed butt, grip, taper into a collar."""
    if family == "precision":  # straight knurled barrel under a short swivel cap
        knots = np.array([[0.0, 0.7], [0.01, 0.95], [0.06, 1.0], [0.85, 1.0], [0.95, 0.75], [1.0, 0.55]])
    else:
        belly = rng.uniform(0.3, 0.6)
        knots = np.array([[0.0, 0.45], [0.03, 0.85], [0.09, 0.97], [belly, 1.0], [0.86, rng.uniform(0.75, 0.9)],
                          [0.93, rng.uniform(0.5, 0.62)], [1.0, rng.uniform(0.4, 0.5)]])
    prof = pchip(knots, 36)
    prof[:, 0] *= length
    prof[:, 1] *= radius
    handle = revolve(prof, 96)
    if family == "precision":
        handle = radial_ribs(handle, 24, 0.05, 0.15 * length, 0.8 * length)
        cap = revolve(np.array([[-0.006, 0.75 * radius], [-0.001, 0.8 * radius], [0.001, 0.6 * radius]]), 48)
        return cap.translate((0.0, 0.0, 0.006)) + handle.translate((0.0, 0.0, 0.006))
    if rng.random() < 0.75:  # finger flutes along the grip
        handle = radial_ribs(handle, int(rng.choice([6, 8])), rng.uniform(0.06, 0.12), 0.1 * length,
                             0.85 * length)
    return handle


def t_bar(rng: np.random.Generator, thick: float, width: float) -> tuple[Manifold, float]:
    """A T-handle: a rounded bar along x, ``width`` long and ``thick`` across, lying on z = 0, with a hub
    on top. Returns the handle and the height the shaft starts at (m)."""
    r = thick / 2
    knots = np.array([[0.0, 0.6], [0.004 / width, 0.95], [0.012 / width, 1.0], [0.5, 1.1],
                      [1 - 0.012 / width, 1.0], [1 - 0.004 / width, 0.95], [1.0, 0.6]])
    bar = revolve(pchip(knots, 40) * [width, r], 64)
    bar = bar.rotate((0.0, 90.0, 0.0)).translate((-width / 2, 0.0, 1.1 * r))
    hub_h = rng.uniform(0.012, 0.02)
    hub = revolve(np.array([[r, 0.7 * r], [2.2 * r + hub_h, 0.45 * r]]), 64)
    return bar + hub, 2.2 * r + hub_h


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random screwdriver of ``family`` (metres, frame above)."""
    lengths, handles, radii, shafts = SIZES[family]
    total = rng.uniform(*lengths)
    if family == "t_handle":
        handle, handle_len = t_bar(rng, rng.uniform(*handles), rng.uniform(0.07, 0.10))
    else:
        handle_len = rng.uniform(handles[0], min(handles[1], total - 0.03))
        handle = grip(rng, family, handle_len, rng.uniform(*radii))
        handle_len += 0.006 if family == "precision" else 0.0

    shaft_r = rng.uniform(*shafts)
    tip_len = rng.uniform(0.006, 0.012)
    z0, z_tip = handle_len - min(0.02, 0.4 * handle_len), total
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
