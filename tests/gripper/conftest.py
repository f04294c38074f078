"""A synthetic hand grasp with known contacts on a box cloud; no hand model needed."""
import numpy as np
import pytest
import trimesh

from t2g_core.hand.base import DIGIT_JOINTS, TIP_JOINTS


def box_cloud(extents, n: int = 4000, seed: int = 0, centre=(0.0, 0.0, 0.0)) -> np.ndarray:
    """(n, 3) surface samples of a box (m) centred at ``centre``."""
    box = trimesh.creation.box(extents=extents)
    pts, _ = trimesh.sample.sample_surface_even(box, n, seed=seed)
    return np.asarray(pts) + np.asarray(centre)


def pinch(thumb, fingers, palm_z: float = -0.09) -> tuple[np.ndarray, np.ndarray]:
    """One hand (vertices (1, V, 3), joints (1, 21, 3)): fingertips at ``thumb`` and at each point of
    ``fingers`` (dict name -> (3,)), the other fingertips far away, wrist and knuckles at z = palm_z."""
    joints = np.zeros((21, 3))
    joints[:, 2] = palm_z
    joints[0] = [0.0, -0.03, palm_z]
    for k, name in enumerate(("index", "middle", "ring", "little")):
        joints[DIGIT_JOINTS[name][0]] = [0.0, 0.02 - 0.012 * k, palm_z + 0.01]
    far = {"index": [0.3, 0.3, 0.3], "middle": [0.3, -0.3, 0.3], "ring": [-0.3, 0.3, 0.3], "little": [-0.3, -0.3, 0.3]}
    joints[TIP_JOINTS["thumb"]] = thumb
    for name in far:
        joints[TIP_JOINTS[name]] = fingers.get(name, far[name])
    tips = joints[16:21]
    # skin: each tip and a few vertices around it (within the tip radius)
    offsets = np.array([[0, 0, 0], [0.003, 0, 0], [-0.003, 0, 0], [0, 0.003, 0], [0, -0.003, 0]])
    verts = (tips[:, None] + offsets[None]).reshape(-1, 3)
    return verts[None], joints[None]


@pytest.fixture
def box_points() -> np.ndarray:
    """A 6 x 4 x 4 cm box at the origin."""
    return box_cloud((0.06, 0.04, 0.04))
