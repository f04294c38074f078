"""Read the category and the part out of a free-form grasp prompt.

"Could you pick up the knife by its handle please", "the mug's grip",
"GRAB THE BOTTLE LID!" all parse to a (category, part) pair of taxonomy keys.
Rules, in order:

- Phrases are matched on word stems, so case, punctuation, plurals and
  possessives do not matter; the longest phrase wins ("frying pan" over "pan").
- The category is the first object named that is not negated ("not the mug")
  and not a destination ("pour it into the glass"); when the text names none,
  ``category_hint`` is used; otherwise it is None.
- A word that names both a category and a part ("pan", "cup") is the part when
  another word names the category, else the category. A compound ("bottle
  cap", "the mug's handle") names both.
- A part word is read against the category: "top" is a bottle's cap and a
  hammer's head; "handle" of a flashlight is its body. Without a category a
  word meaning several parts is ambiguous (part None).
- A one-word part followed by "the", "it"... or after "you", "to"... is a
  verb ("handle the knife", "pump some soap", "that you grip") and names nothing; a negated part is skipped, and when
  the category has exactly one part left, that one is meant ("not by the
  handle" of a mug: the body).
- A part right after a relation ("under the lid", "between the bowl and the
  foot") is a landmark, not the part to hold. When no other
  part is named, the landmark gives the part: the other part of a two-part
  object, else the neighbour in the category's top-to-bottom order ("the
  thin bit under the lid" of a bottle: its neck).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from t2g_core.errors import InputError
from t2g_core.text.normalize import Token, tokenize
from t2g_core.text.validate import check_text
from t2g_core.text.vocabulary import KnownParts, Sense, Vocabulary, vocabulary

# Words before a mention that are searched for negations and destinations. An
# object is negated only right before it ("not the mug"; "don't drop the mug"
# is about the dropping), a part a little further ("not by the handle").
WINDOW = 3
CATEGORY_NEGATION_WINDOW = 2


@dataclass(frozen=True)
class ParsedPrompt:
    """What a prompt asks for: taxonomy keys (or None) plus the evidence."""

    category: str | None
    part: str | None
    text: str  # the prompt, whitespace collapsed
    matched: dict = field(default_factory=dict)  # which words gave what; see parse_prompt
    landmark_parts: tuple[str, ...] = ()  # part keys named only as landmarks ("under the lid": cap)


@dataclass(frozen=True)
class Mention:
    """A phrase of the text that names a category and/or a part."""

    start: int  # token index
    end: int  # token index, exclusive
    words: str  # as written (lower-case)
    categories: tuple[str, ...]
    parts: tuple[Sense, ...]
    negated: bool
    destination: bool
    verb_use: bool
    relation: str | None = None  # a landmark: "below", "above" or "between" (vocabulary relation_words)


def find_mentions(tokens: list[Token], vocab: Vocabulary) -> list[Mention]:
    """Every category/part phrase in ``tokens``, in sentence order, with its context flags."""
    raw = [t.word for t in tokens]
    dets = set(vocab.determiners)
    verb_before = set(vocab.verb_before)
    out: list[Mention] = []
    for m in vocab.matcher.find(tokens):
        cats = tuple(s.key for s in m.payloads if s.kind == "category")
        parts = tuple(s for s in m.payloads if s.kind == "part")
        before = raw[max(0, m.start - WINDOW) : m.start]
        prev = raw[m.start - 1] if m.start > 0 else None
        nxt = raw[m.end] if m.end < len(raw) else None
        out.append(
            Mention(
                start=m.start,
                end=m.end,
                words=" ".join(raw[m.start : m.end]),
                categories=cats,
                parts=parts,
                negated=is_negated(raw, m.start, vocab, WINDOW if parts else CATEGORY_NEGATION_WINDOW),
                destination=any(w in vocab.destination_words for w in before),
                verb_use=m.end - m.start == 1 and (prev in verb_before or (nxt in dets and prev not in dets)),
                relation=relation_before(tokens, m.start, vocab, out[-1] if out else None) if parts else None,
            )
        )
    return out


def relation_before(tokens: list[Token], start: int, vocab: Vocabulary, previous: Mention | None) -> str | None:
    """The relation kind whose words end right before ``start`` (determiners may come between), or
    None; "and" continues a "between" of the ``previous`` mention ("between the bowl and the foot")."""
    raw = [t.word for t in tokens]
    j = start
    while j > 0 and raw[j - 1] in vocab.determiners and not tokens[j].boundary:
        j -= 1
    if j > 0 and raw[j - 1] == "and" and previous is not None and previous.relation == "between":
        return "between"
    for kind, phrases in vocab.relation_words.items():
        for ws in phrases:
            i = j - len(ws)
            if i < 0 or tuple(raw[i:j]) != ws or any(t.boundary for t in tokens[i + 1 : start + 1]):
                continue
            if kind in ("below", "above") and i > 0 and tokens[i - 1].stem in vocab.contact_words:
                return None  # "fingers under the handle": the hand goes on it
            return kind
    return None


def is_negated(raw: list[str], start: int, vocab: Vocabulary, window: int = WINDOW) -> bool:
    """Whether a negation ("not", "don't", "instead of", ...) ends within ``window`` words before ``start``."""
    lo = max(0, start - window)
    for j in range(lo, start):
        w = raw[j]
        if w == "t" and j > 0 and raw[j - 1].endswith("n"):  # don't, can't, shouldn't
            return True
        for phrase in vocab.negation_words:
            ws = phrase.split()
            if raw[max(0, j - len(ws) + 1) : j + 1] == ws:
                return True
    return False


def category_mention(mentions: list[Mention]) -> Mention | None:
    """The mention that names the grasped object (see the module rules), or None."""
    usable = [m for m in mentions if m.categories and not m.negated and not m.destination]
    pure = [m for m in usable if not m.parts or is_compound(m)]
    if pure:
        return pure[0]
    return usable[0] if usable else None


def is_compound(m: Mention) -> bool:
    """Whether ``m`` names a category and one of its parts at once ("bottle cap")."""
    return any(s.only_for in m.categories for s in m.parts)


def part_candidates(m: Mention, category: str | None, vocab: Vocabulary) -> tuple[str, ...]:
    """Part keys ``m`` can mean, read against ``category`` (None: any category)."""
    if category is not None:
        valid = vocab.parts.get(category, ())
        keys = [s.key for s in m.parts if s.key in valid and s.only_for in (None, category)]
    else:
        generic = [s.key for s in m.parts if s.only_for is None]
        keys = generic or [s.key for s in m.parts]
    keys = list(dict.fromkeys(keys))
    if len(keys) > 1:  # "handles" said exactly: prefer the part whose display form it is
        exact = [k for k in keys if vocab.display(k) == m.words]
        if len(exact) == 1:
            return tuple(exact)
    return tuple(keys)


@dataclass(frozen=True)
class PartChoice:
    part: str | None
    mention: Mention | None
    candidates: tuple[str, ...]  # when ambiguous
    negated: tuple[str, ...]  # part keys the text excludes
    foreign: tuple[str, ...]  # part words that are no part of the category
    landmarks: tuple[tuple[str, str], ...] = ()  # (relation, part key): parts named as landmarks


def choose_part(
    mentions: list[Mention], category: str | None, vocab: Vocabulary, *, skip: Mention | None = None
) -> PartChoice:
    """The part the mentions name for ``category`` (rules in the module docstring)."""
    candidates: tuple[str, ...] = ()
    negated: list[str] = []
    foreign: list[str] = []
    landmarks: list[tuple[str, str]] = []
    for m in mentions:
        if m is skip or not m.parts or m.verb_use:
            continue
        keys = part_candidates(m, category, vocab)
        if not keys:
            foreign.append(m.words)
            continue
        if m.negated:
            negated.extend(keys)
            continue
        if m.relation is not None:
            if len(keys) == 1:
                landmarks.append((m.relation, keys[0]))
            continue
        if len(keys) == 1:
            return PartChoice(keys[0], m, (), tuple(negated), tuple(foreign), tuple(landmarks))
        candidates = candidates or keys
    if not candidates and landmarks and category is not None:
        near = part_beside(landmarks, vocab.parts[category], vocab.part_order.get(category))
        if near is not None and near not in negated:
            return PartChoice(near, None, (), tuple(negated), tuple(foreign), tuple(landmarks))
    if not candidates and negated and category is not None:
        left = [p for p in vocab.parts[category] if p not in negated]
        if len(left) == 1:
            return PartChoice(left[0], None, (), tuple(negated), tuple(foreign), tuple(landmarks))
    return PartChoice(None, None, candidates, tuple(negated), tuple(foreign), tuple(landmarks))


def part_beside(landmarks: list[tuple[str, str]], parts: tuple[str, ...], order: tuple[str, ...] | None) -> str | None:
    """The part that (relation, part) landmarks point to, or None when they leave it open.

    Two parts: the one that is no landmark. More: by ``order`` (top to bottom) the part right below
    ("below") or above ("above") the landmark, or the one part between two landmarks ("between");
    every landmark must agree.
    """
    named = {p for _, p in landmarks}
    if len(parts) == 2:
        left = [p for p in parts if p not in named]
        return left[0] if len(left) == 1 else None
    if order is None:
        return None
    pos = {p: i for i, p in enumerate(order)}
    answers: set[str] = set()
    between = sorted(pos[p] for r, p in landmarks if r == "between")
    if len(between) == 1 or (len(between) == 2 and between[1] - between[0] != 2) or len(between) > 2:
        return None
    if len(between) == 2:
        answers.add(order[between[0] + 1])
    for relation, p in landmarks:
        i = pos[p]
        if relation == "below":
            answers.add(order[i + 1] if i + 1 < len(order) else "")
        elif relation == "above":
            answers.add(order[i - 1] if i > 0 else "")
    return answers.pop() if len(answers) == 1 and "" not in answers else None


def parse_prompt(
    text: str,
    *,
    category_hint: str | None = None,
    known_parts: KnownParts | None = None,
) -> ParsedPrompt:
    """Parse a grasp prompt into taxonomy keys.

    ``category_hint`` (a category key) is used when the text names no object.
    ``known_parts`` adds categories and parts (e.g. a checkpoint's) to the
    taxonomy's. ``matched`` holds the words behind the answer: ``category``
    (or ``category_hint``), ``part``, and when useful ``part_candidates``
    (ambiguous part words), ``negated_parts``, ``parts_not_of_category``.

    Raises InputError for empty, over-long or binary-looking text, or an
    unknown ``category_hint``.
    """
    clean = check_text(text, what="prompt")
    vocab = vocabulary(known_parts)
    if category_hint is not None and category_hint not in vocab.parts:
        raise InputError(f"unknown category {category_hint!r}; known: {', '.join(vocab.parts)}")
    tokens = tokenize(clean, vocab.irregular)
    mentions = find_mentions(tokens, vocab)

    matched: dict = {}
    cat_m = category_mention(mentions)
    if cat_m is not None:
        category: str | None = cat_m.categories[0]
        matched["category"] = cat_m.words
    else:
        category = category_hint
        if category_hint is not None:
            matched["category_hint"] = category_hint

    choice = choose_part(mentions, category, vocab, skip=None if cat_m is None or is_compound(cat_m) else cat_m)
    if choice.mention is not None:
        matched["part"] = choice.mention.words
    if choice.landmarks:
        matched["landmarks"] = [f"{relation} {part}" for relation, part in choice.landmarks]
    if choice.candidates:
        matched["part_candidates"] = list(choice.candidates)
    if choice.negated:
        matched["negated_parts"] = list(dict.fromkeys(choice.negated))
    if choice.foreign and category is not None:
        matched["parts_not_of_category"] = list(choice.foreign)
    return ParsedPrompt(category=category, part=choice.part, text=clean, matched=matched,
                        landmark_parts=tuple(dict.fromkeys(part for _, part in choice.landmarks)))
