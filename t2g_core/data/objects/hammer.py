"""Hammer: an oval handle along +z and a head across it along x.

Frame: handle butt at z = 0, head at the top; the head's striking face points
to +x and its claw, peen or second face to -x. Families (overall length):
``claw`` (a curved, slotted claw, 26-42 cm), ``ball_peen`` (a ball on a neck,
22-38 cm), ``club`` (a heavy two-faced lump head, 3-4.5 cm high, 18-30 cm)
and ``mallet`` (a cylindrical wood or rubber head 4.5-8 cm across, 22-36 cm).
Heads 9-15 cm long; steel heads 2.2-3.2 cm high. Handles are straight ovals
or flare into a swelled grip at the butt.
"""
from __future__ import annotations

import numpy as np
from manifold3d import Manifold

from t2g_core.data.objects.assembly import PartAssembler
from t2g_core.data.objects.shapes import arc_path, extrude_xz, pchip, revolve, rounded_rect, sweep
from t2g_core.geometry.part_mesh import PartMesh

FAMILIES = ("claw", "ball_peen", "club", "mallet")
EXTENTS = {"z": (0.18, 0.42)}  # overall length
LENGTHS = {"claw": (0.26, 0.42), "ball_peen": (0.22, 0.38), "club": (0.18, 0.30), "mallet": (0.22, 0.36)}


def along_x(solid_along_z: Manifold, x0: float, z: float, sign: float) -> Manifold:
    """A solid built along +z from z = 0, turned to run from ``x0`` along ``sign`` * x at height ``z``."""
    return solid_along_z.rotate((0.0, 90.0 * sign, 0.0)).translate((x0, 0.0, z))


def face_solid(radius: float, length: float, chamfer: float) -> Manifold:
    """A striking face: short cylinder along +z with a chamfered end (m)."""
    return revolve(np.array([[0.0, radius * 0.92], [0.3 * length, radius], [length - chamfer, radius],
                             [length, radius - chamfer]]))


def steel_head(rng: np.random.Generator, kind: str, top: float, head_len: float) -> tuple[Manifold, float]:
    """Steel head whose top is at z = ``top``: an eye block, a face to +x and the back to -x.

    Returns the head and its height (m).
    """
    height = rng.uniform(0.03, 0.045) if kind == "club" else rng.uniform(0.022, 0.032)
    width = rng.uniform(0.9, 1.0) * height if kind == "club" else rng.uniform(0.022, 0.03)
    zc = top - height / 2
    block_x = rng.uniform(0.03, 0.04)
    block = Manifold.extrude(rounded_rect(block_x, width, 0.004), height).translate((0.0, 0.0, top - height))
    face_r = rng.uniform(0.85, 1.0) * min(0.016 if kind != "club" else 0.022, height / 2)  # no taller than the block
    fore = head_len * rng.uniform(0.42, 0.5)  # from the handle axis to the face
    head = block + along_x(face_solid(face_r, fore - 0.01, 0.002), 0.01, zc, 1.0)
    back = head_len - fore
    if kind == "club":
        return head + along_x(face_solid(face_r, back - 0.01, 0.002), -0.01, zc, -1.0), height
    if kind == "ball_peen":
        ball_r = rng.uniform(0.010, 0.013)
        neck = Manifold.cylinder(back - ball_r, 0.6 * face_r, 0.75 * ball_r, 32)
        ball = Manifold.sphere(ball_r, 32).translate((0.0, 0.0, back - ball_r))
        return head + along_x(neck + ball, 0.0, zc, -1.0), height
    # Claw: a tapered bar curving down and back, split by a slot for pulling nails.
    bend = back / np.radians(rng.uniform(40.0, 75.0))  # radius, so the claw keeps heading to -x
    path = arc_path((-0.01, zc - bend), bend, 90.0, 90.0 + np.degrees(back / bend))
    claw = sweep(rounded_rect(rng.uniform(0.010, 0.014), width, 0.003), path, scale=lambda s: 1.0 - 0.45 * s)
    x_slot = min(path[len(path) // 3, 0], -block_x / 2 - 0.005)
    slot = extrude_xz(np.array([[x_slot - 0.2, zc - 0.2], [x_slot, zc - 0.2], [x_slot, zc + 0.05],
                                [x_slot - 0.2, zc + 0.05]]), rng.uniform(0.003, 0.005))
    return head + claw - slot, height


def generate(rng: np.random.Generator, family: str) -> PartMesh:
    """One random hammer of ``family`` (metres, frame above)."""
    kind = family
    total = rng.uniform(*LENGTHS[kind])
    size = (total - EXTENTS["z"][0]) / (EXTENTS["z"][1] - EXTENTS["z"][0])
    head_len = rng.uniform(0.10, 0.14) if kind == "mallet" else rng.uniform(0.09, 0.11 + 0.04 * size)

    asm = PartAssembler("hammer")
    if kind == "mallet":
        diameter = rng.uniform(0.045, 0.06 + 0.02 * size)
        head = revolve(np.array([[0.0, diameter / 2 - 0.004], [0.004, diameter / 2],
                                 [head_len - 0.004, diameter / 2], [head_len, diameter / 2 - 0.004]]), 64)
        head = along_x(head, -head_len / 2, total - diameter / 2, 1.0)
        head_low = total - diameter
    else:
        head, height = steel_head(rng, kind, total, head_len)
        head_low = total - height
    handle_len = head_low + 0.6 * (total - head_low)  # runs up into the eye
    grip = rng.uniform(0.25, 0.4)
    if rng.random() < 0.5:  # straight oval
        knots = np.array([[0.0, 0.8], [0.012 / handle_len, 1.0], [grip, 1.0], [1.0, rng.uniform(0.85, 0.95)]])
    else:  # a swelled grip flaring at the butt, a slim neck under the head
        knots = np.array([[0.0, 0.85], [0.012 / handle_len, 1.12], [0.03 / handle_len, 1.0], [grip, 1.0],
                          [0.8, rng.uniform(0.7, 0.82)], [1.0, rng.uniform(0.7, 0.8)]])
    prof = pchip(knots, 40)
    prof[:, 0] *= handle_len
    handle = revolve(prof).scale((rng.uniform(0.013, 0.017), rng.uniform(0.010, 0.013), 1.0))
    return asm.build(asm.tag("handle", handle) + asm.tag("head", head))
