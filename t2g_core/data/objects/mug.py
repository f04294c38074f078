"""Mug: a hollow revolved body and a handle on +x; families by handle design.

Frame: standing upright on z = 0, body axis on +z, opening at the top, handle
in the x-z plane on the +x side. Families: ``round`` (a C-shaped bow),
``d_shaped`` (a straight vertical grip joined by two rounded legs), ``square``
(straight legs and grip with tight corners) and ``loop`` (a closed ring on a
short stub). Each family draws a straight, tapered, barrel or narrowing body.
Sizes: from espresso cups to large mugs, body height 5.5-12.5 cm, largest
outer diameter 5.5-9.5 cm, wall 2.5-5 mm. Every handle leaves an opening of
>= 2 cm across for fingers (between the body and the grip, or inside the ring).
"""
from __future__ import annotations

import numpy as np
from manifold3d import CrossSection, Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import (ellipse, hollow_revolve, pchip, ring_xz, rounded_polyline, rounded_rect,
                                          spline_path, sweep)
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("round", "d_shaped", "square", "loop")
EXTENTS = {"z": (0.055, 0.125), "y": (0.055, 0.095)}  # height; body diameter (the handle is narrower)


def body_profile(rng: np.random.Generator, height: float, radius: float) -> np.ndarray:
    """(N, 2) outer ``(z, r)`` profile: straight, tapered, barrel or narrowing, max radius ``radius``."""
    style = rng.choice(["straight", "tapered", "barrel", "narrowing"])
    f_bottom, f_mid, f_top = {
        "straight": (1.0, 1.0, 1.0),
        "tapered": (b := rng.uniform(0.72, 0.9), (1 + b) / 2, 1.0),
        "barrel": (rng.uniform(0.8, 0.93), 1.0, rng.uniform(0.8, 0.93)),
        "narrowing": (1.0, (1 + (t := rng.uniform(0.78, 0.92))) / 2, t),
    }[style]
    foot = rng.uniform(0.002, 0.004)  # chamfer at the base, as on real mugs
    knots = np.array([[0.0, f_bottom - foot / radius], [0.008 / height, f_bottom], [0.5, f_mid], [1.0, f_top]])
    prof = pchip(knots, 28)
    prof[:, 0] *= height
    prof[:, 1] *= radius / prof[:, 1].max()
    return prof


def handle_section(rng: np.random.Generator, family: str, scale: float) -> tuple[CrossSection, float]:
    """The handle's cross-section (first axis in the handle's plane) and its in-plane half-thickness (m)."""
    if family == "loop" or rng.random() < 0.4:
        r = rng.uniform(0.004, 0.0055) * scale
        return ellipse(r, r * rng.uniform(1.0, 1.5)), r
    half = rng.uniform(0.0025, 0.0035) * scale
    return rounded_rect(2 * half, rng.uniform(0.009, 0.016) * scale, rng.uniform(0.0012, 0.0022)), half


def handle_path(rng: np.random.Generator, family: str, r_at, wall: float, z_top: float, z_bottom: float,
                reach: float, half_thick: float) -> np.ndarray:
    """(P, 3) centreline in the x-z plane from the upper to the lower attachment.

    The ends start inside the wall, leaving it horizontally (the cavity cut
    trims them); the grip lies ``reach`` from the body surface.
    """
    zc, half = (z_top + z_bottom) / 2, (z_top - z_bottom) / 2
    x_in_top, x_in_bot = r_at(z_top) - 0.6 * wall, r_at(z_bottom) - 0.6 * wall
    x_out = max(r_at(z) for z in np.linspace(z_bottom, z_top, 9)) + reach
    if family != "round":  # legs and grip straight: tight corners (square) or a round-cornered D
        corner = (np.full(2, max(1.6 * half_thick, rng.uniform(0.004, 0.006))) if family == "square"
                  else np.array([rng.uniform(0.5, 0.7), rng.uniform(0.3, 0.5)]) * min(reach, half))
        lean = 0.0 if family == "square" else rng.uniform(0.0, 0.25) * reach  # D grips lean out at the top
        rise = 0.0 if family == "square" else rng.uniform(0.0, 0.15) * half
        return rounded_polyline(np.array([[x_in_top, z_top], [x_out + lean, z_top + rise], [x_out, z_bottom],
                                          [x_in_bot, z_bottom]]), np.maximum(corner, 1.6 * half_thick))
    skew = rng.uniform(-0.3, 0.3) * half  # moves the bow up ("ear" handles) or down
    rise = rng.uniform(0.0, 0.25) * half
    knots = [[x_in_top, z_top], [r_at(z_top) + 0.55 * reach, z_top + 0.3 * rise], [r_at(zc) + reach, zc + skew],
             [r_at(z_bottom) + 0.55 * reach, z_bottom - 0.1 * rise], [x_in_bot, z_bottom]]
    knots = np.array(knots)
    return spline_path(np.stack([knots[:, 0], np.zeros(len(knots)), knots[:, 1]], axis=1))


def loop_handle(rng: np.random.Generator, section: CrossSection, r_at, wall: float, z_mid: float,
                half_thick: float) -> Manifold:
    """A closed ring on a short horizontal stub at height ``z_mid``; the ring's opening is >= 2.2 cm."""
    radius = rng.uniform(0.011, 0.014) + half_thick  # centreline radius
    stub = rng.uniform(0.004, 0.009)
    x0 = r_at(z_mid) - 0.6 * wall
    xc = r_at(z_mid) + stub + radius
    z = z_mid + rng.uniform(-0.2, 0.2) * radius
    bar = np.stack([np.linspace(x0, xc - radius + 0.5 * half_thick, 8), np.zeros(8), np.full(8, z)], axis=1)
    return sweep(section, bar, divisions=8) + ring_xz((xc, z), radius, section)


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random mug of ``family`` (metres, frame above)."""
    height = rng.uniform(*EXTENTS["z"])
    diameter = np.clip(0.045 + 0.38 * height + rng.uniform(-0.01, 0.01), *EXTENTS["y"])
    radius = diameter / 2
    scale = 0.8 + 0.2 * (height - EXTENTS["z"][0]) / (EXTENTS["z"][1] - EXTENTS["z"][0])  # smaller cups, thinner
    wall = rng.uniform(0.003, 0.005) * scale
    prof = body_profile(rng, height, radius)
    r_at = lambda z: float(np.interp(z, prof[:, 0], prof[:, 1]))  # noqa: E731
    outer, cavity = hollow_revolve(prof, wall, bottom=rng.uniform(0.006, 0.010) * scale)

    section, half_thick = handle_section(rng, family, scale)
    if family == "loop":
        handle = loop_handle(rng, section, r_at, wall, rng.uniform(0.45, 0.62) * height, half_thick)
    else:
        z_top = height - rng.uniform(0.1, 0.2) * height
        span = max(0.026 + 2 * half_thick, rng.uniform(0.5, 0.7) * height)
        span = min(span, z_top - 0.006)
        gap = rng.uniform(0.02, 0.022 + 0.008 * scale)  # clear space between body and the handle's inner side
        handle = sweep(section, handle_path(rng, family, r_at, wall, z_top, z_top - span, gap + half_thick, half_thick))

    asm = PartAssembler("mug")
    solid = asm.tag("body", outer) + asm.tag("handle", handle) - asm.tag("body", cavity)
    return asm.build(solid)
