"""Text2Grasp.synthesize as INTERFACES.md promises it (fast settings: few steps and iterations)."""
import threading

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from t2g_core import GraspSet, InputError

FAST = dict(diffusion_steps=10, opt_iterations=10)


def test_result_fields_shapes_and_frame(pipe, mug_cloud):
    res = pipe.synthesize(mug_cloud, "grasp the handle of the mug", num_grasps=6, seed=0, **FAST)
    assert isinstance(res, GraspSet) and len(res) == 6
    assert res.pose.shape == (6, 48) and res.betas.shape == (6, 10) and res.transl.shape == (6, 3)
    assert res.fingers.shape == (6, 5) and set(np.unique(res.fingers)) <= {0, 1}
    assert res.vertices.shape[0] == 6 and res.vertices.shape[2] == 3 and res.joints.shape == (6, 21, 3)
    assert res.faces.ndim == 2 and res.faces.shape[1] == 3
    assert res.part == "handle" and res.category == "mug" and res.prompt == "grasp the handle of the mug"
    for key in ("penetration_cm", "contact_part", "score"):
        assert len(res.scores[key]) == 6
    assert np.all(np.diff(res.scores["score"]) <= 1e-12)  # ranked best first
    stages = ("validate", "parse", "segment", "field", "diffusion", "optimise", "score")
    assert max(res.timings[stage] for stage in stages) <= res.timings["total"]  # every stage timed within the call
    # hands are near the object, in the input (camera) frame: the cloud is ~0.5 m away
    centre = mug_cloud.mean(0)
    assert np.linalg.norm(res.joints[:, 0] - centre, axis=1).max() < 0.3


def test_deterministic_for_a_seed(pipe, mug_cloud):
    a = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=3, **FAST)
    b = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=3, **FAST)
    np.testing.assert_allclose(a.pose, b.pose, atol=1e-5)
    np.testing.assert_allclose(a.transl, b.transl, atol=1e-6)


def test_phrasings_of_one_part_reach_the_networks_as_its_template(pipe, mug_cloud):
    a = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 3, seed=2, **FAST)
    b = pipe.synthesize(mug_cloud, "could you pick the mug up by its handle, please", 3, seed=2, **FAST)
    assert (a.part, a.category) == (b.part, b.category) == ("handle", "mug")
    assert b.prompt == "could you pick the mug up by its handle, please"
    np.testing.assert_allclose(a.pose, b.pose, atol=1e-5)
    raw = pipe.synthesize(mug_cloud, b.prompt, 3, seed=2, canonical_prompt=False, **FAST)
    assert not np.allclose(raw.pose, b.pose, atol=1e-3)  # the words themselves condition the networks
    mask = pipe.segment(mug_cloud, b.prompt, seed=0)
    np.testing.assert_allclose(mask.probability, pipe.segment(mug_cloud, a.prompt, seed=0).probability)


def test_the_best_of_the_candidates_are_returned(mug_cloud):
    from dataclasses import replace

    from t2g_core import Text2Grasp

    one = Text2Grasp.from_pretrained()
    one.config = replace(one.config, candidates_per_grasp=1)
    many = Text2Grasp(one.hand, one.generator, one.segnet, one.text_encoder,
                      replace(one.config, candidates_per_grasp=3), meta=one.meta)
    # no second round (top_up), so the 12 candidates are the same ones
    every = one.synthesize(mug_cloud, "grasp the handle of the mug", 12, seed=1, top_up=False, **FAST)  # ranked
    best = many.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=1, top_up=False, **FAST)  # 4 of those
    assert len(best) == 4
    np.testing.assert_allclose(best.pose, every.pose[:4], atol=1e-5)
    np.testing.assert_allclose(best.scores["score"], every.scores["score"][:4], atol=1e-6)
    # without optimisation nothing is chosen: the diffusion's own grasps
    c = one.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=1, opt_iterations=0, diffusion_steps=10)
    d = many.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=1, opt_iterations=0, diffusion_steps=10)
    np.testing.assert_allclose(c.pose, d.pose, atol=1e-6)
    with pytest.raises(InputError, match="candidates_per_grasp"):
        one.synthesize(mug_cloud, "grasp the handle of the mug", 4, candidates_per_grasp=0)


def test_a_second_round_of_candidates_when_too_few_touch_the_part(pipe, mug_cloud):
    once = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 12, seed=1, candidates_per_grasp=1,
                           top_up=False, **FAST)
    assert (once.scores["contact_part"] != "handle").any() and "top_up" not in once.timings
    twice = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 12, seed=1, candidates_per_grasp=1, **FAST)
    assert "top_up" in twice.timings  # some of the first 12 missed the handle: 12 more were made
    # the best 12 of the 24, the first 12 among them: each rank scores at least as well as before
    assert np.all(twice.scores["score"] >= once.scores["score"] - 1e-9)
    assert not np.allclose(twice.pose, once.pose)  # and some of the second round made it
    assert (twice.scores["contact_part"] == "handle").sum() >= (once.scores["contact_part"] == "handle").sum()
    # enough on the body in the first round: no second one
    body = pipe.synthesize(mug_cloud, "hold the mug by its body", 2, seed=1, candidates_per_grasp=3, **FAST)
    assert (body.scores["contact_part"] == "body").all() and "top_up" not in body.timings
    with pytest.raises(InputError, match="top_up"):
        pipe.synthesize(mug_cloud, "grasp the handle of the mug", 3, top_up="no")


def test_the_dorsal_weight_keeps_the_back_of_the_hand_off(pipe, mug_cloud):
    args = (mug_cloud, "grasp the handle of the mug", 6)
    plain = pipe.synthesize(*args, seed=3, **FAST)
    assert np.allclose(pipe.synthesize(*args, seed=3, dorsal_weight=0.0, **FAST).pose, plain.pose)  # 0: off
    back = pipe.synthesize(*args, seed=3, dorsal_weight=300.0, **FAST)
    assert not np.allclose(back.pose, plain.pose)
    assert np.nanmean(back.scores["palmar_share"]) > np.nanmean(plain.scores["palmar_share"])
    for bad in (-1.0, float("nan"), 1e6, "much", True):
        with pytest.raises(InputError, match="dorsal_weight"):
            pipe.synthesize(*args, dorsal_weight=bad)


def test_follows_a_rigid_motion_of_the_cloud(pipe, mug_cloud):
    """A translated cloud gives hands translated by the same amount (same seed)."""
    shift = np.array([0.3, -0.2, 0.1])
    a = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=1, diffusion_steps=10, opt_iterations=0)
    b = pipe.synthesize(mug_cloud + shift, "grasp the handle of the mug", 4, seed=1, diffusion_steps=10,
                        opt_iterations=0)
    np.testing.assert_allclose(b.joints.mean(axis=(0, 1)) - a.joints.mean(axis=(0, 1)), shift, atol=2e-3)


def test_any_rotation_is_accepted(pipe, mug_cloud):
    rot = Rotation.from_euler("xyz", [40, -70, 120], degrees=True)
    cloud = rot.apply(mug_cloud)
    res = pipe.synthesize(cloud, "hold the mug by its body", 3, seed=0, **FAST)
    assert np.isfinite(res.vertices).all() and res.part == "body"
    assert np.linalg.norm(res.joints[:, 0] - cloud.mean(0), axis=1).max() < 0.3


def test_large_clouds_are_subsampled(pipe, mug_cloud):
    big = np.repeat(mug_cloud, 70, axis=0) + np.random.default_rng(0).normal(scale=1e-4, size=(70 * 3000, 3))
    res = pipe.synthesize(big, "grasp the handle of the mug", 2, seed=0, **FAST)
    assert len(res) == 2


@pytest.mark.parametrize("points, prompt, words", [
    (np.zeros((0, 3)), "grasp the handle of the mug", "empty"),
    (np.full((500, 3), np.nan), "grasp the handle of the mug", "NaN"),
    (np.random.default_rng(0).normal(size=(500, 2)), "grasp the handle of the mug", "(N, 3)"),
    (None, "", "prompt"),
    (None, "grasp the blade of the mug", "parts are: body, handle"),
    (None, "hello there", "names no"),
    (None, "x" * 5000, "long"),
])
def test_bad_input_raises_input_error(pipe, mug_cloud, points, prompt, words):
    pts = mug_cloud if points is None else points
    with pytest.raises(InputError, match=None) as err:
        pipe.synthesize(pts, prompt, 2, seed=0, **FAST)
    assert words.lower() in str(err.value).lower()


def test_bad_num_grasps(pipe, mug_cloud):
    with pytest.raises(InputError):
        pipe.synthesize(mug_cloud, "grasp the handle of the mug", 0)


def test_thread_safe_concurrent_calls(pipe, mug_cloud):
    out, errors = [], []

    def call(seed):
        try:
            out.append(pipe.synthesize(mug_cloud, "grasp the body of the mug", 2, seed=seed, **FAST))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=call, args=(s,)) for s in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(out) == 3


def test_to_dict_is_json_ready(pipe, mug_cloud):
    import json

    res = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 2, seed=0, **FAST)
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    g = d["grasps"][0]
    assert len(g["pose"]) == 48 and len(g["betas"]) == 10 and len(g["transl"]) == 3 and len(g["fingers"]) == 5
    assert len(g["wrist_pose"]["position"]) == 3 and len(g["wrist_pose"]["orientation_xyzw"]) == 4
    assert g["rank"] == 0 and "penetration_cm" in g["scores"]
    assert 0.0 <= g["scores"]["part_confidence"] <= 1.0
    assert g["gripper"]["part_confidence"] is None or 0.0 <= g["gripper"]["part_confidence"] <= 1.0


def test_part_confidence_follows_the_segmenter(pipe, mug_cloud):
    """The grasps' part confidence is the segmenter's probability of the named part where they touch:
    high for the handle of a mug it segments well, and what ``segment`` gives at the contact points."""
    from t2g_core.pipeline.scoring import contact_pairs

    res = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 4, seed=0, **FAST)
    prob = pipe.segment(res.points, "grasp the handle of the mug", seed=0).probability
    grasp_of, point_of = contact_pairs(res.vertices, res.points)
    want = np.array([prob[point_of[grasp_of == g]].mean() for g in range(len(res))])
    np.testing.assert_allclose(res.scores["part_confidence"], want, atol=0.05)
    on = res.scores["contact_part"] == "handle"
    assert on.any() and res.scores["part_confidence"][on].min() > 0.5
    ok = res.gripper.valid
    assert np.isfinite(res.gripper.part_confidence[ok]).all() and (res.gripper.part_confidence[ok] > 0.5).all()


def test_segment_returns_a_mask_per_point(pipe, mug_cloud):
    seg = pipe.segment(mug_cloud, "grasp the handle of the mug")
    assert seg.probability.shape == (len(mug_cloud),) and seg.mask.dtype == bool
    assert seg.part == "handle"


def test_a_larger_field_radius_keeps_the_hand_clearer_of_the_points(pipe, mug_cloud):
    from dataclasses import replace

    from scipy.spatial import cKDTree

    from t2g_core.pipeline import PipelineConfig, Text2Grasp

    def clearance(radius):
        wide = Text2Grasp(pipe.hand, pipe.generator, pipe.segnet, pipe.text_encoder,
                          replace(pipe.config, field_point_radius=radius, gripper=None))
        res = wide.synthesize(mug_cloud, "grasp the body of the mug", num_grasps=6, seed=0, diffusion_steps=10,
                              opt_iterations=60)
        d, _ = cKDTree(res.points).query(res.vertices.reshape(-1, 3))
        return np.mean(np.sort(d.reshape(len(res), -1), axis=1)[:, :20])  # each hand's 20 nearest vertices

    assert clearance(0.006) > clearance(0.0) + 0.001
    with pytest.raises(InputError, match="field_point_radius"):
        PipelineConfig(field_point_radius=-0.001)


def test_a_mug_as_wide_as_it_is_tall_is_grasped_by_its_handle_for_every_seed(pipe):
    """A mug of primitives whose two largest extents are close (8 cm body + handle, 9 cm tall), as
    a 20,000-point scan: the canonical frame of a 2,048-point subsample turned with the seed (a
    quarter of the seeds put every grasp on the body); the frame of the whole cloud does not."""
    import trimesh

    body = trimesh.creation.cylinder(radius=0.04, height=0.09, sections=64)
    handle = trimesh.creation.torus(major_radius=0.025, minor_radius=0.006, major_sections=48, minor_sections=16)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    handle.apply_translation([0.055, 0, 0])
    points, _ = trimesh.sample.sample_surface(trimesh.util.concatenate([body, handle]), 20000, seed=1)
    on_handle = []
    for seed in range(4):
        res = pipe.synthesize(points, "grasp the handle of the mug", 6, seed=seed)
        wrists = res.joints[:, 0]
        on_handle.append(float(np.mean(wrists[:, 0] > 0.0)))  # the handle is on +x
    assert min(on_handle) >= 0.5, on_handle


def test_the_hold_check_scores_and_ranks_every_grasp(pipe, mug_cloud):
    from t2g_core.pipeline.scoring import rank_key

    res = pipe.synthesize(mug_cloud, "grasp the handle of the mug", 3, seed=2, hold_check=True, **FAST)
    s = res.scores
    assert s["hold_cm"].shape == (3,) and np.all(s["hold_cm"] >= 0.0)
    np.testing.assert_allclose(s["score"], rank_key(s["on_part_share"], s["penetration_cm"], s["tip_distance_cm"],
                                                    s["hold_cm"], s["palmar_share"]))
    assert np.all((s["palmar_share"] >= 0.0) & (s["palmar_share"] <= 1.0))
    assert "hold" in res.timings
    assert "hold_cm" not in pipe.synthesize(mug_cloud, "grasp the handle of the mug", 3, seed=2, **FAST).scores
    with pytest.raises(InputError, match="gravity"):
        pipe.synthesize(mug_cloud, "grasp the handle of the mug", 3, hold_check=True, gravity=(0, 0, 0))
    with pytest.raises(InputError, match="hold_check"):
        pipe.synthesize(mug_cloud, "grasp the handle of the mug", 3, hold_check="yes")
