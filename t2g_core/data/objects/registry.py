"""Registry of the procedural object generators, one per taxonomy category.

Each category module (``mug``, ``bottle``, ...) offers ``generate(rng) ->
PartMesh`` and ``EXTENTS``, the range (metres) its bounding box spans along
named axes. ``generate_object`` seeds a generator from the category and the
instance seed, so one seed gives the same mesh on every machine and run.
"""
from __future__ import annotations

import zlib
from collections.abc import Callable
from dataclasses import dataclass
from types import MappingProxyType, ModuleType

import numpy as np

from t2g_core.data.objects import (bottle, flashlight, frying_pan, hammer, knife, ladle, mug, pump_dispenser,
                                   scissors, screwdriver, spatula, wine_glass)
from t2g_core.domain.taxonomy import CATEGORIES
from t2g_core.errors import InputError
from t2g_core.geometry.part_mesh import PartMesh


@dataclass(frozen=True)
class ObjectSpec:
    """What a category's generator promises.

    extents: axis name ("x", "y", "z") -> (min, max) bounding-box size along it, metres.
    """

    category: str
    generate: Callable[[np.random.Generator], PartMesh]
    extents: MappingProxyType


def _spec(module: ModuleType) -> ObjectSpec:
    key = module.__name__.rsplit(".", 1)[-1]  # module names are the category keys
    return ObjectSpec(key, module.generate, MappingProxyType(dict(module.EXTENTS)))


_MODULES = (mug, bottle, knife, scissors, hammer, frying_pan, screwdriver, pump_dispenser, wine_glass, flashlight,
            spatula, ladle)
SPECS: dict[str, ObjectSpec] = {c.key: s for c in CATEGORIES for s in map(_spec, _MODULES) if s.category == c.key}


def list_categories() -> tuple[str, ...]:
    """Category keys with a generator, in the taxonomy's order (seen first, then unseen)."""
    return tuple(SPECS)


def object_spec(category: str) -> ObjectSpec:
    """The spec of ``category``; raises InputError for an unknown key."""
    if category not in SPECS:
        raise InputError(f"no object generator for category {category!r}; known: {', '.join(SPECS)}")
    return SPECS[category]


def generate_object(category: str, seed: int) -> PartMesh:
    """A watertight part-labelled mesh of one ``category`` instance (metres, canonical frame).

    seed: any non-negative integer; the same (category, seed) always gives the
    same mesh. Frames are documented per category module: main axis +z,
    lowest point on z = 0, axis through x = y = 0.
    """
    spec = object_spec(category)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    rng = np.random.default_rng([int(seed), zlib.crc32(category.encode())])
    return spec.generate(rng)
