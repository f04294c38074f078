"""The embedded default example: a procedural mug from the test split, seen by a depth camera.

Deterministic: the same cloud on every machine, never trained on (test split).
Camera optical frame (x right, y down, z forward), metres; the mug stands
0.5 m in front of the camera, its handle turned towards the camera's right.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from t2g_core.data.objects import generate_object
from t2g_core.domain.splits import instance_seeds
from t2g_core.geometry.sampling import sample_surface

DEMO_CATEGORY = "mug"
DEMO_PROMPT = "grasp the handle of the mug"
DEMO_FRAME_ID = "camera_depth_optical_frame"
# Object z (up) -> camera -y (up in the image), tilted 20 degrees towards the camera.
_ROTATION = Rotation.from_euler("x", -110, degrees=True) * Rotation.from_euler("z", 30, degrees=True)
_OFFSET = np.array([0.0, 0.05, 0.5])


def demo_cloud(n: int = 4096, *, rng: np.random.Generator | None = None) -> np.ndarray:
    """(n, 3) float64 surface points of the demo mug in the camera optical frame, metres.

    With ``rng`` the sample (not the mug) varies, as successive frames of a camera would.
    """
    mesh = generate_object(DEMO_CATEGORY, instance_seeds(DEMO_CATEGORY, "test", 1)[0])
    seed = 0 if rng is None else int(rng.integers(2**31))
    pts = sample_surface(mesh, n, seed=seed).points
    pts = pts - pts.mean(0)
    return _ROTATION.apply(pts) + _OFFSET
