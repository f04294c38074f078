"""A request's settings reach synthesize as the preset plus the settings that override it, and the gripper."""
import pytest

from msg_adapters.grasp_request import RequestOptions
from t2g_core.errors import InputError
from t2g_core.gripper import GripperConfig
from t2g_core.pipeline import PipelineConfig


def test_defaults_ask_for_the_fast_preset_and_the_default_gripper():
    assert RequestOptions().pipeline_settings == {"preset": "fast", "gripper": GripperConfig()}


def test_set_values_override_the_preset():
    opts = RequestOptions(preset="paper", diffusion_steps=20, opt_iterations=0, candidates_per_grasp=1,
                          hold_check=True, gravity=(0.0, 1.0, 0.0))
    assert opts.pipeline_settings == {"preset": "paper", "diffusion_steps": 20, "opt_iterations": 0,
                                      "candidates_per_grasp": 1, "hold_check": True, "gravity": (0.0, 1.0, 0.0),
                                      "gripper": GripperConfig()}
    assert RequestOptions(preset="paper").pipeline_settings == {"preset": "paper", "gripper": GripperConfig()}
    assert RequestOptions(top_up=False).pipeline_settings["top_up"] is False
    assert RequestOptions(dorsal_weight=30.0).pipeline_settings["dorsal_weight"] == 30.0


def test_the_gripper_settings_make_the_gripper():
    opts = RequestOptions(gripper_max_width=0.14, gripper_finger_depth=0.06, gripper_palm_offset=0.05,
                          gripper_min_part_confidence=0.0)
    assert opts.pipeline_settings["gripper"] == GripperConfig(max_width=0.14, finger_depth=0.06, palm_offset=0.05,
                                                              min_part_confidence=0.0)
    with pytest.raises(InputError, match="palm_offset"):  # fingers shorter than the palm's distance
        RequestOptions(gripper_finger_depth=0.02).pipeline_settings


def test_the_request_presets_are_the_pipelines():
    for name in ("fast", "paper"):
        PipelineConfig().for_preset(RequestOptions(preset=name).preset)  # a known preset: no error
