"""How the pipeline reads a prompt: the parser's words, then the part by meaning when no word names one."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from t2g_core.domain.taxonomy import CATEGORIES
from t2g_core.errors import InputError
from t2g_core.text.part_meaning import PartMeaning, part_descriptions, reference_sentence

ASSETS = Path(__file__).parents[1] / "assets"
DEV = yaml.safe_load((ASSETS / "parser_dev_prompts.yaml").read_text())
CHECK = yaml.safe_load((ASSETS / "parser_check_prompts.yaml").read_text())


def test_every_part_of_every_category_has_descriptions():
    descriptions = part_descriptions()
    for cat in CATEGORIES:
        assert set(descriptions[cat.key]) == set(cat.parts), cat.key
        assert all(len(d) >= 3 for d in descriptions[cat.key].values()), cat.key


def test_a_described_part_is_read_and_an_unknown_one_is_refused(pipe):
    assert pipe.read_prompt("hold the mug where the coffee is") == ("mug", "body")
    assert pipe.read_prompt("lift the ladle by the long stick") == ("ladle", "handle")
    assert pipe.read_prompt("grasp the handle of the mug") == ("mug", "handle")  # words first
    assert pipe.read_prompt("hold it by the neck", category="bottle") == ("bottle", "neck")
    with pytest.raises(InputError, match="wheel.*names no part of a mug; its parts are"):
        pipe.read_prompt("grasp the wheel of the mug")
    with pytest.raises(InputError, match="names no graspable part"):
        pipe.read_prompt("hold it where the coffee is")  # no object named: the part is not guessed


def _read(pipe, phrasings: dict) -> tuple[int, int, int]:
    """(right, wrong, total) of reading a development set's part phrasings; each of its no_part
    phrasings must be refused."""
    cases = [(c, p, text) for c, parts in phrasings["parts"].items() for p, texts in parts.items() for text in texts]
    right = wrong = 0
    for category, part, text in cases:
        try:
            got = pipe.read_prompt(text)
        except InputError:
            continue
        right, wrong = right + (got == (category, part)), wrong + (got != (category, part))
    for category, texts in phrasings["no_part"].items():
        for text in texts:
            with pytest.raises(InputError, match="names no part|has no"):
                pipe.read_prompt(text)
    return right, wrong, len(cases)


def test_development_phrasings_are_read_right_and_parts_an_object_lacks_are_refused(pipe):
    right, wrong, total = _read(pipe, DEV)
    # The first vocabulary alone read 54.5 % of these right (85 of 156) and 5 wrong; with the
    # meaning match 81.4 %, with the part words added since 91.7 % (143) and 4 wrong; with
    # landmarks ("under the lid") and more part descriptions 93.6 % (146) and 3 wrong.
    assert right >= 0.93 * total and wrong <= 3, (right, wrong, total)


def test_second_development_phrasings_are_read_right(pipe):
    right, wrong, total = _read(pipe, CHECK)
    # Written after the reader was tuned on the first set: 80.8 % right (105 of 130), 13 wrong;
    # with landmarks 83.1 % and 10 wrong; with the part descriptions written since 90.0 %, 7 wrong.
    assert right >= 0.9 * total and wrong <= 7, (right, wrong, total)


def _unit(v):
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v)


def test_meaning_needs_a_lift_over_the_bare_request_and_a_margin_over_other_parts():
    """A stand-in embedding: sentences are placed by hand, so the thresholds are what is tested."""
    descriptions = part_descriptions()["mug"]
    body, handle = descriptions["body"][0], descriptions["handle"][0]
    place = {reference_sentence("mug"): _unit([1, 0, 0]),
             reference_sentence("mug", body): _unit([1, 1, 0]), reference_sentence("mug", handle): _unit([1, 0, 1])}
    prompts = {"near the body": _unit([1, 0.9, 0.1]), "between the two": _unit([1, 0.5, 0.5]),
               "about the mug only": _unit([1, 0.05, 0.0])}

    def embed(sentences):
        return np.stack([place.get(s, prompts.get(s, _unit([1, 0, 0]))) for s in sentences])

    meaning = PartMeaning(embed)
    got = meaning.match("near the body", "mug")
    assert (got.part, got.description) == ("body", body) and got.margin > 0.02 and got.lift > 0.07
    assert meaning.match("between the two", "mug") is None  # both parts equally close: no margin
    assert meaning.match("about the mug only", "mug") is None  # no closer to a part than the bare request


def test_a_landmark_without_an_object_asks_for_the_object(pipe):
    with pytest.raises(InputError, match="names the cap only as a landmark; name the object"):
        pipe.read_prompt("hold it just below the cap")
    assert pipe.read_prompt("hold it just below the cap", category="bottle") == ("bottle", "neck")
