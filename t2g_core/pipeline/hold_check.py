"""Does a grasp hold the object it was made for? The simulation test, run on the cloud alone.

The metric's simulation (``metrics.simulation``: a static hand, the object at
1 kg under gravity, PyBullet's protocol) needs the object's closed mesh for
VHACD; a request has only its cloud. So here the object is the cloud's convex
patches (``geometry.cloud_patches``) with its centre of mass at the cloud's
centroid, and the hand is the convex hull of each bone's skin (the vertices
each bone moves most), which PyBullet simulates in a third of the time of the
whole skin as one concave mesh and which ranked the validation split's
candidates as well (NOTES.md gives the agreement with the metric and what
ranking by it buys). One world serves all the candidates of a request: the
object is made once and put back at rest before each hand, and the pipeline
finds each bone's hull once, on the hand's rest pose, so a candidate costs
little more than its simulation.
"""
from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pybullet

from t2g_core.errors import InputError
from t2g_core.geometry.cloud_patches import convex_patches, hull_corners
from t2g_core.geometry.mesh_io import write_obj
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics.convex_decomposition import ConvexDecomposition
from t2g_core.metrics.simulation import (HAND_FRICTION, HAND_RESTITUTION, OBJECT_FRICTION, OBJECT_MASS_KG,
                                         OBJECT_RESTITUTION, add_object, gravity_vector, measure_fall, reset_world,
                                         simulate_each)

HOLD_PATCHES = 32  # chosen on val: 16 and 64 patches ranked the candidates no better
HOLD_STOP_CM = 3.0  # an object that moved this far has fallen: how much further does not matter
HOLD_LIMIT_CM = 2.0  # a grasp holds when the object moves at most this far (the ground truth's limit)
# Hands simulated in one world before it is made again: PyBullet frees a removed hand's shape (about
# 0.2 MB) only when its world is reset, so a request of a thousand candidates would hold 200 MB.
HANDS_PER_WORLD = 64


def hold_displacement_cm(hand_vertices: np.ndarray, vertex_bones: np.ndarray, points: np.ndarray,
                         gravity_dir: Sequence[float] = (0.0, 0.0, -1.0), *, seed: int = 0,
                         reference: np.ndarray | None = None) -> np.ndarray:
    """(G,) cm: how far the object of the cloud ``points`` (N, 3) m moves in the simulation test,
    held by each hand (vertices (G, V, 3) m, in the cloud's frame; ``vertex_bones`` (V,) the bone
    of each vertex, e.g. its largest skinning weight's), gravity along ``gravity_dir`` in that frame.
    ``reference`` (V, 3) m: a pose of the same hand (e.g. its rest pose) whose bone hulls name the
    corners of every hand's pieces, found once instead of per hand (a bone's skin moves nearly
    rigidly, and PyBullet takes the hull of a piece's corners anyway); None: each hand's own hulls.
    Either way a hand's figure does not depend on the others in the batch. A fall stops the
    simulation at ``HOLD_STOP_CM`` (the value is then a little above it); a simulation PyBullet
    fails or that diverges counts ``FAILED_SD_CM`` (and the next hand gets a new world), and so
    does a hand none of whose bones spans a solid. InputError for a reference of another shape."""
    pts = np.asarray(points, dtype=np.float64)
    hands = np.asarray(hand_vertices, dtype=np.float64)
    gravity = gravity_vector(gravity_dir)
    bones = np.asarray(vertex_bones)
    shared = None
    if reference is not None:
        ref = np.asarray(reference, dtype=np.float64)
        if ref.shape != (len(bones), 3):
            raise InputError(f"reference must be one (x, y, z) per hand vertex, shape ({len(bones)}, 3); "
                             f"got {ref.shape}")
        shared = _bone_hulls(ref, bones)
        if not shared:
            raise InputError("reference spans no solid for any bone: give the hand's rest pose, or None")
    if len(hands) == 0:
        return np.zeros(0)
    centre = pts.mean(0)
    world = {"object": -1, "hands": HANDS_PER_WORLD}  # the object's body, hands simulated with it

    def displacement_m(client: int, hand: np.ndarray) -> float:
        if world["hands"] == HANDS_PER_WORLD:
            reset_world(client, gravity)
            # Shapes made from vertex lists are never freed by PyBullet (about 1 MB each, even after
            # resetSimulation); shapes loaded from files are, when its file cache is off.
            pybullet.setPhysicsEngineParameter(enableFileCaching=0, physicsClientId=client)
            world.update(object=add_object(client, parts, OBJECT_MASS_KG, OBJECT_FRICTION, OBJECT_RESTITUTION),
                         hands=0)
        world["hands"] += 1
        moved = math.nan
        try:
            moved = fall_m(client, world["object"], hand, _bone_hulls(hand, bones) if shared is None else shared)
        finally:
            if not math.isfinite(moved):  # a failed or diverged simulation may leave its world broken
                world["hands"] = HANDS_PER_WORLD
        return moved

    def fall_m(client: int, held: int, hand: np.ndarray, bone_pieces: list) -> float:
        """How far (m) the object ``held`` falls from rest held by ``hand``; NaN without a solid bone."""
        if not bone_pieces:
            return math.nan  # counted as a failed simulation
        pybullet.resetBasePositionAndOrientation(held, parts.centre_of_mass.tolist(), (0.0, 0.0, 0.0, 1.0),
                                                 physicsClientId=client)  # at rest: the reset zeroes velocity
        pieces = [(hand[ids], tris) for ids, tris in bone_pieces]
        shape = pybullet.createCollisionShape(
            pybullet.GEOM_MESH, fileName=str(_pieces_file(pieces, np.zeros(3), Path(tmp) / "hand.obj")),
            physicsClientId=client)
        body = pybullet.createMultiBody(baseMass=0, baseCollisionShapeIndex=shape, physicsClientId=client)
        try:
            pybullet.changeDynamics(body, -1, lateralFriction=HAND_FRICTION, restitution=HAND_RESTITUTION,
                                    physicsClientId=client)
            return measure_fall(client, held, centre, HOLD_STOP_CM / 100.0)
        finally:
            pybullet.removeBody(body, physicsClientId=client)  # its shape goes with the world

    with tempfile.TemporaryDirectory(prefix="t2g-hold-") as tmp:
        patches = convex_patches(pts, min(HOLD_PATCHES, len(pts)), seed=seed)
        parts = ConvexDecomposition(_pieces_file(patches, centre, Path(tmp) / "patches.obj"), centre)
        return simulate_each(hands, displacement_m)


def _bone_hulls(vertices: np.ndarray, vertex_bones: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per bone of ``vertex_bones`` (V,), the convex hull of its vertices in ``vertices`` (V, 3) m as
    (vertex ids (K,) into the hand, triangles (T, 3) into those K); a bone whose vertices span no
    solid is left out."""
    out = []
    for bone in np.unique(vertex_bones):
        ids = np.flatnonzero(vertex_bones == bone)
        hull = hull_corners(vertices[ids])
        if hull is not None:
            out.append((ids[hull[0]], hull[1]))
    return out


def _pieces_file(pieces: list[tuple[np.ndarray, np.ndarray]], origin: np.ndarray, path: Path) -> Path:
    """An OBJ file of convex pieces, an ``o`` group each (PyBullet makes one convex child of each),
    vertices relative to ``origin``."""
    starts = np.cumsum([0] + [len(v) for v, _ in pieces[:-1]])
    mesh = PartMesh(np.concatenate([v for v, _ in pieces]) - origin,
                    np.concatenate([t + s for (_, t), s in zip(pieces, starts)]),
                    np.concatenate([np.full(len(t), k) for k, (_, t) in enumerate(pieces)]),
                    tuple(f"piece{k}" for k in range(len(pieces))))
    write_obj(mesh, path)
    return path
