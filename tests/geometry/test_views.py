"""Augmentations: rotating an object with its grasps keeps the hand-object relation; partial views."""
import numpy as np
import pytest
import torch

from t2g_core.geometry import views


def rodrigues(axis_angle):
    return views.Rotation.from_rotvec(axis_angle).as_matrix()


def test_rotation_about_the_root_pivot_without_a_hand_model():
    """Pure check: a point p of the hand is R_g (p - j0) + j0 + transl; rotating the scene maps it to R p."""
    rng = np.random.default_rng(0)
    g = np.zeros((5, 66))
    g[:, :3] = rng.normal(size=(5, 3))
    g[:, 58:61] = rng.normal(scale=0.1, size=(5, 3))
    j0 = rng.normal(scale=0.05, size=(5, 3))
    local = rng.normal(scale=0.05, size=(5, 3))  # a hand point in the rest frame
    R = views.random_rotation(rng)
    out = views.rotate_grasps(g, R, j0)
    for i in range(5):
        before = rodrigues(g[i, :3]) @ (local[i] - j0[i]) + j0[i] + g[i, 58:61]
        after = rodrigues(out[i, :3]) @ (local[i] - j0[i]) + j0[i] + out[i, 58:61]
        np.testing.assert_allclose(after, R @ before, atol=1e-9)
    np.testing.assert_array_equal(out[:, 3:58], g[:, 3:58])


def test_rotation_keeps_the_real_hand_on_the_object():
    hand = pytest.importorskip("t2g_core.hand").load_hand("openhand")
    rng = np.random.default_rng(1)
    g = np.zeros((4, 66))
    g[:, :48] = rng.normal(scale=0.4, size=(4, 48))
    g[:, 48:58] = rng.normal(scale=1.0, size=(4, 10))  # betas move the root joint
    g[:, 58:61] = rng.normal(scale=0.1, size=(4, 3))
    with torch.no_grad():
        def verts(v):
            v = torch.as_tensor(v, dtype=torch.float32)
            return hand(v[:, :48], v[:, 48:58], v[:, 58:61]).vertices.double().numpy()

        j0 = hand(torch.zeros(4, 48), torch.as_tensor(g[:, 48:58], dtype=torch.float32)).joints[:, 0].double().numpy()
    assert np.abs(j0).max() > 1e-5  # otherwise the pivot would not be tested
    R = views.random_rotation(rng)
    expected = verts(g) @ R.T
    np.testing.assert_allclose(verts(views.rotate_grasps(g, R, j0)), expected, atol=2e-5)
    wrong = g.copy()
    wrong[:, :3] = views.Rotation.from_matrix(R @ np.stack([rodrigues(a) for a in g[:, :3]])).as_rotvec()
    wrong[:, 58:61] = g[:, 58:61] @ R.T  # the naive formula that ignores the pivot
    assert np.abs(verts(wrong) - expected).max() > 1e-4


def test_translation_and_per_grasp_rotations():
    g = np.zeros((2, 66))
    out = views.translate_grasps(g, [1.0, 2.0, 3.0])
    assert out[:, 58:61].tolist() == [[1, 2, 3]] * 2 and g[:, 58:61].sum() == 0
    rng = np.random.default_rng(2)
    rots = views.random_rotations(2, rng)
    both = views.rotate_grasps(g + 0.1, rots, np.zeros(3))
    for i in range(2):
        np.testing.assert_allclose(both[i], views.rotate_grasps(g[i : i + 1] + 0.1, rots[i], np.zeros(3))[0])


def test_hidden_point_removal_keeps_the_near_side_of_a_sphere():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(2000, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    view = np.array([0.0, 0.0, 5.0])
    vis = views.hidden_point_removal(pts, view)
    assert 0.2 * len(pts) < len(vis) < 0.6 * len(pts)
    assert (pts[vis, 2] > 0.05).all()  # nothing beyond the horizon (z = 0.2 from this distance)
    assert (np.diff(vis) > 0).all()


def test_resample_indices_covers_small_sets_and_subsamples_large_ones():
    rng = np.random.default_rng(4)
    small = views.resample_indices(10, 25, rng)
    assert len(small) == 25 and set(small) == set(range(10))
    big = views.resample_indices(100, 30, rng)
    assert len(set(big)) == 30
    with pytest.raises(ValueError):
        views.resample_indices(0, 5, rng)
    v = views.random_viewpoint(np.zeros((4, 3)), rng, distance=(1.0, 1.0))
    assert abs(np.linalg.norm(v) - 1.0) < 1e-9


def test_stable_rest_poses_match_trimesh():
    trimesh = pytest.importorskip("trimesh")
    from trimesh.poses import compute_stable_poses

    from t2g_core.data.objects import generate_object

    box = trimesh.creation.box((0.01, 0.02, 0.04))
    mug = generate_object("mug", 1).to_trimesh()
    for mesh in (box, mug):
        rots, probs = views.stable_rest_rotations(mesh.vertices, mesh.center_mass)
        _, expected = compute_stable_poses(mesh, threshold=0.01)
        expected = expected / expected.sum()
        n = min(len(probs), len(expected), 4)
        np.testing.assert_allclose(probs[:n], expected[:n], atol=0.02)
        assert probs.sum() == pytest.approx(1.0) and (np.diff(probs) <= 1e-12).all()
        for rot in rots:  # a proper rotation that puts >= 3 hull points flat on the table
            assert np.linalg.det(rot) == pytest.approx(1.0)
            z = (mesh.vertices @ rot.T)[:, 2]
            assert (z < z.min() + 1e-7).sum() >= 3
    rots, probs = views.stable_rest_rotations(box.vertices)
    assert len(probs) == 6 and probs[:2].sum() > 0.6  # a brick lies on its largest faces most often


def test_random_rest_rotation_turns_about_the_table_normal():
    rng = np.random.default_rng(5)
    rots, probs = views.stable_rest_rotations(rng.normal(size=(500, 3)) * [0.01, 0.02, 0.05])
    drawn = [views.random_rest_rotation(rots, probs, rng) for _ in range(40)]
    down = np.array([0.0, 0.0, -1.0])
    faces = rots.transpose(0, 2, 1) @ down
    for r in drawn:
        assert np.abs(faces @ (r.T @ down) - 1.0).min() < 1e-9  # one of the stable faces points down
    yaws = {round(float(np.arctan2(r[1, 0], r[0, 0])), 3) for r in drawn}
    assert len(yaws) == len(drawn)


def test_viewpoint_elevation_band_and_table_contact():
    rng = np.random.default_rng(6)
    for _ in range(50):
        v = views.random_viewpoint(np.zeros((3, 3)), rng, distance=(1.0, 1.0), elevation=(15.0, 75.0))
        assert np.sin(np.radians(15.0)) - 1e-12 <= v[2] <= np.sin(np.radians(75.0)) + 1e-12
    pts = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 0.1015], [0.0, 0.0, 0.103]])
    assert views.table_contact(pts, 0.002).tolist() == [True, True, False]


def test_depth_camera_artefacts():
    rng = np.random.default_rng(7)
    pts = rng.uniform(-0.05, 0.05, size=(4000, 3)) * [1.0, 1.0, 0.0]  # a 10 cm square in z = 0
    normals = np.tile([0.0, 0.0, 1.0], (len(pts), 1))
    above, grazing = np.array([0.0, 0.0, 0.5]), np.array([0.5, 0.0, 0.02])
    assert views.uneven_density_mask(pts, above, rng, 0.0, normals).all()
    head_on = views.uneven_density_mask(pts, above, rng, 1.0, normals).mean()
    side_on = views.uneven_density_mask(pts, grazing, rng, 1.0, normals).mean()
    assert side_on < 0.5 * head_on  # grazing surfaces come back sparser
    # The thinning is patchy, not uniform: kept shares per 1 cm cell spread more than chance would.
    keep = views.uneven_density_mask(pts, above, rng, 0.8)
    cell = np.floor((pts[:, :2] + 0.05) / 0.01).astype(int)
    cells = cell[:, 0] * 10 + cell[:, 1]
    share = np.bincount(cells, keep) / np.bincount(cells)
    n = np.bincount(cells).mean()
    assert share.std() > 2 * np.sqrt(keep.mean() * (1 - keep.mean()) / n)
    # Holes drop exactly the points within their radius of their centre.
    assert views.hole_mask(pts, rng, 0, (0.01, 0.01)).all()
    holed = views.hole_mask(pts, rng, 1, (0.01, 0.01))
    gone = pts[~holed]
    assert 0 < len(gone) and np.ptp(gone, axis=0).max() <= 0.02 + 1e-9
    # Depth noise runs along the rays and grows with the square of the range.
    near, far = np.array([[0.0, 0.0, 0.0]] * 2000), np.array([[0.0, 0.0, -0.5]] * 2000)
    off_near = views.depth_noise(near, above, rng, 0.001)
    off_far = views.depth_noise(far, above, rng, 0.001)
    assert np.abs(off_near[:, :2]).max() < 1e-12
    assert off_near[:, 2].std() == pytest.approx(0.001, rel=0.1)
    assert off_far[:, 2].std() == pytest.approx(0.004, rel=0.1)  # twice the range, four times the noise
