"""Pump dispenser (soap, lotion): a bottle body and a pump head with a spout towards +x.

Frame: standing upright on z = 0, axis on +z; the spout points to +x.
Families: ``round`` (a cylindrical bottle, 15-26 cm tall, 6-9 cm across),
``oval`` (flattened to 60-85 % along y, 15-24 cm), ``square`` (a
round-cornered square body, 12-22 cm, 6-8.5 cm across) and ``foamer`` (a
short wide bottle, 12-17 cm tall, 7-9.5 cm across, under a large round pump
head with a short spout). Pump heads (screw collar, stem, actuator and spout)
are 4-7 cm high, spouts 1.5-4.5 cm long.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import (ellipse, flatten_y, pchip, radial_ribs, revolve, rounded_rect, squarish,
                                          sweep)
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("round", "oval", "square", "foamer")
EXTENTS = {"z": (0.12, 0.26)}  # overall height
# family -> ranges of (overall height, body radius), metres
SIZES = {"round": ((0.15, 0.26), (0.03, 0.045)), "oval": ((0.15, 0.24), (0.03, 0.045)),
         "square": ((0.12, 0.22), (0.03, 0.0425)), "foamer": ((0.12, 0.17), (0.035, 0.0475))}


def body_solid(rng: np.random.Generator, family: str, height: float, radius: float, neck_r: float) -> Manifold:
    """Body from the base to the top of its neck (radius ``neck_r``), round, oval or square."""
    fillet = rng.uniform(0.004, 0.012)
    shoulder = rng.uniform(0.12, 0.25) * height
    side = height - shoulder - 0.008
    r_top = radius * rng.uniform(0.85, 1.0)  # straight or slightly tapered sides
    knots = np.array([[0.0, radius - fillet], [0.3 * fillet, radius - 0.3 * fillet], [fillet, radius],
                      [side, r_top], [side + 0.7 * shoulder, 0.5 * (r_top + neck_r)], [side + shoulder, neck_r],
                      [height, neck_r]])
    body = revolve(pchip(knots, 48), 64)
    if family == "oval":
        body = flatten_y(body, rng.uniform(0.6, 0.85), 0.7 * side, side + shoulder)
    elif family == "square":
        body = squarish(body, rng.uniform(4.0, 8.0), 0.8 * side, side + shoulder)
    return body


def pump_head(rng: np.random.Generator, family: str, z0: float, top: float, neck_r: float) -> Manifold:
    """Collar, stem, actuator and spout between heights ``z0`` (on the neck) and ``top`` (metres)."""
    collar_r = neck_r + rng.uniform(0.002, 0.004)
    collar_h = rng.uniform(0.012, 0.02)
    collar = revolve(np.array([[z0 - 0.004, collar_r], [z0 + collar_h - 0.0015, collar_r],
                               [z0 + collar_h, collar_r - 0.0015]]), 96)
    if rng.random() < 0.7:
        collar = radial_ribs(collar, 32, 0.04, z0, z0 + collar_h)
    foamer = family == "foamer"
    head_h = rng.uniform(0.022, 0.03) if foamer else rng.uniform(0.012, 0.02)
    stem_top = top - head_h
    stem = Manifold.cylinder(stem_top - z0 - collar_h + 0.004, rng.uniform(0.004, 0.006), -1.0, 32) \
        .translate((0.0, 0.0, z0 + collar_h - 0.002))
    width = rng.uniform(0.036, 0.046) if foamer else rng.uniform(0.022, 0.034)
    if foamer or rng.random() < 0.5:  # round cap-like actuator
        actuator = revolve(np.array([[stem_top, width / 2], [top - 0.003, width / 2], [top, width / 2 - 0.004]]), 48)
    else:  # squared actuator, longer along the spout
        actuator = Manifold.extrude(rounded_rect(width * 1.2, width * 0.8, 0.005), head_h) \
            .translate((0.0, 0.0, stem_top))
    spout_len = rng.uniform(0.015, 0.022) if foamer else rng.uniform(0.025, 0.045)
    droop = rng.uniform(0.0, 0.012)
    zs = stem_top + 0.45 * head_h
    s = np.linspace(0.0, 1.0, 24)
    path = np.stack([s * (0.5 * width + spout_len), np.zeros_like(s), zs - droop * s ** 2], axis=1)
    r = rng.uniform(0.0035, 0.005)
    spout = sweep(ellipse(r, r * rng.uniform(1.0, 1.4)), path, divisions=24)
    return collar + stem + actuator + spout


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random pump dispenser of ``family`` (metres, frame above)."""
    heights, radii = SIZES[family]
    total = rng.uniform(*heights)
    radius = rng.uniform(*radii)
    neck_r = rng.uniform(0.016, 0.02) if family == "foamer" else rng.uniform(0.011, 0.015)
    head_total = rng.uniform(0.04, 0.07)
    body_h = total - head_total
    asm = PartAssembler("pump_dispenser")
    body = asm.tag("body", body_solid(rng, family, body_h, radius, neck_r))
    head = asm.tag("pump_head", pump_head(rng, family, body_h - 0.012, total, neck_r))
    return asm.build(body + head)
