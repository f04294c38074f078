"""Bottle: a (possibly oval) body, a neck and a cap; families by shoulder, neck and cap.

Frame: standing upright on z = 0, axis on +z, cap at the top. The shoulder
belongs to the body; the neck is the part between the body and the cap.
Every neck is at least 1.8 cm tall and steps in under its cap by the cap's
wall (2-3.5 mm in radius; 1.5-2.5 mm under a capsule or crown), as on real
bottles, so neck and cap meet at an edge a depth camera sees.
Families:

- ``screw_cap``: water and soda bottles: a rounded, conical or flat
  shoulder, a short neck (2-3.2 cm, often with the PET ring) and a ribbed
  screw cap.
- ``long_neck``: wine and beer bottles: a short rounded shoulder, a long
  neck (5-10 cm) and a capsule or crown cap.
- ``tapered``: no shoulder: the body narrows steadily from low on its side
  into the neck (sauce, oil and flask bottles), screw or sports cap.
- ``flip_cap``: squeeze bottles: a straight body with a flat, short
  shoulder, a short wide neck (1.8-2.5 cm) and a flip-top cap with a hinge and thumb tab.

Sizes: overall height 10-33 cm, body diameter 4-10 cm, caps 2.4-4 cm across.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import flatten_y, pchip, radial_ribs, revolve, rounded_rect
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("screw_cap", "long_neck", "tapered", "flip_cap")
EXTENTS = {"z": (0.10, 0.33), "x": (0.04, 0.10)}  # height; body diameter

# family -> ranges of (overall height, body radius at the smallest and at the largest height), metres
SIZES = {
    "screw_cap": ((0.12, 0.30), (0.022, 0.03), (0.035, 0.048)),
    "long_neck": ((0.18, 0.33), (0.026, 0.03), (0.036, 0.045)),
    "tapered": ((0.10, 0.28), (0.02, 0.03), (0.032, 0.045)),
    "flip_cap": ((0.10, 0.25), (0.02, 0.028), (0.03, 0.042)),
}


def body_profile(rng: np.random.Generator, family: str, height: float, radius: float, neck_r: float) -> np.ndarray:
    """(N, 2) ``(z, r)`` of the body from the base to the top of the shoulder (radius ``neck_r``)."""
    fillet = rng.uniform(0.003, 0.008)
    knots = [[0.0, radius - fillet], [0.3 * fillet, radius - 0.3 * fillet], [fillet, radius]]
    if family == "tapered":  # straight low side, then a long steady taper with no shoulder
        start = rng.uniform(0.15, 0.5) * height
        knots += [[start, radius], [height, neck_r]]
        return pchip(np.array(knots), 64)
    shoulder = height * {"screw_cap": rng.uniform(0.18, 0.35), "long_neck": rng.uniform(0.1, 0.2),
                         "flip_cap": rng.uniform(0.04, 0.08)}[family]
    side = height - shoulder
    style = rng.choice(["straight", "waisted", "rounded", "ribbed"]) if family == "screw_cap" else "straight"
    r_side = radius * rng.uniform(0.9, 0.97) if style == "rounded" else radius  # radius where the shoulder starts
    if style == "waisted":  # grip waist, as on many water and soda bottles
        knots += [[0.35 * side, radius], [0.55 * side, radius * rng.uniform(0.82, 0.92)], [0.75 * side, radius]]
    elif style == "rounded":
        knots += [[0.5 * side, radius]]
    knots += [[side, r_side]]
    top = rng.choice(["conical", "flat", "round"], p=[0.3, 0.3, 0.4]) if family == "screw_cap" else "round"
    if top == "conical":  # a straight conical shoulder
        knots += [[side + 0.85 * shoulder, neck_r * 1.15], [height, neck_r]]
    elif top == "flat":  # a near-horizontal shoulder a few millimetres high (medicine and cosmetic bottles)
        rise = rng.uniform(0.004, 0.01)
        knots[-1] = [height - rise, r_side]
        knots += [[height - 0.35 * rise, r_side - 0.6 * rise], [height, neck_r]]
    else:  # a convex quarter-round shoulder (flat and short on squeeze bottles)
        a = np.linspace(0.25, 1.0, 4) * np.pi / 2
        knots += np.stack([side + shoulder * np.sin(a), neck_r + (r_side - neck_r) * np.cos(a)], axis=1).tolist()
    prof = pchip(np.array(knots), 64)
    if style == "ribbed":  # shallow horizontal grip rings over the middle of the side
        z = prof[:, 0]
        band = (z > 0.3 * side) & (z < 0.8 * side)
        prof[band, 1] -= rng.uniform(0.0008, 0.0015) * np.sin((z[band] - 0.3 * side) / (0.5 * side) * np.pi * 6) ** 2
    return prof


def cap_solid(rng: np.random.Generator, family: str, zc: float, cap_r: float, cap_h: float) -> Manifold:
    """Cap from height ``zc`` up ``cap_h``: screw (ribbed), sports (spout), capsule/crown or flip-top."""
    round_top = rng.uniform(0.001, 0.003)
    plain = np.array([[zc, cap_r], [zc + cap_h - round_top, cap_r],
                      [zc + cap_h - 0.3 * round_top, cap_r - 0.3 * round_top], [zc + cap_h, cap_r - round_top]])
    if family == "long_neck":  # capsule or crown: a plain cylinder
        return revolve(plain, 64)
    if family == "flip_cap":  # base ring, a lid a little wider above a parting groove, hinge and thumb tab
        split = zc + rng.uniform(0.5, 0.65) * cap_h
        groove = 0.0008
        cap = revolve(np.array([[zc, cap_r - 0.0005], [split - groove, cap_r - 0.0005], [split, cap_r - 0.0012],
                                [split + groove, cap_r], [zc + cap_h - round_top, cap_r],
                                [zc + cap_h, cap_r - round_top]]), 64)
        tab_w, tab_out = rng.uniform(0.008, 0.012), rng.uniform(0.003, 0.005)
        tab = Manifold.extrude(rounded_rect(2 * tab_out, tab_w, 0.001), rng.uniform(0.003, 0.005)) \
            .translate((cap_r - 0.5 * tab_out, 0.0, split))
        hinge = Manifold.cylinder(2 * 0.6 * cap_r, 0.002, -1.0, 16, True).rotate((90.0, 0.0, 0.0)) \
            .translate((-cap_r, 0.0, split))
        return cap + tab + hinge
    if family == "tapered" and rng.random() < 0.4:  # sports cap: a narrower spout on top
        spout_h = rng.uniform(0.006, 0.01)
        spout_r = cap_r * rng.uniform(0.45, 0.6)
        return revolve(np.array([[zc, cap_r], [zc + cap_h - spout_h, cap_r], [zc + cap_h - spout_h + 0.001, spout_r],
                                 [zc + cap_h, spout_r]]), 96)
    return radial_ribs(revolve(plain, 96), 24, rng.uniform(0.03, 0.06), zc, zc + cap_h)  # grip ridges


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random bottle of ``family`` (metres, frame above)."""
    heights, r_small, r_large = SIZES[family]
    height = rng.uniform(*heights)
    size = (height - heights[0]) / (heights[1] - heights[0])
    radius = rng.uniform(r_small[0] + size * (r_large[0] - r_small[0]), r_small[1] + size * (r_large[1] - r_small[1]))
    if family == "long_neck":
        cap_r = rng.uniform(0.0135, 0.016)
        cap_h = rng.uniform(0.008, 0.012) if rng.random() < 0.4 else rng.uniform(0.025, 0.045)
        neck_len = rng.uniform(0.05, min(0.10, 0.3 * height))
        wall = rng.uniform(0.0015, 0.0025)  # a capsule or crown over the neck's lip
    elif family == "flip_cap":
        cap_r = rng.uniform(max(0.014, 0.4 * radius), min(0.02, 0.75 * radius))
        cap_h = rng.uniform(0.018, 0.028)
        neck_len = rng.uniform(0.018, 0.025)
        wall = rng.uniform(0.0025, 0.004)  # under a base ring 0.5 mm inside the lid
    else:
        cap_r = rng.uniform(0.013, min(0.019, 0.6 * radius))
        cap_h = rng.uniform(0.012, 0.022)
        neck_len = rng.uniform(0.02, 0.032)
        wall = rng.uniform(0.002, 0.0035)
    neck_top_r = cap_r - wall
    # wine necks widen into the shoulder; short necks stay under their caps
    flare = rng.uniform(1.15, 1.5) if family == "long_neck" else rng.uniform(1.0, 1.12)
    neck_base_r = min(neck_top_r * flare, 0.8 * radius if family == "long_neck" else cap_r - 0.001)
    body_h = height - cap_h - neck_len

    body = revolve(body_profile(rng, family, body_h, radius, neck_base_r))
    if family in ("screw_cap", "flip_cap") and rng.random() < 0.35:  # oval bottles, round again at the top
        body = flatten_y(body, rng.uniform(0.65, 0.9), 0.6 * body_h, body_h)
    z0, z1 = body_h - 0.006, body_h + neck_len + 0.004  # overlaps the shoulder and runs into the cap
    z_top = body_h + neck_len  # the neck reaches its top radius where the cap starts
    neck = revolve(pchip(np.array([[z0, neck_base_r], [body_h, neck_base_r], [z_top, neck_top_r], [z1, neck_top_r]]),
                         16))
    if family == "screw_cap" and rng.random() < 0.6:  # the ring under the cap of PET bottles
        zr = body_h + neck_len - rng.uniform(0.004, 0.007)
        neck = neck + revolve(np.array([[zr, neck_top_r + 0.0025], [zr + 0.0025, neck_top_r + 0.0025]]))
    cap = cap_solid(rng, family, body_h + neck_len, cap_r, cap_h)

    asm = PartAssembler("bottle")
    return asm.build(asm.tag("body", body) + asm.tag("neck", neck) + asm.tag("cap", cap))
