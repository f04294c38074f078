"""Training-prompt rewrites keep the part, vary the rest, and never bring held-out text into training."""
import numpy as np
import pytest

from t2g_core.domain import taxonomy
from t2g_core.text.augment import _words, add_filler, generic_object, rewrites
from t2g_core.text.paraphrase import _bank, paraphrases, word_split
from t2g_core.text.prompt_parse import parse_prompt

TEMPLATES = [(c.key, p) for c in taxonomy.CATEGORIES for p in c.parts]


@pytest.mark.parametrize("category, part", TEMPLATES)
def test_rewrites_still_name_the_part(category, part):
    for source in [taxonomy.template_prompt(category, part), *paraphrases(category, part, n=20, seed=2)]:
        for text in rewrites(source, category, part):
            # the prompt reader needs an object word to read "the pan of the thing": put the name back
            named = text
            for noun in _words()["generic_objects"]:
                named = named.replace(f" {noun}", f" {taxonomy.CATEGORY_BY_KEY[category].display}")
            parsed = parse_prompt(named)
            assert (parsed.category, parsed.part) == (category, part), (source, text, parsed.matched)


def test_a_generic_noun_replaces_the_object_word_only():
    rng = np.random.default_rng(0)
    out = generic_object("Grasp the frying pan's handle", "frying_pan", "handle", rng)
    assert out.split()[:2] == ["Grasp", "the"] and "frying" not in out and out.endswith("'s handle")
    assert out.split()[2].rstrip("'s") in _words()["generic_objects"]
    # an unseen object word is left alone: the held-out word stays unseen and unchanged
    _, _, _, held_cat = word_split("frying_pan", "handle")
    assert generic_object(f"Grasp the {held_cat[0]} by its handle", "frying_pan", "handle", rng) == \
        f"Grasp the {held_cat[0]} by its handle"
    # a category of a user's dataset that the taxonomy lacks is named by its key
    out = generic_object("Grasp the spout of the tea pot", "tea_pot", "spout", rng)
    assert out.startswith("Grasp the spout of the ") and "tea pot" not in out


def test_fillers_go_before_the_request_or_before_its_closing_mark():
    seen = {add_filler("Could you grasp the mug by its handle?", np.random.default_rng(s)) for s in range(40)}
    assert all(t.endswith("?") and t[0].isupper() for t in seen)
    assert any(t.startswith("Could you grasp the mug by its handle ") for t in seen)
    assert any(t.endswith(" could you grasp the mug by its handle?") for t in seen)


def test_rewrites_are_fixed_per_prompt():
    assert rewrites("Grasp the handle of the mug", "mug", "handle") == \
        rewrites("Grasp the handle of the mug", "mug", "handle")
    assert len(set(rewrites("Grasp the handle of the mug", "mug", "handle"))) >= 1


def test_rewrite_words_are_none_of_the_held_out_ones():
    bank = _bank()
    held = [v for v in bank["verbs"]["heldout"]]
    held += [w.replace("{}", "").strip(" ,:?") for k in ("imperative", "statement") for w in bank["wrappers"]["heldout"][k]]
    held += [frag.strip(" ,") for k in ("imperative", "statement") for p in bank["patterns"]["heldout"][k]
             for frag in p.replace("{cat_s}", "{}").replace("{verb}", "{}").replace("{part}", "{}")
             .replace("{cat}", "{}").split("{}") if len(frag.strip(" ,")) > 3]
    added = [*_words()["generic_objects"], *_words()["prefixes"], *_words()["suffixes"]]
    for category, part in TEMPLATES:
        _, held_part, _, held_cat = word_split(category, part)
        held += [*held_part, *held_cat]
    for text in added:
        low = f" {text.lower().strip(',')} "
        assert not any(f" {h.lower()} " in low for h in held if h), text
