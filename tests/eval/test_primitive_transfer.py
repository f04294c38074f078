"""scripts/primitive_transfer.py: hand-built objects with true parts, scanned in a camera frame."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

from t2g_core.domain.taxonomy import CATEGORY_BY_KEY

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "primitive_transfer.py"


def _script():
    spec = importlib.util.spec_from_file_location("primitive_transfer", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_objects_name_every_part_of_their_category_and_label_every_face():
    for name, mesh in _script().objects().items():
        assert set(mesh.part_names) == set(CATEGORY_BY_KEY[mesh.category].parts), name
        assert mesh.face_labels.shape == (len(mesh.faces),)
        assert set(np.unique(mesh.face_labels)) == set(range(len(mesh.part_names))), name
        extent = np.ptp(mesh.vertices, axis=0).max()
        assert 0.05 < extent < 0.5, (name, extent)  # hand-held, in metres
        solid = mesh.to_trimesh()
        assert solid.is_watertight and solid.body_count == 1, name  # one solid, its parts joined


def test_a_scan_holds_no_point_inside_the_solid():
    script = _script()
    mesh = script.objects()["bottle"]
    cloud = script.scan(mesh, seed=1)
    back = (cloud.points - cloud.translation) @ cloud.rotation
    radius = np.hypot(back[:, 0], back[:, 1])
    # the discs where body, neck and cap meet lie inside the bottle (z = 15 and 18 cm, off its surface)
    inner = (np.isclose(back[:, 2], 0.15, atol=1e-4) & (radius < 0.015 - 1e-4)) | \
            (np.isclose(back[:, 2], 0.18, atol=1e-4) & (radius < 0.015 - 1e-4))
    assert not inner.any()


def test_a_scan_is_the_mesh_in_a_camera_pose_with_its_true_labels():
    script = _script()
    mesh = script.objects()["bottle"]
    cloud = script.scan(mesh, seed=3)
    assert cloud.points.shape == (script.CLOUD_POINTS, 3) and cloud.labels.shape == (script.CLOUD_POINTS,)
    assert 0.3 < np.linalg.norm(cloud.points.mean(0)) < 1.2  # away from the origin, as from a camera
    back = (cloud.points - cloud.translation) @ cloud.rotation  # into the object frame
    lo, hi = mesh.vertices.min(0) - 1e-6, mesh.vertices.max(0) + 1e-6
    assert np.all((back >= lo) & (back <= hi))
    neck = back[cloud.labels == mesh.part_names.index("neck")]
    assert np.all((neck[:, 2] > 0.15 - 1e-6) & (neck[:, 2] < 0.18 + 1e-6))  # the neck's true height
