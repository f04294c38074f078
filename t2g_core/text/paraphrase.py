"""Personalised prompts: rule-based paraphrases of the template prompt.

The paper trains on semi-automatic, personalised text besides the template
"Grasp the [part] of the [category]". This bank composes a phrasing from a
pattern ("{verb} the {cat} by its {part}"), a verb, words for the part and
the category (taxonomy synonyms and shipped extras), and a politeness
wrapper ("could you ...?"), all from ``assets/text/paraphrase_bank.yaml``.

Splits: ``train`` uses only training patterns, verbs, wrappers and words;
``heldout`` uses only held-out patterns (with every verb, wrapper and word,
so held-out verbs and words are unseen in training too). The two sets are
disjoint. Every phrasing parses back to its (category, part) with
:func:`t2g_core.text.prompt_parse.parse_prompt`.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from t2g_core.domain import taxonomy
from t2g_core.domain.assets import load_yaml_asset
from t2g_core.errors import InputError
from t2g_core.text.vocabulary import vocabulary

SPLITS = ("train", "heldout")
STYLES = ("template", "personalised", "heldout")
_DEFAULT_SEED = 0  # seed=None still gives one fixed, well-mixed order


@dataclass(frozen=True)
class _Group:
    """Patterns that share a kind (imperative or statement) and the wrappers that fit them."""

    patterns: tuple[str, ...]
    wrappers: tuple[str, ...]


@dataclass(frozen=True)
class _Parts:
    """The components one (category, part, split) composes its phrasings from."""

    groups: tuple[_Group, ...]
    verbs: tuple[str, ...]
    part_words: tuple[str, ...]
    cat_words: tuple[str, ...]

    def group_count(self, g: _Group) -> int:
        return len(g.patterns) * len(g.wrappers) * len(self.verbs) * len(self.part_words) * len(self.cat_words)

    @property
    def count(self) -> int:
        return sum(self.group_count(g) for g in self.groups)


def paraphrases(
    category: str, part: str, *, split: str = "train", n: int | None = None, seed: int | None = None
) -> list[str]:
    """Distinct phrasings asking to grasp ``part`` of ``category``.

    ``n`` None gives all of them; otherwise ``n`` distinct ones (at most all),
    drawn without replacement. The order is deterministic for a ``seed``
    (``None`` means one fixed default order).
    """
    comp = _components(category, part, split)
    if n is not None and n < 0:
        raise InputError(f"n must be >= 0, got {n}")
    rng = np.random.default_rng(_DEFAULT_SEED if seed is None else seed)
    k = comp.count if n is None else min(n, comp.count)
    idx = rng.choice(comp.count, size=k, replace=False)
    return [_render(comp, int(i)) for i in idx]


def sample_prompt(
    category: str, part: str, *, style: str = "template", rng: np.random.Generator | None = None
) -> str:
    """One prompt for training or evaluation.

    ``template``: the paper's template; ``personalised``: a random train-split
    paraphrase; ``heldout``: a random held-out paraphrase (test only).
    """
    if style not in STYLES:
        raise InputError(f"unknown prompt style {style!r}; choose one of {', '.join(STYLES)}")
    if style == "template":
        _check(category, part)
        return taxonomy.template_prompt(category, part)
    comp = _components(category, part, "train" if style == "personalised" else "heldout")
    rng = rng if rng is not None else np.random.default_rng()
    return _render(comp, int(rng.integers(comp.count)))


def _render(comp: _Parts, index: int) -> str:
    for g in comp.groups:
        if index < comp.group_count(g):
            break
        index -= comp.group_count(g)
    index, i_cat = divmod(index, len(comp.cat_words))
    index, i_part = divmod(index, len(comp.part_words))
    index, i_verb = divmod(index, len(comp.verbs))
    i_pat, i_wrap = divmod(index, len(g.wrappers))
    cat = comp.cat_words[i_cat]
    core = g.patterns[i_pat].format(
        verb=comp.verbs[i_verb], part=comp.part_words[i_part], cat=cat, cat_s=_possessive(cat)
    )
    text = g.wrappers[i_wrap].format(core)
    return text[0].upper() + text[1:]


def _possessive(word: str) -> str:
    return word + ("'" if word.endswith("s") else "'s")


@lru_cache(maxsize=1)
def _bank() -> dict:
    return load_yaml_asset("text", "paraphrase_bank.yaml")


def _check(category: str, part: str) -> None:
    cat = taxonomy.CATEGORY_BY_KEY.get(category)
    if cat is None:
        raise InputError(f"unknown category {category!r}; known: {', '.join(taxonomy.CATEGORY_BY_KEY)}")
    if part not in cat.parts:
        raise InputError(f"{category!r} has no part {part!r}; parts: {', '.join(cat.parts)}")


@lru_cache(maxsize=None)
def word_split(category: str, part: str) -> tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...], tuple[str, ...]]:
    """(train part words, held-out part words, train category words, held-out category words).

    A word naming another part of the category is left out; a word naming both
    the category and this part is a category word, unless it is the part's
    display form ("pan"). Of three or more words the last (never the display
    form, which comes first) is held out.
    """
    _check(category, part)
    vocab = vocabulary()
    odd = _bank()["not_for"].get(category, {}).get(part, ())
    part_displays = {vocab.display(p) for p in vocab.parts[category]}
    others = {w for p in vocab.parts[category] if p != part for w in vocab.forms_of_part(category, p)}
    cat_words = tuple(w for w in vocab.category_forms[category] if w not in part_displays)
    part_words = tuple(
        w for w in vocab.forms_of_part(category, part) if w not in others and w not in cat_words and w not in odd
    )
    return (*_hold_out_last(part_words), *_hold_out_last(cat_words))


def _hold_out_last(words: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    return (words[:-1], words[-1:]) if len(words) >= 3 else (words, ())


@lru_cache(maxsize=None)
def _components(category: str, part: str, split: str) -> _Parts:
    if split not in SPLITS:
        raise InputError(f"unknown split {split!r}; choose one of {', '.join(SPLITS)}")
    bank = _bank()
    part_train, part_held, cat_train, cat_held = word_split(category, part)
    kinds = ("imperative", "statement")
    pat, wrap = bank["patterns"], bank["wrappers"]
    if split == "train":
        groups = tuple(_Group(tuple(pat["train"][k]), tuple(wrap["train"][k])) for k in kinds)
        return _Parts(groups, tuple(bank["verbs"]["train"]), part_train, cat_train)
    groups = tuple(_Group(tuple(pat["heldout"][k]), tuple(wrap["train"][k] + wrap["heldout"][k])) for k in kinds)
    verbs = tuple(bank["verbs"]["train"] + bank["verbs"]["heldout"])
    return _Parts(groups, verbs, part_train + part_held, cat_train + cat_held)
