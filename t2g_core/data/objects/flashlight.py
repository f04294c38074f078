"""Flashlight (torch): a cylindrical body and a head with a recessed lens; families by size and head.

Frame: tail at z = 0, lens at the top (+z), axis on z; a side switch, when
present, is on +x. Families (overall length; body diameter; head):

- ``penlight``: 12-16 cm; 1.2-1.6 cm; a bezel 10-20 % wider than the barrel around a
  flat lens, a pocket clip at the tail and mostly a tail-cap button (as on real
  penlights: the two ends of a slim barrel look different).
- ``tactical``: 10-18 cm; 2.2-3 cm; a head 5-25 % wider, often with cooling fins.
- ``maglite``: 22-38 cm; 3-4 cm; a flared head 1.4-1.9x the body, a knurled grip.
- ``lantern``: 14-22 cm; 3-4 cm; a large bell head 6-9 cm across, 5-7 cm long.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import pchip, radial_ribs, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("penlight", "tactical", "maglite", "lantern")
EXTENTS = {"z": (0.10, 0.38)}  # overall length
# family -> ranges of (overall length, body radius, head radius / body radius, head length), metres
SIZES = {
    "penlight": ((0.12, 0.16), (0.006, 0.008), (1.1, 1.2), (0.02, 0.03)),
    "tactical": ((0.10, 0.18), (0.011, 0.015), (1.05, 1.25), (0.03, 0.05)),
    "maglite": ((0.22, 0.38), (0.015, 0.02), (1.4, 1.9), (0.05, 0.07)),
    "lantern": ((0.14, 0.22), (0.015, 0.02), (1.9, 2.6), (0.05, 0.07)),
}


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random flashlight of ``family`` (metres, frame above)."""
    lengths, radii, head_scale, head_lens = SIZES[family]
    total = rng.uniform(*lengths)
    body_r = rng.uniform(*radii)
    head_r = min(rng.uniform(*head_scale) * body_r, 0.045)
    head_len = rng.uniform(*head_lens)
    body_len = total - head_len
    flared = family in ("maglite", "lantern")
    penlight = family == "penlight"

    tail = min(rng.uniform(0.002, 0.004), 0.3 * body_r)
    button = penlight and rng.random() < 0.7  # a tail-cap switch standing out of the tail
    base = rng.uniform(0.002, 0.0035) if button else 0.0
    z = np.linspace(base + tail, body_len + 0.01, int(body_len / 0.0025))
    r = np.full_like(z, body_r)
    if not penlight and rng.random() < 0.7:  # grip grooves around the middle of the body
        band = (z > 0.25 * body_len) & (z < 0.7 * body_len)
        period = rng.uniform(0.004, 0.006) if family == "maglite" else rng.uniform(0.012, 0.018)
        r[band] -= rng.uniform(0.0006, 0.0012) * (np.sin((z[band] - 0.25 * body_len) * np.pi / period) ** 2)
    prof = np.concatenate([[[base, body_r - tail]], np.stack([z, r], axis=1)])
    if button:
        button_r = rng.uniform(0.5, 0.7) * body_r
        prof = np.concatenate([[[0.0, button_r], [base - 1e-4, button_r]], prof])
    body = revolve(prof, 64)
    if penlight:
        body = body + _pocket_clip(rng, body_r, base + tail)
    if not penlight and rng.random() < 0.5:  # rubber switch on the side
        switch_z = rng.uniform(0.55, 0.8) * body_len
        switch = Manifold.sphere(rng.uniform(0.004, 0.006), 24).scale((0.6, 1.0, 1.4)) \
            .translate((body_r - 0.0005, 0.0, switch_z))
        body = body + switch

    z0 = body_len - 0.008
    lens_depth = rng.uniform(0.002, 0.005)
    bezel = min(rng.uniform(0.002, 0.004), 0.3 * head_r)
    if penlight:  # a short step up to the bezel, then straight to a flat front
        head_knots = np.array([[0.0, body_r], [0.25, head_r], [1.0, head_r]])
    else:
        head_knots = np.array([[0.0, body_r], [0.15, body_r * 1.02], [0.6 if flared else 0.3, head_r],
                               [1.0, head_r]])
    head_prof = pchip(head_knots, 24)
    head_prof[:, 0] = z0 + head_prof[:, 0] * (total - z0)
    head = revolve(head_prof, 64)
    if family == "tactical" and rng.random() < 0.6:  # cooling fins
        head = radial_ribs(head, 8, 0.06, z0 + 0.3 * (total - z0), total - bezel)
    lens_r = head_prof[-1, 1] - bezel
    lens = Manifold.cylinder(lens_depth + 0.01, lens_r, -1.0, 64).translate((0.0, 0.0, total - lens_depth))

    asm = PartAssembler("flashlight")
    solid = asm.tag("body", body) + asm.tag("head", head) - asm.tag("head", lens)
    return asm.build(solid)


def _pocket_clip(rng: np.random.Generator, body_r: float, z_root: float) -> Manifold:
    """A pen-style spring clip on +x: a strip standing 0.8-1.2 mm off the barrel, held by a block at its
    tail end (z from ``z_root``; metres)."""
    width, thick = rng.uniform(0.004, 0.006), rng.uniform(0.0008, 0.001)
    gap, length, block = rng.uniform(0.0008, 0.0012), rng.uniform(0.03, 0.05), rng.uniform(0.004, 0.006)
    inner = np.sqrt(body_r ** 2 - (width / 2) ** 2) - 0.0005  # just inside the barrel, so the block fuses
    strip = Manifold.cube((thick, width, length)).translate((body_r + gap, -width / 2, z_root))
    root = Manifold.cube((body_r + gap + thick - inner, width, block)).translate((inner, -width / 2, z_root))
    return strip + root
