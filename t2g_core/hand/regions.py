"""Vertex regions of a hand chosen from its rest geometry and skinning weights.

Works for any mesh rigged on MANO's joint tree (the open hand, a user's
MANO file): fingers from the skinning weights, fingertips around an anchor
vertex at the end of each finger, the inner palm from surface normals.
"""
from __future__ import annotations

import numpy as np

from t2g_core.hand.base import DIGIT_JOINTS, FINGERS


def palm_normal(rest_joints: np.ndarray) -> np.ndarray:
    """Unit normal (3,) pointing out of the palm of a right hand, from its rest joints (16, 3)."""
    across = rest_joints[DIGIT_JOINTS["index"][0]] - rest_joints[DIGIT_JOINTS["little"][0]]
    along = rest_joints[DIGIT_JOINTS["middle"][0]] - rest_joints[0]
    n = np.cross(across, along)
    return n / np.linalg.norm(n)


def finger_vertex_ids(weights: np.ndarray) -> dict[str, np.ndarray]:
    """Vertices (sorted ids) whose strongest joint moves a phalanx of that finger.

    The thumb's metacarpal (its first joint) lies in the palm, so only its two
    phalanges count, as for the other fingers.
    """
    dominant = weights.argmax(axis=1)
    out = {}
    for name in FINGERS:
        joints = DIGIT_JOINTS[name][1:] if name == "thumb" else DIGIT_JOINTS[name]
        out[name] = np.flatnonzero(np.isin(dominant, joints))
    return out


def tip_anchor_ids(vertices: np.ndarray, weights: np.ndarray, rest_joints: np.ndarray) -> np.ndarray:
    """(5,) per finger, the vertex of its distal segment farthest along the distal bone."""
    dominant = weights.argmax(axis=1)
    out = np.zeros(len(FINGERS), dtype=np.int64)
    for f, name in enumerate(FINGERS):
        j1, j2, j3 = DIGIT_JOINTS[name]
        cand = np.flatnonzero(dominant == j3)
        d = rest_joints[j3] - rest_joints[j2]
        out[f] = cand[np.argmax((vertices[cand] - rest_joints[j3]) @ d)]
    return out


def tip_vertex_ids(vertices: np.ndarray, normals: np.ndarray, weights: np.ndarray,
                   anchors: np.ndarray, pad_dirs: np.ndarray, radius: float) -> dict[str, np.ndarray]:
    """Per finger, its distal pad and tip: distal-segment skin within ``radius`` of the anchor.

    The nail side is left out: a vertex is kept when its normal faces the
    pad direction (``pad_dirs`` (5, 3), the way the finger flexes) or the
    fingertip's end. Sorted ids; the anchor is always included.
    """
    dominant = weights.argmax(axis=1)
    out = {}
    for f, name in enumerate(FINGERS):
        end_dir = vertices[anchors[f]] - vertices[dominant == DIGIT_JOINTS[name][2]].mean(axis=0)
        end_dir /= np.linalg.norm(end_dir)
        near = np.linalg.norm(vertices - vertices[anchors[f]], axis=1) <= radius
        facing = (normals @ pad_dirs[f] >= -0.2) | (normals @ end_dir >= 0.7)
        ids = np.flatnonzero(near & facing & (dominant == DIGIT_JOINTS[name][2]))
        out[name] = np.union1d(ids, [anchors[f]]).astype(np.int64)
    return out


def palm_vertex_ids(vertices: np.ndarray, normals: np.ndarray, weights: np.ndarray,
                    rest_joints: np.ndarray, *, min_facing: float = 0.5) -> np.ndarray:
    """Inner palm surface (sorted ids): palm or thenar skin that faces the palm normal.

    Kept between the wrist and the knuckles (projection on the wrist to
    middle-MCP axis between 5 % and 100 % of its length).
    """
    n = palm_normal(rest_joints)
    axis = rest_joints[DIGIT_JOINTS["middle"][0]] - rest_joints[0]
    s = (vertices - rest_joints[0]) @ axis / (axis @ axis)
    dominant = weights.argmax(axis=1)
    keep = np.isin(dominant, (0, DIGIT_JOINTS["thumb"][0]))
    keep &= (normals @ n) >= min_facing
    keep &= (s >= 0.05) & (s <= 1.0)
    return np.flatnonzero(keep)


def palmar_vertex_mask(normals: np.ndarray, weights: np.ndarray, rest_joints: np.ndarray,
                       frames: np.ndarray, tip_ids: np.ndarray, *, min_facing: float = -0.5) -> np.ndarray:
    """(V,) bool: the skin a person grasps with, the palm and the finger pads and sides.

    A finger vertex counts when its rest normal does not face away from its
    bone's flexion direction (``normals @ flex > min_facing``, by default
    within 120 degrees of it: pads and sides, not the nail or the knuckles'
    backs); a palm vertex (dominant joint the wrist) when it does not face
    away from the palm normal that way; fingertip ids
    ``tip_ids`` always count. normals (V, 3) at rest; weights (V, 16);
    rest_joints (16, 3); frames (15, 3, 3) anatomical frames (row 1 the flexion direction).
    """
    dominant = weights.argmax(axis=1)
    flex = np.concatenate([palm_normal(rest_joints)[None], frames[:, 1]])  # (16, 3) per joint
    facing = np.einsum("vk,vk->v", normals, flex[dominant])
    mask = facing > min_facing
    mask[np.asarray(tip_ids, dtype=np.int64)] = True
    return mask
