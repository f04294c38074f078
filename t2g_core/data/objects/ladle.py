"""Ladle: a hollow bowl and a long handle rising from its rim; families by bowl and handle.

Frame: the bowl rests on z = 0 with its opening up and its axis on +z; the
handle leaves the rim on the +x side and climbs, leaning outward, to the top.
Families (overall height; bowl diameter x depth):

- ``soup``: a deep round bowl, a flat strip handle leaning 5-20 degrees, 25-38 cm; 7-10 x 3.5-5.5 cm.
- ``sauce``: a small round bowl, a slimmer strip, 15-25 cm; 4.5-6.5 x 2-3.5 cm.
- ``hooked``: a soup bowl and a strip that curls over into a hanging hook at its end, 25-34 cm.
- ``dipper``: a straight-sided cylindrical cup on a near-vertical round rod, 22-30 cm; 7-10 x 5-8 cm.

Walls 2.5-3.5 mm; strips 4-6 mm thick and 1-2 cm wide, widening towards the
end (often with a hanging hole); rods 1-1.4 cm across.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import ellipse, hollow_revolve, pan_profile, rounded_rect, sweep
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("soup", "sauce", "hooked", "dipper")
EXTENTS = {"z": (0.15, 0.38)}  # overall height
# family -> ranges of (overall height, bowl radius, bowl depth, handle lean (degrees)), metres
SIZES = {
    "soup": ((0.25, 0.38), (0.035, 0.05), (0.035, 0.055), (5.0, 20.0)),
    "sauce": ((0.15, 0.25), (0.0225, 0.0325), (0.02, 0.035), (5.0, 20.0)),
    "hooked": ((0.25, 0.34), (0.035, 0.05), (0.035, 0.055), (5.0, 15.0)),
    "dipper": ((0.22, 0.30), (0.035, 0.05), (0.05, 0.08), (0.0, 8.0)),
}


def bowl_profile(radius: float, depth: float, flat: float) -> np.ndarray:
    """(N, 2) outer ``(z, r)``: a quarter ellipse from a small flat bottom (radius ``flat``) to the rim."""
    a = np.linspace(np.arcsin(flat / radius), np.pi / 2, 28)
    z = (np.cos(a[0]) - np.cos(a)) / np.cos(a[0])  # 0 at the flat bottom, 1 at the rim
    return np.stack([depth * z, radius * np.sin(a)], axis=1)


def handle_path(rng: np.random.Generator, family: str, start: np.ndarray, top: float, lean: float) -> np.ndarray:
    """(P, 3) centreline in the x-z plane: level out through the wall at ``start`` (x, z), bend up on a
    circular arc, lean straight up to height ``top``; hooked handles then curl outward and down."""
    bend = rng.uniform(0.015, 0.03)
    phi = np.linspace(0.0, np.pi / 2 - lean, 16)
    arc = start + [0.012, 0.0] + np.stack([bend * np.sin(phi), bend * (1 - np.cos(phi))], axis=1)
    hook_r = rng.uniform(0.012, 0.018) if family == "hooked" else 0.0
    end = top - hook_r * (1 - np.sin(lean))  # where the hook (tangent to the climb) starts
    climb = np.linspace(0.0, (end - arc[-1, 1]) / np.cos(lean), 24)[1:]
    straight = arc[-1] + climb[:, None] * [np.sin(lean), np.cos(lean)]
    parts = [[start], arc, straight]
    if family == "hooked":  # turn clockwise over the top, ending pointing down and back in
        centre = straight[-1] + hook_r * np.array([np.cos(lean), -np.sin(lean)])
        t = np.linspace(np.pi - lean, -np.radians(rng.uniform(40.0, 70.0)), 24)[1:]
        parts.append(centre + hook_r * np.stack([np.cos(t), np.sin(t)], axis=1))
    xz = np.concatenate(parts)
    return np.stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]], axis=1)


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random ladle of ``family`` (metres, frame above)."""
    heights, radii, depths, leans = SIZES[family]
    total = rng.uniform(*heights)
    radius = rng.uniform(*radii)
    depth = rng.uniform(depths[0], min(depths[1], 1.1 * radius) if family != "dipper" else depths[1])
    wall = rng.uniform(0.0025, 0.0035)
    if family == "dipper":
        prof = pan_profile(radius, depth, np.radians(rng.uniform(0.0, 5.0)), rng.uniform(0.15, 0.3) * depth)
    else:
        prof = bowl_profile(radius, depth, rng.uniform(0.2, 0.4) * radius)
    outer, cavity = hollow_revolve(prof, wall, bottom=0.004, segments=64)

    lean = np.radians(rng.uniform(*leans))
    if family == "dipper":
        r = rng.uniform(0.005, 0.007)
        section, thick, grow = ellipse(r, r), 2 * r, 0.0
    else:
        thick = rng.uniform(0.004, 0.006)
        width = rng.uniform(0.01, 0.014) if family == "sauce" else rng.uniform(0.012, 0.02)
        section, grow = rounded_rect(thick, width, 0.0015), rng.uniform(0.2, 0.6)  # the grip end widens
    # The top is the hook's crown, or the corner of the widened end cap, square to the leaning path.
    top = total - 0.5 * (1 + grow) * thick * (1.0 if family == "hooked" else np.sin(lean))
    start = np.array([radius - 0.6 * wall - 0.004, depth - 0.008])
    path = handle_path(rng, family, start, top, lean)
    n_climb = 1 + 16 + 23  # start, the arc and the straight climb; the hook follows
    s_end = np.linalg.norm(np.diff(path[:n_climb], axis=0), axis=1).sum() / \
        np.linalg.norm(np.diff(path, axis=0), axis=1).sum()
    handle = sweep(section, path, scale=lambda s: 1.0 + grow * np.clip((s - 0.6 * s_end) / (0.3 * s_end), 0.0, 1.0) ** 2)

    asm = PartAssembler("ladle")
    handle = asm.tag("handle", handle)
    if family in ("soup", "sauce") and rng.random() < 0.6:  # hanging hole through the flat of the grip
        p, q = path[-8], path[-9]
        t = (p - q) / np.linalg.norm(p - q)
        tilt = np.degrees(np.arctan2(t[0], t[2]))  # lean of the path from +z towards +x
        hole = Manifold.cylinder(0.1, 0.35 * width, -1.0, 24, True).rotate((0.0, 90.0 + tilt, 0.0))
        handle = handle - asm.tag("handle", hole.translate(tuple(p)))
    solid = asm.tag("bowl", outer) + handle - asm.tag("bowl", cavity)
    return asm.build(solid)
