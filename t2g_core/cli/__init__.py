"""The ``t2g`` command line.

Each subcommand lives in its own module of this package and exposes
``register(subparsers)``; it sets ``func`` on its parser. Packages outside the
core (the ROS layer) add subcommands through the ``t2g.commands`` entry-point
group, so the core never imports them.
"""
from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
import warnings
from importlib.metadata import entry_points

from t2g_core.errors import InputError

# Modules of this package that are helpers, not subcommands.
_NOT_COMMANDS = {"arg_types", "output", "__main__"}


def core_commands() -> list[str]:
    """Names of the core subcommand modules (every module here with ``register``)."""
    import t2g_core.cli as pkg

    return sorted(m.name for m in pkgutil.iter_modules(pkg.__path__) if m.name not in _NOT_COMMANDS)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="t2g",
        description="Text2Grasp: hand grasps for a point cloud from a text prompt naming the part.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in core_commands():
        importlib.import_module(f"t2g_core.cli.{name}").register(sub)
    for ep in entry_points(group="t2g.commands"):
        try:
            register = ep.load()
        except ImportError as exc:  # e.g. the ROS layer without rclpy installed
            warnings.warn(f"t2g: subcommand {ep.name!r} unavailable: {exc}", stacklevel=1)
            continue
        register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except InputError as exc:
        print(f"t2g: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("t2g: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
