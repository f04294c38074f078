"""Comma-separated names as users type them on a command line ("fast, paper", "bottle,mug")."""
from __future__ import annotations


def split_names(text: str | None) -> tuple[str, ...]:
    """The names in ``text``, stripped, empty ones dropped, each once, in the order given ("" or None: ())."""
    return tuple(dict.fromkeys(n.strip() for n in str(text or "").split(",") if n.strip()))
