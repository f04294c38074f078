"""Process helpers for the bag tests: each test graph gets its own ROS_DOMAIN_ID,
every process has a bounded wait and is killed in the end."""
from __future__ import annotations

import importlib.util
import os
import random
import subprocess
import sys
import time
import types
from pathlib import Path

import pytest
from rosbags.rosbag2 import Reader

HERE = Path(__file__).parent
# The t2g CLI without relying on the console script being installed.
T2G = [sys.executable, "-c", "from t2g_core.cli import main; raise SystemExit(main())"]


def private_domain_id() -> int:
    """A ROS domain id from this test process's range (``tests/conftest.py``: one per xdist worker)."""
    lo, hi = map(int, os.environ.get("T2G_TEST_ROS_DOMAINS", "50:200").split(":"))
    return random.SystemRandom().randint(lo, hi)


class Graph:
    """Starts processes in one private ROS domain and cleans them up."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(private_domain_id()), PYTHONUNBUFFERED="1")
        self.env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)  # LOCALHOST discovery takes seconds
        self.procs: list[subprocess.Popen] = []

    def start(self, args: list[str], name: str) -> subprocess.Popen:
        """Start ``args`` with stdout/stderr in ``<tmp>/<name>.out|.err``."""
        out, err = open(self.tmp / f"{name}.out", "w"), open(self.tmp / f"{name}.err", "w")
        proc = subprocess.Popen(args, stdout=out, stderr=err, env=self.env, cwd=HERE.parents[1])
        out.close()
        err.close()
        proc.name = name
        self.procs.append(proc)
        return proc

    def t2g(self, *args: str, name: str) -> subprocess.Popen:
        return self.start([*T2G, *map(str, args)], name)

    def publisher(self, out: Path, count: int) -> subprocess.Popen:
        return self.start([sys.executable, str(HERE / "publisher_process.py"), str(out), str(count)], "publisher")

    def log(self, name: str) -> str:
        return (self.tmp / f"{name}.err").read_text()

    def wait_for_log(self, name: str, text: str, timeout: float = 30.0) -> None:
        deadline = time.monotonic() + timeout
        while text not in self.log(name):
            if time.monotonic() > deadline:
                raise AssertionError(f"{name} did not log {text!r} in {timeout} s:\n{self.log(name)}")
            time.sleep(0.05)

    def wait_until(self, condition, what: str, timeout: float = 30.0, period: float = 0.05):
        """Poll ``condition()`` until it returns something truthy (returned) or ``timeout`` s pass."""
        deadline = time.monotonic() + timeout
        while not (value := condition()):
            if time.monotonic() > deadline:
                logs = "\n".join(f"--- {p.name}:\n{self.log(p.name)}" for p in self.procs)
                raise AssertionError(f"not within {timeout} s: {what}\n{logs}")
            time.sleep(period)
        return value

    def finish(self, proc: subprocess.Popen, timeout: float = 30.0) -> int:
        try:
            return proc.wait(timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{proc.name} still running after {timeout} s:\n{self.log(proc.name)}") from None

    def close(self) -> None:
        for proc in self.procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait(10)


@pytest.fixture
def graph(tmp_path):
    g = Graph(tmp_path)
    try:
        yield g
    finally:
        g.close()


@pytest.fixture(scope="module")
def module_graph(tmp_path_factory):
    g = Graph(tmp_path_factory.mktemp("graph"))
    try:
        yield g
    finally:
        g.close()


def read_bag(path: Path) -> tuple[list[tuple[str, str, int, bytes]], dict]:
    """(topic, type, timestamp ns, raw bytes) of every message, and per topic its connections."""
    with Reader(path) as reader:
        messages = [(c.topic, c.msgtype, t, bytes(raw)) for c, t, raw in reader.messages()]
        connections = {c.topic: c for c in reader.connections}
    return messages, connections


@pytest.fixture
def bags():
    """Bag helpers, as one namespace for tests."""
    return types.SimpleNamespace(read=read_bag)


@pytest.fixture(scope="session")
def demo_script():
    """scripts/make_demo_bag.py as a module (scripts/ is not a package)."""
    spec = importlib.util.spec_from_file_location("make_demo_bag", HERE.parents[1] / "scripts" / "make_demo_bag.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
