"""Named settings of the pipeline's sampler and optimiser: ``fast`` (the default) and ``paper``.

``paper`` is the paper's procedure: the DDPM sampler over all T = 100 steps
and 200 contact-optimisation iterations for every grasp. ``fast`` samples the
same trained model with a few deterministic DDIM steps, stops each grasp's
optimisation once its energy no longer falls and adds two terms to the
optimiser's energy: force closure (opposed contacts hold better) and the skin
kept off the object's other parts (a short part between two others, such as a
bottle's neck, is then held by more than the fingertips); its settings were
chosen on the validation split (NOTES.md gives both presets' measured cost and
quality).
Both make ``candidates_per_grasp`` grasps per grasp returned and keep the best.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

from t2g_core.domain.name_lists import split_names
from t2g_core.errors import InputError, choose


@dataclass(frozen=True)
class SettingsPreset:
    """One named setting of the generator and the optimiser.

    diffusion_steps: reverse-diffusion network calls (None: the model's T);
    eta: 0 deterministic DDIM, 1 DDPM (``models.diffusion.sampler``);
    opt_iterations: the optimiser's step budget per grasp; opt_tolerance: a
    grasp stops when its energy fell by less than this share over
    ``opt_window`` iterations (0: the whole budget); opt_lr_scale: the
    optimiser's learning rates are the paper's times this (Adamax moves each
    parameter by about its rate per iteration, so a shorter budget needs
    larger steps to travel as far); opt_closure: the weight of the
    optimiser's force-closure term (``OptimConfig.w_closure``; 0: the paper's
    energy, without it); opt_others: the weight of its term keeping the skin
    off the object's other parts (``OptimConfig.w_others``; 0: without it);
    candidates_per_grasp: grasps made, optimised and scored per grasp returned.
    """

    name: str
    diffusion_steps: int | None
    eta: float
    opt_iterations: int
    opt_tolerance: float
    opt_window: int
    opt_lr_scale: float
    opt_closure: float
    candidates_per_grasp: int
    opt_others: float = 0.0

    def to_json(self) -> dict:
        return asdict(self)


FAST = SettingsPreset("fast", diffusion_steps=10, eta=0.0, opt_iterations=60, opt_tolerance=0.01, opt_window=10,
                      opt_lr_scale=3.0, opt_closure=0.5, candidates_per_grasp=2, opt_others=60.0)
PAPER = SettingsPreset("paper", diffusion_steps=None, eta=1.0, opt_iterations=200, opt_tolerance=0.0,
                       opt_window=10, opt_lr_scale=1.0, opt_closure=0.0, candidates_per_grasp=2)
PRESETS: dict[str, SettingsPreset] = {p.name: p for p in (FAST, PAPER)}


def get_preset(name: str | SettingsPreset) -> SettingsPreset:
    """The preset called ``name`` (a preset passes through); InputError naming the choices otherwise."""
    return name if isinstance(name, SettingsPreset) else choose(PRESETS, name, "settings preset")


def parse_presets(text: str) -> tuple[str, ...]:
    """Preset names from a comma-separated list ("fast,paper"), each checked, in the order given."""
    names = split_names(text)
    if not names:
        raise InputError(f"name at least one settings preset ({', '.join(PRESETS)})")
    return tuple(get_preset(n).name for n in names)
