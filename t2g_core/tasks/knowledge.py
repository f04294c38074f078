"""The offline task parser's knowledge base: activities, object words, unknown things.

Loaded from ``t2g_core/assets/tasks/knowledge.yaml`` (format described there)
and checked against the taxonomy, so a typo in the file fails at load time,
not as a wrong answer.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping


from t2g_core.domain import taxonomy
from t2g_core.domain.assets import load_yaml_asset
from t2g_core.text.normalize import stem_phrase
from t2g_core.text.phrase_match import PhraseMatcher
from t2g_core.text.vocabulary import vocabulary

UNSUPPORTED = "unsupported"  # activity name of the unsupported-activity phrases
UNSUPPORTED_PRIORITY = 20
# Tables of category -> part that an activity's ``parts`` may name instead of listing its own.
PART_TABLES = ("use_parts", "carry_parts")


@dataclass(frozen=True)
class Activity:
    """Something a task does with an object, and the part the hand grasps for it."""

    name: str
    priority: int
    why: str  # reason template with {category} and {part}
    parts: Mapping[str, str]  # category -> part
    weights: Mapping[str, float]  # category -> how strongly the activity implies it
    moves: bool = False  # the hand moves the object itself (hand over, put away): what it acts on is held


@dataclass(frozen=True)
class Thing:
    """A word for something a task mentions: an object word implying categories, or an unknown object.

    ``worked_on``: a thing a tool works on (an apple is cut with a knife). It
    implies the tool only when a task does something to it with one; a task
    that grasps or moves it, does to it what is done by hand (``by_hand``
    activities: a banana is peeled by hand), or does nothing to it, is about
    the thing itself, which no category stands for.
    """

    name: str
    default: Mapping[str, float]  # category -> weight; empty for an unknown object
    by_activity: Mapping[str, Mapping[str, float]]  # activity name -> weights replacing the default
    unknown: bool = False
    worked_on: bool = False
    by_hand: frozenset[str] = frozenset()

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
    return build_knowledge(load_yaml_asset("tasks", "knowledge.yaml"))


def build_knowledge(data: dict) -> Knowledge:
    """A Knowledge from the YAML structure; raises ValueError on an unknown category or part."""
    irregular = vocabulary().irregular
    named_parts = {key: dict(data[key]) for key in PART_TABLES}
    for key, table in named_parts.items():
        _check_parts(table, key)

    activities: dict[str, Activity] = {}
    act_matcher: PhraseMatcher[str] = PhraseMatcher()
    for name, a in data["activities"].items():
        parts = named_parts[a["parts"]] if isinstance(a["parts"], str) else dict(a["parts"])
        _check_parts(parts, f"activity {name!r}")
        weights = {c: float(a.get("weights", {}).get(c, 1.0)) for c in parts}
        activities[name] = Activity(name, int(a["priority"]), a["why"], parts, weights, bool(a.get("moves", False)))
        for pattern in a["phrases"]:
            for phrase in expand(pattern):
                act_matcher.add(stem_phrase(phrase, irregular), name)
    activities[UNSUPPORTED] = Activity(UNSUPPORTED, UNSUPPORTED_PRIORITY, "", {}, {})
    for pattern in data["unsupported_activities"]:
        for phrase in expand(pattern):
            act_matcher.add(stem_phrase(phrase, irregular), UNSUPPORTED)

    things: PhraseMatcher[Thing] = PhraseMatcher()
    for section, worked_on in (("objects", False), ("worked_on", True)):
        for names, spec in data[section].items():
            default = {c: float(w) for c, w in spec["default"].items()}
            by_hand = frozenset(spec.get("by_hand", ()))
            by_act = {act: {c: float(w) for c, w in ws.items()} for act, ws in spec.items()
                      if act not in ("default", "by_hand")}
            for ws in (default, *by_act.values()):
                _check_categories(ws, f"object {names!r}")
            unknown_acts = (set(by_act) | by_hand) - set(activities)
            if unknown_acts:
                raise ValueError(f"object {names!r}: unknown activities {sorted(unknown_acts)}")
            for name in names.split("|"):
                things.add(stem_phrase(name, irregular), Thing(name, default, by_act, worked_on=worked_on,
                                                               by_hand=by_hand))
    for name in data["unknown_objects"]:
        things.add(stem_phrase(name, irregular), Thing(name, {}, {}, unknown=True))

    cues: PhraseMatcher[str] = PhraseMatcher((stem_phrase(c, irregular), c) for c in data["grasp_cues"])
    return Knowledge(activities, act_matcher, things, cues, named_parts["use_parts"], data["use_why"])


def _check_categories(weights: Mapping[str, object], where: str) -> None:
    bad = [c for c in weights if c not in taxonomy.CATEGORY_BY_KEY]
    if bad:
        raise ValueError(f"{where}: unknown categories {bad}")


def _check_parts(parts: Mapping[str, str], where: str) -> None:
    _check_categories(parts, where)
    for c, p in parts.items():
        if p not in taxonomy.CATEGORY_BY_KEY[c].parts:
            raise ValueError(f"{where}: {c!r} has no part {p!r}")
