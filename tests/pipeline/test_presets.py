"""Settings presets (fast by default, paper on request), per-call overrides, sampler checks and the device guard."""
from dataclasses import replace

import numpy as np
import pytest
import torch

from t2g_core import InputError
from t2g_core.pipeline import PipelineConfig, Text2Grasp
from t2g_core.pipeline.device import check_device, describe_device
from t2g_core.pipeline.presets import FAST, PAPER, PRESETS, get_preset, parse_presets

PROMPT = "grasp the handle of the mug"


def test_the_default_config_is_the_fast_preset_and_paper_is_the_papers_procedure():
    assert PipelineConfig() == PipelineConfig().for_preset("fast")
    paper = PipelineConfig().for_preset("paper")
    assert (paper.diffusion_steps, paper.eta, paper.optim.iterations, paper.optim.tolerance) == (None, 1.0, 200, 0.0)
    assert paper.candidates_per_grasp == 2 and paper.optim.mode == "finger_part"
    fast = PipelineConfig()
    assert fast.eta == 0.0 and fast.diffusion_steps < 100 and fast.optim.tolerance > 0
    assert fast.optim.iterations < paper.optim.iterations and fast.candidates_per_grasp == 2
    # a shorter budget takes larger steps: each grasp can still travel as far as with paper's
    assert fast.optim.lr_pose * fast.optim.iterations >= 0.8 * paper.optim.lr_pose * paper.optim.iterations
    # the paper's energy has neither the closure nor the others term; fast adds both
    assert (paper.optim.w_closure, paper.optim.w_others) == (0.0, 0.0)
    assert fast.optim.w_closure > 0 and fast.optim.w_others == FAST.opt_others > 0
    # the other fields stay the config's
    custom = replace(PipelineConfig(), field_points=1000).for_preset(PAPER)
    assert custom.field_points == 1000 and custom.diffusion_steps is None
    assert set(PRESETS) == {"fast", "paper"} and PRESETS["fast"] is FAST


def test_preset_names_are_checked():
    assert get_preset("paper") is PAPER
    assert parse_presets(" fast, paper,fast") == ("fast", "paper")
    with pytest.raises(InputError, match="fast, paper"):
        get_preset("turbo")
    with pytest.raises(InputError, match="turbo"):
        parse_presets("fast,turbo")
    with pytest.raises(InputError):
        parse_presets(" , ")


def test_a_call_with_a_preset_uses_its_sampler(pipe, mug_cloud):
    """Without optimisation the sampler alone decides: preset="paper" is DDPM over all T steps."""
    paper = pipe.synthesize(mug_cloud, PROMPT, 3, seed=4, opt_iterations=0, preset="paper")
    ddpm = pipe.synthesize(mug_cloud, PROMPT, 3, seed=4, opt_iterations=0, diffusion_steps=100, eta=1.0)
    fast = pipe.synthesize(mug_cloud, PROMPT, 3, seed=4, opt_iterations=0)
    ddim = pipe.synthesize(mug_cloud, PROMPT, 3, seed=4, opt_iterations=0, preset="fast")
    np.testing.assert_array_equal(paper.pose, ddpm.pose)
    np.testing.assert_array_equal(fast.pose, ddim.pose)
    assert not np.allclose(paper.pose, fast.pose, atol=1e-3)


def test_a_pipeline_loaded_with_a_preset_keeps_it(checkpoints):
    pipe = Text2Grasp.from_pretrained(str(checkpoints), preset="paper")
    assert pipe.config == PipelineConfig().for_preset("paper")


@pytest.mark.parametrize("kwargs, match", [
    (dict(preset="quick"), "preset"), (dict(diffusion_steps=0), "from 1 to 100"),
    (dict(diffusion_steps=101), "from 1 to 100"), (dict(eta=2.0), "eta"), (dict(opt_iterations=-1), "opt_iterations"),
    (dict(guidance=-0.5), "guidance"), (dict(guidance=float("nan")), "guidance"),
])
def test_bad_settings_are_input_errors(pipe, mug_cloud, kwargs, match):
    with pytest.raises(InputError, match=match):
        pipe.synthesize(mug_cloud, PROMPT, 2, seed=0, **kwargs)


def test_guidance_per_call_changes_the_sampled_grasps(pipe, mug_cloud):
    run = dict(seed=0, opt_mode="none")
    default = pipe.synthesize(mug_cloud, PROMPT, 3, **run)  # the checkpoint's own guidance
    same = pipe.synthesize(mug_cloud, PROMPT, 3, guidance=pipe.generator.cfg.guidance, **run)
    other = pipe.synthesize(mug_cloud, PROMPT, 3, guidance=pipe.generator.cfg.guidance + 1.0, **run)
    np.testing.assert_array_equal(default.transl, same.transl)
    assert not np.allclose(default.transl, other.transl)


def test_devices_are_checked_up_front():
    assert check_device("cpu") == "cpu"
    assert describe_device("cpu")["device"] == "cpu" and describe_device("cpu")["torch_threads"] >= 1
    with pytest.raises(InputError, match="'cpu', 'cuda'"):
        check_device("tpu")
    if not torch.cuda.is_available():
        with pytest.raises(InputError, match="CUDA is not available"):
            check_device("cuda")
        with pytest.raises(InputError, match="CUDA is not available"):
            Text2Grasp.from_pretrained(device="cuda")


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")
def test_the_same_code_runs_on_cuda(checkpoints, mug_cloud):
    gpu = Text2Grasp.from_pretrained(str(checkpoints), device="cuda")
    res = gpu.synthesize(mug_cloud, PROMPT, 4, seed=1, opt_iterations=20)
    assert len(res) == 4 and np.isfinite(res.pose).all() and np.isfinite(res.vertices).all()
    assert describe_device("cuda")["name"]


@pytest.mark.parametrize("seed", [-1, 1.5, "7", True, 2**63])
def test_a_bad_seed_is_an_input_error(pipe, mug_cloud, seed):
    with pytest.raises(InputError, match="seed must be an integer from 0 to 2\\*\\*63 - 1"):
        pipe.synthesize(mug_cloud, PROMPT, 2, seed=seed)
    with pytest.raises(InputError, match="seed must be"):
        pipe.segment(mug_cloud, PROMPT, seed=seed)


def test_a_numpy_integer_seed_is_the_same_seed(pipe, mug_cloud):
    a = pipe.synthesize(mug_cloud, PROMPT, 2, seed=np.int64(3), opt_mode="none")
    b = pipe.synthesize(mug_cloud, PROMPT, 2, seed=3, opt_mode="none")
    np.testing.assert_array_equal(a.pose, b.pose)
