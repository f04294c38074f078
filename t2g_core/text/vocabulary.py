"""Which words name which category and part: the taxonomy plus shipped extra words.

Built from ``t2g_core.domain.taxonomy`` (keys, display forms, synonyms), the
extra words in ``t2g_core/assets/text/vocabulary.yaml`` and, optionally, the
categories and parts of a loaded checkpoint (``known_parts``), which are
named by their keys ("tea_pot" -> "tea pot").
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping


from t2g_core.domain import taxonomy
from t2g_core.domain.assets import load_yaml_asset
from t2g_core.errors import InputError
from t2g_core.text.normalize import stem_phrase, stem_word
from t2g_core.text.phrase_match import PhraseMatcher

KnownParts = Mapping[str, "tuple[str, ...] | list[str]"]


@dataclass(frozen=True)
class Sense:
    """One meaning of a phrase: a category, or a part (optionally only for one category).

    A compound ("bottle cap") carries both a category sense and a part sense
    ``only_for`` that category.
    """

    kind: str  # "category" or "part"
    key: str
    only_for: str | None = None  # a category-specific part word


@dataclass(frozen=True)
class Vocabulary:
    """Categories, their parts, and every phrase that names one of them."""

    parts: dict[str, tuple[str, ...]]  # category key -> part keys
    category_forms: dict[str, tuple[str, ...]]  # category key -> phrases
    part_forms: dict[str, tuple[str, ...]]  # part key -> phrases valid for any category
    category_part_forms: dict[tuple[str, str], tuple[str, ...]]  # (category, part) -> extra phrases
    irregular: dict[str, str]
    destination_words: tuple[str, ...]
    negation_words: tuple[str, ...]
    determiners: tuple[str, ...]
    verb_before: tuple[str, ...]
    relation_words: dict[str, tuple[tuple[str, ...], ...]]  # kind (below, above, between) -> word lists
    contact_words: frozenset[str]  # stems of hand words: "fingers under the handle" puts them on it
    part_order: dict[str, tuple[str, ...]]  # category key -> its parts from top to bottom (3+ parts)
    matcher: PhraseMatcher[Sense]

    def display(self, key: str) -> str:
        """How a prompt says a category or part key."""
        cat = taxonomy.CATEGORY_BY_KEY.get(key)
        if cat is not None:
            return cat.display
        return taxonomy.PART_DISPLAY.get(key, key.replace("_", " "))

    def forms_of_part(self, category: str, part: str) -> tuple[str, ...]:
        """Every phrase naming ``part`` of ``category``: generic forms first, then specific ones."""
        return _unique(self.part_forms.get(part, ()) + self.category_part_forms.get((category, part), ()))

    def categories_with_part(self, part: str) -> tuple[str, ...]:
        return tuple(c for c, ps in self.parts.items() if part in ps)


def merge_known_parts(extra: KnownParts | None = None) -> dict[str, tuple[str, ...]]:
    """Taxonomy categories and parts, plus ``extra`` (e.g. from a checkpoint), as one mapping.

    Raises InputError when ``extra`` is not a mapping of category key to part keys.
    """
    merged = {c.key: tuple(c.parts) for c in taxonomy.CATEGORIES}
    if extra is None:
        return merged
    if not isinstance(extra, Mapping):
        raise InputError("known_parts must map a category key to its part keys, e.g. {'teapot': ('lid', 'handle')}")
    for cat, parts in extra.items():
        if not _is_key(cat) or isinstance(parts, str) or not all(_is_key(p) for p in parts):
            raise InputError(
                f"known_parts entry {cat!r}: {parts!r} is not a category key with a list of part keys "
                f"(lower-case words joined by '_')"
            )
        merged[cat] = _unique(merged.get(cat, ()) + tuple(parts))
    return merged


def vocabulary(known_parts: KnownParts | None = None) -> Vocabulary:
    """The vocabulary for the taxonomy plus ``known_parts`` (cached per distinct mapping)."""
    merged = merge_known_parts(known_parts)
    return _build(tuple((c, tuple(ps)) for c, ps in merged.items()))


@lru_cache(maxsize=1)
def _assets() -> dict:
    return load_yaml_asset("text", "vocabulary.yaml")


@lru_cache(maxsize=16)
def _build(parts_items: tuple[tuple[str, tuple[str, ...]], ...]) -> Vocabulary:
    data = _assets()
    parts = dict(parts_items)
    irregular = {str(k): str(v) for k, v in data["irregular_words"].items()}

    category_forms: dict[str, tuple[str, ...]] = {}
    for key in parts:
        cat = taxonomy.CATEGORY_BY_KEY.get(key)
        tax = (cat.display, *cat.synonyms) if cat else ()
        category_forms[key] = _unique((_spaced(key), *tax, *data["category_synonyms"].get(key, ())))

    all_parts = _unique(tuple(p for ps in parts.values() for p in ps))
    part_forms = {
        p: _unique((_spaced(p), taxonomy.PART_DISPLAY.get(p, _spaced(p)), *taxonomy.PART_SYNONYMS.get(p, ())))
        for p in all_parts
    }
    category_part_forms: dict[tuple[str, str], tuple[str, ...]] = {}
    for cat, by_part in data["category_part_synonyms"].items():
        for part, forms in by_part.items():
            if cat in parts and part in parts[cat]:
                category_part_forms[(cat, part)] = tuple(forms)

    matcher: PhraseMatcher[Sense] = PhraseMatcher()
    for key, forms in category_forms.items():
        for f in forms:
            matcher.add(stem_phrase(f, irregular), Sense("category", key))
    for part, forms in part_forms.items():
        for f in forms:
            matcher.add(stem_phrase(f, irregular), Sense("part", part))
    for (cat, part), forms in category_part_forms.items():
        for f in forms:
            matcher.add(stem_phrase(f, irregular), Sense("part", part, only_for=cat))
    # Compounds name both: "bottle cap", and "the mug's handle" once the possessive is gone.
    for cat, cat_parts in parts.items():
        for part in cat_parts:
            for pf in part_forms[part] + category_part_forms.get((cat, part), ()):
                for cf in category_forms[cat]:
                    phrase = stem_phrase(f"{cf} {pf}", irregular)
                    matcher.add(phrase, Sense("category", cat))
                    matcher.add(phrase, Sense("part", part, only_for=cat))

    return Vocabulary(
        parts=parts,
        category_forms=category_forms,
        part_forms=part_forms,
        category_part_forms=category_part_forms,
        irregular=irregular,
        destination_words=tuple(data["destination_words"]),
        negation_words=tuple(data["negation_words"]),
        determiners=tuple(data["determiners"]),
        verb_before=tuple(data["verb_before"]),
        relation_words={kind: tuple(tuple(ph.split()) for ph in phrases)
                        for kind, phrases in data["relation_words"].items()},
        contact_words=frozenset(stem_word(w) for w in data["contact_words"]),
        part_order={c: tuple(order) for c, order in data["part_order"].items()
                    if c in parts and set(order) == set(parts[c])},
        matcher=matcher,
    )


def _spaced(key: str) -> str:
    return key.replace("_", " ")


def _is_key(k: object) -> bool:
    return isinstance(k, str) and bool(k) and all(w.isalpha() and w.islower() for w in k.split("_"))


def _unique(items: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(items))
