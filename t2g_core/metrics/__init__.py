"""The field's hand-grasp metrics; docs/METRICS.md says how each is computed and how ``t2g eval`` pools them.

Inputs are plain arrays in metres in the object's canonical frame: hand
vertices (G, V, 3), hand faces (F, 3) of a closed surface, joints
(G, 21, 3), and the object as a watertight ``PartMesh``. Each metric returns
per-grasp numpy arrays (cm, cm^3) or a percent; ``summarise`` turns pooled
per-grasp arrays into one ``t2g eval`` row. Pass one ``ObjectCache`` to
reuse per-object work (voxels, convex parts, proximity) across calls.
"""
from t2g_core.metrics.contact import contact_ratio, fingers_in_contact, grasp_in_contact, vertices_in_contact
from t2g_core.metrics.diversity import diversity
from t2g_core.metrics.gripper_simulation import gripper_hold
from t2g_core.metrics.mass import object_mass_kg
from t2g_core.metrics.intersection_volume import solid_intersection_volume_cm3
from t2g_core.metrics.object_cache import ObjectCache
from t2g_core.metrics.part_labels import NO_CONTACT, contact_part_labels, part_accuracy
from t2g_core.metrics.penetration import penetration_depth_cm
from t2g_core.metrics.simulation import simulation_displacement_cm
from t2g_core.metrics.summary import ROW_KEYS, summarise

__all__ = [
    "NO_CONTACT",
    "ROW_KEYS",
    "ObjectCache",
    "contact_part_labels",
    "contact_ratio",
    "diversity",
    "fingers_in_contact",
    "grasp_in_contact",
    "gripper_hold",
    "object_mass_kg",
    "part_accuracy",
    "penetration_depth_cm",
    "simulation_displacement_cm",
    "solid_intersection_volume_cm3",
    "summarise",
    "vertices_in_contact",
]
