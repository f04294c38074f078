"""Presets of ``t2g eval``: how many objects and grasps, and which rows."""
from __future__ import annotations

from dataclasses import asdict, dataclass, replace

from t2g_core.domain.name_lists import check_categories
from t2g_core.errors import InputError, choose
from t2g_core.eval.rows import ROWS
from t2g_core.models.diffusion.sampler import check_guidance
from t2g_core.pipeline.text2grasp import check_dorsal_weight


@dataclass(frozen=True)
class EvalPreset:
    """What one evaluation covers.

    max_objects / max_unseen_objects: test / unseen objects evaluated (None:
    all), picked round-robin over categories. categories: only the objects of
    these categories (taxonomy keys; None: all). grasps_per_object: grasps made
    per object, the prompts cycling over its parts. rows: the rows computed.
    diffusion_steps / opt_iterations: None keeps the pipeline's defaults
    (T = 100, 200 iterations); guidance: None keeps the diffusion checkpoint's;
    candidates_per_grasp: None keeps the settings preset's. hold_check: the pipeline's hold check
    on (``PipelineConfig.hold_check``; gravity along the canonical frame's -z, as the SD test's).
    top_up: the pipeline's second round of candidates (None keeps ``PipelineConfig.top_up``).
    dorsal_weight: the optimiser's term keeping the back of the hand off the object (None keeps the
    settings preset's, 0; ``Text2Grasp.synthesize``'s ``dorsal_weight``).
    input_points: points sampled from each mesh
    as the input cloud. picture_objects: objects shown in the picture.
    data_dir: the dataset folder read when neither ``--data`` nor
    ``$T2G_DATA`` names one (relative to the working directory).
    data_build: the build preset (``t2g_core.data.presets``) that makes
    ``data_dir`` when it holds no dataset yet; None: it must be built first.
    """

    name: str
    max_objects: int | None = None
    max_unseen_objects: int | None = None
    categories: tuple[str, ...] | None = None
    grasps_per_object: int = 20
    rows: tuple[str, ...] = ROWS
    diffusion_steps: int | None = None
    opt_iterations: int | None = None
    guidance: float | None = None
    candidates_per_grasp: int | None = None
    hold_check: bool = False
    top_up: bool | None = None
    dorsal_weight: float | None = None
    input_points: int = 2048
    picture_objects: int = 4
    data_dir: str = "data_cache/default"
    data_build: str | None = None

    def __post_init__(self) -> None:
        for name in ("max_objects", "max_unseen_objects", "diffusion_steps", "opt_iterations",
                     "candidates_per_grasp"):
            value = getattr(self, name)
            if value is not None and value < (0 if name == "opt_iterations" else 1):
                raise InputError(f"{name} must be positive (or unset), got {value}")
        if self.guidance is not None:
            check_guidance(self.guidance)
        if self.dorsal_weight is not None:
            check_dorsal_weight(self.dorsal_weight)
        if self.categories is not None:
            object.__setattr__(self, "categories", check_categories(self.categories))
        if self.grasps_per_object < 1 or self.input_points < 100 or self.picture_objects < 0:
            raise InputError("grasps_per_object must be >= 1, input_points >= 100 and picture_objects >= 0")

    def with_overrides(self, **changes) -> "EvalPreset":
        """A copy with the non-None ``changes`` applied."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def to_json(self) -> dict:
        return asdict(self)


PRESETS: dict[str, EvalPreset] = {
    # Every row on two test objects and one unseen object, 6 grasps each, default pipeline
    # settings (SD simulation and optimisation dominate its time). Runs on a fresh clone: the
    # tiny build (four categories) is made on first use.
    "quick": EvalPreset("quick", max_objects=2, max_unseen_objects=1, grasps_per_object=6, picture_objects=2,
                        data_dir="data_cache/tiny", data_build="tiny"),
    # The whole table: every test and unseen object, 20 grasps each (the paper's protocol).
    "full": EvalPreset("full"),
}


def get_preset(name: str) -> EvalPreset:
    """The preset called ``name``; InputError naming the choices otherwise."""
    return choose(PRESETS, name, "eval preset")
