"""argparse types that refuse bad numbers and names when the command line is read, before any model loads."""
from __future__ import annotations

import argparse
from collections.abc import Callable

from t2g_core.domain.seeds import MAX_SEED, SEED_BITS
from t2g_core.domain.name_lists import check_categories, split_names
from t2g_core.errors import InputError


def int_at_least(low: int) -> Callable[[str], int]:
    """A type: an integer >= ``low``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be at least {low}, got {value}")
        return value

    parse.__name__ = f"integer >= {low}"  # argparse names the type in its messages
    return parse


def seed(text: str) -> int:
    """A type: a random seed, an integer from 0 to 2**63 - 1 (leave the option out for a random one;
    the rule of ``domain.seeds``)."""
    value = int_at_least(0)(text)
    if value >= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be below 2**{SEED_BITS}, got {value}")
    return value


def category_list(text: str) -> tuple[str, ...]:
    """A type: comma-separated category keys ("bottle,mug"), each known, in the order given."""
    try:
        return check_categories(split_names(text))
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


category_list.__name__ = "category list"
