"""Map the category and part names of real datasets onto the taxonomy's keys."""
from __future__ import annotations

import re

from t2g_core.domain.taxonomy import CATEGORY_BY_KEY, PART_DISPLAY, PART_SYNONYMS

# Dataset category names (AffordPose classes, OakInk / OakBase folders) -> taxonomy keys.
CATEGORY_ALIASES: dict[str, str] = {
    "mug": "mug", "cup": "mug",
    "bottle": "bottle", "cylinder_bottle": "bottle",
    "knife": "knife",
    "scissor": "scissors", "scissors": "scissors",
    "hammer": "hammer",
    "frying_pan": "frying_pan", "fryingpan": "frying_pan", "pan": "frying_pan",
    "screwdriver": "screwdriver",
    "dispenser": "pump_dispenser", "lotion_bottle": "pump_dispenser", "lotion_pump": "pump_dispenser",
    "pump_dispenser": "pump_dispenser",
    "wineglass": "wine_glass", "wine_glass": "wine_glass",
    "flashlight": "flashlight", "torch": "flashlight",
    "spatula": "spatula", "ladle": "ladle",
}


def snake(name: str) -> str:
    """Lower-case snake_case of a free-form name ('Pump Head' -> 'pump_head')."""
    return re.sub(r"[^a-z0-9]+", "_", name.strip().lower()).strip("_")


def category_key(name: str | None) -> str | None:
    """The taxonomy key for a dataset's category name, or None when it has none."""
    return CATEGORY_ALIASES.get(snake(name)) if name else None


def part_key(name: str, category: str | None = None) -> str:
    """The taxonomy part key a dataset's part name means, else the name in snake_case.

    Matches keys, display forms and synonyms; with a known ``category`` only its
    parts are candidates (synonyms such as 'top' or 'grip' are ambiguous otherwise).
    """
    word = snake(name)
    candidates = CATEGORY_BY_KEY[category].parts if category in CATEGORY_BY_KEY else tuple(PART_DISPLAY)
    for key in candidates:
        if word in {key, snake(PART_DISPLAY[key])}:
            return key
    hits = [k for k in candidates if word in {snake(s) for s in PART_SYNONYMS.get(k, ())}]
    return hits[0] if len(hits) == 1 else word
