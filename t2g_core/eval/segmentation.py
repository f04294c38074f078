"""``t2g eval --segmentation``: TextSegNet's mean IoU of the named part on a split of a built dataset.

``TARGETS`` holds the mean IoU each condition should reach; the tables
print it beside the measured one.

For every object of the split (up to ``max_per_category`` per category)
and every condition (``CONDITIONS``), one view of the object's stored
labelled surface points (``obj_points`` / ``obj_labels``, canonical frame,
metres) is drawn with ``dataset.draw_view`` as in training, from an rng that
is a function of (seed, split, object, view), so runs repeat exactly and
``template`` and ``heldout`` see the same cloud. A phrased condition
(``heldout``) draws ``phrasings`` prompts per (object, part), each one sample
(one by default; more give a steadier mean: a few words the model misreads
otherwise decide it). All prompts of the object are segmented in one batched
``segment_parts`` call; a point is predicted on the part when its probability
is >= ``THRESHOLD``.

Which points the IoU counts: the distinct input points of the view (the
model's point count of them, fewer for a partial cloud). There are never
more of them than the network's point count, so the network sees every one
of them and the IoU is over exactly the points the model saw. An (object,
part) whose part has no labelled point in the view (e.g. hidden in a partial
cloud) is skipped and counted in ``skipped``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from t2g_core.domain import taxonomy
from t2g_core.data.dataset import SplitData, ViewOptions, draw_view
from t2g_core.domain.schema import SPLITS
from t2g_core.errors import InputError
from t2g_core.models.inference import segment_parts
from t2g_core.text.paraphrase import sample_prompt

THRESHOLD = 0.5  # probability from which a point is predicted on the named part


@dataclass(frozen=True)
class Condition:
    """One evaluation condition: prompt style ("template" or "heldout"), the view (full or partial
    cloud, canonical or randomly rotated), and ``view_tag``: conditions with the same tag see the same cloud."""

    prompts: str
    partial: bool
    rotate: bool
    view_tag: int


CONDITIONS: dict[str, Condition] = {
    "template": Condition("template", partial=False, rotate=False, view_tag=0),
    "heldout": Condition("heldout", partial=False, rotate=False, view_tag=0),
    "partial": Condition("template", partial=True, rotate=False, view_tag=1),
    "rotated": Condition("template", partial=False, rotate=True, view_tag=2),
}
# The product's segmentation targets (mean IoU); None: no target.
TARGETS: dict[str, float | None] = {"template": 0.90, "heldout": 0.85, "partial": 0.85, "rotated": None}
_PROMPT_TAG, _SEED_TAG = 10, 11


def mask_iou(pred: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """IoU (P,) of boolean masks pred, truth (P, N) row by row; 1 where both rows are empty."""
    pred, truth = np.asarray(pred, bool), np.asarray(truth, bool)
    if pred.shape != truth.shape or pred.ndim != 2:
        raise ValueError(f"pred and truth must be (P, N) of one shape, got {pred.shape} and {truth.shape}")
    inter = (pred & truth).sum(1)
    union = (pred | truth).sum(1)
    return np.where(union > 0, inter / np.maximum(union, 1), 1.0)


def first_per_category(categories: np.ndarray, limit: int | None,
                       only: tuple[str, ...] | None = None) -> np.ndarray:
    """Indices (sorted) of the first ``limit`` objects of each category (None: all); with ``only``, of
    those categories alone."""
    cats = np.asarray(categories).astype(str)
    if limit is not None and limit < 1:
        raise InputError(f"objects per category must be >= 1, got {limit}")
    keep = [np.flatnonzero(cats == c)[:limit] for c in dict.fromkeys(cats.tolist()) if not only or c in only]
    return np.sort(np.concatenate(keep)) if keep else np.zeros(0, np.int64)


def _rng(seed: int, split: str, obj: int, *tags: int) -> np.random.Generator:
    split_tag = SPLITS.index(split) if split in SPLITS else len(SPLITS)
    return np.random.default_rng([int(seed), split_tag, int(obj), *tags])


def _prompt(category: str, part: str, style: str, rng: np.random.Generator) -> str:
    if style == "template":
        return taxonomy.template_prompt(category, part)
    return sample_prompt(category, part, style="heldout", rng=rng)


def _summary(values: list[float]) -> dict:
    if not values:
        return {"mean_iou": None, "std_iou": None, "n": 0}
    v = np.asarray(values, dtype=np.float64)
    return {"mean_iou": float(v.mean()), "std_iou": float(v.std()), "n": int(len(v))}


def evaluate_segmentation(
    model,
    text_encoder,
    split: SplitData,
    *,
    conditions: tuple[str, ...] = tuple(CONDITIONS),
    max_per_category: int | None = None,
    categories: tuple[str, ...] | None = None,
    seed: int = 0,
    phrasings: int = 1,
    progress: bool = True,
) -> dict:
    """Mean IoU of the named part per condition for a TextSegNet (``model``, ``text_encoder``) on ``split``.

    conditions: names in ``CONDITIONS``. max_per_category: the first N
    objects of each category (None: all); categories: only these categories' objects (None: all); phrasings:
    prompts per (object, part) of a phrased condition (the first is the one of ``phrasings=1``). Returns plain data:
    ``{"split", "seed", "threshold", "iou_points", "phrasings", "objects": [obj_id],
    "conditions": {COND: {"mean_iou", "std_iou", "n", "skipped", "target"}},
    "per_category": {CATEGORY: {COND: {"mean_iou", "std_iou", "n"}}},
    "per_part": {CATEGORY: {PART: {COND: {"mean_iou", "std_iou", "n"}}}}}``
    (std over the (object, part) samples, ddof 0; mean and std None when n is 0).
    """
    unknown = [c for c in conditions if c not in CONDITIONS]
    if unknown or not conditions:
        raise InputError(f"unknown conditions {unknown}; choose among {', '.join(CONDITIONS)}")
    if phrasings < 1:
        raise InputError(f"phrasings must be >= 1, got {phrasings}")
    a = split.a
    chosen = first_per_category(a["obj_category"], max_per_category, categories)
    num_points = int(model.cfg.condition.num_points)
    views = {c: ViewOptions(num_points=num_points, rotate=CONDITIONS[c].rotate,
                            partial_prob=1.0 if CONDITIONS[c].partial else 0.0) for c in conditions}
    ious: dict[str, list[float]] = {c: [] for c in conditions}
    by_cat: dict[str, dict[str, list[float]]] = {}
    by_part: dict[str, dict[str, dict[str, list[float]]]] = {}
    skipped = dict.fromkeys(conditions, 0)
    for o in tqdm(chosen.tolist(), desc="t2g eval --segmentation", unit="object", disable=not progress):
        category = str(a["obj_category"][o])
        pts = np.asarray(a["obj_points"][o], np.float64)  # (P, 3) canonical, m
        labels = np.asarray(a["obj_labels"][o], np.int64)  # (P,)
        names = [str(n) for n in a["obj_part_names"][o]]
        parts = [k for k, n in enumerate(names) if n]
        cat_lists = by_cat.setdefault(category, {c: [] for c in conditions})
        for cond in conditions:
            spec = CONDITIONS[cond]
            idx, rot, _ = draw_view(pts, views[cond], _rng(seed, split.name, o, spec.view_tag))
            idx = np.unique(idx)  # distinct points: a partial view repeats some to fill num_points
            truth = labels[idx][None, :] == np.asarray(parts)[:, None]  # (K, n)
            present = truth.any(1)
            skipped[cond] += int((~present).sum())
            if not present.any():
                continue
            per_part = 1 if spec.prompts == "template" else phrasings
            keep = [p for p, ok in zip(parts, present) if ok for _ in range(per_part)]
            rngs = {p: _rng(seed, split.name, o, _PROMPT_TAG, p) for p in set(keep)}
            prompts = [_prompt(category, names[p], spec.prompts, rngs[p]) for p in keep]
            run_seed = int(_rng(seed, split.name, o, _SEED_TAG, spec.view_tag).integers(2**31))
            prob = segment_parts(model, text_encoder, pts[idx] @ rot.T, prompts, seed=run_seed)  # (k, n)
            iou = mask_iou(prob >= THRESHOLD, np.repeat(truth[present], per_part, 0)).tolist()
            ious[cond] += iou
            cat_lists[cond] += iou
            part_lists = by_part.setdefault(category, {})
            for p, value in zip(keep, iou):
                part_lists.setdefault(names[p], {c: [] for c in conditions})[cond].append(value)
    return {
        "split": split.name,
        "seed": int(seed),
        "threshold": THRESHOLD,
        "iou_points": "distinct input points of each view (all of them reach the network)",
        "phrasings": int(phrasings),
        "objects": [str(a["obj_ids"][o]) for o in chosen],
        "conditions": {c: dict(_summary(ious[c]), skipped=skipped[c], target=TARGETS[c]) for c in conditions},
        "per_category": {cat: {c: _summary(v) for c, v in lists.items()} for cat, lists in by_cat.items()},
        "per_part": {cat: {part: {c: _summary(v) for c, v in lists.items()} for part, lists in sorted(parts.items())}
                     for cat, parts in by_part.items()},
    }


def load_segnet(checkpoints=None, device: str = "cpu"):
    """(TextSegNet in eval mode, its text encoder, checkpoint meta) from a checkpoint folder
    (default: ``$T2G_CHECKPOINT_DIR`` or the shipped ones)."""
    from t2g_core.models.checkpoint import load_checkpoint
    from t2g_core.models.text_encoder import load_text_encoder
    from t2g_core.pipeline.checkpoints import checkpoint_path

    path = checkpoint_path("segnet", checkpoints)
    model, meta = load_checkpoint(path, device)
    if getattr(model, "kind", None) != "segnet":
        raise InputError(f"{path} holds a {getattr(model, 'kind', '?')} model, not a TextSegNet")
    return model, load_text_encoder(model.cfg.condition.text_encoder, device=device), dict(meta, path=str(path))


def markdown(result: dict) -> str:
    """The report of an ``evaluate_segmentation`` result (plus the CLI's ``meta``, if any) as markdown."""
    conds = result["conditions"]
    meta = result.get("meta", {})
    out = [f"# t2g eval --segmentation (TextSegNet, {result['split']} split)", ""]
    data = meta.get("data", {})
    if data:
        out += [f"Data: `{data.get('dir')}` (hash {str(data.get('hash'))[:12]}); {len(result['objects'])} objects"
                f" ({meta.get('max_per_category') or 'all'} per category); seed {result['seed']}; "
                f"{meta.get('wall_s')} s.", ""]
    out += ["IoU of the named part (probability >= "
            f"{result['threshold']}) over the {result['iou_points']}; "
            f"{result.get('phrasings', 1)} held-out phrasing(s) per (object, part).", "",
            "| condition | mean IoU | std | n | skipped | target |", "|---|---:|---:|---:|---:|---:|"]
    for name, r in conds.items():
        target = "-" if r["target"] is None else f">= {r['target']:.2f}"
        out.append(f"| {name} | {_num(r['mean_iou'])} | {_num(r['std_iou'])} | {r['n']} | {r['skipped']} | "
                   f"{target} |")
    out += ["", "## Mean IoU per category", "",
            "| category | " + " | ".join(conds) + " |", "|---|" + "---:|" * len(conds)]
    for cat, per in result["per_category"].items():
        out.append(f"| {cat} | " + " | ".join(_num(per[c]["mean_iou"]) for c in conds) + " |")
    out += ["", "## Mean IoU per part", "",
            "| category | part | " + " | ".join(conds) + " |", "|---|---|" + "---:|" * len(conds)]
    for cat, parts in result.get("per_part", {}).items():
        for part, per in parts.items():
            out.append(f"| {cat} | {part} | " + " | ".join(_num(per[c]["mean_iou"]) for c in conds) + " |")
    notes = meta.get("notes") or {}
    if notes:
        out += ["", "Notes:", ""] + [f"- {k}: {v}" for k, v in notes.items()]
    return "\n".join(out + [""])


def _num(value: float | None) -> str:
    return "-" if value is None else f"{value:.3f}"
