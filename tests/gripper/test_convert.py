"""The hand-to-gripper converter: pose convention, width, the reasons a grasp is not valid."""
import numpy as np
import pytest
import trimesh

from t2g_core.errors import InputError
from t2g_core.gripper import GripperConfig, collision_free, gripper_from_contacts, gripper_grasps, hand_contacts, jaw_span
from t2g_core.gripper.antipodal import anchored_frames
from t2g_core.gripper.convert import LEVER_GAIN, closing_lever
from t2g_core.optim import build_object_field

from .conftest import box_cloud, pinch

# thumb on the -x face, index and middle on the +x face of the 6 cm box; palm behind (-z)
THUMB = [-0.031, 0.0, 0.0]
FINGERS = {"index": [0.031, 0.006, 0.0], "middle": [0.031, -0.006, 0.0]}


def _one(points, verts, joints, labels=None, part="body", names=("body",), config=GripperConfig()):
    labels = np.zeros(len(points), np.int64) if labels is None else labels
    field = build_object_field(points)
    return gripper_grasps(verts, joints, points, labels, names, part, field, config)


def test_contacts_found_on_the_cloud(box_points):
    verts, joints = pinch(THUMB, FINGERS)
    c = hand_contacts(verts, joints, box_points)
    assert c.in_contact[0].tolist() == [True, True, True, False, False]
    assert np.all(np.abs(np.abs(c.points[0, :3, 0]) - 0.03) < 0.004)  # on the +-x faces


def test_pose_convention_and_width(box_points):
    verts, joints = pinch(THUMB, FINGERS)
    grip = _one(box_points, verts, joints)
    assert grip.status.tolist() == ["ok"] and grip.valid.tolist() == [True] and grip.on_part[0]
    pose = grip.poses[0]
    rot = pose[:3, :3]
    np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-9)
    assert np.linalg.det(rot) == pytest.approx(1.0)
    np.testing.assert_allclose(rot[:, 1], np.cross(rot[:, 2], rot[:, 0]), atol=1e-9)  # y = z x x
    np.testing.assert_allclose(rot[:, 0], [1, 0, 0], atol=0.05)   # x: thumb -> fingers
    np.testing.assert_allclose(rot[:, 2], [0, 0, 1], atol=0.05)   # z: from the palm towards the object
    np.testing.assert_allclose(pose[:3, 3], [0, 0, 0], atol=0.004)  # centre between the contacts
    np.testing.assert_allclose(pose[3], [0, 0, 0, 1])
    assert grip.widths[0] == pytest.approx(0.06 + GripperConfig().width_margin, abs=0.003)


def test_wrapped_hand_gives_the_jaws_the_whole_piece():
    # the contacts lie 4 cm apart on a 6 cm wide box's top face edges: the jaws need the full 6 cm
    pts = box_cloud((0.06, 0.04, 0.04))
    verts, joints = pinch([-0.02, 0.0, 0.0], {"index": [0.02, 0.0, 0.0]})
    lo, hi = jaw_span(np.eye(4)[None], np.array([-0.02]), np.array([0.02]), pts)
    assert lo[0] == pytest.approx(-0.03, abs=0.003) and hi[0] == pytest.approx(0.03, abs=0.003)


def test_jaws_skip_a_piece_beyond_a_gap():
    near = box_cloud((0.02, 0.04, 0.04))
    beyond = box_cloud((0.02, 0.04, 0.04), centre=(0.05, 0.0, 0.0))  # 3 cm gap
    lo, hi = jaw_span(np.eye(4)[None], np.array([-0.01]), np.array([0.01]), np.concatenate([near, beyond]))
    assert hi[0] == pytest.approx(0.01, abs=0.003) and lo[0] == pytest.approx(-0.01, abs=0.003)


def test_no_finger_but_the_thumb_touching_is_no_contact(box_points):
    verts, joints = pinch(THUMB, {})
    grip = _one(box_points, verts, joints)
    assert grip.status.tolist() == ["no_contact"] and not grip.valid[0]
    assert np.isnan(grip.poses[0]).all() and np.isnan(grip.widths[0])


def test_hook_without_thumb_opposes_the_fingers_to_the_palm(box_points):
    # fingers on the box's +z face, thumb far: the closing axis runs palm -> fingers (z)
    verts, joints = pinch([0.3, 0.3, -0.3], {"index": [0.0, 0.005, 0.021], "middle": [0.0, -0.005, 0.021]})
    base, pairs, has_pair = gripper_from_contacts(hand_contacts(verts, joints, box_points))
    assert has_pair[0]
    assert abs(base[0, :3, 0] @ np.array([0, 0, 1.0])) > 0.5


def test_wider_than_the_gripper_is_too_wide():
    pts = box_cloud((0.10, 0.10, 0.10))
    verts, joints = pinch([-0.051, 0, 0], {"index": [0.051, 0.006, 0], "middle": [0.051, -0.006, 0]}, palm_z=-0.14)
    grip = _one(pts, verts, joints)
    assert grip.status.tolist() == ["too_wide"] and grip.widths[0] > GripperConfig().max_width


def test_closing_point_off_the_named_part(box_points):
    verts, joints = pinch(THUMB, FINGERS)
    labels = np.zeros(len(box_points), np.int64)  # all "body"
    grip = _one(box_points, verts, joints, labels, part="handle", names=("body", "handle"))
    assert grip.status.tolist() == ["off_part"] and not grip.on_part[0]


def test_part_confidence_is_the_part_probability_around_the_closing_point(box_points):
    from t2g_core.gripper.convert import CONFIDENCE_POINTS

    verts, joints = pinch(THUMB, FINGERS)
    labels = np.zeros(len(box_points), np.int64)
    prob = np.clip(0.5 + 5.0 * box_points[:, 1], 0.0, 1.0)  # surer towards +y
    field = build_object_field(box_points)
    grip = gripper_grasps(np.concatenate([verts, verts + [0.0, 0.0, 1.0]]), np.concatenate([joints, joints]),
                          box_points, labels, ("body",), "body", field, part_probability=prob)
    centre = grip.poses[0, :3, 3]
    near = np.argsort(np.linalg.norm(box_points - centre, axis=1))[:CONFIDENCE_POINTS]
    assert grip.part_confidence[0] == pytest.approx(prob[near].mean())
    assert grip.status[1] == "no_contact" and np.isnan(grip.part_confidence[1])
    assert _one(box_points, verts, joints).part_confidence is None  # not asked for


def test_a_doubtful_part_under_the_closing_point_is_off_part(box_points):
    verts, joints = pinch(THUMB, FINGERS)
    labels = np.zeros(len(box_points), np.int64)
    field = build_object_field(box_points)
    doubtful = np.full(len(box_points), 0.55)  # labelled the part, but barely
    strict = gripper_grasps(verts, joints, box_points, labels, ("body",), "body", field,
                            part_probability=doubtful)
    assert strict.status.tolist() == ["off_part"] and not strict.valid[0]
    lenient = gripper_grasps(verts, joints, box_points, labels, ("body",), "body", field,
                             GripperConfig(min_part_confidence=0.0), part_probability=doubtful)
    assert lenient.status.tolist() == ["ok"] and lenient.part_confidence[0] == pytest.approx(0.55)
    sure = gripper_grasps(verts, joints, box_points, labels, ("body",), "body", field,
                          part_probability=np.full(len(box_points), 0.9))
    assert sure.status.tolist() == ["ok"]


def test_a_doubtful_closing_point_gives_way_to_a_surer_one(box_points):
    verts, joints = pinch(THUMB, FINGERS)
    labels = np.zeros(len(box_points), np.int64)
    field = build_object_field(box_points)
    prob = np.where(box_points[:, 1] > 0.01, 0.95, 0.3)  # sure of the part only on the +y side
    lenient = gripper_grasps(verts, joints, box_points, labels, ("body",), "body", field,
                             GripperConfig(min_part_confidence=0.0), part_probability=prob)
    strict = gripper_grasps(verts, joints, box_points, labels, ("body",), "body", field, part_probability=prob)
    assert lenient.status.tolist() == strict.status.tolist() == ["ok"]
    assert lenient.part_confidence[0] < 0.6 <= strict.part_confidence[0]
    assert strict.poses[0, 1, 3] > lenient.poses[0, 1, 3] + 0.005  # moved towards the sure side


def test_a_wall_behind_the_object_turns_the_approach_aside(box_points):
    # the hand's palm comes from behind (-z), through a wall: the gripper comes in from a side instead
    wall = box_cloud((0.5, 0.5, 0.004), centre=(0.0, 0.0, -0.06))
    pts = np.concatenate([box_points, wall])
    verts, joints = pinch(THUMB, FINGERS, palm_z=-0.05)
    grip = _one(pts, verts, joints)
    assert grip.status.tolist() == ["ok"]
    assert grip.poses[0, 2, 2] < 0.5  # the approach does not come up through the wall
    assert collision_free(grip.poses, grip.widths, pts, build_object_field(pts))[0]


def test_an_enclosed_object_collides_every_way(box_points):
    shell = box_cloud((0.16, 0.16, 0.16), n=20000)  # a closed box around the object: no way in
    verts, joints = pinch(THUMB, FINGERS, palm_z=-0.05)
    grip = _one(np.concatenate([box_points, shell]), verts, joints)
    assert grip.status.tolist() == ["collision"] and not grip.valid[0]


def _tube(outer: float, wall: float, height: float, n: int = 6000) -> np.ndarray:
    """Surface samples (n, 3) of an open tube along z (a mug's body without its bottom), m."""
    tube = trimesh.creation.annulus(r_min=outer / 2 - wall, r_max=outer / 2, height=height, sections=64)
    pts, _ = trimesh.sample.sample_surface_even(tube, n, seed=0)
    return np.asarray(pts)


def test_a_wrap_round_a_wide_tube_becomes_a_grasp_of_its_wall():
    # the hand wraps a 9 cm tube (wider than the 8 cm opening); the jaws take its 4 mm wall instead
    pts = _tube(0.09, 0.004, 0.10)
    verts, joints = pinch([-0.046, 0, 0], {"index": [0.046, 0.006, 0], "middle": [0.046, -0.006, 0]}, palm_z=-0.14)
    grip = _one(pts, verts, joints)
    assert grip.status.tolist() == ["ok"], grip.status
    assert grip.widths[0] == pytest.approx(0.004 + GripperConfig().width_margin, abs=0.003)
    radius = np.linalg.norm(grip.poses[0, :2, 3])
    assert radius == pytest.approx(0.043, abs=0.003)            # the centre lies in the wall
    assert abs(abs(grip.poses[0, :2, 0] @ grip.poses[0, :2, 3]) / radius - 1) < 0.1  # closing across it


def test_a_solid_part_is_taken_across_its_whole_thickness():
    # a 12 cm solid cube face to face is too wide; its 5 cm thick side is what the jaws close on
    pts = box_cloud((0.12, 0.05, 0.12), n=8000)
    verts, joints = pinch([-0.061, 0, 0], {"index": [0.061, 0.006, 0], "middle": [0.061, -0.006, 0]}, palm_z=-0.14)
    grip = _one(pts, verts, joints)
    assert grip.status.tolist() == ["ok"], grip.status
    assert grip.widths[0] == pytest.approx(0.05 + GripperConfig().width_margin, abs=0.004)
    assert abs(grip.poses[0, 1, 0]) > 0.95                      # closing along y, the thin side


def test_gripper_config_is_checked():
    with pytest.raises(InputError, match="palm_offset"):
        GripperConfig(palm_offset=0.1)
    with pytest.raises(InputError, match="max_width"):
        GripperConfig(max_width=-0.01)


def test_part_normal_frames_are_right_handed_and_close_along_the_normal():
    rng = np.random.default_rng(0)
    anchors = rng.normal(size=(2, 3, 3)) * 0.05
    normals = rng.normal(size=(2, 3, 3))
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    poses, pairs = anchored_frames(anchors, anchors + 0.01 * normals, normals, np.array([[0, 0, 1.0]] * 2),
                                   np.zeros(3))
    assert poses.shape[:2] == pairs.shape[:2] == (2, 3 * 8)
    rot = poses[..., :3, :3]
    np.testing.assert_allclose(np.einsum("gkji,gkjl->gkil", rot, rot), np.broadcast_to(np.eye(3), rot.shape),
                               atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-9)
    # the first candidate of each grasp: its nearest anchor, closing along that anchor's normal
    np.testing.assert_allclose(np.abs((rot[:, 0, :, 0] * normals[:, 0]).sum(-1)), 1.0, atol=1e-9)
    np.testing.assert_allclose(poses[:, 0, :3, 3], anchors[:, 0], atol=1e-12)
    np.testing.assert_allclose(pairs[:, 0], np.stack([anchors[:, 0], anchors[:, 0] + 0.01 * normals[:, 0]], 1))


def _glass_like() -> tuple[np.ndarray, np.ndarray]:
    """A 7 cm square foot 6 mm thick (label 0) under a 30 cm column (label 1): the centroid stands high."""
    foot = box_cloud((0.07, 0.07, 0.006), n=6000)
    column = box_cloud((0.015, 0.015, 0.30), n=6000, centre=(0.0, 0.0, 0.153))
    return np.concatenate([foot, column]), np.repeat([0, 1], [len(foot), len(column)])


def test_a_pinch_far_from_the_middle_gives_way_to_one_through_the_part():
    # the hand pinches the foot across its 7 cm (closing line 9 cm below the centroid): the glass would
    # turn about that line, so the jaws take the foot's thickness instead, nearer the middle
    pts, labels = _glass_like()
    verts, joints = pinch([-0.036, 0, 0], {"index": [0.036, 0.006, 0], "middle": [0.036, -0.006, 0]})
    names = ("base", "stem")
    across = _one(pts, verts, joints, labels, "base", names, GripperConfig(lever_fallback=1.0))
    assert across.status.tolist() == ["ok"] and abs(across.poses[0, 0, 0]) > 0.95   # the hand's own line
    grip = _one(pts, verts, joints, labels, "base", names)
    assert grip.status.tolist() == ["ok"] and grip.on_part[0], grip.status
    assert abs(grip.poses[0, 2, 0]) > 0.95                      # closing through the foot's thickness
    assert grip.widths[0] == pytest.approx(0.006 + GripperConfig().width_margin, abs=0.003)
    lever = closing_lever(grip.poses, pts.mean(0))
    assert lever[0] <= LEVER_GAIN * closing_lever(across.poses, pts.mean(0))[0]
