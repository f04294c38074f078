"""Procedural, part-labelled, watertight objects of every taxonomy category.

``generate_object(category, seed) -> PartMesh`` builds one instance (metres)
whose faces carry the category's part labels in the taxonomy's order; each
category has several families (designs), ``object_family(category, seed)``
names an instance's and ``PartMesh.family`` records it;
``rest_pose.random_resting_pose`` lays a mesh in a random stable pose;
``list_categories()`` names the categories offered. Canonical frame: the
object's main axis is +z, its lowest point lies on z = 0 and the axis passes
through x = y = 0. Vessels (mug, bottle, pump dispenser, wine glass, frying
pan, ladle) stand upright with their opening or top up and any side handle or
spout towards +x; tools (knife, scissors, hammer, screwdriver, flashlight,
spatula) run from the grip end at z = 0 to the working end, flat parts lying
in the x-z plane, thin along y. Each category module documents its sizes.
"""
from t2g_core.data.objects.registry import ObjectSpec, generate_object, list_categories, object_family, object_spec

__all__ = ["ObjectSpec", "generate_object", "list_categories", "object_family", "object_spec"]
