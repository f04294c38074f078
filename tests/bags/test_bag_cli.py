"""``t2g bag`` parsing and the errors a user can act on (in process, no graph traffic)."""
from __future__ import annotations

import random

import pytest

from t2g_core.cli import build_parser, main


@pytest.fixture(autouse=True)
def private_domain(monkeypatch):
    monkeypatch.setenv("ROS_DOMAIN_ID", str(random.SystemRandom().randint(50, 200)))


def test_bag_subcommands_are_registered():
    parser = build_parser()
    args = parser.parse_args(["bag", "record", "--topics", "a", "b", "--out", "x", "--max-messages", "3"])
    assert args.topics == ["a", "b"] and args.storage == "mcap" and args.max_messages == 3
    args = parser.parse_args(["bag", "play", "x", "--clock", "--rate", "2"])
    assert args.clock == 40.0 and args.rate == 2.0 and not args.loop
    assert parser.parse_args(["bag", "play", "x", "--clock", "100"]).clock == 100.0
    assert parser.parse_args(["bag", "play", "x"]).clock is None
    with pytest.raises(SystemExit):
        parser.parse_args(["bag"])
    with pytest.raises(SystemExit):
        parser.parse_args(["bag", "record", "--out", "x"])


def _run(capsys, *argv):
    code = main(["bag", *map(str, argv)])
    return code, capsys.readouterr().err


def test_record_refuses_existing_bag(tmp_path, capsys):
    code, err = _run(capsys, "record", "--topics", "object_cloud", "--out", tmp_path)
    assert code == 2 and "exists" in err


@pytest.mark.parametrize(
    "args, message",
    [
        (["--duration", "0"], "--duration"),
        (["--max-messages", "0"], "--max-messages"),
    ],
)
def test_record_rejects_bad_limits(tmp_path, capsys, args, message):
    code, err = _run(capsys, "record", "--topics", "t", "--out", tmp_path / "new", *args)
    assert code == 2 and message in err
    assert not (tmp_path / "new").exists()


def test_record_rejects_invalid_topic_name(tmp_path, capsys):
    code, err = _run(capsys, "record", "--topics", "bad name!", "--out", tmp_path / "new")
    assert code == 2 and "invalid topic name 'bad name!'" in err
    assert not (tmp_path / "new").exists()


def test_play_reports_unreadable_bag(tmp_path, capsys):
    code, err = _run(capsys, "play", tmp_path / "missing")
    assert code == 2 and "cannot read the bag" in err and "reindex" not in err
    (tmp_path / "killed").mkdir()
    (tmp_path / "killed" / "killed.mcap").write_bytes(b"\x89MCAP0\r\n")
    code, err = _run(capsys, "play", tmp_path / "killed")
    assert code == 2 and f"if its recorder died, run: t2g bag reindex {tmp_path / 'killed'}" in err


def test_reindex_and_info_subcommands_are_registered():
    parser = build_parser()
    assert parser.parse_args(["bag", "reindex", "b", "--json", "-"]).json == "-"
    assert parser.parse_args(["bag", "info", "b"]).bag == "b"


@pytest.mark.parametrize(
    "args, message",
    [
        (["--topics", "object_cloud", "nope"], "no topic ['/nope']"),
        (["--rate", "0"], "--rate"),
        (["--start-delay", "-1"], "--start-delay"),
        (["--clock", "0"], "--clock"),
    ],
)
def test_play_rejects_bad_arguments(tmp_path, capsys, demo_script, args, message):
    bag = demo_script.write_demo_bag(tmp_path / "demo", num_clouds=1)
    code, err = _run(capsys, "play", bag, *args)
    assert code == 2 and message in err
