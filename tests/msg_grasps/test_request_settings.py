"""A request's settings reach synthesize as the preset plus the settings that override it."""
from msg_adapters.grasp_request import RequestOptions
from t2g_core.pipeline import PipelineConfig


def test_defaults_ask_for_the_fast_preset_and_nothing_else():
    assert RequestOptions().pipeline_settings == {"preset": "fast"}


def test_set_values_override_the_preset():
    opts = RequestOptions(preset="paper", diffusion_steps=20, opt_iterations=0, candidates_per_grasp=1)
    assert opts.pipeline_settings == {"preset": "paper", "diffusion_steps": 20, "opt_iterations": 0,
                                      "candidates_per_grasp": 1}
    assert RequestOptions(preset="paper").pipeline_settings == {"preset": "paper"}


def test_the_request_presets_are_the_pipelines():
    for name in ("fast", "paper"):
        PipelineConfig().for_preset(RequestOptions(preset=name).preset)  # a known preset: no error
