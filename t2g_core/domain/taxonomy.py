"""The object categories and named parts the project knows.

One source of truth for the procedural objects, the prompt templates, the
prompt parser and the task parser. Names are lower-case snake_case keys;
``display`` forms are what a prompt says ("frying pan", "pump head").
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Category:
    """An object category: its key, how prompts say it, and its parts."""

    key: str
    display: str
    parts: tuple[str, ...]
    synonyms: tuple[str, ...] = ()
    unseen: bool = False  # never trained on; used for the generalisation test


# Parts: key -> how a prompt says it.
PART_DISPLAY: dict[str, str] = {
    "body": "body",
    "handle": "handle",
    "neck": "neck",
    "cap": "cap",
    "blade": "blade",
    "blades": "blades",
    "handles": "handles",
    "head": "head",
    "pan": "pan",
    "shaft": "shaft",
    "pump_head": "pump head",
    "bowl": "bowl",
    "stem": "stem",
    "base": "base",
}

# Words users say for a part, per part key (the key's display form is implied).
PART_SYNONYMS: dict[str, tuple[str, ...]] = {
    "handle": ("grip", "haft", "hilt", "helve", "holder"),
    "handles": ("finger holes", "finger loops", "rings", "grips", "loops", "bows"),
    "cap": ("lid", "top", "cover", "stopper", "screw cap"),
    "blade": ("edge", "cutting edge", "sharp end", "knife edge"),
    "blades": ("cutting blades", "jaws", "edges", "sharp end"),
    "head": ("striking head", "face", "working end", "top"),
    "neck": ("bottleneck", "throat", "spout"),
    "body": ("main body", "barrel", "container", "cylinder", "side", "belly"),
    "pan": ("cooking surface", "skillet", "basin", "pot"),
    "shaft": ("tip", "rod", "bit", "stem"),
    "pump_head": ("pump", "nozzle", "pump top", "dispenser head", "actuator"),
    "bowl": ("cup", "scoop", "basin"),
    "stem": ("leg", "stalk"),
    "base": ("foot", "bottom", "stand"),
}

CATEGORIES: tuple[Category, ...] = (
    Category("mug", "mug", ("body", "handle"), ("cup", "coffee mug", "tea cup", "teacup")),
    Category("bottle", "bottle", ("body", "neck", "cap"), ("water bottle", "flask", "soda bottle")),
    Category("knife", "knife", ("blade", "handle"), ("kitchen knife", "chef knife", "cutter")),
    Category("scissors", "scissors", ("blades", "handles"), ("shears", "pair of scissors")),
    Category("hammer", "hammer", ("head", "handle"), ("mallet", "claw hammer")),
    Category("frying_pan", "frying pan", ("pan", "handle"), ("pan", "skillet", "frypan", "saute pan")),
    Category("screwdriver", "screwdriver", ("shaft", "handle"), ("driver", "screw driver")),
    Category("pump_dispenser", "pump dispenser", ("pump_head", "body"), ("soap dispenser", "pump bottle", "lotion bottle", "dispenser")),
    Category("wine_glass", "wine glass", ("bowl", "stem", "base"), ("glass", "goblet", "stemware")),
    Category("flashlight", "flashlight", ("head", "body"), ("torch", "flash light")),
    Category("spatula", "spatula", ("head", "handle"), ("turner", "flipper"), unseen=True),
    Category("ladle", "ladle", ("bowl", "handle"), ("soup ladle", "dipper"), unseen=True),
)

CATEGORY_BY_KEY: dict[str, Category] = {c.key: c for c in CATEGORIES}
FINGERS: tuple[str, ...] = ("thumb", "index", "middle", "ring", "little")


def seen_categories() -> tuple[Category, ...]:
    """Categories used for training (train/val/test instance splits)."""
    return tuple(c for c in CATEGORIES if not c.unseen)


def unseen_categories() -> tuple[Category, ...]:
    """Categories held out from training entirely (generalisation test)."""
    return tuple(c for c in CATEGORIES if c.unseen)


def template_prompt(category: str, part: str) -> str:
    """The paper's template: 'Grasp the [part] of the [category]'."""
    cat = CATEGORY_BY_KEY[category]
    if part not in cat.parts:
        raise KeyError(f"{category!r} has no part {part!r}; parts: {', '.join(cat.parts)}")
    return f"Grasp the {PART_DISPLAY[part]} of the {cat.display}"
