"""Spatula: a long handle and a flat head, joined by a thin neck; families by head.

Frame: handle end at z = 0, head at the top (+z); the head is a plate facing
+-y. Families (overall length; head width x length; plate thickness):

- ``turner``: a slotted plate tilted 8-25 degrees about x, 25-38 cm; 5.5-9.5 x 7-11 cm; 2.5-4 mm.
- ``fish``: a long, slanted, thin-slotted plate tilted 8-18 degrees, 28-35 cm; 6-7.5 x 12-15 cm; 2.5-3 mm.
- ``scraper``: a straight, rounded, unslotted plate in line with the handle, 16-28 cm; 4.5-6.5 x 6-9 cm; 4-6 mm.
- ``offset``: a long narrow blade parallel to the handle, stepped 1.5-2.5 cm towards +y by the
  neck (icing spatulas), 18-36 cm; 2.5-4 x 10-18 cm; 2.5-3 mm.

Tilted and stepped heads lean towards +y. Handles are 8-15 cm long
(including the neck that joins the head), flat bars or ovals.
"""
from __future__ import annotations

import numpy as np
from manifold3d import CrossSection, Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import ccw, ellipse, extrude_xz, rounded_rect, spline_path, sweep
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("turner", "fish", "scraper", "offset")
EXTENTS = {"z": (0.16, 0.38)}  # overall length
# family -> ranges of (overall length, head width, head length, thickness, tilt (degrees), slots, handle length)
DESIGNS = {
    "turner": ((0.25, 0.38), (0.055, 0.095), (0.07, 0.11), (0.0025, 0.004), (8.0, 25.0), (0, 5), (0.10, 0.14)),
    "fish": ((0.28, 0.35), (0.06, 0.075), (0.12, 0.15), (0.0025, 0.003), (8.0, 18.0), (3, 6), (0.10, 0.13)),
    "scraper": ((0.16, 0.28), (0.045, 0.065), (0.06, 0.09), (0.004, 0.006), (0.0, 0.0), (0, 1), (0.10, 0.15)),
    "offset": ((0.18, 0.36), (0.025, 0.04), (0.10, 0.18), (0.0025, 0.003), (0.0, 0.0), (0, 1), (0.10, 0.14)),
}


def head_outline(rng: np.random.Generator, family: str, width: float, length: float, n_slots: int) -> CrossSection:
    """Plate outline in (x, s), s from 0 (neck) to ``length`` (tip): tapered neck end, rounded corners, slots."""
    tip_w = width * (rng.uniform(0.9, 1.15) if family in ("turner", "fish") else rng.uniform(0.95, 1.0))
    root_w = width * (rng.uniform(0.45, 0.7) if family in ("turner", "fish") else rng.uniform(0.7, 0.9))
    slant = (rng.uniform(0.15, 0.3) if family == "fish" else rng.uniform(-0.15, 0.15)) * width  # slanted tip edge
    poly = np.array([[-root_w / 2, 0.0], [root_w / 2, 0.0], [width / 2, 0.35 * length],
                     [tip_w / 2, length - max(slant, 0.0)], [-tip_w / 2, length + min(slant, 0.0)],
                     [-width / 2, 0.35 * length]])
    r = rng.uniform(0.004, 0.01) if family in ("turner", "fish") else rng.uniform(0.35, 0.49) * width
    r = min(r, 0.45 * root_w)
    plate = CrossSection([ccw(poly)]).offset(-r).offset(r, circular_segments=24)
    if n_slots:
        slot_w = rng.uniform(0.003, 0.004) if family == "fish" else rng.uniform(0.004, 0.007)
        slot_l = rng.uniform(0.45, 0.6) * length
        pitch = 0.7 * width / n_slots
        for k in range(n_slots):
            slot = rounded_rect(slot_w, slot_l, slot_w / 2 - 1e-4).translate(
                ((k - (n_slots - 1) / 2) * pitch, 0.55 * length))
            plate = plate - slot
    return plate


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random spatula of ``family`` (metres, frame above)."""
    lengths, widths, head_lens, thicks, tilts, slots, handles = DESIGNS[family]
    total = rng.uniform(lengths[0] + 0.004, lengths[1])  # rounded tip corners end up to 4 mm lower
    tilt = np.radians(rng.uniform(*tilts))
    head_len, head_w, thick = min(rng.uniform(*head_lens), 0.45 * total), rng.uniform(*widths), rng.uniform(*thicks)
    longest = min(handles[1], total - head_len * np.cos(tilt) - 0.025)
    handle_len = rng.uniform(min(handles[0], longest - 0.005), longest)
    # Height the neck climbs (>= 2 cm): the plate's top corner then lands on ``total``.
    neck_z = total - handle_len - head_len * np.cos(tilt) - 0.5 * thick * np.sin(tilt)
    step = rng.uniform(0.015, 0.025) if family == "offset" else neck_z * np.tan(tilt) * 0.5

    # Handle: a straight bar with a rounded end, slightly tapering towards the neck.
    grip = rng.uniform(0.02, 0.03), rng.uniform(0.012, 0.018)
    section = rounded_rect(*grip, rng.uniform(0.004, 0.006)) if rng.random() < 0.6 else ellipse(*(g / 2 for g in grip))
    bar = np.stack([np.zeros(16), np.zeros(16), np.linspace(0.0, handle_len, 16)], axis=1)
    handle = sweep(section, bar, scale=lambda s: 1.0 - 0.3 * s, divisions=16)  # wide along x, thin along y
    end_cap = Manifold.sphere(1.0, 32).scale((grip[0] / 2 * 0.999, grip[1] / 2 * 0.999, 0.008))
    handle = handle + end_cap.translate((0.0, 0.0, 0.008))
    if rng.random() < 0.5:  # hanging hole through the flat of the handle
        hole = Manifold.cylinder(0.1, rng.uniform(0.003, 0.005), -1.0, 24, True).rotate((90.0, 0.0, 0.0))
        handle = handle - hole.translate((0.0, 0.0, rng.uniform(0.015, 0.025)))

    # Neck: a thin flat strip from inside the handle, bending over to the head's angle (or stepping aside).
    root = np.array([0.0, step, handle_len + neck_z])
    along = np.array([0.0, np.sin(tilt), np.cos(tilt)])  # the plate's direction
    knots = np.array([[0.0, 0.0, handle_len - 0.02], [0.0, 0.0, handle_len + 0.3 * neck_z],
                      root - 0.3 * neck_z * along, root + 0.004 * along])
    neck_w = min(rng.uniform(0.01, 0.016), 0.8 * head_w)
    neck = sweep(rounded_rect(thick, neck_w, 0.001), spline_path(knots, 32),
                 plane_normal=(1.0, 0.0, 0.0), divisions=32, scale=lambda s: 1.0 + 0.3 * s)

    n_slots = int(rng.integers(*slots))
    plate = extrude_xz(head_outline(rng, family, head_w, head_len, n_slots), thick)  # in x-z, thin along y
    plate = plate.rotate((-np.degrees(tilt), 0.0, 0.0)).translate(tuple(root))

    asm = PartAssembler("spatula")
    return asm.build(asm.tag("handle", handle + neck) + asm.tag("head", plate))
