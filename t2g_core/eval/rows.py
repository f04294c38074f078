"""The rows of ``t2g eval`` (the paper's tables 1 and 2 plus generalisation) and how each row's grasps are made."""
from __future__ import annotations

from dataclasses import dataclass

from t2g_core.domain.name_lists import split_names
from t2g_core.errors import InputError
from t2g_core.optim.contact_opt import OPT_MODES

GENERATORS = ("diffusion", "diffusion_add", "vae")
PROMPT_STYLES = ("template", "heldout", "free")
VIEWS = ("canonical", "rotated", "partial")


@dataclass(frozen=True)
class RowSpec:
    """How one row's grasps are made.

    source: "gt" (the dataset's own grasps) or "model" (``Text2Grasp.synthesize``).
    split: the dataset split whose objects are evaluated ("test" or "unseen").
    generator: the pipeline's generator (``GENERATORS``); opt_mode: its
    contact optimisation (``t2g_core.optim.contact_opt.OPT_MODES``); prompts: "template", the bank's "heldout"
    paraphrases (``t2g_core.text.paraphrase``) or the hand-written "free" phrasings
    (``t2g_core.eval.free_prompts``: words neither the parser nor the bank was made from);
    view: the input cloud, "canonical"
    (sampled from the mesh in the object frame), "rotated" (the same cloud
    under a random rotation; grasps are mapped back) or "partial" (one
    camera's visible points). canonical_prompts: the pipeline hands the networks the template
    prompt of the parsed category and part (its default); False gives them the row's own words,
    which measures how well the networks themselves follow other phrasings.
    Metrics always use the full mesh in the object frame.
    """

    source: str = "model"
    split: str = "test"
    generator: str = "diffusion"
    opt_mode: str = "finger_part"
    prompts: str = "template"
    view: str = "canonical"
    canonical_prompts: bool = True

    def __post_init__(self) -> None:
        for name, value, allowed in (("source", self.source, ("gt", "model")), ("split", self.split, ("test", "unseen")),
                                     ("generator", self.generator, GENERATORS), ("opt_mode", self.opt_mode, OPT_MODES),
                                     ("prompts", self.prompts, PROMPT_STYLES), ("view", self.view, VIEWS)):
            if value not in allowed:
                raise ValueError(f"RowSpec.{name} must be one of {allowed}, got {value!r}")


ROW_SPECS: dict[str, RowSpec] = {
    "Test_GT": RowSpec(source="gt"),
    "Ours_template": RowSpec(),
    "Ours_personalised": RowSpec(prompts="free"),
    "Ours_personalised_raw": RowSpec(prompts="free", canonical_prompts=False),
    "Base_VAE": RowSpec(generator="vae", opt_mode="none"),
    "Base_diffusion": RowSpec(opt_mode="none"),
    "Add_fusion": RowSpec(generator="diffusion_add", opt_mode="none"),
    "Opt_global": RowSpec(opt_mode="global"),
    "Opt_finger": RowSpec(opt_mode="finger"),
    "Opt_finger_part": RowSpec(opt_mode="finger_part"),
    "Ours_unseen": RowSpec(split="unseen"),
    "Ours_rotated": RowSpec(view="rotated"),
    "Ours_partial": RowSpec(view="partial"),
}
ROWS: tuple[str, ...] = tuple(ROW_SPECS)

# The markdown layout: (title, rows) per table, as in the paper (GT / baselines / ours; ablations).
TABLES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Table 1: comparison with the ground truth and the baselines",
     ("Test_GT", "Base_VAE", "Base_diffusion", "Ours_template", "Ours_personalised", "Ours_personalised_raw")),
    ("Table 2: ablations (fusion; contact optimisation)",
     ("Add_fusion", "Base_diffusion", "Opt_global", "Opt_finger", "Opt_finger_part")),
    ("Generalisation (unseen categories, rotated and partial clouds)",
     ("Ours_template", "Ours_unseen", "Ours_rotated", "Ours_partial")),
)


def parse_rows(text: str | None) -> tuple[str, ...]:
    """Row names from a comma-separated list (None or "" means all), in ``ROWS`` order."""
    if not text:
        return ROWS
    wanted = split_names(text)
    unknown = [r for r in wanted if r not in ROW_SPECS]
    if unknown or not wanted:
        raise InputError(f"unknown rows {unknown}; choose among {', '.join(ROWS)}")
    return tuple(r for r in ROWS if r in wanted)
