"""``GripperGrasps``: one parallel-jaw grasp per hand grasp, in the hand grasps' rank order."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from t2g_core.gripper.config import GripperConfig

# Why a gripper grasp is not valid ("ok": it is): no finger but the thumb touches, wider than the
# gripper opens, closing point off the named part, fingers or palm hit the cloud.
STATUSES = ("ok", "no_contact", "too_wide", "off_part", "collision")


@dataclass
class GripperGrasps:
    """G gripper grasps, row g made from hand grasp g (so ranked as the hand grasps).

    poses: (G, 4, 4) grasp frames in the cloud's frame, metres (origin between the finger
    contacts, x closing axis, z approach towards the object, y = z x x; NaN where no contact
    pair exists). widths: (G,) m between the finger pads at the grasp (contact distance plus
    margin). valid: (G,) bool, the grasp is executable (``status == "ok"``). status: (G,) str
    objects, one of ``STATUSES``. on_part: (G,) bool, the closing point lies on the named part.
    part_confidence: (G,) in [0, 1], the segmenter's mean probability of the named part at the
    cloud points nearest the closing point (NaN where no pose), or None when it was not given: an
    ``ok`` grasp on a part the segmenter was unsure of has a low one. config: the gripper they
    were made for (None: not recorded).
    """

    poses: np.ndarray
    widths: np.ndarray
    valid: np.ndarray
    status: np.ndarray
    on_part: np.ndarray
    part_confidence: np.ndarray | None = None
    config: GripperConfig | None = None

    def __len__(self) -> int:
        return int(self.widths.shape[0])

    def take(self, index) -> "GripperGrasps":
        """The grasps at ``index`` (a slice, indices or a mask) as a new set."""
        return GripperGrasps(self.poses[index], self.widths[index], self.valid[index], self.status[index],
                             self.on_part[index],
                             None if self.part_confidence is None else self.part_confidence[index], self.config)

    def positions_quaternions(self) -> tuple[np.ndarray, np.ndarray]:
        """Origins (G, 3) m and orientations (G, 4) as unit quaternions x, y, z, w (NaN where no pose)."""
        rot = self.poses[:, :3, :3]
        ok = np.isfinite(rot).all(axis=(1, 2))
        quats = np.full((len(self), 4), np.nan)
        if ok.any():
            quats[ok] = Rotation.from_matrix(rot[ok]).as_quat()
        return self.poses[:, :3, 3].copy(), quats

    @property
    def ranks(self) -> np.ndarray:
        """Ranks (hand-grasp ranks, best first) of the valid grasps."""
        return np.flatnonzero(self.valid)
