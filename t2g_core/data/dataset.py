"""Torch datasets over a split of a built dataset (layout: ``t2g_core.domain.schema``).

``GraspDataset`` (TextGraspDiff, CVAE): items are one view of an object
(2,048 points, + normals) with ``grasps_per_cloud`` of its grasps and one
prompt per grasp naming the grasp's contact part. ``PartSegDataset``
(TextSegNet): one view of an object, a prompt naming one of its parts and the
per-point mask of that part.

Views (``ViewOptions``): an optional uniformly random SO(3) rotation of the
object with its grasps rotated consistently (``views.rotate_grasps``), an
optional single-view partial cloud (hidden point removal from a random
viewpoint), resampled to ``num_points``. Partial views can also show the
object lying in a stable resting pose on a table, seen from above with the
points touching the table hidden (``rest_pose_prob``), and a depth camera's
artefacts: uneven density, small holes, missing patches and depth noise
along the viewing rays (``density_jitter``, ``holes``, ``patch_prob``,
``depth_noise``). Every cloud is then centred at the
centroid of its observed points and the grasps are expressed in that centred
frame (``transl`` shifted by minus the centroid): at inference the offset is
added back (``t2g_core.models.inference``).

Randomness is a function of (seed, epoch, item index), so it is the same with
any number of DataLoader workers or processes, and after a resume.
"""
from __future__ import annotations

import json
from functools import cached_property, lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np
import torch
from torch.utils.data import Dataset

from t2g_core.domain import taxonomy
from t2g_core.geometry import views
from t2g_core.models.canonical import canonical_rotation
from t2g_core.domain.npz_io import load_npz
from t2g_core.domain.schema import GRASP_DIM, SLICES, SPLIT_ARRAYS
from t2g_core.errors import InputError
from t2g_core.data.view_options import HOLE_RADIUS, MIN_KEPT, PATCH_RADIUS, TABLE_CLEARANCE, ViewOptions


def read_manifest(data_dir: str | Path) -> dict:
    """The dataset's ``manifest.json`` (empty dict when absent)."""
    path = Path(data_dir) / "manifest.json"
    return json.loads(path.read_text()) if path.is_file() else {}


class SplitData:
    """The arrays of one ``{split}.npz`` (see ``schema.SPLIT_ARRAYS``), loaded without pickles."""

    def __init__(self, arrays: dict[str, np.ndarray], name: str = ""):
        missing = [k for k in SPLIT_ARRAYS if k not in arrays]
        if missing:
            raise InputError(f"split {name!r} lacks arrays {missing}; rebuild it with `t2g data build`")
        self.name = name
        self.a = arrays
        if arrays["g_vec"].ndim != 2 or arrays["g_vec"].shape[1] != GRASP_DIM:
            raise InputError(f"split {name!r}: g_vec must be (G, {GRASP_DIM}), got {arrays['g_vec'].shape}")

    @classmethod
    def load(cls, data_dir: str | Path, split: str) -> "SplitData":
        path = Path(data_dir) / f"{split}.npz"
        if not path.is_file():
            raise InputError(f"no split file {path}; build a dataset with `t2g data build --out {data_dir}`")
        return cls(load_npz(path), split)

    @property
    def num_objects(self) -> int:
        return len(self.a["obj_ids"])

    @property
    def num_grasps(self) -> int:
        return len(self.a["g_vec"])

    def part_name(self, obj: int, part: int) -> str:
        return str(self.a["obj_part_names"][obj][part])

    def vocabulary(self) -> dict[str, list[str]]:
        """category -> part names present in this split, in taxonomy order."""
        found: dict[str, set[str]] = {}
        for cat, names in zip(self.a["obj_category"], self.a["obj_part_names"]):
            found.setdefault(str(cat), set()).update(str(n) for n in names if str(n))
        out = {}
        for cat, parts in sorted(found.items()):
            known = taxonomy.CATEGORY_BY_KEY[cat].parts if cat in taxonomy.CATEGORY_BY_KEY else ()
            out[cat] = sorted(parts, key=lambda p: (known.index(p) if p in known else len(known), p))
        return out

    def hand_names(self) -> list[str]:
        return sorted({str(h) for h in self.a["g_hand"]})

    @cached_property
    def grasps_by_object(self) -> list[np.ndarray]:
        """Per object, the indices of its grasps."""
        order = np.argsort(self.a["g_obj"], kind="stable")
        bounds = np.searchsorted(self.a["g_obj"][order], np.arange(self.num_objects + 1))
        return [order[bounds[i] : bounds[i + 1]] for i in range(self.num_objects)]


def rest_root_joints(hand_names: np.ndarray, betas: np.ndarray) -> np.ndarray:
    """Rest root joint (G, 3) m of each grasp's hand for its betas (zero pose and transl).

    Computed in float64: float32 sums round differently with the batch size
    and the kernels a process picks, so the same grasp would get a root joint
    that depends on which others it was computed with.
    """
    from t2g_core.hand import load_hand

    out = np.zeros((len(betas), 3), dtype=np.float64)
    for name in sorted(set(str(h) for h in hand_names)):
        sel = np.flatnonzero(np.asarray(hand_names) == name)
        hand = load_hand(name).double()
        for chunk in np.array_split(sel, max(1, len(sel) // 4096)):
            out[chunk] = hand.rest_root_joint(torch.as_tensor(betas[chunk], dtype=torch.float64)).numpy()
    return out


def sample_text(category: str, part: str, opts: ViewOptions, rng: np.random.Generator) -> str:
    """A training prompt for (category, part) in the style of ``opts``."""
    personalised = opts.text_style == "personalised" or (
        opts.text_style == "mixed" and rng.random() < opts.personalised_ratio
    )
    if not personalised:
        prompt = taxonomy.template_prompt(category, part)
    elif opts.prompt_pool == 0:
        from t2g_core.text.paraphrase import sample_prompt

        prompt = sample_prompt(category, part, style="personalised", rng=rng)
    else:
        pool = _phrasings(category, part, opts.prompt_pool)
        prompt = pool[int(rng.integers(len(pool)))]
    if opts.text_augment and rng.random() < opts.text_augment:
        from t2g_core.text.augment import rewrites

        options = rewrites(prompt, category, part)
        prompt = options[int(rng.integers(len(options)))]
    return prompt


@lru_cache(maxsize=None)
def _phrasings(category: str, part: str, n: int) -> tuple[str, ...]:
    """A fixed set of ``n`` train-split phrasings of (category, part)."""
    from t2g_core.text.paraphrase import paraphrases

    return tuple(paraphrases(category, part, split="train", n=n, seed=0))


class View(NamedTuple):
    """One drawn view: indices (n,) into the stored points, the rotation (3, 3) to apply, the
    centroid (3,) of the observed points after rotation (and noise), and offsets (n, 3) m
    to add to the rotated points (depth noise; zeros when off)."""

    idx: np.ndarray
    rot: np.ndarray
    centroid: np.ndarray
    offsets: np.ndarray


def draw_sensor_view(
    points: np.ndarray, opts: ViewOptions, rng: np.random.Generator, normals: np.ndarray | None = None,
    rest_poses: tuple[np.ndarray, np.ndarray] | None = None,
) -> View:
    """One view of an object's stored surface points (P, 3) m (normals (P, 3) shape its density).

    The view's points are ``points[v.idx] @ v.rot.T + v.offsets``. rest_poses:
    ``views.stable_rest_rotations(points)`` when already known (computed when
    needed otherwise). With every artefact off the rng draws only the base view.
    """
    base = np.eye(3)  # object -> scene frame (the table's when resting)
    offsets = None
    if rng.random() < opts.partial_prob:
        resting = bool(opts.rest_pose_prob) and rng.random() < opts.rest_pose_prob
        if resting:
            base = views.random_rest_rotation(*(rest_poses or views.stable_rest_rotations(points)), rng)
        scene = points @ base.T
        viewpoint = views.random_viewpoint(scene, rng, elevation=(15.0, 75.0) if resting else None)
        visible = views.hidden_point_removal(scene, viewpoint, opts.hpr_exponent)
        keep = np.ones(len(visible), dtype=bool)
        if resting:
            keep &= ~views.table_contact(scene[visible], TABLE_CLEARANCE)
        if opts.density_jitter:
            nrm = None if normals is None else normals[visible] @ base.T
            keep &= views.uneven_density_mask(scene[visible], viewpoint, rng, opts.density_jitter, nrm)
        if opts.holes:
            keep &= views.hole_mask(scene[visible], rng, int(rng.integers(0, opts.holes + 1)), HOLE_RADIUS)
        if opts.patch_prob and rng.random() < opts.patch_prob:
            keep &= views.hole_mask(scene[visible], rng, 1, PATCH_RADIUS)
        if keep.sum() >= MIN_KEPT * len(visible):
            visible = visible[keep]
        if opts.depth_noise:
            offsets = views.depth_noise(scene[visible], viewpoint, rng, opts.depth_noise)  # scene frame
    else:
        visible = np.arange(len(points))
    pick = views.resample_indices(len(visible), opts.num_points, rng)
    turn = views.random_rotation(rng) if opts.rotate else np.eye(3)
    rot = turn @ base
    if offsets is None:
        offsets = np.zeros((len(visible), 3))
    offsets = offsets @ turn.T
    centroid = (points[visible] @ rot.T + offsets).mean(0)
    return View(visible[pick], rot, centroid, offsets[pick])


def draw_view(
    points: np.ndarray, opts: ViewOptions, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One view of an object's stored surface points (P, 3), without its depth noise
    (``draw_sensor_view`` has it): -> (indices (n,) into the points, rotation (3, 3)
    to apply, centroid (3,) of the observed points after rotation)."""
    v = draw_sensor_view(points, opts, rng)
    return v.idx, v.rot, v.centroid


class _ViewDataset(Dataset):
    """Shared view drawing; subclasses list their items."""

    def __init__(self, split: SplitData, opts: ViewOptions, seed: int):
        self.split, self.opts, self.seed, self.epoch = split, opts, int(seed), 0
        self._rest_poses: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # per object, computed once

    def set_epoch(self, epoch: int) -> None:
        """Choose the randomness of ``epoch`` (call before iterating it)."""
        self.epoch = int(epoch)

    def _rng(self, index: int) -> np.random.Generator:
        return np.random.default_rng([self.seed, self.epoch, int(index)])

    def _view(self, obj: int, rng: np.random.Generator) -> tuple[dict, np.ndarray, np.ndarray, np.ndarray]:
        pts = self.split.a["obj_points"][obj].astype(np.float64)
        normals = self.split.a["obj_normals"][obj].astype(np.float64)
        rest = None
        if self.opts.rest_pose_prob:
            if obj not in self._rest_poses:
                self._rest_poses[obj] = views.stable_rest_rotations(pts)
            rest = self._rest_poses[obj]
        idx, rot, c, offsets = draw_sensor_view(pts, self.opts, rng, normals, rest)
        view = {
            "points": torch.from_numpy((pts[idx] @ rot.T + offsets - c).astype(np.float32)),
            "normals": torch.from_numpy((normals[idx] @ rot.T).astype(np.float32)),
        }
        return view, idx, rot, c


class GraspDataset(_ViewDataset):
    """Items: {points (n, 3), normals (n, 3), grasps (G, 66) float32, prompts [G]} (centred frame).

    Each epoch groups every grasp exactly once into items of ``grasps_per_cloud``
    grasps of one object (an object's last group is topped up with its other
    grasps). root_joints: (G, 3) rest root joint per grasp; computed from the
    hand models when None and rotations are on. canonical: each view and its
    grasps are turned into the view's canonical frame (``models.canonical``),
    as models with ``canonical_frame`` see them.
    """

    def __init__(
        self,
        split: SplitData,
        opts: ViewOptions,
        *,
        grasps_per_cloud: int = 4,
        seed: int = 0,
        root_joints: np.ndarray | None = None,
        canonical: bool = False,
    ):
        super().__init__(split, opts, seed)
        self.canonical = canonical
        if split.num_grasps == 0:
            raise InputError(f"split {split.name!r} has no grasps")
        if grasps_per_cloud < 1:
            raise InputError("grasps_per_cloud must be >= 1")
        self.grasps_per_cloud = grasps_per_cloud
        if root_joints is None and (opts.rotate or canonical):
            root_joints = rest_root_joints(split.a["g_hand"], split.a["g_vec"][:, SLICES["betas"]])
        self.root_joints = None if root_joints is None else np.asarray(root_joints, dtype=np.float64)
        self.set_epoch(0)

    def set_epoch(self, epoch: int) -> None:
        super().set_epoch(epoch)
        rng = np.random.default_rng([self.seed, self.epoch, 1 << 30])
        k, groups = self.grasps_per_cloud, []
        for ids in self.split.grasps_by_object:
            if len(ids) == 0:
                continue
            ids = rng.permutation(ids)
            short = (-len(ids)) % k
            if short:
                ids = np.concatenate([ids, rng.choice(ids, size=short, replace=len(ids) < short)])
            groups.extend(ids.reshape(-1, k))
        self.groups = [groups[i] for i in rng.permutation(len(groups))]

    def __len__(self) -> int:
        return len(self.groups)

    def __getitem__(self, index: int) -> dict:
        rng = self._rng(index)
        gids = self.groups[index]
        a = self.split.a
        obj = int(a["g_obj"][gids[0]])
        view, _, rot, c = self._view(obj, rng)
        g = a["g_vec"][gids].astype(np.float64)
        if self.opts.rotate:
            g = views.rotate_grasps(g, rot, self.root_joints[gids])
        g = views.translate_grasps(g, -c)
        if self.canonical:
            to_canon = canonical_rotation(view["points"].numpy())
            view["points"] = view["points"] @ torch.from_numpy(to_canon.T.astype(np.float32))
            view["normals"] = view["normals"] @ torch.from_numpy(to_canon.T.astype(np.float32))
            g = views.rotate_grasps(g, to_canon, self.root_joints[gids])
        cat = str(a["obj_category"][obj])
        view["grasps"] = torch.from_numpy(g.astype(np.float32))
        parts = [self.split.part_name(obj, int(a["g_part"][i])) for i in gids]
        # One phrasing per named part of the item: grasps with the same (cloud, prompt) share one
        # fused condition, so the fusion runs per part, not per grasp.
        phrasing = {part: sample_text(cat, part, self.opts, rng) for part in dict.fromkeys(parts)}
        view["prompts"] = [phrasing[part] for part in parts]
        return view

    def stats_vectors(self) -> np.ndarray:
        """All grasp vectors (G, 66), each under one random rotation when rotations are on (in its
        object's canonical frame when canonical): the distribution the model sees, for the
        normalisation statistics."""
        g = self.split.a["g_vec"].astype(np.float64)
        if self.canonical:
            pts = self.split.a["obj_points"].astype(np.float64)  # (O, P, 3)
            centre = pts.mean(1)
            rot = np.stack([canonical_rotation(p - c) for p, c in zip(pts, centre)])
            obj = self.split.a["g_obj"]
            g[:, SLICES["transl"]] -= centre[obj]
            return views.rotate_grasps(g, rot[obj], self.root_joints)
        if not self.opts.rotate:
            return g
        rng = np.random.default_rng([self.seed, 1 << 31])
        return views.rotate_grasps(g, views.random_rotations(len(g), rng), self.root_joints)


class PartSegDataset(_ViewDataset):
    """Items: {points (n, 3), normals (n, 3), prompt, mask (n,) bool of the named part} (centred frame).

    One item per (object, part) with labelled points.
    """

    def __init__(self, split: SplitData, opts: ViewOptions, *, seed: int = 0):
        super().__init__(split, opts, seed)
        labels = split.a["obj_labels"]
        self.items = [
            (o, p)
            for o in range(split.num_objects)
            for p in range(len(split.a["obj_part_names"][o]))
            if split.part_name(o, p) and np.any(labels[o] == p)
        ]
        if not self.items:
            raise InputError(f"split {split.name!r} has no labelled parts")

    def __len__(self) -> int:
        return len(self.items)

    def __getitem__(self, index: int) -> dict:
        rng = self._rng(index)
        obj, part = self.items[index]
        view, idx, _, _ = self._view(obj, rng)
        cat = str(self.split.a["obj_category"][obj])
        view["prompt"] = sample_text(cat, self.split.part_name(obj, part), self.opts, rng)
        view["mask"] = torch.from_numpy(self.split.a["obj_labels"][obj][idx] == part)
        return view


def collate_grasps(items: list[dict]) -> dict:
    """Batch of ``GraspDataset`` items: points/normals (C, n, 3), grasps (B, 66), prompts [B],
    cloud_index (B,) long: the cloud of each grasp."""
    counts = [len(it["prompts"]) for it in items]
    return {
        "points": torch.stack([it["points"] for it in items]),
        "normals": torch.stack([it["normals"] for it in items]),
        "grasps": torch.cat([it["grasps"] for it in items]),
        "prompts": [p for it in items for p in it["prompts"]],
        "cloud_index": torch.repeat_interleave(torch.arange(len(items)), torch.tensor(counts)),
    }


def collate_parts(items: list[dict]) -> dict:
    """Batch of ``PartSegDataset`` items: points/normals (B, n, 3), masks (B, n) bool, prompts [B]."""
    return {
        "points": torch.stack([it["points"] for it in items]),
        "normals": torch.stack([it["normals"] for it in items]),
        "masks": torch.stack([it["mask"] for it in items]),
        "prompts": [it["prompt"] for it in items],
    }
