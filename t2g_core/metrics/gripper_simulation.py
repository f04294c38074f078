"""Gripper simulation check: does a parallel-jaw gripper closed at the grasp lift and shake the object?

Protocol (PyBullet, DIRECT, time step 1/240 s, 150 solver iterations; the
object's VHACD convex decomposition as in ``simulation``): the object floats
free at its realistic mass (``t2g_core.metrics.mass.object_mass_kg``: mesh volume
x its category's material density, clamped to 0.05-1.0 kg, or the mass given) with friction ``OBJECT_FRICTION``.
The gripper (``GripperConfig``: a palm box and two finger boxes on prismatic
joints) stands at the grasp with its fingers at the pre-grasp opening, moved
by a fixed constraint. Without gravity the fingers close, position-controlled
towards each other with ``force_n`` each (``CLOSE_S``); then gravity (9.8 m/s^2
along ``gravity_dir``, object frame) acts, the gripper lifts ``LIFT_M`` against
it (``LIFT_S``) and shakes ``SHAKE_AMPLITUDE_M`` along three axes at
``SHAKE_HZ`` (``SHAKE_S``). Success: both fingers still touch the object at the
end (it stays between them). A grasp wider than the gripper opens, or whose
pose is not finite, fails without simulating.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np
import pybullet
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.gripper.config import GripperConfig
from t2g_core.metrics.convex_decomposition import VHACD_RESOLUTION, ConvexDecomposition
from t2g_core.metrics.mass import checked_mass_kg, object_mass_kg
from t2g_core.metrics.object_cache import ObjectCache, cache_or_temporary
from t2g_core.metrics.simulation import GRAVITY_M_S2, TIME_STEP_S, add_object, gravity_vector, reset_world

OBJECT_FRICTION, OBJECT_RESTITUTION = 1.0, 0.0
FINGER_MASS_KG, PALM_MASS_KG = 0.05, 0.7
FINGER_SPEED_M_S = 0.1
CLOSE_S, LIFT_S, SHAKE_S = 0.3, 0.4, 0.6
LIFT_M = 0.1
SHAKE_AMPLITUDE_M, SHAKE_HZ = 0.02, 2.0
CHECK_EVERY = 30  # steps between early-stop checks: a grasp that lost the object stops there


def _gripper(client: int, pose: np.ndarray, opening: float, cfg: GripperConfig) -> tuple[int, int]:
    """The gripper body at a grasp frame (4, 4) with fingers ``opening`` apart, and its constraint."""
    t, fy = cfg.finger_thickness, cfg.finger_width
    palm_half = [0.5 * v for v in cfg.palm_size]
    palm_z = -cfg.palm_offset - palm_half[2]  # palm centre behind the palm face, grasp frame
    palm = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=palm_half, collisionFramePosition=[0, 0, palm_z],
                                         physicsClientId=client)
    finger = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=[0.5 * t, 0.5 * fy, 0.5 * cfg.finger_depth],
                                           physicsClientId=client)
    finger_z = cfg.tip_z - 0.5 * cfg.finger_depth
    side = 0.5 * opening + 0.5 * t
    position = pose[:3, 3]
    quat = Rotation.from_matrix(pose[:3, :3]).as_quat()
    # base frame = grasp frame; the palm box sits behind it (its collision frame offset)
    body = pybullet.createMultiBody(
        baseMass=PALM_MASS_KG, baseCollisionShapeIndex=palm, basePosition=position.tolist(),
        baseOrientation=quat.tolist(),
        linkMasses=[FINGER_MASS_KG, FINGER_MASS_KG], linkCollisionShapeIndices=[finger, finger],
        linkVisualShapeIndices=[-1, -1], linkPositions=[[-side, 0, finger_z], [side, 0, finger_z]],
        linkOrientations=[[0, 0, 0, 1]] * 2, linkInertialFramePositions=[[0, 0, 0]] * 2,
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2, linkParentIndices=[0, 0],
        linkJointTypes=[pybullet.JOINT_PRISMATIC] * 2, linkJointAxis=[[1, 0, 0], [-1, 0, 0]],
        physicsClientId=client)
    for link in (0, 1):
        pybullet.changeDynamics(body, link, lateralFriction=cfg.friction, jointLowerLimit=0.0,
                                jointUpperLimit=0.5 * opening, physicsClientId=client)
    pybullet.changeDynamics(body, -1, lateralFriction=cfg.friction, physicsClientId=client)
    constraint = pybullet.createConstraint(body, -1, -1, -1, pybullet.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                           position.tolist(), childFrameOrientation=quat.tolist(),
                                           physicsClientId=client)
    pybullet.changeConstraint(constraint, maxForce=2000.0, physicsClientId=client)
    return body, constraint


def _hold(client: int, pose: np.ndarray, width: float, parts: ConvexDecomposition, mass_kg: float,
          gravity: list[float], cfg: GripperConfig) -> bool:
    """One grasp from a clean world: True when the object is still between both fingers at the end."""
    reset_world(client, [0.0, 0.0, 0.0])
    obj = add_object(client, parts, mass_kg, OBJECT_FRICTION, OBJECT_RESTITUTION)
    opening = float(cfg.opening(width))
    body, constraint = _gripper(client, pose, opening, cfg)
    for link in (0, 1):
        pybullet.setJointMotorControl2(body, link, pybullet.POSITION_CONTROL, targetPosition=0.5 * opening,
                                       force=cfg.force_n, maxVelocity=FINGER_SPEED_M_S, physicsClientId=client)
    quat = Rotation.from_matrix(pose[:3, :3]).as_quat().tolist()
    up = -np.asarray(gravity) / GRAVITY_M_S2
    phases = np.array([0.0, 2.1, 4.2])
    axes = np.linalg.svd(up[None])[2]  # up and two directions across it
    step_count = {"close": round(CLOSE_S / TIME_STEP_S), "lift": round(LIFT_S / TIME_STEP_S),
                  "shake": round(SHAKE_S / TIME_STEP_S)}
    step = 0
    for stage, count in step_count.items():
        if stage == "lift":
            pybullet.setGravity(*gravity, physicsClientId=client)
        for i in range(1, count + 1):
            if stage == "close":
                offset = np.zeros(3)
            elif stage == "lift":
                offset = up * LIFT_M * 0.5 * (1.0 - math.cos(math.pi * i / count))
            else:
                s = i * TIME_STEP_S
                wobble = SHAKE_AMPLITUDE_M * np.sin(2 * math.pi * SHAKE_HZ * s + phases) * np.sin(math.pi * i / count)
                offset = up * LIFT_M + wobble @ axes
            if stage != "close":
                pybullet.changeConstraint(constraint, (pose[:3, 3] + offset).tolist(), quat, maxForce=2000.0,
                                          physicsClientId=client)
            pybullet.stepSimulation(physicsClientId=client)
            step += 1
            if stage != "close" and step % CHECK_EVERY == 0 and not _between(client, body, obj):
                return False
    return _between(client, body, obj)


def _between(client: int, gripper: int, obj: int) -> bool:
    """Both fingers touch the object."""
    return all(len(pybullet.getContactPoints(gripper, obj, linkIndexA=link, physicsClientId=client)) > 0
               for link in (0, 1))


def gripper_hold(
    poses: ArrayLike,
    widths: ArrayLike,
    obj_mesh: PartMesh,
    *,
    config: GripperConfig = GripperConfig(),
    mass_kg: float | None = None,
    gravity_dir: Sequence[float] = (0.0, 0.0, -1.0),
    vhacd_resolution: int = VHACD_RESOLUTION,
    cache: ObjectCache | None = None,
) -> np.ndarray:
    """(G,) bool: the gripper closed at each grasp holds the object through the lift and shake.

    poses: (G, 4, 4) grasp frames in the object's frame (m; ``t2g_core.gripper`` convention);
    widths: (G,) m. mass_kg: the object's mass (default ``object_mass_kg``). gravity_dir: the
    direction of gravity in the object frame (default -z). A grasp whose simulation fails
    (PyBullet error or a non-finite state), every grasp when VHACD fails (with a warning), and a
    grasp wider than ``config.max_width`` or with a non-finite pose counts as not held.
    """
    poses = np.asarray(poses, dtype=np.float64)
    widths = np.asarray(widths, dtype=np.float64).reshape(-1)
    if poses.ndim != 3 or poses.shape[1:] != (4, 4) or len(poses) != len(widths):
        raise InputError(f"poses must be (G, 4, 4) and widths (G,), got {poses.shape} and {widths.shape}")
    if mass_kg is not None:
        mass_kg = checked_mass_kg(mass_kg)
    gravity = gravity_vector(gravity_dir)
    out = np.zeros(len(poses), dtype=bool)
    runnable = np.isfinite(poses).all(axis=(1, 2)) & np.isfinite(widths) & (widths <= config.max_width) \
        & (widths > 0)
    if not runnable.any():
        return out
    with cache_or_temporary(cache) as objects:
        try:
            parts = objects.convex_parts(obj_mesh, vhacd_resolution)
        except RuntimeError as exc:
            warnings.warn(f"{exc}; no gripper grasp of this object counts as held", stacklevel=2)
            return out
        mass = object_mass_kg(obj_mesh, cache=objects) if mass_kg is None else float(mass_kg)
        client = pybullet.connect(pybullet.DIRECT)
        try:
            for g in np.flatnonzero(runnable):
                try:
                    out[g] = _hold(client, poses[g], float(widths[g]), parts, mass, gravity, config)
                except pybullet.error:
                    continue
        finally:
            pybullet.disconnect(physicsClientId=client)
    return out
