"""The frozen set of free, hand-written phrasings the personalised rows of ``t2g eval`` ask with.

``assets/eval/free_prompts.yaml`` holds, per (category, part), phrasings written
by hand without the prompt parser's vocabulary or the paraphrase bank. They
measure what a user's own words get, so neither the parser nor the training
text may be tuned on them.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from t2g_core.domain import taxonomy
from t2g_core.domain.assets import load_yaml_asset
from t2g_core.errors import InputError


@lru_cache(maxsize=1)
def free_prompts() -> dict[str, dict[str, tuple[str, ...]]]:
    """category key -> part key -> its free phrasings (each tuple non-empty)."""
    raw = load_yaml_asset("eval", "free_prompts.yaml")
    return {str(cat): {str(part): tuple(str(p) for p in phrasings) for part, phrasings in parts.items()}
            for cat, parts in raw.items()}


def sample_free_prompt(category: str, part: str, rng: np.random.Generator) -> str:
    """One free phrasing asking for ``part`` of ``category`` (taxonomy keys), drawn with ``rng``."""
    known = free_prompts().get(category, {}).get(part)
    if not known:
        cat = taxonomy.CATEGORY_BY_KEY.get(category)
        raise InputError(f"no free phrasings for the {part!r} of {category!r} in assets/eval/free_prompts.yaml"
                         + ("" if cat is None else f" (its parts: {', '.join(cat.parts)})"))
    return known[int(rng.integers(len(known)))]
