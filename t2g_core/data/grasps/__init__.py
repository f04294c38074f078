"""Ground-truth grasp synthesis: grasp types, approach sampling, energies, optimiser, filters.

``synthesise_object(kit, mesh, points, normals, labels, rng, ...)`` gives the
kept grasps of one object (``ObjectGrasps``); ``hand_kit(hand)`` prepares a
hand model once. See ``synthesise.py`` for the pipeline.
"""
from t2g_core.data.grasps.filters import FilterLimits, judge
from t2g_core.data.grasps.optimise import SearchConfig
from t2g_core.data.grasps.scene import HandKit, hand_kit
from t2g_core.data.grasps.synthesise import ObjectGrasps, synthesise_object
from t2g_core.data.grasps.types import GRASP_TYPES, GraspType

__all__ = [
    "GRASP_TYPES", "FilterLimits", "GraspType", "HandKit", "ObjectGrasps", "SearchConfig", "hand_kit", "judge",
    "synthesise_object",
]
