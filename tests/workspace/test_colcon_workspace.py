"""A ROS 2 workspace builds, tests and finds the package (colcon and ament_index_python from PyPI).

The build tools (tools.txt: colcon-common-extensions, ament_index_python) are
installed into a scratch venv, cached under ``build/workspace-tools/`` and keyed
on tools.txt and the Python version. The project's pinned stack (torch, the
rclpy wheels) is that venv's underlay, as ``/opt/ros/jazzy`` is a ROS user's:
its site-packages is appended to the venv's path by a ``.pth`` line and its ROS
libraries go on ``LD_LIBRARY_PATH``, which is what sourcing an underlay does.
The underlay's own ``.pth`` files (the editable install of this package among
them) are not processed, so the package comes only from the workspace.

The workspace tests run for a fresh workspace built with ``colcon build`` and
for one built with ``colcon build --symlink-install``. The launch file is also
checked on its own, statically: ros2launch is not on PyPI.
"""
from __future__ import annotations

import ast
import configparser
import fcntl
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import pytest
from ros_wheels_bootstrapper import get_ros_paths

REPO = Path(__file__).resolve().parents[2]
PACKAGE = "text2grasp_ros"
LAUNCH_FILE = REPO / "launch" / "text2grasp.launch.py"
TOOLS_FILE = Path(__file__).with_name("tools.txt")
TOOLS_CACHE = REPO / "build" / "workspace-tools"
# Variables of the caller's shell that would point colcon at other workspaces.
FOREIGN_ENV = ("PYTHONPATH", "PYTHONHOME", "AMENT_PREFIX_PATH", "COLCON_PREFIX_PATH",
               "CMAKE_PREFIX_PATH", "VIRTUAL_ENV", "PYTEST_ADDOPTS")
# A meaningful, quick part of the package's own suite for `colcon test`: the ROS
# message adapters, the grasp messages and the import-cycle check.
COLCON_TEST_DIRS = ("tests/msg_adapters", "tests/msg_grasps", "tests/architecture")

AMENT_QUERY = """
import json, ament_index_python as ai
from ament_index_python.packages import get_package_prefix, get_package_share_directory
from ament_index_python.resources import get_resource
print(json.dumps({
    "module": ai.__file__,
    "prefix": get_package_prefix("text2grasp_ros"),
    "share": get_package_share_directory("text2grasp_ros"),
    "marker_prefix": get_resource("packages", "text2grasp_ros")[1],
}))
"""

IMPORT_QUERY = """
import json, importlib.metadata as md, t2g_core, t2g_ros, msg_adapters
print(json.dumps({
    "modules": [m.__file__ for m in (t2g_core, t2g_ros, msg_adapters)],
    "commands": sorted(e.name for e in md.entry_points(group="t2g.commands")),
}))
"""


def setup_cfg() -> configparser.ConfigParser:
    """The package metadata as pip and colcon read it."""
    cfg = configparser.ConfigParser(interpolation=None)
    cfg.read(REPO / "setup.cfg")
    return cfg


def console_scripts() -> list[str]:
    """Names of the console scripts setup.cfg declares."""
    lines = setup_cfg()["options.entry_points"]["console_scripts"].strip().splitlines()
    return [line.split("=", 1)[0].strip() for line in lines]


def source_files() -> list[str]:
    """The working tree's files that git does not ignore: a clone's, plus any not yet added."""
    out = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         cwd=REPO, capture_output=True, check=True).stdout
    return [p for p in out.decode().split("\0") if p and (REPO / p).is_file()]


def launch_constants() -> dict[str, object]:
    """The launch file's module-level constants, read with ast (the file is not imported)."""
    tree = ast.parse(LAUNCH_FILE.read_text(), filename=str(LAUNCH_FILE))
    return {t.id: ast.literal_eval(n.value) for n in tree.body if isinstance(n, ast.Assign)
            for t in n.targets if isinstance(t, ast.Name)}


def _inside(path: str | Path, folder: Path) -> bool:
    return Path(os.path.realpath(path)).is_relative_to(os.path.realpath(folder))


@dataclass(frozen=True)
class Tools:
    """The scratch venv with colcon, and the environment colcon runs in."""

    venv: Path
    env: dict[str, str]

    @property
    def python(self) -> Path:
        return self.venv / "bin" / "python"

    @property
    def colcon(self) -> Path:
        return self.venv / "bin" / "colcon"


def _install_tools(venv: Path) -> None:
    """Create the scratch venv and pip-install tools.txt; skip the tests when pip cannot."""
    shutil.rmtree(venv, ignore_errors=True)
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, capture_output=True)
    pip = subprocess.run(
        [str(venv / "bin" / "python"), "-m", "pip", "install", "--disable-pip-version-check",
         "-q", "-r", str(TOOLS_FILE)],
        capture_output=True, text=True, timeout=480)
    if pip.returncode != 0:
        shutil.rmtree(venv, ignore_errors=True)
        tail = " | ".join((pip.stderr or pip.stdout).strip().splitlines()[-3:])
        pytest.skip(f"colcon tools ({TOOLS_FILE.name}) could not be installed from PyPI "
                    f"(pip exit {pip.returncode}): {tail}")
    (venv / ".complete").touch()


@pytest.fixture(scope="module")
def colcon_tools(tmp_path_factory: pytest.TempPathFactory) -> Tools:
    """The cached scratch venv with the pinned colcon tools, layered on this interpreter's stack."""
    key = hashlib.sha256(TOOLS_FILE.read_bytes() + sys.version.encode()).hexdigest()[:12]
    venv = TOOLS_CACHE / f"venv-{key}"
    TOOLS_CACHE.mkdir(parents=True, exist_ok=True)
    with open(TOOLS_CACHE / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        for stale in TOOLS_CACHE.glob("venv-*"):
            if stale != venv:
                shutil.rmtree(stale, ignore_errors=True)
        if not (venv / ".complete").is_file():
            _install_tools(venv)
        site = subprocess.run([str(venv / "bin" / "python"), "-c",
                               "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                              capture_output=True, text=True, check=True).stdout.strip()
        underlay = dict.fromkeys(sysconfig.get_paths()[k] for k in ("purelib", "platlib"))
        (Path(site) / "underlay.pth").write_text("".join(f"{p}\n" for p in underlay))
    env = {k: v for k, v in os.environ.items() if k not in FOREIGN_ENV}
    env.update(LD_LIBRARY_PATH=get_ros_paths(), PYTHONNOUSERSITE="1",
               COLCON_HOME=str(tmp_path_factory.mktemp("colcon_home")))
    return Tools(venv=venv, env=env)


@dataclass
class Workspace:
    """A colcon workspace whose ``src/text2grasp_ros`` is a copy of the repository's source files."""

    root: Path
    tools: Tools
    symlink_install: bool

    @property
    def source(self) -> Path:
        return self.root / "src" / PACKAGE

    @property
    def prefix(self) -> Path:
        return self.root / "install" / PACKAGE

    def colcon(self, *args: str, timeout: float = 480) -> subprocess.CompletedProcess[str]:
        """Run ``colcon ARGS`` in the workspace root."""
        return subprocess.run([str(self.tools.colcon), *args], cwd=self.root, env=self.tools.env,
                              capture_output=True, text=True, timeout=timeout)

    def sourced(self, *cmd: str, cwd: Path | None = None,
                timeout: float = 180) -> subprocess.CompletedProcess[str]:
        """Run CMD after ``source install/setup.bash``, as a user's shell would."""
        script = 'source "$1" && shift && exec "$@"'
        return subprocess.run(["bash", "-c", script, "bash", str(self.root / "install" / "setup.bash"),
                               *cmd], cwd=cwd or self.root, env=self.tools.env,
                              capture_output=True, text=True, timeout=timeout)

    def log_tail(self, verb: str) -> str:
        """The end of colcon's log of this package for VERB (build, test)."""
        log = self.root / "log" / f"latest_{verb}" / PACKAGE / "stdout_stderr.log"
        return log.read_text()[-3000:] if log.is_file() else "(no package log)"


def build_workspace(root: Path, tools: Tools, symlink_install: bool) -> Workspace:
    """Copy the source files into ``root/src/text2grasp_ros`` and ``colcon build`` there."""
    ws = Workspace(root=root, tools=tools, symlink_install=symlink_install)
    for rel in source_files():
        dest = ws.source / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / rel, dest)
    args = ["build", "--symlink-install"] if symlink_install else ["build"]
    start = time.perf_counter()
    run = ws.colcon(*args)
    print(f"colcon {' '.join(args)}: exit {run.returncode}, {time.perf_counter() - start:.1f} s")
    assert run.returncode == 0, f"{run.stdout[-2000:]}\n{ws.log_tail('build')}"
    return ws


@pytest.fixture(scope="module")
def install_ws(colcon_tools: Tools, tmp_path_factory: pytest.TempPathFactory) -> Workspace:
    """A fresh workspace after ``colcon build``."""
    return build_workspace(tmp_path_factory.mktemp("ws_install"), colcon_tools, False)


@pytest.fixture(scope="module")
def symlink_ws(colcon_tools: Tools, tmp_path_factory: pytest.TempPathFactory) -> Workspace:
    """A fresh workspace after ``colcon build --symlink-install``."""
    return build_workspace(tmp_path_factory.mktemp("ws_symlink"), colcon_tools, True)


@pytest.fixture(params=["install", "symlink"])
def workspace(request: pytest.FixtureRequest) -> Workspace:
    """Each of the two workspaces in turn."""
    return request.getfixturevalue(f"{request.param}_ws")


def test_ament_index_finds_package_manifest_and_launch_file(workspace: Workspace) -> None:
    run = workspace.sourced(str(workspace.tools.python), "-c", AMENT_QUERY)
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stdout)
    assert _inside(found["module"], workspace.tools.venv), "ament_index_python is not the PyPI one"
    assert Path(found["prefix"]) == workspace.prefix
    assert Path(found["marker_prefix"]) == workspace.prefix
    share = Path(found["share"])
    assert share == workspace.prefix / "share" / PACKAGE

    manifest = ET.parse(share / "package.xml").getroot()
    assert manifest.findtext("name") == PACKAGE
    assert manifest.findtext("version") == setup_cfg()["metadata"]["version"]
    assert manifest.findtext("export/build_type") == "ament_python"

    launch = share / "launch" / LAUNCH_FILE.name
    assert launch.read_text() == LAUNCH_FILE.read_text()
    if workspace.symlink_install:
        assert launch.is_symlink() and _inside(launch, workspace.source)


# Every script from the plain install; from the symlink install (scripts made the same
# way, by `setup.py develop`) the core CLI and a ROS node.
@pytest.mark.parametrize(("kind", "script"), [("install", s) for s in console_scripts()]
                         + [("symlink", s) for s in ("t2g", "t2g-grasp-node")])
def test_entry_point_starts_from_install(request: pytest.FixtureRequest, kind: str, script: str,
                                         tmp_path: Path) -> None:
    workspace: Workspace = request.getfixturevalue(f"{kind}_ws")
    exe = workspace.prefix / "lib" / PACKAGE / script  # where `ros2 run` looks
    run = workspace.sourced(str(exe), "--help", cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.startswith(f"usage: {script}"), run.stdout[:500]
    if script == "t2g":  # subcommands from the t2g.commands entry-point group
        assert "bag" in run.stdout.split("options:")[0]


def test_package_is_imported_from_the_workspace(workspace: Workspace, tmp_path: Path) -> None:
    run = workspace.sourced(str(workspace.tools.python), "-c", IMPORT_QUERY, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    found = json.loads(run.stdout)
    home = workspace.source if workspace.symlink_install else workspace.prefix
    assert all(_inside(m, home) for m in found["modules"]), found["modules"]
    assert found["commands"] == ["bag"]
    site = Path(found["modules"][0]).parents[1]
    assets = [p for p in source_files() if p.startswith("t2g_core/assets/")]
    missing = [p for p in assets if not (site / p).is_file()]
    assert assets and not missing, f"package data not installed: {missing[:5]}"


def test_console_scripts_are_where_ros2_run_and_launch_look(workspace: Workspace) -> None:
    consts = launch_constants()
    folder = workspace.prefix / "lib" / consts["PACKAGE"]  # <prefix>/lib/<package>/<executable>
    installed = {p.name for p in folder.iterdir() if p.is_file() and os.access(p, os.X_OK)}
    assert set(console_scripts()) <= installed, installed
    assert {exe for exe, _ in consts["NODES"]} <= installed


def test_colcon_test_runs_the_package_pytest(install_ws: Workspace) -> None:
    workspace = install_ws
    run = workspace.colcon("test", "--packages-select", PACKAGE,
                           "--pytest-args", *COLCON_TEST_DIRS, " -p", "no:randomly")
    assert run.returncode == 0, f"{run.stdout[-2000:]}\n{workspace.log_tail('test')}"
    suite = ET.parse(workspace.root / "build" / PACKAGE / "pytest.xml").getroot()
    suite = suite if suite.tag == "testsuite" else suite.find("testsuite")
    counts = {k: int(suite.get(k)) for k in ("tests", "failures", "errors", "skipped")}
    assert counts["failures"] == counts["errors"] == 0, f"{counts}\n{workspace.log_tail('test')}"
    passed = [case.get("classname") for case in suite.iter("testcase") if not len(case)]
    for folder in COLCON_TEST_DIRS:
        prefix = f"{PACKAGE}.{folder.replace('/', '.')}."
        assert any(c.startswith(prefix) for c in passed), f"no passing test from {folder}"

    result = workspace.colcon("test-result", "--test-result-base", "build")
    assert result.returncode == 0, result.stdout
    summary = f"Summary: {counts['tests']} tests, 0 errors, 0 failures, {counts['skipped']} skipped"
    assert summary in result.stdout, result.stdout


def test_launch_file_parses_and_names_installed_entry_points() -> None:
    tree = ast.parse(LAUNCH_FILE.read_text(), filename=str(LAUNCH_FILE))
    modules = {n.module.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    modules |= {a.name.split(".")[0] for n in ast.walk(tree) if isinstance(n, ast.Import)
                for a in n.names}
    assert modules <= {"launch", "launch_ros"}, modules
    assert any(isinstance(n, ast.FunctionDef) and n.name == "generate_launch_description"
               for n in tree.body)

    consts = launch_constants()
    assert consts["PACKAGE"] == ET.parse(REPO / "package.xml").getroot().findtext("name")
    executables = [exe for exe, _ in consts["NODES"]]
    assert executables and set(executables) <= set(console_scripts()), executables

    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)]
    declared = {c.args[0].value for c in calls if c.func.id == "DeclareLaunchArgument"}
    used = {c.args[0].value for c in calls if c.func.id == "LaunchConfiguration"}
    assert used and used <= declared, used - declared
    # Every Node runs PACKAGE's executable bound by a loop over NODES.
    exe_names = {f.target.elts[0].id for f in ast.walk(tree) if isinstance(f, ast.For)
                 and isinstance(f.iter, ast.Name) and f.iter.id == "NODES"}
    nodes = [c for c in calls if c.func.id == "Node"]
    assert nodes
    for node in nodes:
        kwargs = {k.arg: k.value for k in node.keywords}
        assert isinstance(kwargs["package"], ast.Name) and kwargs["package"].id == "PACKAGE"
        assert isinstance(kwargs["executable"], ast.Name) and kwargs["executable"].id in exe_names


def test_package_metadata_has_one_source() -> None:
    # colcon-ros reads setup.cfg itself only while setup.py is a bare setup() call;
    # a [project] table would be a second copy that pip reads instead.
    assert not re.search(r"^\[project", (REPO / "pyproject.toml").read_text(), re.M)
    calls = [n for n in ast.walk(ast.parse((REPO / "setup.py").read_text()))
             if isinstance(n, ast.Call)]
    assert [(c.func.id, c.args, c.keywords) for c in calls] == [("setup", [], [])]
    manifest = ET.parse(REPO / "package.xml").getroot()
    metadata = setup_cfg()["metadata"]
    assert (manifest.findtext("name"), manifest.findtext("version")) == (metadata["name"],
                                                                         metadata["version"])
