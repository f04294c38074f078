"""parse_prompt: free phrasing to (category, part)."""
import pytest

from t2g_core.domain import taxonomy
from t2g_core.errors import InputError
from t2g_core.text.prompt_parse import parse_prompt


@pytest.mark.parametrize(
    "text, category, part",
    [
        ("Grasp the handle of the mug", "mug", "handle"),
        ("could you pick up the knife by its handle please", "knife", "handle"),
        ("GRAB THE BOTTLE LID!!", "bottle", "cap"),
        ("the mug's grip", "mug", "handle"),
        ("hold the scissors' blades", "scissors", "blades"),
        ("take the knives by the blades", "knife", "blade"),
        ("grasp the top of the bottle", "bottle", "cap"),
        ("grasp the top of the hammer", "hammer", "head"),
        ("hold the flashlight by the handle", "flashlight", "body"),
        ("grip the wine glass at the stem", "wine_glass", "stem"),
        ("hold the ladle by its cup", "ladle", "bowl"),
        ("grasp the pan of the frying pan", "frying_pan", "pan"),
        ("take the skillet by the handle", "frying_pan", "handle"),
        ("press the pump head of the soap dispenser", "pump_dispenser", "pump_head"),
        ("hold the soap dispenser by the bottle", "pump_dispenser", "body"),
        ("grasp the bottle cap", "bottle", "cap"),
        ("hold the screwdriver by the tip", "screwdriver", "shaft"),
        ("hold the knife by the tip", "knife", "blade"),
        ("grab the cup", "mug", None),
        ("handle the knife with care", "knife", None),
        ("grasp the mug, not by the handle", "mug", "body"),
        ("grab the knife, but not by the blade", "knife", "handle"),
        ("don't drop the knife, hold it by the handle", "knife", "handle"),
        ("not the mug, grab the bottle by its neck", "bottle", "neck"),
        ("grasp the mug by its cap", "mug", None),
        ("grasp the handle", None, "handle"),
        ("grasp the handles", None, "handles"),
        ("grasp the top", None, None),
        ("pour the water into the glass", None, None),
    ],
)
def test_cases(text, category, part):
    p = parse_prompt(text)
    assert (p.category, p.part) == (category, part), p.matched


def test_template_prompts_round_trip():
    for cat in taxonomy.CATEGORIES:
        for part in cat.parts:
            p = parse_prompt(taxonomy.template_prompt(cat.key, part))
            assert (p.category, p.part) == (cat.key, part)


def test_category_hint_only_fills_a_gap():
    assert parse_prompt("grasp the top", category_hint="bottle").part == "cap"
    assert parse_prompt("grasp the top", category_hint="hammer").category == "hammer"
    assert parse_prompt("grasp the mug's handle", category_hint="knife").category == "mug"


def test_matched_shows_the_evidence():
    p = parse_prompt("  Hold   the knife by its grip ")
    assert p.text == "Hold the knife by its grip"
    assert p.matched == {"category": "knife", "part": "grip"}
    assert parse_prompt("grasp the top").matched["part_candidates"] == ["cap", "head"]
    assert parse_prompt("grasp the mug by its cap").matched["parts_not_of_category"] == ["cap"]


def test_known_parts_extend_the_vocabulary():
    extra = {"teapot": ("spout", "lid", "handle")}
    p = parse_prompt("grab the tea pot by the spout", known_parts={"tea_pot": ("spout",)})
    assert (p.category, p.part) == ("tea_pot", "spout")
    assert parse_prompt("hold the teapot by the lid", known_parts=extra).part == "lid"
    assert parse_prompt("hold the teapot by the lid").category is None


@pytest.mark.parametrize("bad", ["", "   ", "!!!", "a" * 2001, "grasp\x00mug", "\x7fELF\x02\x01"])
def test_bad_input_raises_input_error(bad):
    with pytest.raises(InputError):
        parse_prompt(bad)


def test_bad_hint_and_known_parts_raise_input_error():
    with pytest.raises(InputError, match="unknown category"):
        parse_prompt("grasp it", category_hint="teapot")
    with pytest.raises(InputError, match="known_parts"):
        parse_prompt("grasp it", known_parts={"Tea Pot": ("spout",)})
    with pytest.raises(InputError, match="known_parts"):
        parse_prompt("grasp it", known_parts={"teapot": "spout"})


@pytest.mark.parametrize(
    "text, part, landmarks",
    [
        ("hold the bottle by the thin bit under the lid", "neck", ["below cap"]),
        ("grab the bottle just below the cap", "neck", ["below cap"]),
        ("grab the bottle below the neck", "body", ["below neck"]),
        ("hold the bottle above the neck", "cap", ["above neck"]),
        ("take the bottle by the part between the body and the cap", "neck", ["between body", "between cap"]),
        ("grab the wine glass between the bowl and the foot", "stem", ["between bowl", "between base"]),
        ("hold the wine glass above the base", "stem", ["above base"]),
        ("hold the knife below the blade", "handle", ["below blade"]),
    ],
)
def test_a_part_after_a_relation_is_a_landmark_that_gives_the_part(text, part, landmarks):
    parsed = parse_prompt(text)
    assert parsed.part == part and parsed.matched["landmarks"] == landmarks


@pytest.mark.parametrize(
    "text, part",
    [
        ("hold the bottle by the neck under the cap", "neck"),      # a part named outright wins
        ("put your fingers under the handle of the mug", "handle"),  # the hand goes on the part
        ("hold the knife by the handle, not below the blade", "handle"),
        ("pinch the screwdriver near the tip", "shaft"),              # "near" is no relation
        ("hold the bottle below the cap, under the neck", None),     # two landmarks that disagree
        ("hold the wine glass between the bowl and the stem", None),  # nothing lies between them
        ("grab the bottle between the neck", None),                  # one side of a between
    ],
)
def test_relations_that_give_no_part_or_do_not_apply(text, part):
    assert parse_prompt(text).part == part


def test_a_landmark_without_an_object_gives_no_part():
    parsed = parse_prompt("hold it just below the cap")
    assert parsed.category is None and parsed.part is None
