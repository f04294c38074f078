"""Swept-volume check: points in the finger or palm boxes, and solids the field knows, collide."""
import numpy as np

from t2g_core.gripper import GripperConfig, collision_free, gripper_boxes
from t2g_core.optim import build_object_field

from .conftest import box_cloud

CFG = GripperConfig()


def test_boxes_lie_where_the_config_says():
    boxes = gripper_boxes(np.array([0.04]), CFG)[0]
    half_open = 0.5 * min(0.04 + 2 * CFG.clearance, CFG.max_width)
    np.testing.assert_allclose(boxes[0, 1, 0], -0.02)                       # thumb-side pad at -w/2
    np.testing.assert_allclose(boxes[1, 0, 0], 0.02)
    np.testing.assert_allclose(boxes[1, 1, 0], half_open + CFG.finger_thickness)
    np.testing.assert_allclose(boxes[:2, 1, 2], CFG.tip_z)                  # fingertips past the centre
    np.testing.assert_allclose(boxes[2, 1, 2], -CFG.palm_offset)           # palm face
    assert boxes[2, 0, 2] < -CFG.palm_offset - CFG.palm_size[2]             # with its approach sweep


def test_a_point_in_a_finger_sweep_collides_and_one_between_the_pads_does_not():
    pose = np.eye(4)[None]
    between = np.array([[0.0, 0.0, 0.0], [0.015, 0.0, 0.0]])
    assert collision_free(pose, np.array([0.04]), between, None, CFG).tolist() == [True]
    in_sweep = np.array([[0.025, 0.0, 0.0]])  # outside the 4 cm grasp, inside the opening finger
    assert collision_free(pose, np.array([0.04]), in_sweep, None, CFG).tolist() == [False]
    behind = np.array([[0.0, 0.0, -0.08]])    # where the palm comes from
    assert collision_free(pose, np.array([0.04]), behind, None, CFG).tolist() == [False]


def test_field_catches_a_gripper_buried_in_a_solid():
    # a 40 cm closed shell around the whole gripper: no surface point in its boxes, but inside the solid
    shell = box_cloud((0.4, 0.4, 0.4), n=6000)
    pose = np.eye(4)[None]
    assert collision_free(pose, np.array([0.04]), shell, None, CFG).tolist() == [True]
    assert collision_free(pose, np.array([0.04]), shell, build_object_field(shell), CFG).tolist() == [False]


def test_many_grasps_at_once():
    poses = np.repeat(np.eye(4)[None], 3, axis=0)
    poses[1, :3, 3] = [0.5, 0.0, 0.0]
    pts = np.array([[0.03, 0.0, 0.0]])
    assert collision_free(poses, np.array([0.04, 0.04, 0.08]), pts, None, CFG).tolist() == [False, True, True]


def test_to_grasp_frame_is_the_inverse_transform_coordinate_first():
    from scipy.spatial.transform import Rotation

    from t2g_core.gripper.frames import to_grasp_frame

    rng = np.random.default_rng(2)
    poses = np.tile(np.eye(4), (4, 1, 1))
    poses[:, :3, :3] = Rotation.random(4, random_state=2).as_matrix()
    poses[:, :3, 3] = rng.normal(0.0, 0.1, (4, 3))
    pts = rng.normal(0.0, 0.1, (9, 3))
    want = np.stack([(np.linalg.inv(p) @ np.c_[pts, np.ones(len(pts))].T)[:3] for p in poses], 1)  # (3, G, N)
    got = to_grasp_frame(poses, pts)
    assert got.shape == (3, 4, 9)
    np.testing.assert_allclose(got, want, atol=1e-12)
    np.testing.assert_allclose(to_grasp_frame(poses, pts, np.float32), want, atol=1e-6)
