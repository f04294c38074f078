"""``run_eval``: every requested row of the evaluation, from a built dataset and trained checkpoints.

Per row and object: the input view (canonical, rotated or partial cloud), one
``Text2Grasp.synthesize`` call per part of the object (the prompts cycle over
the parts, so each part gets its share of the grasps), grasps mapped back to
the canonical frame, then every metric against the full labelled mesh (one
``ObjectCache`` for the whole run, so each mesh is processed once). Rows with
the same recipe (``Opt_finger_part`` is ``Ours_template``) are computed once.
``split`` picks the objects of the rows that read the test split ("val" to
tune settings on, "test" to report); ``settings`` runs every model row once
per pipeline settings preset (``pipeline.presets``): with one preset the rows
keep their names, with several each is named ``ROW@preset``.
"""
from __future__ import annotations

import time
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from t2g_core import metrics
from t2g_core.data.dataset import read_manifest
from t2g_core.domain.schema import SLICES
from t2g_core.errors import InputError
from t2g_core.eval import requests
from t2g_core.eval.measure import SKIPPABLE, PerGrasp, measure, null_row, row_of
from t2g_core.eval.objects import EvalObject, load_objects, resolve_data_dir
from t2g_core.eval.presets import EvalPreset, get_preset
from t2g_core.eval.rows import ROW_SPECS, ROWS, RowSpec
from t2g_core.hand import load_hand
from t2g_core.models.checkpoint import trained_on
from t2g_core.pipeline.checkpoints import checkpoint_dir, checkpoint_path
from t2g_core.pipeline.presets import SettingsPreset
from t2g_core.pipeline.presets import get_preset as get_settings
from t2g_core.pipeline.scoring import palmar_mask

# Splits whose objects the test-split rows may read: "val" to choose settings on, "test" to report.
EVAL_SPLITS = ("test", "val")
# Gravity of the SD test in the canonical frame (metrics.simulation); a view rotates it with its points.
DOWN = np.array([0.0, 0.0, -1.0])

# Rows shown in the picture, one column each.
PICTURE_ROWS = ("Test_GT", "Base_diffusion", "Ours_template")


@dataclass
class Example:
    """One grasp for the picture: hand vertices (V, 3) m in the canonical frame, hand faces (F, 3),
    the part its prompt named and the part the contact labeller says it holds (None: no contact)."""

    vertices: np.ndarray
    faces: np.ndarray
    part: str
    held: str | None


@dataclass
class EvalResult:
    """rows: row name -> ``metrics.ROW_KEYS`` dict; meta: provenance, notes, timing;
    objects: the test objects evaluated; examples: row -> obj_id -> ``Example``."""

    preset: str
    rows: dict[str, dict]
    meta: dict
    objects: list[EvalObject] = field(default_factory=list)
    examples: dict[str, dict[str, Example]] = field(default_factory=dict)

    def to_json(self) -> dict:
        """The JSON of ``t2g eval``: {"preset", "rows", "meta"}."""
        return {"preset": self.preset, "rows": self.rows, "meta": self.meta}


class _Pipelines:
    """Text2Grasp pipelines loaded on first use, one per generator; None for an absent optional one."""

    def __init__(self, folder: Path, hand: str, mano_path: str | None) -> None:
        self.folder, self.hand, self.mano_path = folder, hand, mano_path
        self._loaded: dict[str, object] = {}

    def get(self, generator: str):
        if generator not in self._loaded:
            from t2g_core.pipeline import Text2Grasp

            optional = generator == "diffusion_add"
            if checkpoint_path(generator, self.folder, required=not optional) is None:
                self._loaded[generator] = None
            else:
                self._loaded[generator] = Text2Grasp.from_pretrained(
                    str(self.folder), hand=self.hand, mano_path=self.mano_path, generator=generator)
        return self._loaded[generator]

    def provenance(self) -> dict:
        return {g: {k: p.meta.get(k) for k in ("dataset_hash", "dataset_build_key", "epoch", "hand", "metrics")}
                for g, p in self._loaded.items() if p is not None}


def run_eval(
    data_dir: str | Path | None = None,
    *,
    preset: str | EvalPreset = "quick",
    rows: tuple[str, ...] | None = None,
    checkpoints: str | Path | None = None,
    seed: int = 0,
    hand: str = "openhand",
    mano_path: str | None = None,
    progress: bool = True,
    split: str = "test",
    settings: tuple[str | SettingsPreset, ...] = ("fast",),
    skip: tuple[str, ...] = (),
) -> EvalResult:
    """Compute the evaluation table.

    data_dir: a folder built by ``t2g data build`` (default: ``$T2G_DATA`` or
    ``data_cache/default``). preset: "quick", "full" or an ``EvalPreset``.
    rows: row names (``ROWS``; default: the preset's). checkpoints: folder of
    the trained models (default: ``$T2G_CHECKPOINT_DIR`` or the shipped ones).
    Metrics are in cm / cm^3 / percent (see ``t2g_core.metrics``). split: "test" or "val", the
    objects of the test-split rows. settings: pipeline presets ("fast", "paper") of the model rows.
    skip: metrics left out (``measure.SKIPPABLE``: "sd", "gripper"; their columns are null), for
    quick tuning loops on val.
    """
    unknown_skip = sorted(set(skip) - set(SKIPPABLE))
    if unknown_skip:
        raise InputError(f"cannot skip {unknown_skip}; skippable metrics: {', '.join(SKIPPABLE)}")
    skip = frozenset(skip)
    if split not in EVAL_SPLITS:
        raise InputError(f"split must be one of {', '.join(EVAL_SPLITS)}, got {split!r}")
    presets = {p.name: p for p in map(get_settings, settings)}
    settings = tuple(presets)
    if not settings:
        raise InputError("name at least one settings preset")
    start = time.perf_counter()
    data = resolve_data_dir(data_dir)
    cfg = get_preset(preset) if isinstance(preset, str) else preset
    wanted = tuple(r for r in ROWS if r in (rows or cfg.rows))
    unknown = sorted(set(rows or ()) - set(ROWS))
    if unknown or not wanted:
        raise InputError(f"unknown rows {unknown}; choose among {', '.join(ROWS)}")
    limits = {"test": cfg.max_objects, "unseen": cfg.max_unseen_objects}
    splits = {s: load_objects(data, split if s == "test" else s, limits[s], cfg.categories)
              for s in sorted({ROW_SPECS[r].split for r in wanted})}
    needs_models = any(ROW_SPECS[r].source == "model" for r in wanted)
    folder = checkpoint_dir(checkpoints) if needs_models else None
    pipes = _Pipelines(folder, hand, mano_path) if needs_models else None

    # (row name, its spec, the settings preset of a model row: None for the ground truth)
    jobs = [(n, ROW_SPECS[n], None) if ROW_SPECS[n].source == "gt" else
            (n if len(settings) == 1 else f"{n}@{s}", ROW_SPECS[n], s)
            for n in wanted for s in (settings if ROW_SPECS[n].source == "model" else (None,))]
    first_of: dict[tuple[RowSpec, str | None], str] = {}
    for name, spec, preset_name in jobs:
        first_of.setdefault((spec, preset_name), name)
    pictured = {f"{n}@{settings[0]}": n for n in wanted} if len(settings) > 1 else {}  # the picture's rows
    result_rows: dict[str, dict] = {}
    notes: dict[str, str] = {}
    meta_rows: dict[str, dict] = {}
    examples: dict[str, dict[str, Example]] = {}
    picture_ids = {o.obj_id for o in splits.get("test", [])[: cfg.picture_objects]}
    units = sum(len(splits[spec.split]) for spec, _ in first_of)
    bar = tqdm(total=units, desc="t2g eval", unit="object", disable=not progress)
    with metrics.ObjectCache() as cache:
        for name, spec, preset_name in jobs:
            first = first_of[(spec, preset_name)]
            if first != name:  # same recipe as an earlier row: same numbers
                result_rows[name], meta_rows[name] = dict(result_rows[first]), {"same_as": first}
                examples[name] = examples.get(first, {})
                continue
            bar.set_postfix_str(name)
            objects = splits[spec.split]
            row_start = time.perf_counter()
            if spec.source == "gt":
                per, info, shown = _gt_row(objects, cfg, picture_ids, cache, bar, mano_path, skip)
            else:
                pipe = pipes.get(spec.generator)
                if pipe is None:
                    result_rows[name] = null_row()
                    notes[name] = (f"no {spec.generator} checkpoint in {folder}; train one with `t2g train "
                                   f"diffusion --set condition.fusion.kind=add` and save it as diffusion_add.pt")
                    bar.update(len(objects))
                    continue
                per, info, shown = _model_row(pipe, spec, presets[preset_name], objects, cfg, seed, picture_ids,
                                              cache, bar, skip)
            if not objects:
                read = split if spec.split == "test" else spec.split  # the split the test rows read
                of = f" of the categories {', '.join(cfg.categories)}" if cfg.categories else ""
                notes[name] = f"the {read} split of {data} has no objects{of}"
            result_rows[name] = row_of(per, info.get("grasps_requested"))
            examples[name] = shown
            if name in pictured:
                examples[pictured[name]] = shown
            meta_rows[name] = dict(info, wall_s=round(time.perf_counter() - row_start, 2))
            if preset_name is not None:
                meta_rows[name]["settings"] = preset_name
    bar.close()
    manifest = read_manifest(data)
    elsewhere = [g for g, m in (pipes.provenance() if pipes else {}).items() if trained_on(m, manifest) is False]
    if elsewhere:
        notes["checkpoints"] = (f"models {sorted(elsewhere)} were trained on another dataset than {data}: "
                                "make sure its test objects were not in their training set")
    meta = {
        "data": {"dir": str(data), "hash": manifest.get("hash"), "preset": manifest.get("preset")},
        "checkpoints": None if folder is None else {"dir": str(folder), "models": pipes.provenance()},
        "preset_config": cfg.to_json(),
        "split": split,
        "skipped": sorted(skip),
        "settings": {s: presets[s].to_json() for s in settings},
        "seed": int(seed),
        "hand": hand,
        "objects": {s: [o.obj_id for o in objs] for s, objs in splits.items()},
        "rows": meta_rows,
        "notes": notes,
        "wall_s": round(time.perf_counter() - start, 2),
        "torch_threads": torch.get_num_threads(),
    }
    return EvalResult(cfg.name, result_rows, meta, splits.get("test", []), examples)


def _picture_part(obj: EvalObject, position: int) -> int:
    """The part shown for the ``position``-th pictured object (varies over objects)."""
    return position % len(obj.part_names)


def _picture_index(targets: np.ndarray, part: int) -> int:
    """The first grasp aimed at ``part`` (the best ranked for model rows), else the first grasp."""
    hits = np.flatnonzero(targets == part)
    return int(hits[0]) if len(hits) else 0


def _gt_row(objects, cfg: EvalPreset, picture_ids, cache, bar, mano_path,
            skip: frozenset[str]) -> tuple[PerGrasp | None, dict, dict]:
    """The dataset's own grasps: up to ``grasps_per_object`` per object, cycling over its parts; the
    target part is the part each grasp was labelled with."""
    per, shown, hands = [], {}, {}
    for position, obj in enumerate(objects):
        sel = requests.gt_selection(obj, cfg.grasps_per_object)
        if len(sel):
            if obj.gt_hand not in hands:
                loaded = load_hand(obj.gt_hand, mano_path=mano_path)
                hands[obj.gt_hand] = (loaded, palmar_mask(loaded))
            hand, palmar = hands[obj.gt_hand]
            vec = torch.as_tensor(obj.gt_vec[sel], dtype=torch.float32)
            with torch.no_grad():
                out = hand(vec[:, SLICES["pose"]], vec[:, SLICES["betas"]], vec[:, SLICES["transl"]])
            verts, joints = out.vertices.double().numpy(), out.joints.double().numpy()
            m = measure(verts, hand.faces_np, joints, obj.gt_part[sel], obj, cache, palmar, skip)
            per.append(m)
            if obj.obj_id in picture_ids:
                i = _picture_index(m.target_parts, _picture_part(obj, position))
                shown[obj.obj_id] = _example(obj, verts[i], hand.faces_np, m, i)
        bar.update(1)
    return (PerGrasp.concat(per) if per else None), {}, shown


def _model_row(pipe, spec: RowSpec, settings: SettingsPreset, objects, cfg: EvalPreset, seed: int, picture_ids,
               cache, bar, skip: frozenset[str]):
    """Grasps from the pipeline (settings preset ``settings``) for every object of the row; failed requests
    are listed, not fatal."""
    per, shown, failed, asked, wanted = [], {}, [], 0, 0
    stages: dict[str, float] = defaultdict(float)
    palmar = pipe.palmar
    for position, obj in enumerate(objects):
        view = requests.input_view(obj, spec.view, spec.split, seed, cfg.input_points)
        verts, joints, targets, faces = [], [], [], None
        for part, count in enumerate(requests.part_counts(len(obj.part_names), cfg.grasps_per_object)):
            if count == 0:
                continue
            prompt = requests.prompt_for(obj, part, spec.prompts, seed, spec.split)
            asked, wanted = asked + 1, wanted + int(count)
            try:
                res = pipe.synthesize(view.points, prompt, int(count),
                                      requests.request_seed(obj, part, seed, spec.split), opt_mode=spec.opt_mode,
                                      opt_iterations=cfg.opt_iterations, diffusion_steps=cfg.diffusion_steps,
                                      guidance=cfg.guidance, candidates_per_grasp=cfg.candidates_per_grasp,
                                      canonical_prompt=spec.canonical_prompts, preset=settings,
                                      hold_check=cfg.hold_check, gravity=view.rotation @ DOWN,
                                      top_up=cfg.top_up, dorsal_weight=cfg.dorsal_weight)
            except InputError as exc:  # e.g. the segmenter finds no such part on this cloud
                failed.append({"object": obj.obj_id, "prompt": prompt, "grasps": int(count), "error": str(exc)})
                continue
            for k, v in res.timings.items():
                stages[k] += float(v)
            verts.append(view.to_canonical(res.vertices))
            joints.append(view.to_canonical(res.joints))
            targets.append(np.full(len(res), part))
            faces = res.faces
        if verts:
            verts_all, targets_all = np.concatenate(verts), np.concatenate(targets)
            m = measure(verts_all, faces, np.concatenate(joints), targets_all, obj, cache, palmar, skip)
            per.append(m)
            if obj.obj_id in picture_ids:
                i = _picture_index(targets_all, _picture_part(obj, position))
                shown[obj.obj_id] = _example(obj, verts_all[i], faces, m, i)
        bar.update(1)
    info = {"requests": asked, "grasps_requested": wanted, "failed_requests": failed,
            "stage_s": {k: round(v, 3) for k, v in stages.items()}}
    return (PerGrasp.concat(per) if per else None), info, shown


def _example(obj: EvalObject, vertices: np.ndarray, faces: np.ndarray, m: PerGrasp, i: int) -> Example:
    held = int(m.pred_parts[i])
    return Example(vertices, faces, obj.part_names[int(m.target_parts[i])],
                   None if held < 0 else obj.part_names[held])
