"""Ground-truth grasps of one object: sample, optimise, filter, keep up to a quota per part.

For every part, hands of the types that suit it (``part_shape``) start
from approaches aimed at that part (``init``), all parts of the object in one
batch; the optimiser (``optimise``) refines them; the filters (``filters``)
keep the good ones, lowest final energy first, until each part has
``grasps_per_part`` (the slow simulation stops there, or after
``SIM_BUDGET`` times that many simulations). Rounds repeat for parts still
short of grasps and within their simulation budget. Diversity comes from the random approaches,
rolls, grasp types and hand shapes.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from t2g_core.data.grasps.filters import STAGES, FilterLimits, finger_mask, judge
from t2g_core.data.grasps.init import PartSamples, batch_spec, initial_states
from t2g_core.metrics.mass import object_mass_kg
from t2g_core.data.grasps.optimise import HandState, SearchConfig, mano_parameters, optimise
from t2g_core.data.grasps.part_shape import part_shape, suitable_types
from t2g_core.data.grasps.scene import HandKit, object_scene
from t2g_core.data.grasps.types import GRASP_TYPES, GraspType
from t2g_core.domain.schema import GRASP_DIM, SLICES
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.sampling import sample_surface
from t2g_core.metrics import ObjectCache

DENSE_SAMPLES = 20000  # surface samples for part fields and approaches
INSIDE_POINTS = 2048  # object points for the hand-inside-object term
MIN_ROUND = 8  # fewest hands per part in a make-up round
SIM_BUDGET = 2.0  # simulations per part, in units of grasps_per_part (the slowest test)


@dataclass
class ObjectGrasps:
    """Kept grasps of one object (G of them) and what it took.

    vec: (G, 66) float32 grasp vectors; part: (G,) label by the contact
    labeller; intended: (G,) part aimed at; types: (G,) type names; joints:
    (G, 21, 3) m; pd_cm, sd_cm, palmar: (G,) quality (palmar: share of the contact on the
    palmar side); counts: per part index, the number of candidates and survivors of each
    filter stage; mass_kg: the object's mass in the filter's simulation.
    """

    vec: np.ndarray
    part: np.ndarray
    intended: np.ndarray
    types: np.ndarray
    joints: np.ndarray
    pd_cm: np.ndarray
    sd_cm: np.ndarray
    palmar: np.ndarray
    counts: dict[int, dict[str, int]] = field(default_factory=dict)
    mass_kg: float = float("nan")


def part_samples(mesh: PartMesh, rng: np.random.Generator
                 ) -> tuple[list[PartSamples], np.ndarray, np.ndarray, np.ndarray]:
    """Dense samples and shape of every part, plus all dense points, normals and labels."""
    dense = sample_surface(mesh, DENSE_SAMPLES, seed=int(rng.integers(2**31)))
    spacing = float(np.sqrt(mesh.to_trimesh().area / DENSE_SAMPLES))
    out = []
    for p in range(len(mesh.part_names)):
        m = dense.labels == p
        shape = part_shape(dense.points[m], dense.points, spacing)
        out.append(PartSamples(dense.points[m], dense.normals[m], shape))
    return out, dense.points, dense.normals, dense.labels


def _draw_types(part: PartSamples, n: int, rng: np.random.Generator) -> list[GraspType]:
    weights = suitable_types(part.shape)
    names = sorted(weights)
    p = np.array([weights[k] for k in names])
    return [GRASP_TYPES[names[i]] for i in rng.choice(len(names), size=n, p=p / p.sum())]


def synthesise_object(
    kit: HandKit,
    mesh: PartMesh,
    obj_points: np.ndarray,
    obj_normals: np.ndarray,
    obj_labels: np.ndarray,
    rng: np.random.Generator,
    *,
    grasps_per_part: int,
    candidates_per_part: int,
    max_rounds: int,
    config: SearchConfig = SearchConfig(),
    limits: FilterLimits = FilterLimits(),
    cache: ObjectCache | None = None,
) -> ObjectGrasps:
    """Synthesise and filter grasps on every part of ``mesh`` (object frame, metres).

    obj_points (P, 3) m, obj_normals (P, 3), obj_labels (P,): the object's
    stored labelled surface points (the contact labeller counts these).
    """
    counts = {p: {"candidates": 0, **{s: 0 for s in STAGES}, "simulated": 0} for p in range(len(mesh.part_names))}
    if grasps_per_part == 0:  # an objects-only build (part segmentation data)
        return _collect([], counts, float("nan"))
    own_cache = cache is None
    cache = ObjectCache() if own_cache else cache
    try:
        samples, dense_pts, _, dense_lab = part_samples(mesh, rng)
        pick = rng.choice(len(dense_pts), size=min(INSIDE_POINTS, len(dense_pts)), replace=False)
        scene = object_scene(mesh, dense_pts, dense_lab, len(samples), dense_pts[pick])
        tm = mesh.to_trimesh()
        mass_kg = object_mass_kg(mesh)
        pools: dict[int, list[dict]] = {p: [] for p in range(len(samples))}
        sim_budget = int(np.ceil(SIM_BUDGET * grasps_per_part))
        for round_ in range(max_rounds):
            short = [p for p in pools if len(pools[p]) < grasps_per_part and counts[p]["simulated"] < sim_budget]
            if not short:
                break
            # Later rounds only make up the shortfall, at about half acceptance.
            sizes = [candidates_per_part if round_ == 0 else
                     int(np.clip(2 * (grasps_per_part - len(pools[p])), MIN_ROUND, candidates_per_part)) for p in short]
            parts = np.repeat(short, sizes)
            types = [t for p, n in zip(short, sizes) for t in _draw_types(samples[p], n, rng)]
            spec = batch_spec(kit, parts, types)

            def restart(idx: torch.Tensor) -> HandState:
                sub = idx.numpy()
                return initial_states(kit, scene, tm, samples, spec.rows(idx), [types[i] for i in sub], rng)

            state = initial_states(kit, scene, tm, samples, spec, types, rng)
            final, terms = optimise(kit, scene, spec, state, config, restart=restart)
            pose, transl = mano_parameters(kit, final)
            with torch.no_grad():
                out = kit.hand(pose, final.betas, transl)
            verts = out.vertices.numpy().astype(np.float64)
            verdict = judge(
                verts, kit.hand.faces_np, {k: v.numpy() for k, v in kit.hand.tip_vertex_ids.items()}, mesh,
                parts, np.stack([finger_mask(t.fingers) for t in types]), np.array([t.min_fingers for t in types]),
                np.array([t.opposition for t in types]), obj_points, obj_normals, obj_labels,
                palmar_mask=kit.palmar, palm_ids=kit.hand.palm_vertex_ids.cpu().numpy(),
                needs_palm=np.array([t.palm for t in types]), mass_kg=mass_kg, cache=cache,
                limits=limits, quota={p: grasps_per_part - len(pools[p]) for p in short},
                budget={p: sim_budget - counts[p]["simulated"] for p in short},
                priority=terms["total"].numpy(),
            )
            for p in short:
                rows = parts == p
                counts[p]["candidates"] += int(rows.sum())
                for s in STAGES:
                    counts[p][s] += int((verdict.passed[s] & rows).sum())
                counts[p]["simulated"] += int((~np.isnan(verdict.sd_cm) & rows).sum())
            for i in np.flatnonzero(verdict.keep):
                vec = np.zeros(GRASP_DIM, dtype=np.float32)
                vec[SLICES["pose"]] = pose[i].numpy()
                vec[SLICES["betas"]] = final.betas[i].numpy()
                vec[SLICES["transl"]] = transl[i].numpy()
                vec[SLICES["fingers"]] = verdict.fingers[i]
                pools[int(parts[i])].append({
                    "vec": vec, "part": int(verdict.label[i]), "intended": int(parts[i]), "type": types[i].name,
                    "joints": out.joints[i].numpy(), "pd": float(verdict.pd_cm[i]), "sd": float(verdict.sd_cm[i]),
                    "palmar": float(verdict.palmar[i]),
                })
        kept = [g for p in pools for g in pools[p]]
    finally:
        if own_cache:
            cache.close()
    return _collect(kept, counts, mass_kg)


def _collect(kept: list[dict], counts: dict, mass_kg: float) -> ObjectGrasps:
    n = len(kept)
    return ObjectGrasps(
        vec=np.stack([g["vec"] for g in kept]) if n else np.zeros((0, GRASP_DIM), np.float32),
        part=np.array([g["part"] for g in kept], dtype=np.int8),
        intended=np.array([g["intended"] for g in kept], dtype=np.int8),
        types=np.array([g["type"] for g in kept], dtype=str),
        joints=np.stack([g["joints"] for g in kept]).astype(np.float32) if n else np.zeros((0, 21, 3), np.float32),
        pd_cm=np.array([g["pd"] for g in kept]),
        sd_cm=np.array([g["sd"] for g in kept]),
        palmar=np.array([g["palmar"] for g in kept]),
        counts=counts,
        mass_kg=mass_kg,
    )
