"""Ladle: a deep hollow bowl and a long flat handle rising from its rim.

Frame: the bowl rests on z = 0 with its opening up and its axis on +z; the
handle leaves the rim on the +x side and climbs, leaning 5-20 degrees
outward, to the top. Sizes: overall height 25-33 cm, bowl 7-10 cm across and
3.5-5.5 cm deep with 2.5-3.5 mm walls, handle a 4-6 mm thick strip 1.2-2 cm
wide, widening towards its end (often with a hanging hole).
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import hollow_revolve, rounded_rect, sweep
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.25, 0.33)}  # overall height


def bowl_profile(radius: float, depth: float, flat: float) -> np.ndarray:
    """(N, 2) outer ``(z, r)``: a quarter ellipse from a small flat bottom (radius ``flat``) to the rim."""
    a = np.linspace(np.arcsin(flat / radius), np.pi / 2, 28)
    z = (np.cos(a[0]) - np.cos(a)) / np.cos(a[0])  # 0 at the flat bottom, 1 at the rim
    return np.stack([depth * z, radius * np.sin(a)], axis=1)


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random ladle (metres, frame above)."""
    total = rng.uniform(*EXTENTS["z"])
    radius = rng.uniform(0.035, 0.05)
    depth = rng.uniform(0.035, min(0.055, 1.1 * radius))
    wall = rng.uniform(0.0025, 0.0035)
    prof = bowl_profile(radius, depth, rng.uniform(0.2, 0.4) * radius)
    outer, cavity = hollow_revolve(prof, wall, bottom=0.004, segments=64)

    thick, width = rng.uniform(0.004, 0.006), rng.uniform(0.012, 0.02)
    lean = np.radians(rng.uniform(5.0, 20.0))
    grow = rng.uniform(0.2, 0.6)  # the grip end widens
    top = total - 0.5 * (1 + grow) * thick * np.sin(lean)  # the end cap is square to the leaning path
    # Level out through the wall just under the rim, bend up on a circular arc, then lean straight up.
    start = np.array([radius - 0.6 * wall - 0.004, depth - 0.008])
    bend = rng.uniform(0.015, 0.03)
    phi = np.linspace(0.0, np.pi / 2 - lean, 16)
    arc = start + [0.012, 0.0] + np.stack([bend * np.sin(phi), bend * (1 - np.cos(phi))], axis=1)
    climb = np.linspace(0.0, (top - arc[-1, 1]) / np.cos(lean), 24)[1:]
    straight = arc[-1] + climb[:, None] * [np.sin(lean), np.cos(lean)]
    xz = np.concatenate([[start], arc, straight])
    path = np.stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]], axis=1)
    handle = sweep(rounded_rect(thick, width, 0.0015), path,
                   scale=lambda s: 1.0 + grow * np.clip((s - 0.6) / 0.3, 0.0, 1.0) ** 2)

    asm = PartAssembler("ladle")
    handle = asm.tag("handle", handle)
    if rng.random() < 0.6:  # hanging hole through the flat of the grip
        p, q = path[-8], path[-9]
        t = (p - q) / np.linalg.norm(p - q)
        tilt = np.degrees(np.arctan2(t[0], t[2]))  # lean of the path from +z towards +x
        hole = Manifold.cylinder(0.1, 0.35 * width, -1.0, 24, True).rotate((0.0, 90.0 + tilt, 0.0))
        handle = handle - asm.tag("handle", hole.translate(tuple(p)))
    solid = asm.tag("bowl", outer) + handle - asm.tag("bowl", cavity)
    return asm.build(solid)
