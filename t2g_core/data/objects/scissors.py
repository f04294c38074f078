"""Scissors: two crossed halves, each a thin blade and a finger loop, joined by a pivot screw.

Frame: loops at the bottom (z = 0), blade tips at the top (+z); the scissors
lie in the x-z plane, opened by a few degrees, thickness along y; the pivot
is on the z axis. Sizes: overall length 13-21 cm, blades 2-2.8 mm thick,
loop openings >= 2 cm across (thumb) and up to 4.4 cm long (fingers), loops
4-7 mm thick. "blades" is both blades and the pivot; "handles" both loops
and their shanks.
"""
from __future__ import annotations

import numpy as np
from manifold3d import CrossSection, Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import ccw, ellipse, extrude_xz
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.13, 0.21)}  # overall length


def blade_outline(length: float, root_w: float, pointed: bool) -> np.ndarray:
    """(N, 2) ``(x, z)`` blade on the +x side of its cutting edge (x = 0), pivot at the origin."""
    u = np.linspace(1.0, 0.0, 64)  # from the tip back to the pivot
    width = root_w * ((1 - u ** 1.4) if pointed else np.sqrt(np.clip(1 - u ** 4, 0.0, 1.0)))
    back = np.stack([width, u * length], axis=1)
    return ccw(np.concatenate([[[0.0, -root_w]], back, [[0.6 * root_w, -root_w]]]))


def loop_section(rng: np.random.Generator, finger: bool) -> tuple[CrossSection, float, float]:
    """A loop centred on the (x, z) origin: (annulus, outer half-width, outer half-height).

    Thumb loops are round with a 2-2.6 cm opening; finger loops are longer (up to 4.4 cm).
    """
    a_in = rng.uniform(0.011, 0.015) if finger else rng.uniform(0.010, 0.013)
    b_in = rng.uniform(0.014, 0.022) if finger else rng.uniform(0.010, 0.013)
    rim = rng.uniform(0.003, 0.006)
    return ellipse(a_in + rim, b_in + rim, 72) - ellipse(a_in, b_in, 72), a_in + rim, b_in + rim


def handle_section(rng: np.random.Generator, finger: bool, pivot_to_loop: float, boss_r: float) -> CrossSection:
    """Loop plus straight tapered shank of one closed half, pivot at the origin, loop on the -x side."""
    loop, a_out, b_out = loop_section(rng, finger)
    centre = (-(a_out + rng.uniform(0.001, 0.004)), -pivot_to_loop)
    shank_w = rng.uniform(0.006, 0.009)
    top = (centre[0] + 0.3 * a_out, centre[1] + 0.8 * b_out)
    shank = (CrossSection.circle(0.5 * shank_w, 24).translate((0.0, -0.6 * boss_r))
             + CrossSection.circle(0.65 * shank_w, 24).translate(top)).hull()
    return loop.translate(centre) + shank


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random pair of scissors (metres, frame above)."""
    total = rng.uniform(*EXTENTS["z"])
    opening = rng.uniform(3.0, 12.0)  # degrees each half turns from closed
    blade_t = rng.uniform(0.002, 0.0028)
    handle_t = rng.uniform(0.004, 0.007)
    boss_r = rng.uniform(0.006, 0.009)
    root_w = rng.uniform(0.008, 0.013)
    pointed = bool(rng.random() < 0.6)
    pivot_to_loop = rng.uniform(0.3, 0.38) * total
    finger_on_a = bool(rng.random() < 0.5)  # which half carries the long finger loop (symmetric if both)
    both_round = rng.random() < 0.3

    sections = []
    for is_a in (True, False):
        finger = (not both_round) and (finger_on_a == is_a)
        sections.append(handle_section(rng, finger, pivot_to_loop, boss_r))
    # Lowest point after opening: rotating by the angle maps (x, z) to z' = -x sin + z cos (half B mirrored).
    s, c = np.sin(np.radians(opening)), np.cos(np.radians(opening))
    z_low = min(np.min(-sign * p[:, 0] * s + p[:, 1] * c)
                for sign, sec in ((1.0, sections[0]), (-1.0, sections[1].mirror((1.0, 0.0))))
                for p in sec.to_polygons())
    blade_len = (total + z_low) / c  # the tip (x = 0) then reaches z = total above the lowest point

    asm = PartAssembler("scissors")
    pivot = Manifold.cylinder(2 * blade_t + 0.002, rng.uniform(0.003, 0.004), -1.0, 32, True)
    solid = asm.tag("blades", pivot.rotate((90.0, 0.0, 0.0)))
    blade_2d = CrossSection([blade_outline(blade_len, root_w, pointed)]) + CrossSection.circle(boss_r, 32)
    for sign, sec in ((1.0, sections[0]), (-1.0, sections[1])):
        # Half A sits at y > 0 and turns by +opening; half B is its mirror image in x, at y < 0.
        blade = extrude_xz(blade_2d if sign > 0 else blade_2d.mirror((1.0, 0.0)), blade_t)
        handle = extrude_xz(sec if sign > 0 else sec.mirror((1.0, 0.0)), handle_t)
        y = sign * (0.5 * blade_t - 0.0001)  # overlap 0.1 mm so the halves fuse into one body
        blade = blade.translate((0.0, y, 0.0)).rotate((0.0, sign * opening, 0.0))
        handle = handle.translate((0.0, sign * 0.5 * blade_t, 0.0)).rotate((0.0, sign * opening, 0.0))
        solid = solid + asm.tag("blades", blade) + asm.tag("handles", handle)
    return asm.build(solid)
