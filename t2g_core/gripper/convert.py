"""Hand grasp -> parallel-jaw grasp: the thumb's contact against the other fingers' contact centroid.

For each hand grasp (vertices and joints in the cloud's frame, metres): each
fingertip's contact is the cloud point nearest to that finger's tip skin
(the hand vertices nearer to its fingertip joint than to any other, within
``TIP_RADIUS_M``; this needs only the joints, so any MANO-rigged hand works);
a finger is in contact when that point is within ``contact_distance``. The
closing axis x runs from the thumb's contact to the centroid of the other
fingers' contacts, the centre is their midpoint, the approach z runs from the
palm centre (wrist and the four knuckles) towards the centre, made
orthogonal to x (a grasp without the thumb opposes the fingers to the palm).
The jaws then close on the piece of the cloud the hand holds along that axis
(``jaw_span``): the centre moves to its middle and the width is its extent
plus a margin, at least the contact distance plus the margin. Where no turn or
tilt of that frame fits, the jaws take the part where it is thin near the
hand's grasp (``antipodal``); so they do where the working frame's closing line passes far from
the object's middle and theirs nearer (``closing_lever``). See ``t2g_core.gripper`` for the pose
convention.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from t2g_core.gripper.antipodal import anchored_frames, exit_points, part_anchors
from t2g_core.gripper.collision import collision_free_local
from t2g_core.gripper.config import GripperConfig
from t2g_core.gripper.frames import frames, to_grasp_frame
from t2g_core.gripper.grasps import GripperGrasps
from t2g_core.hand.base import DIGIT_JOINTS, FINGERS, TIP_JOINTS
from t2g_core.optim.object_field import ObjectField

TIP_RADIUS_M = 0.015  # a fingertip's skin: hand vertices this close to its tip joint (and nearest to it)
_TIPS = [TIP_JOINTS[f] for f in FINGERS]
_KNUCKLES = [DIGIT_JOINTS[f][0] for f in ("index", "middle", "ring", "little")]
SPAN_BAND_M = 0.005  # the jaws' span counts cloud points this close to the closing line
SPAN_GAP_M = 0.015  # along the closing line, a wider gap between cloud points separates two pieces
_MIN_AXIS_M = 1e-4  # shorter contact pairs (one cloud point for both) take the fingertips' axis
LEVER_GAIN = 0.5  # a part-normal grasp replaces a long-lever one when its lever is at most this share of it


@dataclass
class HandContacts:
    """Contacts of G hand grasps with a cloud, metres in the cloud's frame.

    points: (G, 5, 3) per finger (thumb, index, middle, ring, little), the cloud point nearest
    to its tip skin. in_contact: (G, 5) bool, that point is within the contact distance.
    tips: (G, 5, 3) fingertip joints. palm: (G, 3) palm centre. palm_normal: (G, 3) unit,
    out of the palm (the side the fingers close towards).
    """

    points: np.ndarray
    in_contact: np.ndarray
    tips: np.ndarray
    palm: np.ndarray
    palm_normal: np.ndarray
    forward: np.ndarray


def hand_contacts(vertices: np.ndarray, joints: np.ndarray, points: np.ndarray, *,
                  contact_distance: float = GripperConfig.contact_distance,
                  tree: cKDTree | None = None) -> HandContacts:
    """Fingertip contacts of hands (vertices (G, V, 3), joints (G, 21, 3)) with a cloud (N, 3), all m."""
    verts = np.asarray(vertices, dtype=np.float64)
    joints = np.asarray(joints, dtype=np.float64)
    pts = np.asarray(points, dtype=np.float64)
    tree = cKDTree(pts) if tree is None else tree
    g_count, n_fingers = len(verts), len(FINGERS)
    tips = joints[:, _TIPS]                                                # (G, 5, 3)
    # squared distances summed coordinate by coordinate: no (G, V, 5, 3) difference array
    to_tip = sum((verts[:, :, None, k] - tips[:, None, :, k]) ** 2 for k in range(3))   # (G, V, 5) m^2
    finger = to_tip.argmin(-1)
    g, v = np.nonzero(to_tip.min(-1) <= TIP_RADIUS_M ** 2)
    f = finger[g, v]
    dist, idx = tree.query(verts[g, v])
    # per (grasp, finger): the skin vertex nearest to the cloud
    key = g * n_fingers + f
    order = np.lexsort((dist, key))
    first = order[np.unique(key[order], return_index=True)[1]]
    best_d = np.full(g_count * n_fingers, np.inf)
    best_i = np.zeros(g_count * n_fingers, dtype=np.int64)
    best_d[key[first]], best_i[key[first]] = dist[first], idx[first]
    palm = np.concatenate([joints[:, :1], joints[:, _KNUCKLES]], axis=1).mean(1)
    across = joints[:, DIGIT_JOINTS["index"][0]] - joints[:, DIGIT_JOINTS["little"][0]]
    along = joints[:, DIGIT_JOINTS["middle"][0]] - joints[:, 0]
    normal = _unit(np.cross(across, along))  # as hand.regions.palm_normal, per posed grasp
    return HandContacts(points=pts[best_i].reshape(g_count, n_fingers, 3),
                        in_contact=(best_d <= contact_distance).reshape(g_count, n_fingers),
                        tips=tips, palm=palm, palm_normal=normal, forward=_unit(along))


def gripper_from_contacts(contacts: HandContacts) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hand's own grasp frames (G, 4, 4), contact pairs (G, 2, 3) m and has_pair (G,) bool.

    The thumb's contact opposes the centroid of the other fingers' contacts (the pair); the
    origin is their midpoint, z runs from the palm centre towards it and x from the thumb's
    contact towards the fingers', made orthogonal to z. A grasp whose thumb does not touch (a
    hook) opposes the fingers to the palm: x from the palm centre towards the fingers' centroid,
    z along the hand's forward direction (wrist to middle knuckle), and both ends of its pair are
    that centroid. has_pair: some finger other than the thumb touches; elsewhere all is NaN.
    """
    use = contacts.in_contact[:, 1:].astype(np.float64)                    # the non-thumb fingers
    count = use.sum(1)
    has_pair = count > 0
    thumb = contacts.in_contact[:, 0]
    others = (contacts.points[:, 1:] * use[..., None]).sum(1) / np.maximum(count, 1.0)[:, None]
    near = np.where(thumb[:, None], contacts.points[:, 0], others)
    centre = 0.5 * (near + others)
    approach = _unit(np.where(thumb[:, None], centre - contacts.palm, contacts.forward))
    closing = np.where(thumb[:, None], others - near, others - contacts.palm)
    tip_axis = (contacts.tips[:, 1:] * use[..., None]).sum(1) / np.maximum(count, 1.0)[:, None] \
        - contacts.tips[:, 0]
    closing = np.where((np.linalg.norm(closing, axis=-1) >= _MIN_AXIS_M)[:, None], closing, tip_axis)
    x = closing - (closing * approach).sum(-1, keepdims=True) * approach
    # the closing axis along the approach (rare): the palm's across direction instead
    x = _unit(np.where((np.linalg.norm(x, axis=-1) < 1e-3)[:, None], np.cross(contacts.palm_normal, approach), x))
    poses = frames(x, np.cross(approach, x), approach, centre)
    pairs = np.stack([near, others], axis=1)
    poses[~has_pair], pairs[~has_pair] = np.nan, np.nan
    return poses, pairs, has_pair


def candidate_frames(base: np.ndarray, config: GripperConfig = GripperConfig()) -> np.ndarray:
    """(G, K, 4, 4) candidate grasp frames from base frames (G, 4, 4): turned about their z by each
    of ``config.rotations_deg``, their approach tilted about the turned x by each of
    ``config.tilts_deg``, their origin moved along the approach by each of ``config.depths``
    (towards the object); K = the three counts multiplied, ordered by the sizes of
    the two angles (15 degrees weigh as one step along ``depths``), the base frame first."""
    rot, tilt, depth = np.meshgrid(np.asarray(config.rotations_deg, dtype=np.float64),
                                   np.asarray(config.tilts_deg, dtype=np.float64),
                                   np.arange(len(config.depths)), indexing="ij")
    cost = (np.abs(rot) + np.abs(tilt)) / 15.0 + depth
    order = np.argsort(cost.ravel(), kind="stable")
    theta, alpha = np.deg2rad(rot.ravel()[order]), np.deg2rad(tilt.ravel()[order])
    push = np.asarray(config.depths, dtype=np.float64)[depth.ravel()[order]]
    x0, y0, z0, o0 = (base[:, None, :3, i] for i in range(4))
    c, s = np.cos(theta)[None, :, None], np.sin(theta)[None, :, None]
    x, y = c * x0 + s * y0, c * y0 - s * x0                                   # (G, K, 3)
    ca, sa = np.cos(alpha)[None, :, None], np.sin(alpha)[None, :, None]
    z = ca * z0 + sa * y
    origin = o0 + push[None, :, None] * z
    g, k = x.shape[:2]
    flat = frames(x.reshape(-1, 3), np.cross(z, x).reshape(-1, 3), z.reshape(-1, 3), origin.reshape(-1, 3))
    return flat.reshape(g, k, 4, 4)


def jaw_span(poses: np.ndarray, lower: np.ndarray, upper: np.ndarray, points: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """Where the jaws close on the cloud along each grasp's closing axis: (lower, upper) x (G,) m in
    the grasp frames (G, 4, 4), given the interval [lower, upper] (G,) m the hand's contacts span.

    The cloud points near the closing line (|y| and |z| within ``SPAN_BAND_M``) form pieces along
    x, split where they leave a gap wider than ``SPAN_GAP_M`` (a surface sample leaves the inside
    of a solid empty, so thinner solids stay one piece); the span covers the contact interval and
    every piece that reaches it (widened by ``SPAN_GAP_M``), so the jaws close on the piece the
    hand holds and not on a part beyond a gap.
    """
    return _span(to_grasp_frame(poses, points), np.asarray(lower, dtype=np.float64),
                 np.asarray(upper, dtype=np.float64))


def _span(local: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``jaw_span`` on points already in the grasp frames, local (3, G, N) (``to_grasp_frame``)."""
    g, n = np.nonzero((np.abs(local[1]) <= SPAN_BAND_M) & (np.abs(local[2]) <= SPAN_BAND_M))
    lower, upper = lo.copy(), hi.copy()
    if not len(g):
        return lower, upper
    x = local[0, g, n].astype(np.float64)
    order = np.lexsort((x, g))                      # by grasp, then along x: few points per grasp
    g, x = g[order], x[order]
    new = np.ones(len(x), dtype=bool)
    new[1:] = (g[1:] != g[:-1]) | (np.diff(x) > SPAN_GAP_M)
    starts = np.flatnonzero(new)                    # one piece per start
    piece_g, piece_lo = g[starts], x[starts]
    piece_hi = np.maximum.reduceat(x, starts)
    keep = (piece_lo <= hi[piece_g] + SPAN_GAP_M) & (piece_hi >= lo[piece_g] - SPAN_GAP_M)
    np.minimum.at(lower, piece_g[keep], piece_lo[keep])
    np.maximum.at(upper, piece_g[keep], piece_hi[keep])
    return lower, upper


def gripper_grasps(vertices: np.ndarray, joints: np.ndarray, points: np.ndarray, point_labels: np.ndarray,
                   part_names: tuple[str, ...], part: str, field: ObjectField | None = None,
                   config: GripperConfig = GripperConfig(),
                   part_probability: np.ndarray | None = None) -> GripperGrasps:
    """One gripper grasp per hand grasp (vertices (G, V, 3), joints (G, 21, 3) m) on a labelled cloud
    (points (N, 3) m, point_labels (N,) into part_names); ``part`` is the part the prompt named.

    From the hand's frame (``gripper_from_contacts``; a centre whose nearest cloud point is not on
    ``part`` moves to the nearest point that is) the candidates of ``candidate_frames`` are
    tried in order; each one's origin moves along x to the middle of its ``jaw_span`` and its
    width is that span plus ``config.width_margin``. The first candidate that fits the gripper, whose centre's nearest
    cloud point lies on ``part`` (and, with ``part_probability``, where the mean probability of ``part`` around the
    centre is at least ``config.min_part_confidence``; ``on_part`` reports both) and whose swept volume is free (``collision_free``, with
    ``field``'s signed distance when given) is the grasp. When none is, the frames closing along the
    part's normal near the centre (``antipodal``: a mug's wall, a pan's rim) are tried the same way;
    when none of those is either, the unturned candidate is returned with the reason. A working
    candidate whose closing line passes farther than ``config.lever_fallback`` from the cloud's
    centroid gives way to the first working part-normal one, when that one's line passes at most
    ``LEVER_GAIN`` as far. Same order as the input. With ``part_probability`` (N,), the
    segmenter's probability of ``part`` at each point, each grasp gets its ``part_confidence``
    (``closing_confidence``).
    """
    pts = np.asarray(points, dtype=np.float64)
    labels = np.asarray(point_labels)
    target = part_names.index(part) if part in part_names else -1
    tree = cKDTree(pts)
    contacts = hand_contacts(vertices, joints, pts, contact_distance=config.contact_distance, tree=tree)
    base, pairs, has_pair = gripper_from_contacts(contacts)
    g_count = len(base)
    idx = np.flatnonzero(has_pair)
    poses = np.full((g_count, 4, 4), np.nan)
    widths = np.full(g_count, np.nan)
    on_part = np.zeros(g_count, dtype=bool)
    code = np.where(has_pair, 1, 0)  # index into _FAILURES / ok, for the candidate reported
    if len(idx) and (labels == target).any():
        # a centre whose nearest cloud point is off the named part moves to the part's nearest point
        start_frames = base[idx].copy()
        centres = start_frames[:, :3, 3]
        part_pts = pts[labels == target]
        near = tree.query(centres)[1]
        nearest = pts[near]                      # each centre's nearest point of the named part
        off = labels[near] != target
        if off.any():
            nearest[off] = centres[off] = part_pts[cKDTree(part_pts).query(centres[off])[1]]
        cand = candidate_frames(start_frames, config)                            # (M, K, 4, 4)
        cand_pairs = np.broadcast_to(pairs[idx][:, None], (*cand.shape[:2], 2, 3))
        poses[idx], widths[idx], code[idx], on_part[idx], found = _first_working(
            cand, cand_pairs, pts, labels, target, tree, field, config, part_probability)
        centroid = pts.mean(0)
        lever = closing_lever(poses[idx], centroid)
        # no frame of the hand's fits, or the one that does closes far from the object's middle
        long_lever = found & (lever > config.lever_fallback)
        rest = np.flatnonzero(~found | long_lever)
        if len(rest):  # the part where it is thin, near the hand's grasp
            anchors, normals = part_anchors(part_pts, tree, centres[rest], nearest[rest])
            exits = exit_points(anchors.reshape(-1, 3), normals.reshape(-1, 3), field,
                                config.max_width).reshape(anchors.shape)
            cand, cand_pairs = anchored_frames(anchors, exits, normals, start_frames[rest, :3, 2], centroid)
            got_pose, got_width, _, got_part, hit = _first_working(cand, cand_pairs, pts, labels, target, tree,
                                                                   field, config, part_probability)
            shorter = closing_lever(got_pose, centroid) <= LEVER_GAIN * lever[rest]
            hit &= ~long_lever[rest] | shorter
            sel = idx[rest[hit]]
            poses[sel], widths[sel], code[sel], on_part[sel] = got_pose[hit], got_width[hit], 5, got_part[hit]
    elif len(idx):
        code[idx] = 3  # the segmenter found no point of the named part
    status = np.asarray(STATUSES_BY_CODE, dtype=object)[code]
    confidence = None if part_probability is None else closing_confidence(poses, tree, part_probability)
    return GripperGrasps(poses=poses, widths=widths, valid=status == "ok", status=status, on_part=on_part,
                         part_confidence=confidence, config=config)


CONFIDENCE_POINTS = 8  # cloud points around a closing point whose part probability is averaged


def closing_confidence(poses: np.ndarray, tree: cKDTree, part_probability: np.ndarray) -> np.ndarray:
    """(G,) mean of ``part_probability`` (N,) over the ``CONFIDENCE_POINTS`` cloud points (the tree's)
    nearest each pose's origin (poses (G, 4, 4) m); NaN where the pose is NaN."""
    out = np.full(len(poses), np.nan)
    ok = np.isfinite(poses[:, :3, 3]).all(1)
    if ok.any():
        k = min(CONFIDENCE_POINTS, tree.n)
        near = tree.query(poses[ok, :3, 3], k=k)[1].reshape(int(ok.sum()), k)
        out[ok] = np.asarray(part_probability, np.float64)[near].mean(1)
    return out


STATUSES_BY_CODE = ("no_contact", "no_contact", "too_wide", "off_part", "collision", "ok")
CANDIDATE_CHUNK = 10  # candidate frames per grasp tried at once (memory: grasps x chunk x points)


def _first_working(cand: np.ndarray, pairs: np.ndarray, pts: np.ndarray, labels: np.ndarray, target: int,
                   tree: cKDTree, field: ObjectField | None, config: GripperConfig,
                   part_probability: np.ndarray | None = None):
    """Per grasp, the first of its candidate frames (M, K, 4, 4) that works, tried a chunk at a time
    for the grasps still without one; pairs (M, K, 2, 3): each candidate's contact pair. Returns
    poses (M, 4, 4), widths (M,), codes (M,), on-part flags (M,) and found (M,); where nothing
    works, the first candidate's outcome."""
    m = len(cand)
    poses, widths = np.full((m, 4, 4), np.nan), np.full(m, np.nan)
    code, on_part, found = np.zeros(m, dtype=np.int64), np.zeros(m, dtype=bool), np.zeros(m, dtype=bool)
    for start in range(0, cand.shape[1], CANDIDATE_CHUNK):
        todo = np.flatnonzero(~found)
        if not len(todo):
            break
        chunk = slice(start, start + CANDIDATE_CHUNK)
        got_pose, got_width, got_code, got_part = _try_candidates(cand[todo, chunk], pairs[todo, chunk], pts,
                                                                  labels, target, tree, field, config,
                                                                  part_probability)
        ok = got_code == 5
        pick = np.where(ok.any(1), ok.argmax(1), 0)
        rows = np.arange(len(todo))
        take = ok.any(1) | (start == 0)  # the first candidate's reason stands when nothing works
        sel = todo[take]
        poses[sel], widths[sel] = got_pose[rows, pick][take], got_width[rows, pick][take]
        code[sel], on_part[sel] = got_code[rows, pick][take], got_part[rows, pick][take]
        found[todo] = ok.any(1)
    return poses, widths, code, on_part, found


def _try_candidates(cand: np.ndarray, pairs: np.ndarray, pts: np.ndarray, labels: np.ndarray, target: int,
                    tree: cKDTree, field: ObjectField | None, config: GripperConfig,
                    part_probability: np.ndarray | None = None):
    """Candidate frames (M, C, 4, 4) with contact pairs (M, C, 2, 3): their frames with the origin at
    the jaws' middle, widths (M, C) m, codes (M, C) (``STATUSES_BY_CODE``) and on-part flags (M, C)."""
    m, c = cand.shape[:2]
    flat = cand.reshape(-1, 4, 4).copy()
    rel = pairs.reshape(-1, 2, 3) - flat[:, None, :3, 3]
    ends = (rel * flat[:, None, :3, 0]).sum(-1)                                  # (M*C, 2) along x
    local = to_grasp_frame(flat, pts, np.float32)  # mm-level: float32 will do
    lo, hi = _span(local, np.minimum(ends.min(1), 0.0), np.maximum(ends.max(1), 0.0))
    shift = 0.5 * (lo + hi)
    flat[:, :3, 3] += shift[:, None] * flat[:, :3, 0]
    width = hi - lo + config.width_margin
    fits = width <= config.max_width
    part_ok = labels[tree.query(flat[:, :3, 3])[1]] == target
    if part_probability is not None and config.min_part_confidence > 0 and part_ok.any():
        part_ok[part_ok] = closing_confidence(flat[part_ok], tree, part_probability) >= config.min_part_confidence
    free = np.zeros(len(flat), dtype=bool)
    test = fits & part_ok
    if test.any():
        local = local[:, test]
        local[0] -= shift[test, None].astype(np.float32)                       # the frames moved along x
        free[test] = collision_free_local(local, flat[test], width[test], field, config)
    code = np.select([~fits, ~part_ok, ~free], [2, 3, 4], 5)
    return (flat.reshape(m, c, 4, 4), width.reshape(m, c), code.reshape(m, c), part_ok.reshape(m, c))


def closing_lever(poses: np.ndarray, point: np.ndarray) -> np.ndarray:
    """(G,) m: distance of ``point`` (3,) from each pose's closing line (through its origin along x);
    NaN poses give NaN. Gravity's torque about the closing axis, which only the pads' friction
    resists, is at most the load times this distance for the centre of mass at ``point``."""
    return np.linalg.norm(np.cross(np.asarray(point) - poses[:, :3, 3], poses[:, :3, 0]), axis=-1)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-12)
