"""Quality filters of synthesised grasps, with the field's own metrics (``t2g_core.metrics``).

A grasp is kept when, in this order (cheap tests first; later tests run only
on grasps that passed the earlier ones):
1. penetration depth <= ``max_pd_cm``;
2. for types that hold by opposition, the contacts oppose each other: the
   mean outward normal of the object points the hand touches (within
   ``CONTACT_M``) is shorter than ``max_imbalance`` (a hand that only
   touches one side scores near 1), and its component along gravity is
   below ``max_resting``: a hand the object merely rests on passes a
   simulation under one fixed gravity, the test's known false positive;
3. at least ``min_fingers`` of its type's fingers touch the object, and for
   types that oppose the thumb to the fingers, the thumb and at least one
   other finger;
4. the hand touches with its palmar side, as people do: at least ``min_palmar``
   of the hand vertices that touch (inside the object or within ``TOUCH_M``)
   lie on the palm or the finger pads and sides, not the back of the hand or
   the knuckles (``t2g_core.hand.regions.palmar_vertex_mask``); types that
   wrap the part (power grasps) also hold the palm against it (within ``PALM_M``);
5. the contact labeller names the part it aimed at;
6. simulation displacement (PyBullet protocol, gravity -z) <= ``max_sd_cm``, with
   the object at ``mass_kg`` (the filter weighs objects realistically,
   ``t2g_core.data.grasps.mass``; the metric keeps the protocol's 1 kg). A simulation
   stops once the object has moved further; ``sd_cm`` of a rejected grasp is then a lower bound.

The simulation is by far the slowest test, so with a ``quota`` it runs per
part in ``priority`` order, in small chunks, only until that part has its
quota of kept grasps or has used its ``budget`` of simulations; grasps never
simulated are not kept.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.hand.base import FINGERS
from t2g_core.metrics import (
    ObjectCache,
    contact_part_labels,
    fingers_in_contact,
    penetration_depth_cm,
    simulation_displacement_cm,
    vertices_in_contact,
)

STAGES = ("penetration", "balance", "fingers", "palmar", "label", "simulation")
CONTACT_M = 0.005
TOUCH_M = 0.002  # skin this close touches; at 5 mm a pressed fingertip's nail side would count
PALM_M = 0.01  # a rigid model palm against a curved part: a real palm's soft tissue fills this gap
GRAVITY = np.array([0.0, 0.0, -1.0])  # the simulation's gravity direction (object frame)


@dataclass(frozen=True)
class FilterLimits:
    """Acceptance limits: penetration depth and simulation displacement (cm); length of the
    mean contact normal and its component along gravity (0..1); palmar share of the contact (0..1)."""

    max_pd_cm: float = 0.5
    max_sd_cm: float = 2.0
    max_imbalance: float = 0.8
    max_resting: float = 0.45
    min_palmar: float = 0.9


@dataclass
class Verdict:
    """Per grasp (G,): pd_cm, contact_normal (G, 3) mean contact normal (``mean_contact_normal``),
    fingers (G, 5) 0/1, palmar: share of the contact on the palmar side (NaN: not tested or
    no contact), label (part index, -1 none; -2 not tested),
    sd_cm (NaN where not simulated); passed: stage -> (G,) bool, still in after that stage
    (``passed["simulation"]`` are the kept grasps)."""

    pd_cm: np.ndarray
    contact_normal: np.ndarray
    fingers: np.ndarray
    palmar: np.ndarray
    label: np.ndarray
    sd_cm: np.ndarray
    passed: dict[str, np.ndarray]

    @property
    def keep(self) -> np.ndarray:
        return self.passed[STAGES[-1]]


def judge(
    vertices: np.ndarray,
    faces: np.ndarray,
    tip_ids: dict[str, np.ndarray],
    mesh: PartMesh,
    intended: np.ndarray,
    type_fingers: np.ndarray,
    min_fingers: np.ndarray,
    opposition: np.ndarray,
    obj_points: np.ndarray,
    obj_normals: np.ndarray,
    obj_labels: np.ndarray,
    *,
    palmar_mask: np.ndarray,
    palm_ids: np.ndarray,
    needs_palm: np.ndarray,
    mass_kg: float,
    cache: ObjectCache,
    limits: FilterLimits = FilterLimits(),
    quota: dict[int, int] | None = None,
    budget: dict[int, int] | None = None,
    priority: np.ndarray | None = None,
) -> Verdict:
    """Judge grasps on one object.

    vertices: (G, V, 3) m hand skins in the object frame; faces: (F, 3)
    closed hand surface; tip_ids: finger -> fingertip vertex ids;
    intended: (G,) part indices aimed at; type_fingers: (G, 5) 0/1 fingers of
    each grasp's type; min_fingers: (G,) how many of them must touch;
    opposition: (G,) bool, the type holds by opposition; obj_points (P, 3) m,
    obj_normals (P, 3), obj_labels (P,): the object's labelled surface points
    (the dataset's own, which the labeller counts). palmar_mask: (V,) bool, the
    hand's palmar-side vertices; palm_ids: the inner palm's vertex ids; needs_palm: (G,) bool,
    the palm must touch; mass_kg: the object's mass in the simulation. quota: part index ->
    grasps wanted (None: simulate every survivor); budget: part index -> most
    simulations to run (None: no limit); priority: (G,) lower first.
    """
    g = len(vertices)
    pd = penetration_depth_cm(vertices, mesh, cache=cache)
    ok = pd <= limits.max_pd_cm
    passed = {"penetration": ok.copy()}
    normal = mean_contact_normal(vertices, obj_points, obj_normals)
    balanced = (np.linalg.norm(normal, axis=1) <= limits.max_imbalance) & (normal @ GRAVITY <= limits.max_resting)
    ok &= ~opposition | balanced
    passed["balance"] = ok.copy()
    fingers = fingers_in_contact(vertices, tip_ids, mesh, cache=cache).astype(np.int8)
    ok &= (fingers * type_fingers).sum(1) >= min_fingers
    thumb_opposed = (fingers[:, 0] == 1) & (fingers[:, 1:].sum(1) >= 1)
    ok &= ~(opposition & (type_fingers[:, 0] == 1)) | thumb_opposed
    passed["fingers"] = ok.copy()
    palmar = np.full(g, np.nan)
    palm_touch = np.zeros(g, dtype=bool)
    idx = np.flatnonzero(ok)
    if len(idx):
        palmar[idx] = palmar_share(vertices_in_contact(vertices[idx], mesh, TOUCH_M, cache=cache), palmar_mask)
        palm = vertices_in_contact(vertices[idx][:, palm_ids], mesh, PALM_M, cache=cache)
        palm_touch[idx] = palm.any(axis=1)
    ok &= (np.nan_to_num(palmar, nan=0.0) >= limits.min_palmar) & (~needs_palm | palm_touch)
    passed["palmar"] = ok.copy()
    label = np.full(g, -2, dtype=np.int64)
    idx = np.flatnonzero(ok)
    if len(idx):
        label[idx] = contact_part_labels(vertices[idx], faces, mesh, obj_points, obj_labels)
    ok &= label == intended
    passed["label"] = ok.copy()
    sd = np.full(g, np.nan)
    order = np.arange(g) if priority is None else np.argsort(priority, kind="stable")
    for p in np.unique(intended[ok]):
        queue = order[ok[order] & (intended[order] == p)]
        want = len(queue) if quota is None else quota.get(int(p), 0)
        left = len(queue) if budget is None else budget.get(int(p), 0)
        held = 0
        while held < want and left > 0 and len(queue):
            n = min(want - held + 2, left)
            chunk, queue = queue[:n], queue[n:]
            sd[chunk] = simulation_displacement_cm(vertices[chunk], faces, mesh, cache=cache,
                                                   stop_above_cm=limits.max_sd_cm, mass_kg=mass_kg)
            held += int((sd[chunk] <= limits.max_sd_cm).sum())
            left -= len(chunk)
    ok &= np.nan_to_num(sd, nan=np.inf) <= limits.max_sd_cm
    passed["simulation"] = ok
    return Verdict(pd, normal, fingers, palmar, label, sd, passed)


def palmar_share(touch: np.ndarray, palmar_mask: np.ndarray) -> np.ndarray:
    """(G,) share of each hand's contact vertices (``touch`` (G, V) bool, e.g. from
    ``vertices_in_contact``) that lie on the palmar side (``palmar_mask`` (V,) bool); NaN for a
    hand without contact."""
    total = touch.sum(axis=1)
    share = np.full(len(touch), np.nan)
    has = total > 0
    share[has] = (touch[has] & palmar_mask[None]).sum(axis=1) / total[has]
    return share


def mean_contact_normal(vertices: np.ndarray, obj_points: np.ndarray, obj_normals: np.ndarray) -> np.ndarray:
    """(G, 3) mean outward unit normal of the object points each hand touches ((1, 1, 1) without
    contact, which no balance limit accepts).

    A point is touched when it is the nearest object point, within
    ``CONTACT_M``, of some hand vertex. vertices: (G, V, 3) m.
    """
    g, v, _ = vertices.shape
    dist, idx = cKDTree(obj_points).query(vertices.reshape(-1, 3), distance_upper_bound=CONTACT_M)
    hit = np.isfinite(dist)
    pairs = np.unique(np.stack([np.repeat(np.arange(g), v)[hit], idx[hit]], axis=1), axis=0)
    total = np.zeros((g, 3))
    np.add.at(total, pairs[:, 0], obj_normals[pairs[:, 1]])
    count = np.bincount(pairs[:, 0], minlength=g)
    out = np.ones((g, 3))
    has = count > 0
    out[has] = total[has] / count[has, None]
    return out


def finger_mask(names: tuple[str, ...]) -> np.ndarray:
    """(5,) 0/1 over FINGERS for the given finger names."""
    return np.array([int(f in names) for f in FINGERS], dtype=np.int8)
