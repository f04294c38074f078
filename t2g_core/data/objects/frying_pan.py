"""Frying pan: a shallow hollow pan and a long handle rising towards +x.

Frame: the pan stands on z = 0 with its axis on +z; the handle leaves the rim
on the +x side, rising 5-25 degrees. Families (rim diameter; side height):

- ``skillet``: flared sides with a rounded corner, 14-30 cm; 3-6 cm.
- ``saute``: near-vertical sides with a tight corner, 14-30 cm; 5-8 cm.
- ``crepe``: a flat disc with a low flared rim, 18-32 cm; 1.4-2.2 cm.
- ``wok``: a round-bottomed bowl on a small flat base, 24-32 cm; 7-10 cm.

Handles: 14-24 cm long (horizontal reach beyond the rim, longer on larger
pans), a flat bar or a round tube, optional hanging hole near the end;
walls 3-5 mm. Small pans (14 cm egg pans) are skillets and sautes.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import ellipse, hollow_revolve, pan_profile, rounded_rect, sweep
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("skillet", "saute", "crepe", "wok")
EXTENTS = {"y": (0.14, 0.32), "x": (0.28, 0.56)}  # rim diameter; rim diameter + handle reach
# family -> ranges of (rim diameter, side height, side angle from vertical (degrees), corner radius / height)
SHAPES = {
    "skillet": ((0.14, 0.30), (0.03, 0.06), (10.0, 35.0), (0.3, 0.6)),
    "saute": ((0.14, 0.30), (0.05, 0.08), (0.0, 6.0), (0.15, 0.3)),
    "crepe": ((0.18, 0.32), (0.014, 0.022), (30.0, 50.0), (0.4, 0.6)),
    "wok": ((0.24, 0.32), (0.07, 0.10), (15.0, 25.0), (1.2, 1.35)),
}


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random frying pan of ``family`` (metres, frame above)."""
    diameters, depths = SHAPES[family][:2]
    radius = rng.uniform(*diameters) / 2
    size = (2 * radius - EXTENTS["y"][0]) / (EXTENTS["y"][1] - EXTENTS["y"][0])
    depth = rng.uniform(*depths)
    wall = rng.uniform(0.003, 0.005)
    flare = np.radians(rng.uniform(*SHAPES[family][2]))
    prof = pan_profile(radius, depth, flare, rng.uniform(*SHAPES[family][3]) * depth, 16 if family == "wok" else 10)
    outer, cavity = hollow_revolve(prof, wall, bottom=rng.uniform(0.004, 0.007), segments=72)

    reach = rng.uniform(0.145, 0.18 + 0.06 * size) - 0.004  # keep the end cap inside the size range
    rise = np.radians(rng.uniform(5.0, 15.0) if family == "wok" else rng.uniform(8.0, 25.0))
    z_root = max(depth - rng.uniform(0.008, 0.015), 0.009)
    bow = rng.uniform(-0.004, 0.008)  # > 0: the handle bows upward in the middle
    x_wall = float(np.interp(z_root, prof[:, 0], prof[:, 1]))  # outer wall where the handle joins
    # Starts inside the cavity (the cavity cut trims the root flush with the inner wall), runs level
    # through the wall, then rises; the soft-plus makes that turn smooth.
    x = np.linspace(x_wall - wall - 0.006, radius + reach, 64)
    out = x - x_wall
    z = z_root + np.tan(rise) * 0.01 * np.logaddexp(0.0, out / 0.01) + bow * np.sin(np.pi * np.clip(out / reach, 0, 1))
    path = np.stack([x, np.zeros_like(x), z], axis=1)
    if rng.random() < 0.6:
        section = rounded_rect(rng.uniform(0.008, 0.014), rng.uniform(0.018, 0.03), rng.uniform(0.003, 0.005))
    else:
        r = rng.uniform(0.009, 0.013)
        section = ellipse(r, r * rng.uniform(1.0, 1.3))
    widen = rng.uniform(0.0, 0.3)  # a wider grip towards the end
    handle = sweep(section, path, scale=lambda s: 1.0 + widen * s)

    asm = PartAssembler("frying_pan")
    handle = asm.tag("handle", handle)
    if rng.random() < 0.5:  # hanging hole through the flat of the handle near its end
        end, prev = path[-6], path[-7]
        tangent = (end - prev) / np.linalg.norm(end - prev)
        tilt = np.degrees(np.arctan2(tangent[2], tangent[0]))
        hole = Manifold.cylinder(0.1, rng.uniform(0.004, 0.006), -1.0, 24, True).rotate((0.0, -tilt, 0.0))
        handle = handle - asm.tag("handle", hole.translate(tuple(end)))
    solid = asm.tag("pan", outer) + handle - asm.tag("pan", cavity)
    return asm.build(solid)
