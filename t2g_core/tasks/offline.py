"""The offline task parser: a deterministic reading of a task with the shipped knowledge base.

How an answer is found (each step only when the earlier ones give nothing):

Object. The category given by the caller (the object in view); else one the
task names ("the knife"); else the one the task implies: activities ("cut":
knife or scissors), object words ("apple": knife) and part words ("cap":
bottle) add up per category, restricted to the categories the activities
apply to; a tie asks which object is meant. A named destination ("into
the mug") is never the object. A thing a tool works on implies the tool
only when the task works on it with one ("cut the apple": a knife); a task
that grasps or moves the thing itself ("grasp the banana", "hand me the
apple"), does to it what is done by hand ("peel a banana") or does nothing
to it is about that thing, and an object the project does not have gets an
"unknown object" answer (``unknown_object`` set, no category, no prompt),
never another category. Tasks about activities the project has no object
for ("whisk the eggs") get a clarifying answer.

Part. A part the task tells the hand to hold ("by the blade"); else the
part the highest-priority activity needs (handing over beats what the
receiver will do); else a part the task merely names; else, when the task
implies the object by what it mentions, the part used to use it; else a
clarifying answer that asks which part. Negated parts ("not the blade")
are never chosen.
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

from t2g_core.tasks.answer import TaskAnswer, make_answer
from t2g_core.tasks.base import TaskParser
from t2g_core.tasks.knowledge import UNSUPPORTED, Activity, Knowledge, Thing, knowledge
from t2g_core.text.normalize import Token, tokenize
from t2g_core.text.phrase_match import Match
from t2g_core.text.prompt_parse import (
    Mention,
    category_mention,
    choose_part,
    find_mentions,
    is_compound,
    part_candidates,
)
from t2g_core.text.vocabulary import KnownParts, Vocabulary, vocabulary

CUE_WINDOW = 4  # a grasp cue at most this many words before a part word makes it the grasped part
PART_WORD_BONUS = 1.0  # a part word votes for each category having that part...
UNIQUE_PART_BONUS = 2.0  # ...and more for the one category it can only mean


@dataclass(frozen=True)
class _Reading:
    """What the knowledge base finds in one task."""

    tokens: list[Token]
    mentions: list[Mention]
    activities: list[tuple[Activity, Match[str]]]  # by priority, then position
    things: list[tuple[Thing, Match[Thing]]]
    cue_ends: frozenset[int]

    def words(self, m: Match) -> str:
        return " ".join(t.word for t in self.tokens[m.start : m.end])


def _inside(a: Mention | Match, b: Mention | Match) -> bool:
    """Whether span ``a`` lies within the longer span ``b``."""
    return b.start <= a.start and a.end <= b.end and b.end - b.start > a.end - a.start


class OfflineTaskParser(TaskParser):
    """Deterministic, no network; see the module docstring for the rules."""

    source = "offline"

    def __init__(self, known_parts: KnownParts | None = None, kb: Knowledge | None = None) -> None:
        super().__init__(known_parts)
        self.kb = kb or knowledge()
        self.vocab: Vocabulary = vocabulary(self.extra_parts)

    def _parse(self, task: str, category: str | None) -> TaskAnswer:
        r = self._read(task)
        cat_m = category_mention(r.mentions)
        named = cat_m.categories[0] if cat_m else None
        part_skip = None if cat_m is None or is_compound(cat_m) else cat_m

        unknown = self._unknown_object(r) if named is None else None
        if unknown is not None:  # even with an object in view: never another object instead
            return unknown
        if category is not None and named is not None and named != category:
            return self._ask(
                None,
                f"the task names the {self._d(named)} but the object given is the {self._d(category)}; "
                f"check which object is meant",
            )
        if category is not None or named is not None:
            cat = category or named
            implied = self._object_support(r).get(cat, 0.0) > 0
            return self._choose_part(r, cat, part_skip, implied=implied)

        blocked = self._unsupported(r)
        if blocked:
            return self._ask(None, blocked)
        cat, why_not = self._implied_category(r)
        if cat is None:
            return self._ask(None, why_not)
        return self._choose_part(r, cat, part_skip, implied=True)

    # -- reading -----------------------------------------------------------

    def _read(self, task: str) -> _Reading:
        tokens = tokenize(task, self.vocab.irregular)
        acts = [
            (self.kb.activities[name], m) for m in self.kb.activity_matcher.find(tokens) for name in m.payloads
        ]
        thing_matches = self.kb.thing_matcher.find(tokens)
        mentions = find_mentions(tokens, self.vocab)
        # A word inside an object's name is no activity: "pump" in "pump bottle".
        acts = [(a, m) for a, m in acts if not any(_inside(m, x) for x in mentions)]
        acts.sort(key=lambda am: (-am[0].priority, am[1].start))
        # Across the two vocabularies the longer phrase wins too: "bottle opener" is no bottle.
        mentions = [m for m in mentions if not any(_inside(m, t) for t in thing_matches)]
        things = [(t, m) for m in thing_matches if not any(_inside(m, x) for x in mentions) for t in m.payloads]
        cue_ends = frozenset(m.end for m in self.kb.cue_matcher.find(tokens))
        return _Reading(tokens, mentions, acts, things, cue_ends)

    def _supported(self, r: _Reading) -> list[tuple[Activity, Match[str]]]:
        return [(a, m) for a, m in r.activities if a.name != UNSUPPORTED]

    # -- which object ------------------------------------------------------

    def _unsupported(self, r: _Reading) -> str | None:
        """A reason to ask, when the task's activity needs an object the project does not have.

        An unsupported activity ("whisk the eggs") asks unless a supported one
        of higher priority is there too.
        """
        unsup = [m for a, m in r.activities if a.name == UNSUPPORTED]
        top_supported = max((a.priority for a, _ in self._supported(r)), default=-1)
        if unsup and top_supported <= self.kb.activities[UNSUPPORTED].priority:
            return f"'{r.words(unsup[0])}' needs an object I do not have; {self._known_objects()}"
        return None

    def _unknown_object(self, r: _Reading) -> TaskAnswer | None:
        """The unknown-object answer, when the task is about an object no category stands for.

        That is an unknown object ("the spoon") or a worked-on thing the task
        is about itself ("grasp the banana"), unless other words imply a known
        object ("the spoon next to the coffee").
        """
        unknown = [t for t, m in r.things if t.unknown or self._about_itself(r, t, m)]
        if not unknown or self._object_support(r):
            return None
        name = unknown[0].name
        why = (f"Unknown object {name!r}: it is none of the objects I can grasp, and I grasp no other "
               f"object instead; {self._known_objects()}")
        return make_answer(None, None, why, self.source, self.known, unknown_object=name)

    def _about_itself(self, r: _Reading, thing: Thing, m: Match[Thing]) -> bool:
        """Whether the task is about a worked-on ``thing`` itself rather than a tool's work on it.

        It is when the task names no activity at all ("the banana"), or when
        it sits in a moving phrase ("put the apple in the fridge"), or when
        the nearest grasp cue or activity before it (at most CUE_WINDOW words)
        grasps or moves it ("hold the apple", "hand me the apple") or is done
        to it by hand ("peel a banana"). A cue word inside an activity's
        phrase ("lift the cookies off": flipping) is that activity's.
        """
        if not thing.worked_on:
            return False
        acts = self._supported(r)
        if not acts:
            return True
        if any(a.moves and am.start < m.start and m.end <= am.end for a, am in acts):
            return True  # in a moving phrase's gap: "put the cheese in the fridge"
        before = [(am.end, a.moves or a.name in thing.by_hand) for a, am in acts
                  if 0 <= m.start - am.end <= CUE_WINDOW]
        before += [(e, True) for e in r.cue_ends if 0 <= m.start - e <= CUE_WINDOW
                   and not any(am.start < e <= am.end for _, am in acts)]
        return bool(before) and max(before)[1]

    def _object_support(self, r: _Reading) -> dict[str, float]:
        """Per category: the votes of object words and part words (not of activities).

        An object word votes with the weights for the highest-priority activity
        found that it has weights for ("pour" the wine: a bottle), else its
        default ones. The word that names the object ("grab the pan") is no
        part word here.
        """
        cat_m = category_mention(r.mentions)
        not_part = None if cat_m is None or is_compound(cat_m) else cat_m
        acts = [a.name for a, _ in self._supported(r)]
        votes: dict[str, float] = defaultdict(float)
        for thing, m in r.things:
            if thing.unknown or self._about_itself(r, thing, m):
                continue
            chosen = next((a for a in acts if a in thing.by_activity), None)
            for c, w in thing.weights(chosen).items():
                votes[c] += w
        for m in r.mentions:
            if m is not_part or not m.parts or m.verb_use or m.negated:
                continue
            cats = self._categories_of_part_word(m)
            for c in cats:
                votes[c] += UNIQUE_PART_BONUS if len(cats) == 1 else PART_WORD_BONUS
        return dict(votes)

    def _categories_of_part_word(self, m: Mention) -> set[str]:
        generic = {s.key for s in m.parts if s.only_for is None}
        if generic:
            return {c for p in generic for c in self.vocab.categories_with_part(p)}
        return {s.only_for for s in m.parts if s.only_for}

    def _implied_category(self, r: _Reading) -> tuple[str | None, str]:
        acts = self._supported(r)
        scores = defaultdict(float, self._object_support(r))
        for a in {a.name: a for a, _ in acts}.values():
            for c, w in a.weights.items():
                scores[c] += w
        for m in r.mentions:
            if m.destination:
                for c in m.categories:
                    scores.pop(c, None)
        applicable = {c for a, _ in acts for c in a.parts}
        positive = {c: s for c, s in scores.items() if s > 0 and c in self.known}
        if applicable and set(positive) & applicable:
            positive = {c: s for c, s in positive.items() if c in applicable}
        if not positive:
            return None, f"the task does not say which object to grasp; {self._known_objects()}"
        best = max(positive.values())
        top = sorted(c for c, s in positive.items() if s == best)
        if len(top) > 1:
            names = " or the ".join(self._d(c) for c in top)
            return None, f"do you mean the {names}? Name the object in the task"
        return top[0], ""

    # -- which part --------------------------------------------------------

    def _choose_part(self, r: _Reading, cat: str, skip: Mention | None, *, implied: bool) -> TaskAnswer:
        parts = self.known[cat]
        named = choose_part(r.mentions, cat, self.vocab, skip=skip)
        negated = set(named.negated)

        for m in r.mentions:  # a part the task says to hold
            if m is skip or not m.parts or m.verb_use or m.negated or not self._cued(r, m):
                continue
            keys = part_candidates(m, cat, self.vocab)
            if len(keys) == 1:
                return self._answer(cat, keys[0], f"the task says to grasp the {self._d(cat)} by its {self._d(keys[0])}")

        for act, _ in self._supported(r):
            part = act.parts.get(cat)
            if part is not None and part in parts and part not in negated:
                return self._answer(cat, part, act.why.format(category=self._d(cat), part=self._d(part)))

        if named.part is not None:
            if named.mention is None:
                why = f"the task rules out the {', '.join(self._d(p) for p in negated)}; that leaves the {self._d(named.part)}"
            else:
                why = f"the task names the {self._d(named.part)} of the {self._d(cat)}"
            return self._answer(cat, named.part, why)

        use = self.kb.use_parts.get(cat)
        if implied and use is not None and use in parts and use not in negated:
            return self._answer(cat, use, self.kb.use_why.format(category=self._d(cat), part=self._d(use)))

        options = [p for p in parts if p not in negated] or list(parts)
        lead = ""
        acts = self._supported(r)
        if acts:
            lead = f"'{r.words(acts[0][1])}' does not tell which part of the {self._d(cat)} to grasp. "
        choices = " or the ".join(self._d(p) for p in options)
        example = f"Grasp the {self._d(options[0])} of the {self._d(cat)}"
        return self._ask(cat, f"{lead}Which part of the {self._d(cat)}: the {choices}? Say e.g. '{example}'")

    def _cued(self, r: _Reading, m: Mention) -> bool:
        return any(m.start - CUE_WINDOW <= e <= m.start for e in r.cue_ends)

    # -- answers -----------------------------------------------------------

    def _answer(self, cat: str, part: str, why: str) -> TaskAnswer:
        return make_answer(cat, part, why[0].upper() + why[1:], self.source, self.known)

    def _ask(self, cat: str | None, why: str) -> TaskAnswer:
        return make_answer(cat, None, why[0].upper() + why[1:], self.source, self.known)

    def _d(self, key: str) -> str:
        return self.vocab.display(key)

    def _known_objects(self) -> str:
        return "I know: " + ", ".join(self._d(c) for c in self.known)
