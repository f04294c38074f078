"""The offline task parser: the paper's examples, a dev set, clarifications, validation."""
import json
from pathlib import Path

import numpy as np
import pytest

from t2g_core.errors import InputError
from t2g_core.tasks import OfflineTaskParser, TaskAnswer
from t2g_core.tasks.evaluate import evaluate, load_cases
from t2g_core.tasks.knowledge import knowledge

DEV = Path(__file__).with_name("dev_tasks.jsonl")
PARSER = OfflineTaskParser()


@pytest.mark.parametrize(
    "task, category, part",
    [  # the paper's examples of tasks that need no task labels
        ("I want to cut an apple", "knife", "handle"),
        ("Hand the knife to someone", "knife", "blade"),
        ("Pass the scissors to your friend", "scissors", "blades"),
        ("Hand me the hammer", "hammer", "head"),
        ("Give the screwdriver to the mechanic", "screwdriver", "shaft"),
        ("I'd like to drink some coffee", "mug", "handle"),
        ("Drink some wine", "wine_glass", "stem"),
        ("Pour water from the bottle", "bottle", "body"),
        ("Pour the soup", "ladle", "handle"),
        ("Twist open the cap", "bottle", "cap"),
        ("Press the pump for some soap", "pump_dispenser", "pump_head"),
        ("Hammer the nail into the wall", "hammer", "handle"),
        ("Tighten this screw", "screwdriver", "handle"),
        ("Cut the paper in half", "scissors", "handles"),
        ("Fry the eggs", "frying_pan", "handle"),
        ("Flip the pancake", "spatula", "handle"),
        ("The room is dark", "flashlight", "body"),
    ],
)
def test_paper_examples(task, category, part):
    ans = PARSER.parse(task)
    assert (ans.category, ans.part) == (category, part), ans.reason
    assert ans.source == "offline"


@pytest.mark.parametrize("case", load_cases(DEV), ids=lambda c: c.task)
def test_dev_set(case):
    ans = PARSER.parse(case.task, case.given_category)
    if case.part is None:
        assert ans.prompt is None, ans
    else:
        assert (ans.category, ans.part) == (case.category, case.part), ans.reason


def test_shipped_eval_set_meets_its_target():
    scores = evaluate(PARSER, load_cases())
    assert scores["n_cases"] >= 150 and scores["n_clarify"] >= 5
    assert scores["accuracy"] >= 0.90, scores["failures"]
    assert scores["clarification_accuracy"] >= 0.80, scores["failures"]
    assert scores["answers_outside_known_parts"] == 0


def test_eval_and_dev_sets_share_no_sentence():
    dev = {c.task.lower() for c in load_cases(DEV)}
    assert not dev & {c.task.lower() for c in load_cases()}


def test_answers_are_complete_and_consistent():
    ans = PARSER.parse("cut the bread")
    assert isinstance(ans, TaskAnswer)
    assert ans.to_dict() == {
        "category": "knife",
        "part": "handle",
        "prompt": "Grasp the handle of the knife",
        "reason": ans.reason,
        "source": "offline",
        "unknown_object": None,
    }
    assert json.loads(json.dumps(ans.to_dict())) == ans.to_dict()
    assert PARSER.parse("cut the bread") == ans  # deterministic


@pytest.mark.parametrize(
    "task, category, needle",
    [
        ("pick up the mug", None, "body or the handle"),
        ("cut it", None, "knife or the scissors"),
        ("drink some water", None, "bottle or the mug"),
        ("help me", None, "which object"),
        ("grab the spoon", None, "'spoon'"),
        ("whisk the eggs", None, "whisk"),
        ("cut the apple", "mug", "does not tell which part of the mug"),
        ("hand me the knife", "mug", "names the knife"),
    ],
)
def test_clarifying_answers_say_what_is_missing(task, category, needle):
    ans = PARSER.parse(task, category)
    assert ans.prompt is None and ans.part is None
    assert needle in ans.reason.lower()


def test_given_category_decides_between_objects():
    assert PARSER.parse("drink some water", "bottle").part == "body"
    assert PARSER.parse("drink some water", "mug").part == "handle"
    assert PARSER.parse("hand it to me", "scissors").part == "blades"


def test_known_parts_from_a_checkpoint():
    parser = OfflineTaskParser(known_parts={"teapot": ("spout", "handle", "lid")})
    ans = parser.parse("grab the teapot by its lid")
    assert (ans.category, ans.part, ans.prompt) == ("teapot", "lid", "Grasp the lid of the teapot")
    ans = parser.parse("pour some tea", "teapot")
    assert ans.category == "teapot" and ans.prompt is None
    assert "spout" in ans.reason


@pytest.mark.parametrize("task", ["", "   ", "a" * 2001, "cut\x00the apple", "12345"])
def test_bad_tasks_raise_input_error(task):
    with pytest.raises(InputError):
        PARSER.parse(task)


def test_unknown_category_raises_input_error():
    with pytest.raises(InputError, match="unknown category"):
        PARSER.parse("drink", "teapot")


def test_random_word_salad_never_answers_outside_known_parts():
    kb = knowledge()
    words = sorted({w for m in ("hand me", "cut", "pour", "drink", "open", "the", "by", "not", "top", "handle",
                                "blade", "cap", "pan", "cup", "glass", "soap", "wine", "nail", "dark", "pump",
                                "into", "mug", "bottle", "knife", "spatula", "ladle", "bowl", "head", "stem")
                    for w in m.split()})
    rng = np.random.default_rng(0)
    for _ in range(300):
        task = " ".join(rng.choice(words, size=rng.integers(1, 8)))
        ans = PARSER.parse(task)
        if ans.category is not None:
            assert ans.category in PARSER.known
        if ans.part is not None:
            assert ans.part in PARSER.known[ans.category]
            assert ans.prompt is not None
        else:
            assert ans.prompt is None
    assert kb.activities  # the knowledge base was loaded


@pytest.mark.parametrize(
    "task, thing",
    [
        ("grasp the banana", "banana"),
        ("I want to peel a banana", "banana"),
        ("hold the apple", "apple"),
        ("hand me the bread", "bread"),
        ("put the cheese in the fridge", "cheese"),
        ("a banana", "banana"),
        ("grab the spoon", "spoon"),
    ],
)
def test_objects_outside_the_taxonomy_get_an_unknown_object_answer(task, thing):
    ans = PARSER.parse(task)
    assert (ans.category, ans.part, ans.prompt) == (None, None, None)
    assert ans.unknown_object == thing
    assert ans.reason.lower().startswith(f"unknown object '{thing}'")


@pytest.mark.parametrize(
    "task, category, part",
    [  # a tool's work on a thing still implies the tool
        ("cut the banana", "knife", "handle"),
        ("peel an apple", "knife", "handle"),
        ("bring me something to cut the bread with", "knife", "blade"),
        ("grasp the knife and slice the banana", "knife", "handle"),
    ],
)
def test_a_tools_work_on_a_thing_implies_the_tool(task, category, part):
    ans = PARSER.parse(task)
    assert (ans.category, ans.part, ans.unknown_object) == (category, part, None), ans.reason


@pytest.mark.parametrize(
    "task, category, part",
    [  # moving an object: its body, not the part it is used by
        ("put the mug away", "mug", "body"),
        ("move the bottle to the shelf", "bottle", "body"),
        ("put the soap dispenser back", "pump_dispenser", "body"),
        ("carry the torch to the garage", "flashlight", "body"),
        ("store the hammer in the drawer", "hammer", "handle"),
        ("pass me the mug", "mug", "body"),
        ("give the lotion bottle to grandma", "pump_dispenser", "body"),
    ],
)
def test_moving_or_handing_over_grasps_the_body(task, category, part):
    ans = PARSER.parse(task)
    assert (ans.category, ans.part) == (category, part), ans.reason


def test_moving_a_container_is_not_using_it():
    for task, category in (("put the mug away", "mug"), ("put the soap dispenser back", "pump_dispenser")):
        assert PARSER.parse(task).part != knowledge().use_parts[category]
