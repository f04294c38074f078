"""The answer of every task parser, and its check against the known categories and parts."""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Mapping

from t2g_core.domain import taxonomy


@dataclass(frozen=True)
class TaskAnswer:
    """Which part of which object a task needs, as taxonomy keys.

    ``prompt`` is the template prompt for (category, part), or None when the
    task is ambiguous or unknown; ``reason`` then asks for what is missing.
    ``source`` names the back end ("offline", "openai:MODEL", or
    "offline (fallback: ...)"). ``unknown_object`` names the object the task
    is about when no category stands for it ("banana"); category, part and
    prompt are then None: no other object is grasped instead.
    """

    category: str | None
    part: str | None
    prompt: str | None
    reason: str
    source: str
    unknown_object: str | None = None

    def to_dict(self) -> dict[str, str | None]:
        """Exactly ``ANSWER_FIELDS``: category, part, prompt, reason, source, unknown_object."""
        return {name: getattr(self, name) for name in ANSWER_FIELDS}


ANSWER_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(TaskAnswer))


class InvalidAnswer(ValueError):
    """A back end named a category or part that is not known."""


def prompt_for(category: str, part: str) -> str:
    """The template prompt; categories or parts beyond the taxonomy use the same wording."""
    try:
        return taxonomy.template_prompt(category, part)
    except KeyError:
        cat = taxonomy.CATEGORY_BY_KEY.get(category)
        cat_text = cat.display if cat else category.replace("_", " ")
        part_text = taxonomy.PART_DISPLAY.get(part, part.replace("_", " "))
        return f"Grasp the {part_text} of the {cat_text}"


def make_answer(
    category: str | None,
    part: str | None,
    reason: str,
    source: str,
    known: Mapping[str, tuple[str, ...]],
    unknown_object: str | None = None,
) -> TaskAnswer:
    """A validated TaskAnswer: the prompt exists only for a known (category, part).

    Raises InvalidAnswer when ``category`` is not in ``known`` or ``part`` is not
    one of its parts (a part without a category is invalid too), or when an
    ``unknown_object`` comes with a category.
    """
    if unknown_object is not None and category is not None:
        raise InvalidAnswer(f"the unknown object {unknown_object!r} cannot also be the {category!r}")
    if category is not None and category not in known:
        raise InvalidAnswer(f"unknown category {category!r}")
    if part is not None:
        if category is None:
            raise InvalidAnswer(f"part {part!r} without a category")
        if part not in known[category]:
            raise InvalidAnswer(f"{category!r} has no part {part!r}")
    prompt = prompt_for(category, part) if category is not None and part is not None else None
    return TaskAnswer(category, part, prompt, reason, source, unknown_object)
