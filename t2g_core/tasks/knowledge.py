"""The offline task parser's knowledge base: activities, object words, unknown things.

Loaded from ``t2g_core/assets/tasks/knowledge.yaml`` (format described there)
and checked against the taxonomy, so a typo in the file fails at load time,
not as a wrong answer.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache
from importlib.resources import files
from typing import Mapping

import yaml

from t2g_core.domain import taxonomy
from t2g_core.text.normalize import stem_phrase
from t2g_core.text.phrase_match import PhraseMatcher
from t2g_core.text.vocabulary import vocabulary

UNSUPPORTED = "unsupported"  # activity name of the unsupported-activity phrases
UNSUPPORTED_PRIORITY = 20


@dataclass(frozen=True)
class Activity:
    """Something a task does with an object, and the part the hand grasps for it."""

    name: str
    priority: int
    why: str  # reason template with {category} and {part}
    parts: Mapping[str, str]  # category -> part
    weights: Mapping[str, float]  # category -> how strongly the activity implies it


@dataclass(frozen=True)
class Thing:
    """A word for something a task mentions: an object word implying categories, or an unknown object."""

    name: str
    default: Mapping[str, float]  # category -> weight; empty for an unknown object
    by_activity: Mapping[str, Mapping[str, float]]  # activity name -> weights replacing the default
    unknown: bool = False

    def weights(self, activity: str | None) -> Mapping[str, float]:
        return self.by_activity.get(activity, self.default) if activity else self.default


@dataclass(frozen=True)
class Knowledge:
    activities: dict[str, Activity]
    activity_matcher: PhraseMatcher[str]  # payload: activity name
    thing_matcher: PhraseMatcher[Thing]
    cue_matcher: PhraseMatcher[str]
    use_parts: dict[str, str]
    use_why: str


def expand(pattern: str) -> list[str]:
    """All phrases a pattern stands for: "hand|pass * me|him" -> "hand * me", "hand * him", ..."""
    choices = [w.split("|") for w in pattern.split()]
    return [" ".join(ws) for ws in itertools.product(*choices)]


@lru_cache(maxsize=1)
def knowledge() -> Knowledge:
    """The shipped knowledge base (cached)."""
    text = files("t2g_core").joinpath("assets", "tasks", "knowledge.yaml").read_text(encoding="utf-8")
    return build_knowledge(yaml.safe_load(text))


def build_knowledge(data: dict) -> Knowledge:
    """A Knowledge from the YAML structure; raises ValueError on an unknown category or part."""
    irregular = vocabulary().irregular
    use_parts = dict(data["use_parts"])
    _check_parts(use_parts, "use_parts")

    activities: dict[str, Activity] = {}
    act_matcher: PhraseMatcher[str] = PhraseMatcher()
    for name, a in data["activities"].items():
        parts = use_parts if a["parts"] == "use_parts" else dict(a["parts"])
        _check_parts(parts, f"activity {name!r}")
        weights = {c: float(a.get("weights", {}).get(c, 1.0)) for c in parts}
        activities[name] = Activity(name, int(a["priority"]), a["why"], parts, weights)
        for pattern in a["phrases"]:
            for phrase in expand(pattern):
                act_matcher.add(stem_phrase(phrase, irregular), name)
    activities[UNSUPPORTED] = Activity(UNSUPPORTED, UNSUPPORTED_PRIORITY, "", {}, {})
    for pattern in data["unsupported_activities"]:
        for phrase in expand(pattern):
            act_matcher.add(stem_phrase(phrase, irregular), UNSUPPORTED)

    things: PhraseMatcher[Thing] = PhraseMatcher()
    for names, spec in data["objects"].items():
        default = {c: float(w) for c, w in spec["default"].items()}
        by_act = {act: {c: float(w) for c, w in ws.items()} for act, ws in spec.items() if act != "default"}
        for ws in (default, *by_act.values()):
            _check_categories(ws, f"object {names!r}")
        unknown_acts = set(by_act) - set(activities)
        if unknown_acts:
            raise ValueError(f"object {names!r}: unknown activities {sorted(unknown_acts)}")
        for name in names.split("|"):
            things.add(stem_phrase(name, irregular), Thing(name, default, by_act))
    for name in data["unknown_objects"]:
        things.add(stem_phrase(name, irregular), Thing(name, {}, {}, unknown=True))

    cues: PhraseMatcher[str] = PhraseMatcher((stem_phrase(c, irregular), c) for c in data["grasp_cues"])
    return Knowledge(activities, act_matcher, things, cues, use_parts, data["use_why"])


def _check_categories(weights: Mapping[str, object], where: str) -> None:
    bad = [c for c in weights if c not in taxonomy.CATEGORY_BY_KEY]
    if bad:
        raise ValueError(f"{where}: unknown categories {bad}")


def _check_parts(parts: Mapping[str, str], where: str) -> None:
    _check_categories(parts, where)
    for c, p in parts.items():
        if p not in taxonomy.CATEGORY_BY_KEY[c].parts:
            raise ValueError(f"{where}: {c!r} has no part {p!r}")
