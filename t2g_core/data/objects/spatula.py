"""Spatula (turner): a long handle and a flat, often slotted head angled off the handle axis.

Frame: handle end at z = 0, head at the top (+z); the head is a plate facing
+-y, tilted 8-25 degrees about x so its tip leans towards +y. Sizes: overall
length 25-33 cm, handle 13-19 cm (including the neck that joins the head),
head 5.5-9.5 cm wide, 7-11 cm long, 2.5-4 mm thick.
"""
from __future__ import annotations

import numpy as np
from manifold3d import CrossSection, Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import ccw, ellipse, extrude_xz, rounded_rect, spline_path, sweep
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.25, 0.33)}  # overall length


def head_outline(rng: np.random.Generator, width: float, length: float) -> CrossSection:
    """Plate outline in (x, s), s from 0 (neck) to ``length`` (tip): tapered neck end, rounded corners, slots."""
    tip_w = width * rng.uniform(0.9, 1.15)
    root_w = width * rng.uniform(0.45, 0.7)
    slant = rng.uniform(-0.15, 0.15) * width  # a slanted tip edge, as on many turners
    poly = np.array([[-root_w / 2, 0.0], [root_w / 2, 0.0], [width / 2, 0.35 * length],
                     [tip_w / 2, length - max(slant, 0.0)], [-tip_w / 2, length + min(slant, 0.0)],
                     [-width / 2, 0.35 * length]])
    r = rng.uniform(0.004, 0.01)
    plate = CrossSection([ccw(poly)]).offset(-r).offset(r, circular_segments=24)
    n_slots = int(rng.integers(0, 5))
    if n_slots:
        slot_w = rng.uniform(0.004, 0.007)
        slot_l = rng.uniform(0.45, 0.6) * length
        pitch = 0.7 * width / n_slots
        for k in range(n_slots):
            slot = rounded_rect(slot_w, slot_l, slot_w / 2 - 1e-4).translate(
                ((k - (n_slots - 1) / 2) * pitch, 0.55 * length))
            plate = plate - slot
    return plate


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random spatula (metres, frame above)."""
    total = rng.uniform(EXTENTS["z"][0] + 0.004, EXTENTS["z"][1])  # rounded tip corners end up to 4 mm lower
    tilt = np.radians(rng.uniform(8.0, 25.0))
    head_len = rng.uniform(0.07, 0.11)
    head_w = rng.uniform(0.055, 0.095)
    thick = rng.uniform(0.0025, 0.004)
    handle_len = rng.uniform(0.10, min(0.14, total - head_len * np.cos(tilt) - 0.03))
    # Height the neck climbs (>= 2 cm): the plate's top corner then lands on ``total``.
    neck_z = total - handle_len - head_len * np.cos(tilt) - 0.5 * thick * np.sin(tilt)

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

    # Neck: a thin flat strip from inside the handle, bending over to the head's angle.
    root = np.array([0.0, neck_z * np.tan(tilt) * 0.5, handle_len + neck_z])
    along = np.array([0.0, np.sin(tilt), np.cos(tilt)])  # the plate's direction
    knots = np.array([[0.0, 0.0, handle_len - 0.02], [0.0, 0.0, handle_len + 0.3 * neck_z],
                      root - 0.3 * neck_z * along, root + 0.004 * along])
    neck = sweep(rounded_rect(thick, rng.uniform(0.01, 0.016), 0.001), spline_path(knots, 32),
                 plane_normal=(1.0, 0.0, 0.0), divisions=32, scale=lambda s: 1.0 + 0.3 * s)

    plate = extrude_xz(head_outline(rng, head_w, head_len), thick)  # in x-z, thin along y
    plate = plate.rotate((-np.degrees(tilt), 0.0, 0.0)).translate(tuple(root))

    asm = PartAssembler("spatula")
    return asm.build(asm.tag("handle", handle + neck) + asm.tag("head", plate))
