"""Running models on a user's cloud: input frame, determinism, finger thresholding, bad input."""
import numpy as np
import pytest
import torch
from scipy.spatial.transform import Rotation

from t2g_core.geometry.views import rotate_grasps
from t2g_core.errors import InputError
from t2g_core.hand import load_hand
from t2g_core.models.inference import generate_grasps, segment_part
from t2g_core.models.text_encoder import load_text_encoder

PROMPT = "Grasp the handle of the mug"


@pytest.fixture(scope="module")
def encoder():
    return load_text_encoder("minilm")


@pytest.fixture(scope="module")
def cloud():
    return np.random.default_rng(0).normal(scale=0.05, size=(500, 3))


@pytest.fixture(scope="module")
def hand():
    return load_hand("openhand")


@pytest.mark.parametrize("kind", ["diffusion", "vae"])
def test_grasps_are_in_the_input_frame_and_deterministic(kind, encoder, cloud, hand, tiny_model):
    model = tiny_model(kind).eval()
    a = generate_grasps(model, encoder, cloud, PROMPT, 6, seed=3, steps=5, hand=hand)
    assert a.shape == (6, 66) and a.dtype == np.float32
    assert set(np.unique(a[:, 61:66])) <= {0.0, 1.0}
    np.testing.assert_array_equal(a, generate_grasps(model, encoder, cloud, PROMPT, 6, seed=3, steps=5, hand=hand))
    assert not np.array_equal(a, generate_grasps(model, encoder, cloud, PROMPT, 6, seed=4, steps=5, hand=hand))
    offset = np.array([1.0, -2.0, 0.5])
    b = generate_grasps(model, encoder, cloud + offset, PROMPT, 6, seed=3, steps=5, hand=hand)
    np.testing.assert_allclose(b[:, 58:61] - a[:, 58:61], np.broadcast_to(offset, (6, 3)), atol=1e-4)
    np.testing.assert_allclose(b[:, :58], a[:, :58], atol=1e-4)


def test_guidance_defaults_to_the_models_and_changes_the_grasps(encoder, cloud, hand, tiny_model):
    model = tiny_model("diffusion").eval()
    assert model.cfg.guidance == 1.0
    run = dict(seed=3, steps=5, hand=hand)
    plain = generate_grasps(model, encoder, cloud, PROMPT, 6, **run)
    np.testing.assert_array_equal(plain, generate_grasps(model, encoder, cloud, PROMPT, 6, guidance=1.0, **run))
    guided = generate_grasps(model, encoder, cloud, PROMPT, 6, guidance=3.0, **run)
    assert guided.shape == (6, 66) and not np.allclose(guided[:, :61], plain[:, :61])
    model.cfg.guidance = 3.0  # a checkpoint's config sets the default (the factory makes a new model)
    np.testing.assert_array_equal(guided, generate_grasps(model, encoder, cloud, PROMPT, 6, **run))


@pytest.mark.parametrize("kind", ["diffusion", "vae"])
def test_a_canonical_frame_model_turns_its_grasps_with_the_cloud(kind, encoder, hand, tiny_model):
    rng = np.random.default_rng(1)
    x = rng.normal(size=(400, 3)) * [0.08, 0.03, 0.012]
    x = x + 6.0 * x**2  # skewed along every axis: one canonical pose
    model = tiny_model(kind).eval()
    assert model.cfg.canonical_frame
    a = generate_grasps(model, encoder, x, PROMPT, 4, seed=2, steps=5, hand=hand)
    rot = Rotation.random(random_state=7).as_matrix()
    b = generate_grasps(model, encoder, x @ rot.T, PROMPT, 4, seed=2, steps=5, hand=hand)
    betas = a[:, 48:58]
    with torch.no_grad():
        root = hand(torch.zeros(4, 48), torch.as_tensor(betas)).joints[:, 0].double().numpy()
    np.testing.assert_allclose(b, rotate_grasps(a.astype(np.float64), rot, root), atol=2e-4)
    with pytest.raises(ValueError, match="hand"):
        generate_grasps(model, encoder, x, PROMPT, 2, seed=2, steps=5)


def test_segment_part_gives_a_probability_per_input_point(encoder, cloud, tiny_model):
    model = tiny_model("segnet").eval()
    prob = segment_part(model, encoder, cloud, PROMPT, seed=0)
    assert prob.shape == (500,) and (prob >= 0).all() and (prob <= 1).all()


def test_bad_clouds_and_mismatched_encoders_are_input_errors(encoder, cloud, tiny_model):
    model = tiny_model("diffusion").eval()
    for bad in (np.zeros((10, 2)), np.full((10, 3), np.nan), np.zeros((0, 3))):
        with pytest.raises(InputError):
            generate_grasps(model, encoder, bad, PROMPT, 2)
    with pytest.raises(InputError):
        generate_grasps(model, encoder, cloud, PROMPT, 0)
    model.cfg.condition.text_dim = 512
    with pytest.raises(InputError, match="text encoder"):
        generate_grasps(model, encoder, cloud, PROMPT, 2)


def _spy_axes(model):
    """Record the ``axes`` the segmenter's forward is given (the model itself runs unchanged)."""
    seen, forward = [], model.forward

    def spy(*args, axes=None, **kwargs):
        seen.append(axes)
        return forward(*args, axes=axes, **kwargs)

    model.forward = spy
    return seen


def test_the_segmenter_sees_every_subsample_in_the_frame_of_the_whole_cloud(encoder, tiny_model):
    from t2g_core.models.canonical import principal_axes
    from t2g_core.models.inference import segment_parts

    model = tiny_model("segnet").eval()
    assert model.cfg.canonical_frame
    big = np.random.default_rng(1).normal(size=(5000, 3)) * np.array([0.05, 0.048, 0.02])  # two close variances
    seen = _spy_axes(model)
    for seed in range(3):  # 64-point subsamples: each its own frame, were it computed from them
        segment_parts(model, encoder, big, [PROMPT, "Grasp the body of the mug"], seed=seed)
    whole = principal_axes(torch.as_tensor(big - big.mean(0), dtype=torch.float32)[None])[0]
    for axes in seen:
        assert axes.shape == (2, 3, 3)
        torch.testing.assert_close(axes[0], whole)
        torch.testing.assert_close(axes[1], whole)
    # a subsample the caller drew, in the frame of the cloud it came from
    seen.clear()
    segment_part(model, encoder, big[:300], PROMPT, seed=0, frame_points=big)
    torch.testing.assert_close(seen[0][0], whole)
