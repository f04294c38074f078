"""GraspSet.to_dict: JSON-ready numbers, non-finite ones as null."""
import json

import numpy as np

from t2g_core import GraspSet
from t2g_core.gripper.grasps import GripperGrasps


def _set(n: int = 2) -> GraspSet:
    rng = np.random.default_rng(0)
    pose = rng.normal(0, 0.3, (n, 48)).astype(np.float32)
    pose[1, 7] = np.nan
    grip = GripperGrasps(np.full((n, 4, 4), np.nan), np.array([0.04, np.inf]), np.zeros(n, bool),
                         np.array(["no_contact"] * n, dtype=object), np.zeros(n, bool), np.array([0.5, np.nan]))
    return GraspSet(pose=pose, betas=np.zeros((n, 10), np.float32), transl=rng.normal(0, 0.1, (n, 3)),
                    fingers=np.ones((n, 5), np.int8), vertices=np.zeros((n, 4, 3)), faces=np.zeros((1, 3), int),
                    joints=np.zeros((n, 21, 3)), scores={"penetration_cm": np.array([0.1, np.nan])},
                    timings={"total": 0.5}, gripper=grip)


def test_numbers_are_plain_floats_and_non_finite_ones_null():
    gs = _set()
    d = json.loads(json.dumps(gs.to_dict(), allow_nan=False))
    first, second = d["grasps"]
    assert first["pose"] == [float(v) for v in gs.pose[0]] and second["pose"][7] is None
    assert sum(v is None for v in second["pose"]) == 1 and all(isinstance(v, float) for v in first["transl"])
    assert second["scores"]["penetration_cm"] is None and first["scores"]["penetration_cm"] == 0.1
    assert first["gripper"]["width"] == 0.04 and second["gripper"]["width"] is None
    assert first["gripper"]["part_confidence"] == 0.5 and second["gripper"]["part_confidence"] is None
    assert first["gripper"]["pose"] is None
