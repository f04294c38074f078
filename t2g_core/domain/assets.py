"""The package's own text assets (``t2g_core/assets/...``), read through importlib.resources so an
installed wheel finds them as a source checkout does."""
from __future__ import annotations

from importlib.resources import files
from typing import Any

import yaml


def asset_text(*parts: str) -> str:
    """The UTF-8 text of ``t2g_core/assets/<parts...>`` (e.g. ``asset_text("tasks", "eval_tasks.jsonl")``)."""
    return files("t2g_core").joinpath("assets", *parts).read_text(encoding="utf-8")


def load_yaml_asset(*parts: str) -> Any:
    """The YAML document of ``t2g_core/assets/<parts...>``, read with ``yaml.safe_load``."""
    return yaml.safe_load(asset_text(*parts))
