"""Errors a user can act on."""
from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar

T = TypeVar("T")


class InputError(ValueError):
    """Bad user input (cloud, mesh, prompt, file, parameter).

    The message says what was wrong and what to do instead. It is the only
    exception the public API raises for bad input.
    """


def choose(table: Mapping[str, T], name: object, what: str) -> T:
    """``table[name]``; an InputError naming ``what`` and the choices when there is no such entry."""
    try:
        return table[name]  # type: ignore[index]
    except (KeyError, TypeError):
        raise InputError(f"unknown {what} {name!r}; choose one of {', '.join(table)}") from None
