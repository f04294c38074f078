"""The part a prompt means when none of its words names one, by sentence-embedding similarity.

"Hold the mug where the coffee is" names the mug but no part word the parser
knows. Each part has short descriptions (``assets/text/part_descriptions.yaml``:
"the part that holds the drink"); every description becomes a reference
sentence "grasp the mug by the part that holds the drink", and the prompt
takes the part of its most similar reference (cosine of sentence embeddings)
when the description adds meaning, i.e. the similarity is clearly above that
of the bare request "grasp the mug" (its *lift*), and clearly above the best
reference of any other part (its *margin*). Otherwise nothing is matched and
the caller asks the user to name a part: "grasp the wheel of the mug" names a
part the mug does not have, and its best reference lifts it by no more than
any sentence about the mug would.

This module is torch-free: the caller passes ``embed``, a function from
sentences to unit-length embeddings (the pipeline's frozen text encoder).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

import numpy as np

from t2g_core.domain.assets import load_yaml_asset
from t2g_core.domain.taxonomy import CATEGORY_BY_KEY

#: Chosen on the development phrasings (tests/assets/parser_dev_prompts.yaml), never on the frozen ones,
#: so that a part the object lacks gets no answer and a phrasing the words leave open no wrong one.
MIN_LIFT = 0.07
MIN_MARGIN = 0.02

Embed = Callable[[list[str]], np.ndarray]


@dataclass(frozen=True)
class MeaningMatch:
    """The part a prompt means: taxonomy keys, the description it matched, the cosine similarity, its
    lift over the bare request's similarity and its margin over the best reference of any other part."""

    category: str
    part: str
    description: str
    similarity: float
    lift: float
    margin: float


@lru_cache(maxsize=1)
def part_descriptions() -> dict[str, dict[str, tuple[str, ...]]]:
    """{category: {part: descriptions}} from the shipped asset; every key is a taxonomy key."""
    raw = load_yaml_asset("text", "part_descriptions.yaml")
    out: dict[str, dict[str, tuple[str, ...]]] = {}
    for category, parts in raw.items():
        known = CATEGORY_BY_KEY[category].parts  # a KeyError here is a broken asset, caught by the tests
        if set(parts) - set(known):
            raise ValueError(f"part_descriptions.yaml: {category} has no parts {sorted(set(parts) - set(known))}")
        out[category] = {part: tuple(str(d) for d in descriptions) for part, descriptions in parts.items()}
    return out


def reference_sentence(category: str, description: str | None = None) -> str:
    """The sentence a description is compared in: "grasp the <object> by <description>"; without one,
    the bare request "grasp the <object>"."""
    bare = f"grasp the {CATEGORY_BY_KEY[category].display}"
    return bare if description is None else f"{bare} by {description}"


class PartMeaning:
    """Matches prompts to parts by meaning; embeds the reference sentences once per category."""

    def __init__(self, embed: Embed, *, min_lift: float = MIN_LIFT, min_margin: float = MIN_MARGIN):
        self.embed = embed
        self.min_lift, self.min_margin = float(min_lift), float(min_margin)
        self._refs: dict[str, tuple[list[tuple[str, str]], np.ndarray]] = {}

    def _references(self, category: str) -> tuple[list[tuple[str, str]], np.ndarray]:
        """(part, description) rows and their embeddings, the bare request's last."""
        if category not in self._refs:
            rows = [(part, d) for part, ds in part_descriptions().get(category, {}).items() for d in ds]
            sentences = [reference_sentence(category, d) for _, d in rows] + [reference_sentence(category)]
            self._refs[category] = (rows, np.asarray(self.embed(sentences), np.float64))
        return self._refs[category]

    def match(self, prompt: str, category: str) -> MeaningMatch | None:
        """The part of ``category`` (a taxonomy key) that ``prompt`` means, or None when no description
        lifts it enough or two parts are too close to call."""
        rows, emb = self._references(category)
        if len(rows) < 2:
            return None  # nothing to tell apart
        sims = emb @ np.asarray(self.embed([prompt])[0], np.float64)
        sims, bare = sims[:-1], float(sims[-1])
        best = int(np.argmax(sims))
        part, description = rows[best]
        margin = float(sims[best] - max(s for (p, _), s in zip(rows, sims) if p != part))
        lift = float(sims[best]) - bare
        if lift < self.min_lift or margin < self.min_margin:
            return None
        return MeaningMatch(category, part, description, float(sims[best]), lift, margin)
