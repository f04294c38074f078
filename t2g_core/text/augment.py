"""Rewrites of training prompts that keep the part and vary what does not name it.

A network trained on a few hundred phrasings per part learns their exact
tokens: an unseen object word ("omelette pan") or extra words around the
request ("..., holding it at the handle") then move its reading of the part.
These rewrites teach it that the part word carries the meaning: the object's
name becomes a generic noun ("grasp the handle of the object"; the cloud shows
what the object is), or a clause that names no part is added before or after
the request ("gently, grasp ...", "... with one hand"). The words come from the
``augment`` section of ``assets/text/paraphrase_bank.yaml`` and are disjoint from
the held-out verbs, wrappers and patterns, so held-out evaluations stay unseen.
"""
from __future__ import annotations

import re
import zlib
from functools import lru_cache

import numpy as np

from t2g_core.errors import InputError
from t2g_core.text.paraphrase import _bank, word_split

REWRITES = ("generic_object", "filler", "both")
PER_PROMPT = 2  # rewrites of each prompt: the training set of prompts stays finite, so it is encoded once


def _words() -> dict:
    """The bank's ``augment`` section (the paraphrase module's cached copy of the file)."""
    return _bank()["augment"]


def _whole_words(forms: tuple[str, ...]) -> re.Pattern:
    """Any of ``forms`` as whole words, longest first (so "frying pan" wins over "pan")."""
    forms = tuple(sorted(forms, key=len, reverse=True))
    return re.compile(r"\b(" + "|".join(re.escape(f) for f in forms) + r")\b", re.IGNORECASE)


@lru_cache(maxsize=None)
def _patterns(category: str, part: str) -> tuple[re.Pattern, re.Pattern]:
    """(the train words for ``category``, every word for ``part``) as whole-word patterns; a category
    or part the taxonomy lacks (a user's dataset) is named by its key ("tea_pot" -> "tea pot")."""
    try:
        part_train, part_held, cat_train, _ = word_split(category, part)
    except InputError:
        return _whole_words((category.replace("_", " "),)), _whole_words((part.replace("_", " "),))
    return _whole_words(cat_train), _whole_words(part_train + part_held)


def generic_object(prompt: str, category: str, part: str, rng: np.random.Generator) -> str:
    """``prompt`` with its first name of ``category`` replaced by a generic noun ("object", "thing", ...);
    unchanged when no train word of the category occurs in it outside the part's words ("glass" in
    "the glass part of the wine glass" is the part's)."""
    objects, parts = _patterns(category, part)
    taken = [m.span() for m in parts.finditer(prompt)]
    for m in objects.finditer(prompt):
        if not any(m.start() < end and start < m.end() for start, end in taken):
            nouns = _words()["generic_objects"]
            return prompt[: m.start()] + nouns[int(rng.integers(len(nouns)))] + prompt[m.end():]
    return prompt


def add_filler(prompt: str, rng: np.random.Generator) -> str:
    """``prompt`` with a clause that names no part before it ("Gently, grasp ...") or after it
    ("... with one hand", kept before a closing "?" or ".")."""
    words = _words()
    if rng.random() < 0.5:
        prefix = words["prefixes"][int(rng.integers(len(words["prefixes"])))]
        text = f"{prefix} {prompt[:1].lower()}{prompt[1:]}"
    else:
        suffix = words["suffixes"][int(rng.integers(len(words["suffixes"])))]
        body, end = (prompt[:-1], prompt[-1]) if prompt[-1:] in "?." else (prompt, "")
        text = f"{body} {suffix}{end}"
    return text[:1].upper() + text[1:]


def rewrite(prompt: str, category: str, part: str, rng: np.random.Generator) -> str:
    """One random rewrite of a training prompt for (``category``, ``part``): a generic object noun, a
    filler clause, or both (``REWRITES``, equally likely)."""
    kind = REWRITES[int(rng.integers(len(REWRITES)))]
    if kind != "filler":
        prompt = generic_object(prompt, category, part, rng)
    if kind != "generic_object":
        prompt = add_filler(prompt, rng)
    return prompt


@lru_cache(maxsize=None)
def rewrites(prompt: str, category: str, part: str) -> tuple[str, ...]:
    """The ``PER_PROMPT`` rewrites of ``prompt`` that training draws from, the same in every process
    (seeded by the prompt's CRC-32)."""
    seed = zlib.crc32(prompt.encode("utf-8"))
    return tuple(rewrite(prompt, category, part, np.random.default_rng([k, seed])) for k in range(PER_PROMPT))
