"""The knowledge base loader and the validated answer."""
import copy
from importlib.resources import files

import pytest
import yaml

from t2g_core.domain import taxonomy
from t2g_core.tasks.answer import InvalidAnswer, make_answer, prompt_for
from t2g_core.tasks.knowledge import build_knowledge, expand, knowledge

RAW = yaml.safe_load(files("t2g_core").joinpath("assets", "tasks", "knowledge.yaml").read_text())
KNOWN = {c.key: c.parts for c in taxonomy.CATEGORIES}


def test_expand_alternatives():
    assert expand("hand|pass * me|him") == ["hand * me", "hand * him", "pass * me", "pass * him"]
    assert expand("cut") == ["cut"]


def test_shipped_knowledge_covers_every_category():
    kb = knowledge()
    assert set(kb.use_parts) == set(KNOWN)
    assert set(kb.activities["handover"].parts) == set(KNOWN)
    for act in kb.activities.values():
        for cat, part in act.parts.items():
            assert part in KNOWN[cat]


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d["activities"]["cut"]["parts"].update(knife="cap"), "no part 'cap'"),
        (lambda d: d["activities"]["cut"]["parts"].update(teapot="spout"), "unknown categories"),
        (lambda d: d["use_parts"].update(mug="lid"), "no part 'lid'"),
        (lambda d: d["objects"].update({"tea": {"default": {"teapot": 2}}}), "unknown categories"),
        (lambda d: d["objects"].update({"tea": {"default": {"mug": 2}, "brew": {"mug": 1}}}), "unknown activities"),
    ],
)
def test_a_bad_knowledge_base_fails_at_load(edit, message):
    data = copy.deepcopy(RAW)
    edit(data)
    with pytest.raises(ValueError, match=message):
        build_knowledge(data)


def test_make_answer_validates():
    ans = make_answer("mug", "handle", "why", "test", KNOWN)
    assert ans.prompt == "Grasp the handle of the mug"
    assert make_answer("mug", None, "which part?", "test", KNOWN).prompt is None
    assert make_answer(None, None, "which object?", "test", KNOWN).prompt is None
    for cat, part in [("teapot", None), ("mug", "cap"), (None, "handle"), ("mug", "")]:
        with pytest.raises(InvalidAnswer):
            make_answer(cat, part, "why", "test", KNOWN)


def test_prompt_for_matches_the_template_and_extends_it():
    assert prompt_for("pump_dispenser", "pump_head") == taxonomy.template_prompt("pump_dispenser", "pump_head")
    assert prompt_for("tea_pot", "spout_tip") == "Grasp the spout tip of the tea pot"
    assert prompt_for("mug", "rim") == "Grasp the rim of the mug"
