"""The package import graph has no cycle between t2g_core subpackages (scripts/check_import_cycles.py)."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "check_import_cycles.py"


def _run(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), "--root", str(root)], capture_output=True, text=True)


def test_t2g_core_has_no_cycle():
    res = _run(ROOT / "t2g_core")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "0 cycle(s)" in res.stdout


@pytest.mark.parametrize("style", ["absolute", "relative", "deferred"])
def test_a_cycle_is_reported_with_its_files(tmp_path, style):
    pkg = tmp_path / "pkg"
    for sub in ("low", "high"):
        (pkg / sub).mkdir(parents=True)
        (pkg / sub / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "high" / "top.py").write_text("from pkg.low.base import x\n")
    back = {
        "absolute": "from pkg.high.top import y\n",
        "relative": "from ..high import top\n",
        "deferred": "def f():\n    import pkg.high.top\n",
    }[style]
    (pkg / "low" / "base.py").write_text(back)
    res = _run(pkg)
    assert res.returncode == 1
    assert "1 cycle(s)" in res.stdout
    assert "high <-> low" in res.stdout
    assert "pkg/low/base.py" in res.stdout
