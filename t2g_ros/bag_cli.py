"""``t2g bag``: record, play, run, reindex and inspect rosbag2 bags (``t2g.commands`` entry point).

Each sub-subcommand is one ``_add_*`` function that defines its parser and
handler; ``_SUBCOMMANDS`` lists them. The ROS modules are imported when a
command runs, so ``t2g --help`` stays fast and works without rclpy; ``reindex``
and ``info`` need only rosbags.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from dataclasses import asdict
from types import ModuleType

from t2g_core.cli.output import write_json
from t2g_core.errors import InputError

__all__ = ["register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``bag`` subcommand with its sub-subcommands to the ``t2g`` parser."""
    parser = subparsers.add_parser(
        "bag",
        help="record, play, run, reindex and inspect rosbag2 bags (mcap or sqlite3) that ros2 bag reads",
        description="Record live ROS 2 topics into a bag, play a bag into live topics, repair a bag whose "
        "recorder died (reindex), or print what a bag holds (info).",
    )
    sub = parser.add_subparsers(dest="bag_command", metavar="BAG_COMMAND")
    sub.required = True
    for add in _SUBCOMMANDS:
        add(sub)


def _ros_module(name: str) -> ModuleType:
    try:
        return importlib.import_module(name)
    except ImportError as exc:
        raise InputError(
            f"t2g bag needs ROS 2 Python (rclpy): pip install 'text2grasp_ros[ros]' ({exc})"
        ) from None


def _report(summary, json_path: str | None) -> int:
    data = asdict(summary)
    write_json(data, json_path)
    counts = ", ".join(f"{t}: {v['messages']}" for t, v in data["topics"].items()) or "no topics"
    print(f"t2g bag: {data['messages']} messages ({counts}); {data['bag']}", file=sys.stderr)
    return 0


def _add_record(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("record", help="record topics into a new bag", description=(
        "Subscribe to TOPICS as they appear (type and QoS from the graph) and write the raw "
        "messages into the new bag folder BAG, until --duration, --max-messages or Ctrl-C. What arrived "
        "is flushed to disk four times a second: if the recorder is killed, 't2g bag reindex BAG' makes the "
        "bag readable with all but the last second."
    ))
    p.add_argument("--topics", nargs="+", required=True, metavar="T", help="topic names to record")
    p.add_argument("--out", required=True, metavar="BAG", help="bag folder to create (must not exist)")
    p.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap", help="storage format (default mcap)")
    p.add_argument("--duration", type=float, metavar="S", help="stop after S seconds")
    p.add_argument("--max-messages", type=int, metavar="N", help="stop after N messages in all")
    p.add_argument("--json", metavar="PATH", help="write a summary JSON object ('-' = stdout)")

    def run(args: argparse.Namespace) -> int:
        mod = _ros_module("t2g_ros.bag_record")
        summary = mod.record(
            args.topics, args.out, storage=args.storage, duration=args.duration, max_messages=args.max_messages
        )
        return _report(summary, args.json)

    p.set_defaults(func=run)


def _add_play(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("play", help="play a bag into live topics", description=(
        "Publish the messages of BAG with their recorded timing (scaled by --rate) and QoS."
    ))
    p.add_argument("bag", metavar="BAG", help="bag folder (rosbag2, mcap or sqlite3)")
    p.add_argument("--rate", type=float, default=1.0, help="playback speed factor (default 1)")
    p.add_argument("--loop", action="store_true", help="play again from the start until Ctrl-C")
    p.add_argument(
        "--clock", type=float, nargs="?", const=40.0, metavar="HZ",
        help="also publish the bag time on /clock (default 40 Hz when given)",
    )
    p.add_argument("--topics", nargs="+", metavar="T", help="play only these topics")
    p.add_argument("--start-delay", type=float, default=0.0, metavar="S",
                   help="wait S seconds after creating publishers, before the first message")
    p.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                   help="first wait up to S seconds until every played topic has a subscriber")
    p.add_argument("--json", metavar="PATH", help="write a summary JSON object ('-' = stdout)")

    def run(args: argparse.Namespace) -> int:
        mod = _ros_module("t2g_ros.bag_play")
        summary = mod.play(
            args.bag, rate=args.rate, loop=args.loop, clock_hz=args.clock,
            topics=args.topics, start_delay=args.start_delay, wait_for_subscribers=args.wait_for_subscribers,
        )
        return _report(summary, args.json)

    p.set_defaults(func=run)


def _add_run(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="replay a bag's clouds and prompts through the pipeline into a new bag", description=(
        "Run every prompt of BAG on its cloud (the grasp node's rule, in bag time) without DDS and write the "
        "inputs plus the grasp outputs to OUT."
    ))
    p.add_argument("bag", metavar="BAG", help="input bag folder (rosbag2, mcap or sqlite3)")
    p.add_argument("--out", required=True, metavar="BAG2", help="bag folder to create (must not exist)")
    p.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap")
    # Request settings: the grasp node's parameters of these names; unset, the node's defaults (seed 0).
    p.add_argument("--num", type=int, help="grasps per prompt (num_grasps)")
    p.add_argument("--seed", type=int, help="random seed of each prompt (-1: a new one each time; default 0)")
    p.add_argument("--cloud-topic", default="/object_cloud")
    p.add_argument("--prompt-topic", default="/grasp_prompt")
    p.add_argument("--namespace", default="", help="namespace of the output topics (default: none)")
    p.add_argument("--max-cloud-age", type=float, metavar="S", help="max_cloud_age_s")
    p.add_argument("--cloud-wait-timeout", type=float, metavar="S", help="cloud_wait_timeout_s")
    p.add_argument("--diffusion-steps", type=int)
    p.add_argument("--opt-iterations", type=int)
    p.add_argument("--candidates-per-grasp", type=int)
    p.add_argument("--hold-check", action="store_true", default=None,
                   help="simulate each candidate holding the object against gravity (hold_check)")
    p.add_argument("--gravity", type=float, nargs=3, metavar=("X", "Y", "Z"),
                   help="direction of gravity in the clouds' frame, for --hold-check (default 0 0 -1)")
    p.add_argument("--no-top-up", dest="top_up", action="store_false", default=None,
                   help="no second round of candidates when too few of the first touch the named part (top_up)")
    p.add_argument("--dorsal-weight", type=float, metavar="W",
                   help="the optimiser keeps the back of the hand off the object with this weight (dorsal_weight)")
    p.add_argument("--max-points", type=int, help="clouds with more points are refused")
    p.add_argument("--checkpoints", help="model folder (default: the shipped models)")
    p.add_argument("--json", metavar="PATH", help="write a summary JSON object ('-' = stdout)")

    def run(args: argparse.Namespace) -> int:
        from t2g_core.pipeline import Text2Grasp

        mod = _ros_module("t2g_ros.bag_run")
        summary = mod.run_bag(
            args.bag, args.out, Text2Grasp.from_pretrained(args.checkpoints), num_grasps=args.num, seed=args.seed,
            cloud_topic=args.cloud_topic, prompt_topic=args.prompt_topic, namespace=args.namespace,
            max_cloud_age_s=args.max_cloud_age, cloud_wait_timeout_s=args.cloud_wait_timeout, storage=args.storage,
            diffusion_steps=args.diffusion_steps, opt_iterations=args.opt_iterations,
            candidates_per_grasp=args.candidates_per_grasp, hold_check=args.hold_check,
            gravity=None if args.gravity is None else tuple(args.gravity), top_up=args.top_up,
            dorsal_weight=args.dorsal_weight, max_points=args.max_points,
        )
        print(f"t2g bag run: {summary.requests} prompts ({summary.ok} ok, {summary.failed} failed)", file=sys.stderr)
        return _report(summary, args.json)

    p.set_defaults(func=run)


def _add_reindex(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("reindex", help="rebuild the metadata (and mcap index) of a bag whose recorder died",
                       description=(
        "Like 'ros2 bag reindex': write BAG/metadata.yaml from the bag's .mcap or .db3 files, so rosbags and "
        "ros2 bag read it. An mcap file without its index (its recorder was killed) is rewritten from its "
        "complete records; an sqlite3 file's unfinished transaction is rolled back. Do not run it on a bag "
        "that is still being recorded."
    ))
    p.add_argument("bag", metavar="BAG", help="bag folder (rosbag2, mcap or sqlite3)")
    p.add_argument("--json", metavar="PATH", help="write a summary JSON object ('-' = stdout)")

    def run(args: argparse.Namespace) -> int:
        from t2g_ros.bag_reindex import reindex

        summary = reindex(args.bag)
        if summary.recovered_files:
            print(f"t2g bag reindex: rewrote {', '.join(summary.recovered_files)} with an index "
                  f"({summary.dropped_bytes} bytes of cut or corrupt records dropped)", file=sys.stderr)
        return _report(summary, args.json)

    p.set_defaults(func=run)


def _add_info(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("info", help="print what a bag holds (the fields of ros2 bag info)", description=(
        "Print the files, size, storage id, duration, start and end, message count and, per topic, type, "
        "count and serialization format of BAG, as 'ros2 bag info' does."
    ))
    p.add_argument("bag", metavar="BAG", help="bag folder (rosbag2, mcap or sqlite3)")
    p.add_argument("--json", metavar="PATH", help="write the fields as a JSON object ('-' = stdout, instead of text)")

    def run(args: argparse.Namespace) -> int:
        from t2g_ros.bag_info import bag_info, format_info

        info = bag_info(args.bag)
        if args.json != "-":
            print(format_info(info))
        write_json(asdict(info), args.json)
        return 0

    p.set_defaults(func=run)


_SUBCOMMANDS = (_add_record, _add_play, _add_run, _add_reindex, _add_info)
