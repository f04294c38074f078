"""``t2g tasks``: task sentences to part prompts (parse, eval), and prompt paraphrases."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from t2g_core.cli.output import write_json
from t2g_core.errors import InputError


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("tasks", help="map tasks ('cut the apple') to part prompts; paraphrase prompts")
    sub = p.add_subparsers(dest="tasks_command", metavar="ACTION")
    sub.required = True

    parse = sub.add_parser("parse", help="one task (or a file of tasks, one per line) to its part prompt")
    src = parse.add_mutually_exclusive_group(required=True)
    src.add_argument("text", nargs="?", help="the task, e.g. 'hand me the knife'")
    src.add_argument("--file", help="a text file with one task per line ('-': stdin); blank lines are skipped")
    parse.add_argument("--category", help="the object in view, a category key (e.g. mug)")
    _backend_args(parse)
    parse.add_argument("--json", metavar="PATH", help="write the JSON answer here ('-': stdout)")
    parse.set_defaults(func=_parse)

    ev = sub.add_parser("eval", help="accuracy on the shipped (or a given) evaluation set")
    ev.add_argument("--data", metavar="PATH", help="a JSONL set of {task, category, part[, given_category]}")
    _backend_args(ev)
    ev.add_argument("--json", metavar="PATH", help="write the scores here ('-': stdout)")
    ev.set_defaults(func=_eval)

    para = sub.add_parser("paraphrase", help="paraphrases of the template prompt of a category part")
    para.add_argument("--category", required=True, help="category key, e.g. mug")
    para.add_argument("--part", required=True, help="part key, e.g. handle")
    para.add_argument("--n", type=int, default=20, help="how many (default 20)")
    para.add_argument("--split", choices=("train", "heldout"), default="train", help="bank split (offline back end)")
    para.add_argument("--seed", type=int, default=None, help="bank sampling seed")
    _backend_args(para)
    para.add_argument("--json", metavar="PATH", help="write {category, part, paraphrases} here ('-': stdout)")
    para.set_defaults(func=_paraphrase)


def _backend_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--backend", choices=("offline", "openai"), default="offline", help="default: offline")
    p.add_argument("--base-url", help="OpenAI-compatible server (default: $OPENAI_BASE_URL or api.openai.com/v1)")
    p.add_argument("--model", help="model name (default: $OPENAI_MODEL or gpt-4o-mini)")
    p.add_argument("--timeout", type=float, default=10.0, help="seconds per attempt (default 10)")
    p.add_argument("--retries", type=int, default=1, help="extra attempts after a failure (default 1)")
    p.add_argument("--api-key-env", default="OPENAI_API_KEY", help="variable holding the API key, if any")


def _parser(args: argparse.Namespace):
    from t2g_core.tasks import make_task_parser

    return make_task_parser(
        args.backend,
        base_url=args.base_url,
        model=args.model,
        timeout=args.timeout,
        retries=args.retries,
        api_key_env=args.api_key_env,
    )


def _parse(args: argparse.Namespace) -> int:
    parser = _parser(args)
    if args.file is None:
        answer = parser.parse(args.text, args.category).to_dict()
        if args.json:
            write_json(answer, args.json)
        else:
            _print_answer(args.text, answer)
        return 0
    tasks = _read_tasks(args.file)
    answers = []
    for n, task in tasks:
        try:
            answers.append(parser.parse(task, args.category).to_dict())
        except InputError as exc:
            raise InputError(f"{args.file} line {n}: {exc}") from exc
    if args.json:
        write_json(answers, args.json)
    else:
        for (_, task), answer in zip(tasks, answers):
            _print_answer(task, answer)
    return 0


def _read_tasks(path: str) -> list[tuple[int, str]]:
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path} is not UTF-8 text ({exc.reason}); save it as plain UTF-8, one task per line") from exc
    except OSError as exc:
        raise InputError(f"cannot read {path}: {exc.strerror or exc}") from exc
    tasks = [(n, line) for n, line in enumerate(text.splitlines(), 1) if line.strip()]
    if not tasks:
        raise InputError(f"{path} has no tasks; write one task per line")
    return tasks


def _print_answer(task: str, answer: dict) -> None:
    unknown = answer.get("unknown_object")
    head = answer["prompt"] or (f"unknown object: {unknown}" if unknown else "needs clarification")
    print(f"{task}\n  -> {head}\n     {answer['reason']} [{answer['source']}]")


def _eval(args: argparse.Namespace) -> int:
    from t2g_core.tasks.evaluate import evaluate, load_cases

    scores = evaluate(_parser(args), load_cases(args.data), progress=sys.stderr.isatty())
    if args.json:
        write_json(scores, args.json)
        return 0
    pct = lambda v: "n/a" if v is None else f"{100 * v:.1f} %"  # noqa: E731
    print(f"back end:                     {scores['backend']}")
    print(f"cases:                        {scores['n_cases']} ({scores['n_clarify']} need clarification)")
    print(f"accuracy (category + part):   {pct(scores['accuracy'])}")
    print(f"clarification accuracy:       {pct(scores['clarification_accuracy'])}")
    print(f"answers outside known parts:  {scores['answers_outside_known_parts']}")
    for f in scores["failures"]:
        print(f"  wrong: {f['task']!r}: expected {f['expected']}, got {f['answer']}")
    return 0


def _paraphrase(args: argparse.Namespace) -> int:
    from t2g_core.tasks import make_chat_client
    from t2g_core.text import llm_paraphrases, paraphrases

    if args.n < 1:
        raise InputError(f"--n must be >= 1, got {args.n}")
    if args.backend == "openai":
        client = make_chat_client(
            base_url=args.base_url, model=args.model, timeout=args.timeout, retries=args.retries,
            api_key_env=args.api_key_env,
        )
        items = llm_paraphrases(args.category, args.part, args.n, client, seed=args.seed)
    else:
        items = paraphrases(args.category, args.part, split=args.split, n=args.n, seed=args.seed)
    if args.json:
        write_json({"category": args.category, "part": args.part, "paraphrases": items}, args.json)
    else:
        print("\n".join(items))
    return 0
