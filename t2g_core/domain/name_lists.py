"""Names as users type them on a command line ("fast, paper", "bottle,mug"), and the category check.

Not in ``taxonomy``: that module is part of the shard code digest (``data.code_digest``), so a
helper there would change every build key.
"""
from __future__ import annotations

from collections.abc import Iterable

from t2g_core.domain.taxonomy import CATEGORY_BY_KEY
from t2g_core.errors import InputError


def split_names(text: str | None) -> tuple[str, ...]:
    """The names in ``text``, stripped, empty ones dropped, each once, in the order given ("" or None: ())."""
    return tuple(dict.fromkeys(n.strip() for n in str(text or "").split(",") if n.strip()))


def check_categories(names: Iterable[str]) -> tuple[str, ...]:
    """``names`` (category keys) as a tuple, each known; InputError naming the choices when one is
    not, or when there are none."""
    names = tuple(names)
    unknown = sorted(set(names) - set(CATEGORY_BY_KEY))
    if unknown or not names:
        raise InputError(f"name at least one known category (unknown: {unknown}); choose among "
                         f"{', '.join(CATEGORY_BY_KEY)}")
    return names
