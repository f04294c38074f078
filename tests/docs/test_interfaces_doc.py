"""docs/INTERFACES.md stays true to the code: every `t2g` subcommand and flag, every node parameter
and every topic the nodes make is named in it; no tracked file points outside the repository."""
from __future__ import annotations

import argparse
import re
import subprocess
from pathlib import Path

import pytest

from t2g_core.cli import build_parser

ROOT = Path(__file__).parents[2]
DOC = (ROOT / "docs" / "INTERFACES.md").read_text(encoding="utf-8")


def _section(title: str) -> str:
    """The text of the ``## title`` section (up to the next ``## ``)."""
    match = re.search(rf"^## {re.escape(title)}.*?$(.*?)(?=^## |\Z)", DOC, flags=re.M | re.S)
    assert match, f"INTERFACES.md has no section {title!r}"
    return match.group(1)


def _commands(parser: argparse.ArgumentParser, prefix: tuple[str, ...] = ()):
    """(words, parser) of every leaf subcommand."""
    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        yield prefix, parser
        return
    for name, sub in subs[0].choices.items():
        yield from _commands(sub, prefix + (name,))


CLI = _section("CLI")
COMMANDS = list(_commands(build_parser()))


@pytest.mark.parametrize("words, parser", COMMANDS, ids=[" ".join(w) for w, _ in COMMANDS])
def test_every_subcommand_and_flag_is_documented(words, parser):
    name = "t2g " + " ".join(words)
    # "t2g train {diffusion,segnet,vae}" documents its three subcommands at once.
    alternatives = re.findall(rf"t2g {re.escape(' '.join(words[:-1]))} \{{([^}}]*)\}}", CLI) if len(words) > 1 else []
    assert name in CLI or any(words[-1] in alt.split(",") for alt in alternatives), f"{name} missing"
    flags = {s for a in parser._actions for s in a.option_strings if s.startswith("--") and s != "--help"}
    missing = sorted(f for f in flags if not re.search(rf"{re.escape(f)}(?![\w-])", CLI))
    assert not missing, f"{name}: flags {missing} are not in INTERFACES.md's CLI section"


def test_every_node_parameter_and_topic_is_documented():
    from msg_adapters.grasp_request import OUTPUTS
    from t2g_ros.params import GRASP_PARAMS
    from t2g_ros.task_node import PARAMS as TASK_PARAMS

    ros = _section("ROS 2")
    missing = [p.name for p in (*GRASP_PARAMS, *TASK_PARAMS) if f"`{p.name}`" not in ros]
    assert not missing, f"parameters {missing} are not in INTERFACES.md's ROS 2 section"
    topics = [o.topic for o in OUTPUTS] + ["object_cloud", "grasp_prompt", "task", "task/answer", "task/status"]
    assert not [t for t in topics if f"`{t}`" not in ros]


def test_no_tracked_file_points_outside_the_repository():
    # The patterns are written so that this file does not match them itself.
    patterns = ["\\.\\./shared", "/wor" + "k/"]
    out = subprocess.run(["git", "grep", "-n", "-I", *(f"-e{p}" for p in patterns), "--", ".", ":!.venv"],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode in (0, 1), out.stderr
    assert not out.stdout, "tracked files name paths outside the repository:\n" + out.stdout


def test_eval_row_keys_are_the_documented_ones():
    from t2g_core.metrics import ROW_KEYS

    match = re.search(r'"rows": \{ROW: \{(.*?)\}\}', DOC, flags=re.S)
    assert match, "INTERFACES.md lost the outline of the t2g eval JSON"
    assert re.findall(r'"(\w+)"', match.group(1)) == list(ROW_KEYS)


def test_the_metrics_doc_lists_every_density():
    from t2g_core.metrics.mass import DEFAULT_DENSITY_KG_M3, DENSITY_KG_M3

    doc = (ROOT / "docs" / "METRICS.md").read_text(encoding="utf-8")
    rows = dict(re.findall(r"^\| (\w[\w ]*?) \| (\d+) \|", doc, flags=re.M))
    want = {k: str(int(v[0])) for k, v in DENSITY_KG_M3.items()} | {"any other": str(int(DEFAULT_DENSITY_KG_M3))}
    assert rows == want
