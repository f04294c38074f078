"""Deterministic instance splits of the procedural objects, by seed range.

Scheme: an object instance is ``(category, seed)`` (see
``t2g_core.data.objects.generate_object``). Each split owns a disjoint block
of ``SPLIT_SIZE`` seeds, the same for every category:

    train  [0, 1e6)   val  [1e6, 2e6)   test  [2e6, 3e6)   unseen  [3e6, 4e6)

and ``instance_seeds`` hands out the first ``count`` seeds of a block, so a
larger dataset extends a smaller one. Seen categories have instances in
train, val and test only; unseen categories (spatula, ladle) only in
"unseen", so no model ever trains on them.
"""
from __future__ import annotations

from t2g_core.domain.schema import SPLITS
from t2g_core.domain.taxonomy import CATEGORY_BY_KEY
from t2g_core.errors import InputError

SPLIT_SIZE = 1_000_000
SPLIT_START: dict[str, int] = {name: i * SPLIT_SIZE for i, name in enumerate(SPLITS)}


def splits_for(category: str) -> tuple[str, ...]:
    """The splits that hold instances of ``category``."""
    if category not in CATEGORY_BY_KEY:
        raise InputError(f"unknown category {category!r}; known: {', '.join(CATEGORY_BY_KEY)}")
    return ("unseen",) if CATEGORY_BY_KEY[category].unseen else tuple(s for s in SPLITS if s != "unseen")


def instance_seeds(category: str, split: str, count: int) -> list[int]:
    """The first ``count`` instance seeds of ``category`` in ``split``, in order.

    Raises InputError for an unknown category or split, a split the category
    does not appear in, or a count outside 0..SPLIT_SIZE.
    """
    if split not in SPLIT_START:
        raise InputError(f"unknown split {split!r}; splits: {', '.join(SPLITS)}")
    allowed = splits_for(category)
    if split not in allowed:
        raise InputError(f"category {category!r} has no instances in split {split!r}; it appears in: "
                         f"{', '.join(allowed)}")
    if isinstance(count, bool) or not isinstance(count, int) or not 0 <= count <= SPLIT_SIZE:
        raise InputError(f"count must be an integer in 0..{SPLIT_SIZE}, got {count!r}")
    start = SPLIT_START[split]
    return list(range(start, start + count))


def split_of_seed(seed: int) -> str:
    """The split whose seed block holds ``seed``; raises InputError outside all blocks."""
    for name, start in SPLIT_START.items():
        if start <= seed < start + SPLIT_SIZE:
            return name
    raise InputError(f"seed {seed!r} lies outside every split (0..{len(SPLITS) * SPLIT_SIZE - 1})")
