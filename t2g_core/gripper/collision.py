"""Swept-volume check: the opening fingers and the approaching palm must not touch the object.

Three boxes per grasp, in its grasp frame (x closing, z approach, metres):
each finger from its pad at the grasp width out to its back at the
pre-grasp opening (what it sweeps while closing, and where it stands before),
over the finger's depth; the palm from its face back by its own depth plus
the approach distance (what it sweeps coming in). A grasp collides when a
cloud point lies in a box, or, with an object field, when a sample of a box
lies deeper than ``INSIDE_TOLERANCE_M`` inside the object (a box buried in a
solid holds no surface points).
"""
from __future__ import annotations

import functools

import numpy as np
import torch

from t2g_core.gripper.config import GripperConfig
from t2g_core.gripper.frames import to_grasp_frame
from t2g_core.optim.object_field import SDF, ObjectField

INSIDE_TOLERANCE_M = 0.003  # field samples shallower than this count as surface noise, not collision
# Field samples per box along (x, y, z): fingers about every 5 mm, the palm about every 1 cm.
FINGER_SAMPLES = (4, 5, 10)
PALM_SAMPLES = (21, 7, 12)


def gripper_boxes(widths: np.ndarray, config: GripperConfig = GripperConfig()) -> np.ndarray:
    """(G, 3, 2, 3) boxes (lower, upper corner) in the grasp frame, m: thumb-side finger (-x),
    other finger (+x), palm with its approach sweep, for grasp widths (G,) m."""
    w = np.asarray(widths, dtype=np.float64)
    half_open = 0.5 * config.opening(w)
    half_w, t = 0.5 * w, config.finger_thickness
    fy, tip, palm_face = 0.5 * config.finger_width, config.tip_z, -config.palm_offset
    px, py, pz = config.palm_size
    boxes = np.empty((len(w), 3, 2, 3))
    zeros = np.zeros_like(w)
    boxes[:, 0, 0] = np.stack([-half_open - t, zeros - fy, zeros + palm_face], -1)
    boxes[:, 0, 1] = np.stack([-half_w, zeros + fy, zeros + tip], -1)
    boxes[:, 1, 0] = np.stack([half_w, zeros - fy, zeros + palm_face], -1)
    boxes[:, 1, 1] = np.stack([half_open + t, zeros + fy, zeros + tip], -1)
    boxes[:, 2, 0] = [-0.5 * px, -0.5 * py, palm_face - pz - config.approach_distance]
    boxes[:, 2, 1] = [0.5 * px, 0.5 * py, palm_face]
    return boxes


def collision_free(poses: np.ndarray, widths: np.ndarray, points: np.ndarray, field: ObjectField | None = None,
                   config: GripperConfig = GripperConfig()) -> np.ndarray:
    """(G,) bool: no cloud point (N, 3) m, and no part of the object ``field`` when given, lies in
    the gripper's swept volume (``gripper_boxes``) at grasp frames (G, 4, 4) with widths (G,) m."""
    poses = np.asarray(poses, dtype=np.float64)
    local = to_grasp_frame(poses, points, np.float32)  # mm-level: float32 halves the traffic
    return collision_free_local(local, poses, widths, field, config)


def collision_free_local(local: np.ndarray, poses: np.ndarray, widths: np.ndarray, field: ObjectField | None = None,
                         config: GripperConfig = GripperConfig()) -> np.ndarray:
    """``collision_free`` with the cloud already in each grasp frame: local (3, G, N) m (``to_grasp_frame``)."""
    poses = np.asarray(poses, dtype=np.float64)
    boxes = gripper_boxes(widths, config)
    rot, origin = poses[:, :3, :3], poses[:, :3, 3]
    free = np.ones(len(poses), dtype=bool)
    for b in range(boxes.shape[1]):  # three boxes, each tested over every grasp and point at once
        lo, hi = boxes[:, None, b, 0].astype(np.float32), boxes[:, None, b, 1].astype(np.float32)
        inside = np.ones(local.shape[1:], dtype=bool)
        for axis in (2, 0, 1):  # one coordinate plane at a time
            inside &= (local[axis] >= lo[..., axis]) & (local[axis] <= hi[..., axis])
        free &= ~inside.any(-1)
    if field is None or not free.any():
        return free
    rot, origin, boxes = rot[free], origin[free], boxes[free]
    world = np.concatenate([_box_samples(boxes[:, 0], rot, origin, FINGER_SAMPLES),
                            _box_samples(boxes[:, 1], rot, origin, FINGER_SAMPLES),
                            _box_samples(boxes[:, 2], rot, origin, PALM_SAMPLES)], axis=1)  # (F, S, 3)
    with torch.no_grad():
        sdf = field.query(torch.as_tensor(world, dtype=field.grid.dtype, device=field.grid.device),
                          channels=(SDF,))[..., 0]
    free[free] = (sdf >= -INSIDE_TOLERANCE_M).all(-1).cpu().numpy()
    return free


def _box_samples(boxes: np.ndarray, rot: np.ndarray, origin: np.ndarray, counts: tuple[int, int, int]) -> np.ndarray:
    """(G, S, 3) m: grid samples over boxes (G, 2, 3) of the grasp frames (rotations (G, 3, 3),
    origins (G, 3)), ``counts`` per axis, corners included, in the frame the poses are given in.
    A box's samples are its corner plus the unit grid times its edges, so all frames' samples come
    from one product with the shared grid."""
    lo, hi = boxes[:, 0], boxes[:, 1]
    corner = origin + np.einsum("gij,gj->gi", rot, lo)
    edges = rot * (hi - lo)[:, None, :]                                  # column j: the box's edge j
    return corner[:, None] + np.einsum("sj,gij->gsi", _unit_grid(counts), edges, optimize=True)


@functools.lru_cache(maxsize=4)
def _unit_grid(counts: tuple[int, int, int]) -> np.ndarray:
    """(S, 3) points of a ``counts`` grid over the unit cube, corners included."""
    return np.stack(np.meshgrid(*[np.linspace(0.0, 1.0, c) for c in counts], indexing="ij"), -1).reshape(-1, 3)
