"""Registry of the procedural object generators, one per taxonomy category.

Each category module (``mug``, ``bottle``, ...) offers ``FAMILIES``, the
names of its structurally different designs (a mug's round, D-shaped, square
and loop handles), ``generate(rng, family) -> PartMesh`` and ``EXTENTS``, the
range (metres) its bounding box spans along named axes over all families.
``generate_object`` draws the family from the instance seed (uniformly, on a
stream of its own, so ``object_family`` names it without building the mesh),
then seeds the generator from the category and the seed: one seed gives the
same mesh on every machine and run. The mesh records its family in
``PartMesh.family``.
"""
from __future__ import annotations

import dataclasses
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
    families: names of the category's designs, drawn uniformly per seed.
    """

    category: str
    generate: Callable[[np.random.Generator, str], PartMesh]
    extents: MappingProxyType
    families: tuple[str, ...]


def _spec(module: ModuleType) -> ObjectSpec:
    key = module.__name__.rsplit(".", 1)[-1]  # module names are the category keys
    return ObjectSpec(key, module.generate, MappingProxyType(dict(module.EXTENTS)), tuple(module.FAMILIES))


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


def _check_seed(seed: int) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def object_family(category: str, seed: int) -> str:
    """The family of the ``(category, seed)`` instance, without building its mesh."""
    spec = object_spec(category)
    rng = np.random.default_rng([_check_seed(seed), zlib.crc32(category.encode()), 1])
    return spec.families[int(rng.integers(len(spec.families)))]


def generate_object(category: str, seed: int, family: str | None = None) -> PartMesh:
    """A watertight part-labelled mesh of one ``category`` instance (metres, canonical frame).

    seed: any non-negative integer; the same (category, seed) always gives the
    same mesh. family: one of ``object_spec(category).families`` to build that
    design from the seed's other parameters instead of the seed's own family.
    Frames are documented per category module: main axis +z, lowest point on
    z = 0, axis through x = y = 0. The mesh's ``family`` names its design.
    """
    spec = object_spec(category)
    seed = _check_seed(seed)
    if family is None:
        family = object_family(category, seed)
    elif family not in spec.families:
        raise InputError(f"{category} has no family {family!r}; known: {', '.join(spec.families)}")
    rng = np.random.default_rng([seed, zlib.crc32(category.encode())])
    return dataclasses.replace(spec.generate(rng, family), family=family)
