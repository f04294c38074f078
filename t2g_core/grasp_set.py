"""GraspSet: the result of ``Text2Grasp.synthesize`` (plain arrays, ranked best first)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from t2g_core.gripper.grasps import GripperGrasps
from t2g_core.hand.base import FINGERS


@dataclass
class GraspSet:
    """G grasps of one hand model on one object, ranked best first.

    All positions are metres in the frame of the input points.
    pose: (G, 48) axis-angle (global 3 + 15 joints x 3, MANO order), radians.
    betas: (G, 10) shape coefficients. transl: (G, 3) hand translation parameter.
    fingers: (G, 5) int8 in {0, 1}: thumb, index, middle, ring, little in use.
    vertices: (G, V, 3); faces: (F, 3) closed hand surface; joints: (G, 21, 3).
    scores: per-grasp arrays (G,), at least ``penetration_cm`` and ``contact_part``
    (part key each grasp touches most, as str objects) and ``score`` (the ranking key).
    timings: seconds per stage.
    gripper: one parallel-jaw gripper grasp per hand grasp, same order (``GripperGrasps``: poses
    (G, 4, 4) in the input frame, widths (G,) m, valid (G,)); None when the pipeline made none.
    """

    pose: np.ndarray
    betas: np.ndarray
    transl: np.ndarray
    fingers: np.ndarray
    vertices: np.ndarray
    faces: np.ndarray
    joints: np.ndarray
    scores: dict[str, np.ndarray] = field(default_factory=dict)
    prompt: str = ""
    part: str | None = None
    category: str | None = None
    hand: str = "openhand"
    timings: dict[str, float] = field(default_factory=dict)
    # The object as the pipeline saw it: subsampled cloud (n, 3) m in the input
    # frame, a part label per point (index into point_part_names) from the segmenter.
    points: np.ndarray | None = None
    point_labels: np.ndarray | None = None
    point_part_names: tuple[str, ...] = ()
    gripper: GripperGrasps | None = None

    def __len__(self) -> int:
        return int(self.pose.shape[0])

    @property
    def finger_names(self) -> tuple[str, ...]:
        return FINGERS

    def wrist_poses(self) -> tuple[np.ndarray, np.ndarray]:
        """Wrist poses: positions (G, 3) m (the root joint) and quaternions (G, 4) xyzw.

        The orientation is the global rotation of the hand (pose[:, :3]) in the input frame.
        """
        from scipy.spatial.transform import Rotation

        quat = Rotation.from_rotvec(self.pose[:, :3]).as_quat()  # scipy order: x, y, z, w
        return self.joints[:, 0].copy(), quat

    def top(self, k: int) -> "GraspSet":
        """The k best grasps as a new GraspSet."""
        k = max(0, min(int(k), len(self)))
        sl = slice(0, k)
        return GraspSet(
            pose=self.pose[sl], betas=self.betas[sl], transl=self.transl[sl], fingers=self.fingers[sl],
            vertices=self.vertices[sl], faces=self.faces, joints=self.joints[sl],
            scores={key: np.asarray(v)[sl] for key, v in self.scores.items()},
            prompt=self.prompt, part=self.part, category=self.category, hand=self.hand,
            timings=dict(self.timings), points=self.points, point_labels=self.point_labels,
            point_part_names=self.point_part_names,
            gripper=None if self.gripper is None else self.gripper.take(sl),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: prompt, part, category, hand, timings and the ranked grasps.

        Each grasp: rank, pose [48], betas [10], transl [3] (m), fingers [5],
        wrist_pose {position [3] m, orientation_xyzw [4]}, scores {...} and, when the set has
        gripper grasps, gripper {valid, status, width (m), part_confidence (0..1 or null),
        pose {position [3] m, orientation_xyzw [4]}} (``t2g_core.gripper``'s convention), and then
        ``gripper``: the ``GripperConfig`` they were made for (when recorded). Meshes are left out
        (they are large); non-finite numbers become null.
        """
        positions, quats = self.wrist_poses()
        grasps = [{
            "rank": g,
            "pose": _floats(self.pose[g]),
            "betas": _floats(self.betas[g]),
            "transl": _floats(self.transl[g]),
            "fingers": [int(v) for v in np.asarray(self.fingers[g]).ravel()],
            "wrist_pose": {"position": _floats(positions[g]), "orientation_xyzw": _floats(quats[g])},
            "scores": {k: json_value(np.asarray(v)[g]) for k, v in self.scores.items()},
        } for g in range(len(self))]
        if self.gripper is not None:
            g_pos, g_quat = self.gripper.positions_quaternions()
            for g, grasp in enumerate(grasps):
                grasp["gripper"] = {
                    "valid": bool(self.gripper.valid[g]), "status": str(self.gripper.status[g]),
                    "width": json_value(float(self.gripper.widths[g])),
                    "part_confidence": None if self.gripper.part_confidence is None
                    else json_value(float(self.gripper.part_confidence[g])),
                    "pose": {"position": _floats(g_pos[g]), "orientation_xyzw": _floats(g_quat[g])}
                    if np.isfinite(self.gripper.poses[g]).all() else None,
                }
        out = {
            "prompt": self.prompt, "part": self.part, "category": self.category, "hand": self.hand,
            "timings": {k: json_value(float(v)) for k, v in self.timings.items()},
            "grasps": grasps,
        }
        if self.gripper is not None and self.gripper.config is not None:
            out["gripper"] = self.gripper.config.to_json()
        return out


def json_value(value: Any) -> Any:
    """A JSON-safe Python value: numpy scalars unwrapped, non-finite floats as None."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _floats(values: np.ndarray) -> list[float | None]:
    """The values as a flat list of Python floats, non-finite ones as None."""
    flat = np.asarray(values, dtype=np.float64).ravel()
    out = flat.tolist()
    if not np.isfinite(flat).all():
        out = [v if math.isfinite(v) else None for v in out]
    return out
