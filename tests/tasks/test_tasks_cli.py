"""``t2g tasks``: parse, eval, paraphrase (in-process, plus one real subprocess)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from t2g_core.cli import main

KEYS = ["category", "part", "prompt", "reason", "source", "unknown_object"]


def _json(capsys):
    return json.loads(capsys.readouterr().out)


def test_parse_text_to_json(capsys):
    assert main(["tasks", "parse", "hand me the knife", "--json", "-"]) == 0
    out = _json(capsys)
    assert list(out) == KEYS
    assert (out["category"], out["part"], out["prompt"]) == ("knife", "blade", "Grasp the blade of the knife")


def test_parse_with_category_and_file_output(tmp_path, capsys):
    path = tmp_path / "out" / "a.json"
    assert main(["tasks", "parse", "drink", "--category", "wine_glass", "--json", str(path)]) == 0
    assert capsys.readouterr().out == ""
    assert json.loads(path.read_text())["part"] == "stem"


def test_parse_file_keeps_order_and_skips_blank_lines(tmp_path, capsys):
    f = tmp_path / "tasks.txt"
    f.write_text("cut the apple\n\npick up the mug\nopen the bottle\n")
    assert main(["tasks", "parse", "--file", str(f), "--json", "-"]) == 0
    out = _json(capsys)
    assert [list(o) for o in out] == [KEYS] * 3
    assert [o["prompt"] for o in out] == ["Grasp the handle of the knife", None, "Grasp the cap of the bottle"]


def test_parse_prints_for_people_without_json(capsys):
    assert main(["tasks", "parse", "pick up the mug"]) == 0
    text = capsys.readouterr().out
    assert "needs clarification" in text and "handle" in text


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["tasks", "parse", ""], "empty"),
        (["tasks", "parse", "drink", "--category", "teapot"], "unknown category"),
        (["tasks", "parse", "--file", "/nonexistent/tasks.txt"], "cannot read"),
    ],
)
def test_bad_input_exits_2_with_a_message(argv, needle, capsys):
    assert main(argv) == 2
    assert needle in capsys.readouterr().err


def test_bad_file_lines_are_named(tmp_path, capsys):
    f = tmp_path / "t.txt"
    f.write_text("cut the apple\n" + "a" * 2100 + "\n")
    assert main(["tasks", "parse", "--file", str(f)]) == 2
    assert "line 2" in capsys.readouterr().err
    f.write_bytes(b"\xff\xfe\x00binary")
    assert main(["tasks", "parse", "--file", str(f)]) == 2


def test_text_and_file_are_exclusive():
    with pytest.raises(SystemExit):
        main(["tasks", "parse", "cut", "--file", "x.txt"])
    with pytest.raises(SystemExit):
        main(["tasks", "parse"])


def test_eval_json(capsys):
    assert main(["tasks", "eval", "--json", "-"]) == 0
    out = _json(capsys)
    assert out["backend"] == "offline"
    assert out["n_cases"] >= 150
    assert out["accuracy"] >= 0.9 and out["answers_outside_known_parts"] == 0
    assert 0 <= out["clarification_accuracy"] <= 1


def test_eval_on_a_given_set_prints_a_summary(tmp_path, capsys):
    data = tmp_path / "set.jsonl"
    data.write_text('{"task": "cut the bread", "category": "knife", "part": "handle"}\n'
                    '{"task": "pick up the mug", "category": null, "part": null}\n'
                    '{"task": "pour the wine", "category": "mug", "part": "handle"}\n')
    assert main(["tasks", "eval", "--data", str(data)]) == 0
    text = capsys.readouterr().out
    assert "50.0 %" in text and "100.0 %" in text and "pour the wine" in text


def test_paraphrase(capsys):
    assert main(["tasks", "paraphrase", "--category", "mug", "--part", "handle", "--n", "7", "--seed", "1",
                 "--json", "-"]) == 0
    out = _json(capsys)
    assert len(set(out["paraphrases"])) == 7
    assert main(["tasks", "paraphrase", "--category", "mug", "--part", "cap"]) == 2


def test_openai_backend_through_the_cli(fake_server, capsys):
    argv = ["tasks", "parse", "hand me the knife", "--backend", "openai", "--base-url",
            f"{fake_server.base}/good/v1", "--model", "fm", "--timeout", "2", "--json", "-"]
    assert main(argv) == 0
    assert _json(capsys)["source"] == "openai:fm"
    argv[argv.index("--base-url") + 1] = f"{fake_server.base}/error500/v1"
    assert main(argv) == 0
    assert _json(capsys)["source"].startswith("offline (fallback: openai HTTP 500")


def test_installed_command_runs():
    exe = Path(sys.executable).with_name("t2g")
    if not exe.exists():
        pytest.skip("t2g is not installed in this environment")
    done = subprocess.run([str(exe), "tasks", "parse", "open the bottle", "--json", "-"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["part"] == "cap"
