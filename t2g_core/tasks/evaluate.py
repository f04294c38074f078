"""Accuracy of a task parser on a labelled set of task sentences.

The shipped set (``assets/tasks/eval_tasks.jsonl``) holds one JSON object a
line: ``{"task", "category", "part"}`` with taxonomy keys, ``part`` null
when the right answer is a clarifying question, and optionally
``given_category`` (the object in view, passed to the parser).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from t2g_core.domain.assets import asset_text
from t2g_core.errors import InputError
from t2g_core.tasks.base import TaskParser


@dataclass(frozen=True)
class EvalCase:
    task: str
    category: str | None  # expected
    part: str | None  # expected; None: a clarifying answer is expected
    given_category: str | None = None


def load_cases(path: str | Path | None = None) -> list[EvalCase]:
    """Cases from a JSONL file (default: the shipped evaluation set)."""
    if path is None:
        text = asset_text("tasks", "eval_tasks.jsonl")
        where = "eval_tasks.jsonl"
    else:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot read evaluation set {path}: {exc.strerror}") from exc
        where = str(path)
    cases = []
    for n, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
            cases.append(EvalCase(row["task"], row.get("category"), row.get("part"), row.get("given_category")))
        except (ValueError, KeyError, TypeError) as exc:
            raise InputError(f"{where} line {n}: expected {{'task', 'category', 'part'}} JSON ({exc})") from exc
    return cases


def evaluate(parser: TaskParser, cases: list[EvalCase], *, progress: bool = False) -> dict:
    """Scores of ``parser`` on ``cases``.

    ``accuracy``: share of answerable cases with the right (category, part);
    ``clarification_accuracy``: share of ambiguous cases answered with a
    clarifying question (prompt None); ``answers_outside_known_parts``: answers
    naming a category or part the parser does not know (must be 0);
    ``failures``: the cases answered wrongly, with the answer.
    """
    answerable = clarify = ok = ok_clarify = outside = 0
    failures = []
    for case in tqdm(cases, desc="tasks", disable=not progress, leave=False):
        ans = parser.parse(case.task, case.given_category)
        if ans.category is not None and (
            ans.category not in parser.known or (ans.part is not None and ans.part not in parser.known[ans.category])
        ):
            outside += 1
        if case.part is None:
            clarify += 1
            right = ans.prompt is None
            ok_clarify += right
        else:
            answerable += 1
            right = (ans.category, ans.part) == (case.category, case.part)
            ok += right
        if not right:
            failures.append(
                {"task": case.task, "given_category": case.given_category, "expected": [case.category, case.part],
                 "answer": [ans.category, ans.part], "reason": ans.reason}
            )
    return {
        "backend": parser.source,
        "n_cases": len(cases),
        "n_answerable": answerable,
        "n_clarify": clarify,
        "accuracy": ok / answerable if answerable else None,
        "clarification_accuracy": ok_clarify / clarify if clarify else None,
        "overall_accuracy": (ok + ok_clarify) / len(cases) if cases else None,
        "answers_outside_known_parts": outside,
        "failures": failures,
    }
