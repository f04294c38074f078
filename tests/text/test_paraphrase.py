"""The paraphrase bank: counts, splits, determinism, and that every phrasing parses back."""
import numpy as np
import pytest

from t2g_core.domain import taxonomy
from t2g_core.errors import InputError
from t2g_core.text.paraphrase import _bank, paraphrases, sample_prompt, word_split
from t2g_core.text.prompt_parse import parse_prompt

TEMPLATES = [(c.key, p) for c in taxonomy.CATEGORIES for p in c.parts]


@pytest.mark.parametrize("category, part", TEMPLATES)
def test_at_least_20_distinct_phrasings_per_split(category, part):
    train = paraphrases(category, part, split="train", n=200, seed=0)
    held = paraphrases(category, part, split="heldout", n=200, seed=0)
    assert len(set(train)) == len(train) >= 20
    assert len(set(held)) == len(held) >= 20


@pytest.mark.parametrize("category, part", [("mug", "handle"), ("scissors", "blades"), ("frying_pan", "pan")])
def test_splits_are_disjoint(category, part):
    train = set(paraphrases(category, part, split="train"))
    held = set(paraphrases(category, part, split="heldout"))
    assert train and held and not train & held


def test_held_out_patterns_verbs_and_words_never_reach_training():
    bank = _bank()
    train = paraphrases("knife", "blade", split="train")
    held_verbs = bank["verbs"]["heldout"]
    _, held_part, _, held_cat = word_split("knife", "blade")
    assert held_part and held_cat
    for text in train:
        low = text.lower()
        assert not any(f" {v} " in f" {low} " for v in held_verbs), text
        assert not any(w in low for w in held_part + held_cat), text
    cores = [p.split("{verb}")[-1].split("{part}")[0] for k in ("imperative", "statement") for p in bank["patterns"]["heldout"][k]]
    held = paraphrases("knife", "blade", split="heldout", n=500, seed=1)
    assert all(any(c.strip().lower() in h.lower() for c in cores) for h in held)


@pytest.mark.parametrize("category, part", TEMPLATES)
def test_phrasings_parse_back_to_their_template(category, part):
    for split in ("train", "heldout"):
        for text in paraphrases(category, part, split=split, n=40, seed=7):
            p = parse_prompt(text)
            assert (p.category, p.part) == (category, part), (text, p.matched)


def test_deterministic_for_a_seed():
    assert paraphrases("mug", "handle", n=10, seed=3) == paraphrases("mug", "handle", n=10, seed=3)
    assert paraphrases("mug", "handle", n=10, seed=3) != paraphrases("mug", "handle", n=10, seed=4)
    assert paraphrases("mug", "handle", n=10) == paraphrases("mug", "handle", n=10)
    a = [sample_prompt("mug", "handle", style="personalised", rng=np.random.default_rng(5)) for _ in range(3)]
    b = [sample_prompt("mug", "handle", style="personalised", rng=np.random.default_rng(5)) for _ in range(3)]
    assert a == b


def test_n_larger_than_the_bank_gives_all():
    everything = paraphrases("ladle", "handle", split="heldout")
    assert len(paraphrases("ladle", "handle", split="heldout", n=10**7)) == len(everything)


def test_sample_prompt_styles():
    rng = np.random.default_rng(0)
    assert sample_prompt("mug", "handle", style="template", rng=rng) == "Grasp the handle of the mug"
    train = set(paraphrases("mug", "handle", split="train"))
    held = set(paraphrases("mug", "handle", split="heldout"))
    for _ in range(50):
        assert sample_prompt("mug", "handle", style="personalised", rng=rng) in train
        assert sample_prompt("mug", "handle", style="heldout", rng=rng) in held


@pytest.mark.parametrize(
    "call",
    [
        lambda: paraphrases("teapot", "spout"),
        lambda: paraphrases("mug", "blade"),
        lambda: paraphrases("mug", "handle", split="test"),
        lambda: paraphrases("mug", "handle", n=-1),
        lambda: sample_prompt("mug", "handle", style="fancy"),
        lambda: sample_prompt("mug", "cap", style="template"),
    ],
)
def test_bad_arguments_raise_input_error(call):
    with pytest.raises(InputError):
        call()
