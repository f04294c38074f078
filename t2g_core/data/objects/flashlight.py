"""Flashlight (torch): a cylindrical body and a wider head with a recessed lens.

Frame: tail at z = 0, lens at the top (+z), axis on z; a side switch, when
present, is on +x. Sizes: overall length 12-25 cm, body 2.2-3.8 cm across,
head up to 7 cm across and 3-6 cm long.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import pchip, radial_ribs, revolve
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("classic",)
EXTENTS = {"z": (0.12, 0.25)}  # overall length


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random flashlight (metres, frame above)."""
    total = rng.uniform(*EXTENTS["z"])
    body_r = rng.uniform(0.011, 0.019)
    flared = rng.random() < 0.5  # lantern-style bell, else a tactical head barely wider than the body
    head_r = rng.uniform(1.4 * body_r, min(0.035, 2.2 * body_r)) if flared else rng.uniform(1.05, 1.25) * body_r
    head_len = rng.uniform(0.03, 0.06)
    body_len = total - head_len

    tail = rng.uniform(0.002, 0.004)
    z = np.linspace(tail, body_len + 0.01, int(body_len / 0.0025))
    r = np.full_like(z, body_r)
    if rng.random() < 0.6:  # grip grooves around the middle of the body
        band = (z > 0.25 * body_len) & (z < 0.7 * body_len)
        period = rng.uniform(0.012, 0.018)
        r[band] -= rng.uniform(0.0006, 0.0012) * (np.sin((z[band] - 0.25 * body_len) * np.pi / period) ** 2)
    prof = np.concatenate([[[0.0, body_r - tail]], np.stack([z, r], axis=1)])
    body = revolve(prof, 64)
    if rng.random() < 0.5:  # rubber switch on the side
        switch_z = rng.uniform(0.55, 0.8) * body_len
        switch = Manifold.sphere(rng.uniform(0.004, 0.006), 24).scale((0.6, 1.0, 1.4)) \
            .translate((body_r - 0.0005, 0.0, switch_z))
        body = body + switch

    z0 = body_len - 0.008
    lens_depth = rng.uniform(0.002, 0.005)
    bezel = rng.uniform(0.002, 0.004)
    head_knots = np.array([[0.0, body_r], [0.15, body_r * 1.02], [0.6 if flared else 0.3, head_r],
                           [1.0, head_r]])
    head_prof = pchip(head_knots, 24)
    head_prof[:, 0] = z0 + head_prof[:, 0] * (total - z0)
    head = revolve(head_prof, 64)
    if rng.random() < 0.4 and not flared:  # cooling fins on tactical heads
        head = radial_ribs(head, 8, 0.06, z0 + 0.3 * (total - z0), total - bezel)
    lens = Manifold.cylinder(lens_depth + 0.01, head_r - bezel, -1.0, 64).translate((0.0, 0.0, total - lens_depth))

    asm = PartAssembler("flashlight")
    solid = asm.tag("body", body) + asm.tag("head", head) - asm.tag("head", lens)
    return asm.build(solid)
