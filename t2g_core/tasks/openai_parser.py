"""Task parsing by a chat model, validated; any failure falls back to the offline parser.

The model sees the known categories and parts and answers JSON
``{"category", "part", "unknown_object", "reason"}``. Its answer is read
defensively (JSON in code fences or prose, display names for keys) and must
name a known category and one of its parts, or null for a clarifying
answer, or name the ``unknown_object`` a task is about (no category then);
the prompt is always built from the template, never from the model's text.
An answer that names a category for a task the offline reading finds is
about an unknown object ("grasp the banana") is rejected: no other object
is ever grasped instead. On a ChatError or an invalid answer the offline
parser answers instead, with a logged warning and ``source``
"offline (fallback: WHY)".
"""
from __future__ import annotations

import json
import logging
import re
from dataclasses import replace

from t2g_core.tasks.answer import InvalidAnswer, TaskAnswer, make_answer
from t2g_core.tasks.base import TaskParser
from t2g_core.tasks.offline import OfflineTaskParser
from t2g_core.text.chat import ChatClient, ChatError, extract_json
from t2g_core.text.vocabulary import KnownParts

log = logging.getLogger(__name__)
MAX_REASON_CHARS = 300
MAX_OBJECT_CHARS = 60
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")

SYSTEM_PROMPT = """You map a task for a robot to the object and the object part its hand must grasp.
Known objects and their parts (use these keys only): {known}
Rules:
- To use an object, grasp the part meant for the hand: cutting -> knife handle or scissors handles; \
drinking -> mug handle, wine glass stem, bottle body; pouring -> bottle body, mug handle, ladle handle; \
opening or closing a bottle -> bottle cap; dispensing soap or lotion -> pump dispenser pump_head; \
hammering a nail -> hammer handle; driving screws -> screwdriver handle; light in the dark -> flashlight body.
- When the robot hands an object to a person, it holds the part away from the receiver: \
knife blade, scissors blades, hammer head, screwdriver shaft, mug body, frying pan pan.
- When the robot moves an object (put away, carry, store, relocate), it grasps the object's body: \
mug body, bottle body, pump dispenser body, wine glass bowl; tools by their handle.
- If the task is about an object that is not in the list (for example "grasp the banana", \
"peel a banana"), never answer another object instead: answer null for category and part and put \
the object's name in "unknown_object". An object in the list that works on it ("cut the banana": \
knife handle) is fine.
- If an object in view is given, answer for that object.
- If the task does not determine one known object and one of its parts, answer null for both \
(or the object and a null part) and ask for what is missing in "reason".
Answer with one JSON object only: {{"category": key or null, "part": key or null, \
"unknown_object": name or null, "reason": one short sentence}}."""


class OpenAITaskParser(TaskParser):
    """Asks ``client`` (an OpenAI-compatible chat model); validated; offline fallback."""

    def __init__(
        self, client: ChatClient, *, known_parts: KnownParts | None = None, fallback: TaskParser | None = None
    ) -> None:
        super().__init__(known_parts)
        self.client = client
        self.source = client.name
        self.fallback = fallback or OfflineTaskParser(known_parts)

    def _parse(self, task: str, category: str | None) -> TaskAnswer:
        try:
            text = self.client.complete(self.messages(task, category), json_mode=True)
            answer = self.read_answer(text, category)
            self._check_no_substitute(answer, task, category)
            return answer
        except (ChatError, InvalidAnswer) as exc:
            why = str(exc) if str(exc).startswith("openai") else f"openai answer unusable: {exc}"
            log.warning("task parser %s failed (%s); answering offline", self.source, why)
            return replace(self.fallback.parse(task, category), source=f"offline (fallback: {why})")

    def messages(self, task: str, category: str | None) -> list[dict[str, str]]:
        known = json.dumps({c: list(ps) for c, ps in self.known.items()})
        user = json.dumps({"task": task, "object_in_view": category})
        return [
            {"role": "system", "content": SYSTEM_PROMPT.format(known=known)},
            {"role": "user", "content": user},
        ]

    def _check_no_substitute(self, answer: TaskAnswer, task: str, category: str | None) -> None:
        """InvalidAnswer when the model names a category for a task about an unknown object.

        The offline reading decides (deterministic, milliseconds): a model may
        not turn "grasp the banana" into the knife.
        """
        if answer.category is None:
            return
        unknown = self.fallback.parse(task, category).unknown_object
        if unknown is not None:
            raise InvalidAnswer(f"openai answered the {answer.category!r} for the unknown object {unknown!r}")

    def read_answer(self, text: str, category: str | None) -> TaskAnswer:
        """A validated answer from the model's reply; raises ChatError or InvalidAnswer."""
        obj = extract_json(text)
        if not isinstance(obj, dict):
            raise ChatError(f"openai answer is a JSON {type(obj).__name__}, not an object")
        cat = self._key(obj.get("category"), "category")
        part = self._key(obj.get("part"), "part")
        # With a category, a named unknown object is only what the tool works on ("cut the banana").
        unknown = self._name(obj.get("unknown_object")) if cat is None else None
        if unknown is not None:
            part = None
        elif category is not None:
            if cat is None:
                cat = category
            elif cat != category:
                raise InvalidAnswer(f"openai named the {cat!r} but the object in view is the {category!r}")
        reason = obj.get("reason")
        if not isinstance(reason, str) or not reason.strip():
            reason = "the model gave no reason"
        reason = " ".join(_CONTROL.sub(" ", reason).split())[:MAX_REASON_CHARS]
        try:
            return make_answer(cat, part, reason, self.source, self.known, unknown_object=unknown)
        except InvalidAnswer as exc:
            raise InvalidAnswer(f"openai answer invalid: {exc}") from exc

    @staticmethod
    def _name(value: object) -> str | None:
        """The model's ``unknown_object`` as plain lower-case text; None for null or empty."""
        if value is None:
            return None
        if not isinstance(value, str):
            raise InvalidAnswer(f"openai answer invalid: unknown_object is a {type(value).__name__}, not a string")
        name = " ".join(_CONTROL.sub(" ", value).lower().split())[:MAX_OBJECT_CHARS]
        return None if name in ("", "null", "none") else name

    def _key(self, value: object, what: str) -> str | None:
        """A taxonomy-style key from the model's value ("Frying pan" -> "frying_pan"); None for null."""
        if value is None:
            return None
        if not isinstance(value, str):
            raise InvalidAnswer(f"openai answer invalid: {what} is a {type(value).__name__}, not a string")
        key = "_".join(value.strip().lower().replace("-", " ").split())
        return None if key in ("", "null", "none", "unknown") else key  # unknown keys fail in make_answer
