"""Scissors: two crossed halves, each a thin blade and a finger loop, joined by a pivot screw.

Frame: loops at the bottom (z = 0), blade tips at the top (+z); the scissors
lie in the x-z plane, opened by a few degrees, thickness along y; the pivot
is on the z axis. Families: ``office`` (two round loops, pointed tips,
15-21 cm), ``offset`` (a round thumb loop and a long finger loop, 16-23 cm),
``shears`` (long blades and a loop for three fingers, 5-7 cm long, 20-28 cm)
and ``blunt`` (children's and nail scissors: short, two round loops, rounded
tips, 10-14.5 cm). Blades 2-2.8 mm thick, loops 4-7 mm thick; every loop
opening is >= 2 cm across. "blades" is both blades and the pivot; "handles"
both loops and their shanks.
"""
from __future__ import annotations

import numpy as np
from manifold3d import CrossSection, Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import ccw, ellipse, extrude_xz
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("office", "offset", "shears", "blunt")
EXTENTS = {"z": (0.10, 0.28)}  # overall length
# family -> (overall length (m), the two loops: "thumb", "finger" (two) or "hand" (three fingers), pointed tips)
DESIGNS = {
    "office": ((0.15, 0.21), ("thumb", "thumb"), True),
    "offset": ((0.16, 0.23), ("thumb", "finger"), True),
    "shears": ((0.20, 0.28), ("thumb", "hand"), True),
    "blunt": ((0.10, 0.145), ("thumb", "thumb"), False),
}
# loop -> ranges of the opening's half-width and half-height (m)
LOOPS = {"thumb": ((0.010, 0.013), (0.010, 0.013)), "finger": ((0.011, 0.015), (0.014, 0.022)),
         "hand": ((0.011, 0.014), (0.025, 0.035))}


def blade_outline(length: float, root_w: float, pointed: bool) -> np.ndarray:
    """(N, 2) ``(x, z)`` blade on the +x side of its cutting edge (x = 0), pivot at the origin."""
    u = np.linspace(1.0, 0.0, 64)  # from the tip back to the pivot
    width = root_w * ((1 - u ** 1.4) if pointed else np.sqrt(np.clip(1 - u ** 4, 0.0, 1.0)))
    back = np.stack([width, u * length], axis=1)
    return ccw(np.concatenate([[[0.0, -root_w]], back, [[0.6 * root_w, -root_w]]]))


def handle_section(rng: np.random.Generator, loop: str, pivot_to_loop: float, boss_r: float) -> CrossSection:
    """A ``LOOPS[loop]`` loop plus a straight tapered shank of one closed half, pivot at the origin,
    loop on the -x side; the opening is cut last, so the shank never narrows it."""
    a_in, b_in = (rng.uniform(*r) for r in LOOPS[loop])
    rim = rng.uniform(0.003, 0.006)
    a_out, b_out = a_in + rim, b_in + rim
    centre = (-(a_out + rng.uniform(0.001, 0.004)), -pivot_to_loop)
    shank_w = rng.uniform(0.006, 0.009)
    top = (centre[0] + 0.3 * a_out, centre[1] + 0.8 * b_out)
    shank = (CrossSection.circle(0.5 * shank_w, 24).translate((0.0, -0.6 * boss_r))
             + CrossSection.circle(0.65 * shank_w, 24).translate(top)).hull()
    return ellipse(a_out, b_out, 96).translate(centre) + shank - ellipse(a_in, b_in, 96).translate(centre)


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random pair of scissors of ``family`` (metres, frame above)."""
    lengths, loops, pointed = DESIGNS[family]
    total = rng.uniform(*lengths)
    opening = rng.uniform(3.0, 12.0)  # degrees each half turns from closed
    blade_t = rng.uniform(0.002, 0.0028)
    handle_t = rng.uniform(0.004, 0.007)
    boss_r = rng.uniform(0.006, 0.009)
    root_w = rng.uniform(0.008, 0.013)
    # Loops of three fingers need a longer lever below the pivot.
    pivot_to_loop = rng.uniform(0.3, 0.38) * total + (0.015 if "hand" in loops else 0.0)
    if rng.random() < 0.5:  # which half carries the thumb loop
        loops = loops[::-1]
    sections = [handle_section(rng, loop, pivot_to_loop, boss_r) for loop in loops]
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
