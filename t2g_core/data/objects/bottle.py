"""Bottle: a (possibly oval) body with shoulder, a short tapered neck, and a cap.

Frame: standing upright on z = 0, axis on +z, cap at the top. Sizes: overall
height 15-30 cm, body diameter 5.5-9.5 cm (wider for taller bottles), neck
1.5-5 cm long, cap 1.2-2.5 cm high. The shoulder belongs to the body; the neck
is the taper between shoulder and cap.
"""
from __future__ import annotations

import numpy as np

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import flatten_y, pchip, radial_ribs, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.15, 0.30), "x": (0.055, 0.095)}  # height; body diameter


def body_profile(rng: np.random.Generator, height: float, radius: float, neck_r: float) -> np.ndarray:
    """(N, 2) ``(z, r)`` of the body from the base to the top of the shoulder (radius ``neck_r``)."""
    fillet = rng.uniform(0.004, 0.010)
    shoulder = rng.uniform(0.18, 0.35) * height  # height of the shoulder curve
    side = height - shoulder
    knots = [[0.0, radius - fillet], [0.3 * fillet, radius - 0.3 * fillet], [fillet, radius]]
    style = rng.choice(["straight", "waisted", "rounded", "ribbed"])
    r_side = radius * rng.uniform(0.9, 0.97) if style == "rounded" else radius  # radius where the shoulder starts
    if style == "waisted":  # grip waist, as on many water and soda bottles
        knots += [[0.35 * side, radius], [0.55 * side, radius * rng.uniform(0.82, 0.92)], [0.75 * side, radius]]
    elif style == "rounded":
        knots += [[0.5 * side, radius]]
    knots += [[side, r_side]]
    # Shoulder: convex quarter-round (60 %) or straight cone up to the neck radius.
    if rng.random() < 0.6:
        a = np.linspace(0.25, 1.0, 4) * np.pi / 2
        knots += np.stack([side + shoulder * np.sin(a), neck_r + (r_side - neck_r) * np.cos(a)], axis=1).tolist()
    else:
        knots += [[side + 0.85 * shoulder, neck_r * 1.15], [height, neck_r]]
    knots = np.array(knots)
    prof = pchip(knots, 64)
    if style == "ribbed":  # shallow horizontal grip rings over the middle of the side
        z = prof[:, 0]
        band = (z > 0.3 * side) & (z < 0.8 * side)
        prof[band, 1] -= rng.uniform(0.0008, 0.0015) * np.sin((z[band] - 0.3 * side) / (0.5 * side) * np.pi * 6) ** 2
    return prof


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random bottle (metres, frame above)."""
    height = rng.uniform(*EXTENTS["z"])
    size = (height - EXTENTS["z"][0]) / (EXTENTS["z"][1] - EXTENTS["z"][0])
    radius = rng.uniform(0.0275, 0.035 + 0.0125 * size)
    cap_r = rng.uniform(0.012, min(0.02, 0.5 * radius))
    cap_h = rng.uniform(0.012, 0.025)
    neck_top_r = cap_r - rng.uniform(0.0008, 0.0015)
    neck_base_r = min(neck_top_r * rng.uniform(1.05, 1.5), 0.8 * radius)
    neck_len = rng.uniform(0.015, 0.05)
    body_h = height - cap_h - neck_len

    body = revolve(body_profile(rng, body_h, radius, neck_base_r))
    if rng.random() < 0.35:  # oval bottles, round again at the shoulder
        body = flatten_y(body, rng.uniform(0.7, 0.9), 0.6 * body_h, body_h)
    z0, z1 = body_h - 0.006, body_h + neck_len + 0.004  # overlaps the shoulder and runs into the cap
    neck_knots = np.array([[z0, neck_base_r], [body_h, neck_base_r], [z1, neck_top_r]])
    neck = revolve(pchip(neck_knots, 12))
    if rng.random() < 0.5:  # the ring under the cap of PET bottles
        zr = body_h + neck_len - rng.uniform(0.004, 0.007)
        neck = neck + revolve(np.array([[zr, neck_top_r + 0.0025], [zr + 0.0025, neck_top_r + 0.0025]]))

    zc = body_h + neck_len
    round_top = rng.uniform(0.001, 0.003)
    cap_prof = np.array([[zc, cap_r], [zc + cap_h - round_top, cap_r],
                         [zc + cap_h - 0.3 * round_top, cap_r - 0.3 * round_top], [zc + cap_h, cap_r - round_top]])
    if rng.random() < 0.3:  # sports cap: a narrower spout on top
        spout_h = rng.uniform(0.006, 0.012)
        cap_h_main = cap_h - spout_h
        spout_r = cap_r * rng.uniform(0.45, 0.6)
        cap_prof = np.array([[zc, cap_r], [zc + cap_h_main, cap_r], [zc + cap_h_main + 0.001, spout_r],
                             [zc + cap_h, spout_r]])
    cap = revolve(cap_prof, 96)
    if rng.random() < 0.6:  # grip ridges on screw caps
        cap = radial_ribs(cap, 24, rng.uniform(0.03, 0.06), zc, zc + cap_h)

    asm = PartAssembler("bottle")
    return asm.build(asm.tag("body", body) + asm.tag("neck", neck) + asm.tag("cap", cap))
