"""Realistic object masses: for the ground-truth simulation filter and the gripper check.

The field's simulation metric weighs every object at 1 kg, a protocol
constant that keeps numbers comparable between papers; ``t2g eval`` keeps it
for SD. A real bottle held by its cap, or a wine glass by its stem, weighs
far less, and a grasp that holds the real object is a good training grasp
(or robot grasp) even when it would drop a 1 kg one. So the ground-truth
filter and the gripper check weigh each object at its own mass:
its mesh volume times a density typical of its material, clamped to
``MASS_RANGE_KG``. Procedural mugs and wine glasses are hollow shells, so the
solid material's density applies; the other objects are solid meshes of
objects that are partly hollow or mixed (a wooden handle on a steel blade),
so their density is the whole object's mass over its outer volume.
"""
from __future__ import annotations

import numpy as np

from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.metrics.object_cache import ObjectCache, cache_or_temporary

MASS_RANGE_KG = (0.05, 1.0)

# category -> (kg / m^3, what it is made of); docs/METRICS.md shows the table.
DENSITY_KG_M3: dict[str, tuple[float, str]] = {
    "mug": (2400.0, "ceramic shell"),
    "bottle": (600.0, "plastic bottle, part filled"),
    "knife": (4500.0, "steel blade, wood or plastic handle"),
    "scissors": (4000.0, "steel blades, plastic handles"),
    "hammer": (2500.0, "steel head, wooden handle"),
    "frying_pan": (2700.0, "aluminium pan, plastic handle"),
    "screwdriver": (1800.0, "steel shaft, plastic handle"),
    "pump_dispenser": (700.0, "plastic bottle, part filled"),
    "wine_glass": (2500.0, "glass shell"),
    "flashlight": (1500.0, "aluminium tube with batteries"),
    "spatula": (1200.0, "nylon or steel head, plastic handle"),
    "ladle": (2000.0, "steel or nylon, thin"),
}
DEFAULT_DENSITY_KG_M3 = 500.0  # another household object: plastic, wood or ceramic with hollows


def checked_mass_kg(mass_kg: float) -> float:
    """``mass_kg`` as a float; InputError unless it is a finite positive number of kilograms."""
    if not (np.isfinite(mass_kg) and mass_kg > 0):
        raise InputError(f"mass_kg must be a positive number of kilograms, got {mass_kg!r}")
    return float(mass_kg)


def object_mass_kg(mesh: PartMesh, *, density_kg_m3: float | None = None, cache: ObjectCache | None = None) -> float:
    """Mass (kg) of a watertight object mesh (metres): its volume times ``density_kg_m3`` (default:
    its category's, ``DENSITY_KG_M3``, else ``DEFAULT_DENSITY_KG_M3``), clamped to ``MASS_RANGE_KG``."""
    with cache_or_temporary(cache) as objects:
        tm = objects.mesh(mesh)
    volume = float(abs(tm.volume))
    if not (tm.is_watertight and np.isfinite(volume) and volume > 0):
        raise InputError(f"a {mesh.category or 'object'} mesh must be watertight with a positive volume "
                         "to weigh it; repair it or pass a mass")
    if density_kg_m3 is None:
        density_kg_m3 = DENSITY_KG_M3.get(mesh.category, (DEFAULT_DENSITY_KG_M3, ""))[0]
    return float(np.clip(volume * density_kg_m3, *MASS_RANGE_KG))
