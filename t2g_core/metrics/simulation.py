"""Simulation displacement (SD): does the static hand hold the object against gravity?

Protocol of the field (PyBullet): DIRECT mode, time step 1/240 s, 150 solver
iterations, 35 steps. The hand is static (mass 0), a concave triangle mesh
with lateral friction 3 and restitution 0; the object has mass 1 kg,
friction 3, restitution 0.5, collision from its VHACD convex decomposition,
and its body frame at its centre of mass. SD is the distance the centre of
mass moves. An unheld object falls ~10.7 cm in those 35 steps.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pybullet
from numpy.typing import ArrayLike
from tqdm import tqdm

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics import validation
from t2g_core.metrics.convex_decomposition import VHACD_RESOLUTION, ConvexDecomposition
from t2g_core.metrics.mass import checked_mass_kg
from t2g_core.metrics.object_cache import ObjectCache, cache_or_temporary

TIME_STEP_S = 1.0 / 240.0
SOLVER_ITERATIONS = 150
NUM_STEPS = 35
CHECK_EVERY = 5  # steps between early-stop checks (``stop_above_cm``)
GRAVITY_M_S2 = 9.8
FAILED_SD_CM = 10.0  # what the references count when a simulation fails
HAND_FRICTION, HAND_RESTITUTION = 3.0, 0.0
OBJECT_MASS_KG, OBJECT_FRICTION, OBJECT_RESTITUTION = 1.0, 3.0, 0.5


def gravity_vector(direction: Sequence[float]) -> list[float]:
    """Gravity (m/s^2, ``GRAVITY_M_S2`` long) along ``direction`` (3,); InputError for a zero or
    non-finite one."""
    vec = np.asarray(direction, dtype=np.float64).reshape(-1)
    norm = float(np.linalg.norm(vec)) if vec.shape == (3,) else 0.0
    if not math.isfinite(norm) or norm == 0.0:
        raise InputError(f"gravity_dir must be a non-zero 3-vector in the object frame, got {direction!r}")
    return (GRAVITY_M_S2 * vec / norm).tolist()


def reset_world(client: int, gravity: list[float]) -> None:
    """Empty the client's world and set the protocol's time step, solver iterations and ``gravity`` (m/s^2)."""
    pybullet.resetSimulation(physicsClientId=client)
    pybullet.setPhysicsEngineParameter(
        fixedTimeStep=TIME_STEP_S, numSolverIterations=SOLVER_ITERATIONS, physicsClientId=client
    )
    pybullet.setGravity(*gravity, physicsClientId=client)


def add_object(client: int, parts: ConvexDecomposition, mass_kg: float, friction: float, restitution: float) -> int:
    """Add the object (its convex parts, body frame at its centre of mass, ``mass_kg``, ``friction``,
    ``restitution``) to the client's world; returns its body id."""
    shape = pybullet.createCollisionShape(pybullet.GEOM_MESH, fileName=str(parts.path), physicsClientId=client)
    body = pybullet.createMultiBody(baseMass=mass_kg, baseCollisionShapeIndex=shape,
                                    basePosition=parts.centre_of_mass.tolist(), physicsClientId=client)
    pybullet.changeDynamics(body, -1, lateralFriction=friction, restitution=restitution, physicsClientId=client)
    return body


def _displacement_m(
    client: int, hand: np.ndarray, indices: list[int], parts: ConvexDecomposition, gravity: list[float],
    stop_above_m: float, mass_kg: float,
) -> float:
    """One grasp from a clean world: distance (m) the object's centre of mass moves; stops early
    (returning the distance so far) once it exceeds ``stop_above_m``."""
    reset_world(client, gravity)
    hand_shape = pybullet.createCollisionShape(
        pybullet.GEOM_MESH,
        vertices=hand.tolist(),
        indices=indices,
        flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH,
        physicsClientId=client,
    )
    hand_body = pybullet.createMultiBody(
        baseMass=0, baseCollisionShapeIndex=hand_shape, physicsClientId=client
    )
    pybullet.changeDynamics(
        hand_body, -1, lateralFriction=HAND_FRICTION, restitution=HAND_RESTITUTION, physicsClientId=client
    )
    obj_body = add_object(client, parts, mass_kg, OBJECT_FRICTION, OBJECT_RESTITUTION)
    return measure_fall(client, obj_body, parts.centre_of_mass, stop_above_m)


def measure_fall(client: int, obj_body: int, start: np.ndarray, stop_above_m: float) -> float:
    """Step the client's world by the protocol's ``NUM_STEPS``; the distance (m) the body ``obj_body``
    moved from ``start`` (m), checked every ``CHECK_EVERY`` steps: the distance so far once it
    exceeds ``stop_above_m``."""
    moved = 0.0
    for step in range(1, NUM_STEPS + 1):
        pybullet.stepSimulation(physicsClientId=client)
        if step % CHECK_EVERY == 0 or step == NUM_STEPS:
            end, _ = pybullet.getBasePositionAndOrientation(obj_body, physicsClientId=client)
            moved = float(np.linalg.norm(np.asarray(end) - start))
            if moved > stop_above_m:
                break
    return moved


def simulation_displacement_cm(
    hand_verts: ArrayLike,
    hand_faces: ArrayLike,
    obj_mesh: PartMesh,
    *,
    gravity_dir: Sequence[float] = (0.0, 0.0, -1.0),
    vhacd_resolution: int = VHACD_RESOLUTION,
    cache: ObjectCache | None = None,
    progress: bool = False,
    stop_above_cm: float = math.inf,
    mass_kg: float = OBJECT_MASS_KG,
) -> np.ndarray:
    """Per-grasp simulation displacement in cm, shape (G,).

    hand_verts: (G, V, 3) or (V, 3) m in the object's frame; hand_faces
    (F, 3) (a concave mesh; it need not be closed). gravity_dir: direction of
    gravity in the object frame (default -z), magnitude 9.8 m/s^2. Each
    grasp starts from a reset world in one PyBullet client for the call; a
    grasp whose simulation fails (PyBullet error or non-finite state)
    counts 10 cm, and so does every grasp when VHACD fails (with a warning).
    The VHACD decomposition (seconds per object at the default resolution)
    is cached in ``cache``.

    stop_above_cm: a filter's limit; a simulation stops once the object has
    moved further, and reports that partial distance (a lower bound, above
    the limit). A falling object passes 2 cm after about 15 of the 35 steps,
    so a filter rejects it at half the cost. Metrics leave it at infinity.
    mass_kg: the object's mass; the protocol's 1 kg unless a caller (the
    ground-truth filter) simulates a realistic mass.
    """
    mass_kg = checked_mass_kg(mass_kg)
    verts = validation.hand_vertices(hand_verts)
    faces = validation.hand_faces(hand_faces, verts.shape[1], closed=False)
    gravity = gravity_vector(gravity_dir)
    indices = faces.reshape(-1).tolist()
    with cache_or_temporary(cache) as objects:
        try:
            parts = objects.convex_parts(obj_mesh, vhacd_resolution)
        except RuntimeError as exc:
            warnings.warn(f"{exc}; every grasp of this object counts {FAILED_SD_CM} cm", stacklevel=2)
            return np.full(len(verts), FAILED_SD_CM)
        return simulate_each(verts, lambda client, hand: _displacement_m(
            client, hand, indices, parts, gravity, stop_above_cm / 100.0, mass_kg), progress=progress)


def simulate_each(items: Sequence, displacement_m: Callable[[int, Any], float], *,
                  progress: bool = False) -> np.ndarray:
    """(len(items),) cm: ``displacement_m(client, item)`` (a distance in m) for each item, all in one
    PyBullet DIRECT client; a simulation that fails (PyBullet error or non-finite result) counts
    ``FAILED_SD_CM``."""
    out = np.full(len(items), FAILED_SD_CM)
    client = pybullet.connect(pybullet.DIRECT)
    try:
        for g, item in enumerate(tqdm(items, desc="simulation", unit="grasp", disable=not progress)):
            try:
                moved = displacement_m(client, item)
            except pybullet.error:
                continue
            if math.isfinite(moved):
                out[g] = moved * 100.0
    finally:
        pybullet.disconnect(physicsClientId=client)
    return out
