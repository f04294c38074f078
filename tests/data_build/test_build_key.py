"""The build key's code digest covers the code a shard is made with, and nothing that only runs the build."""
from __future__ import annotations

from t2g_core.data import code_digest
from t2g_core.data.code_digest import _code_tokens, _defining_file, shard_code_files


def _names() -> set[str]:
    return {f.relative_to(code_digest._ROOT).as_posix() for f in shard_code_files()}


def test_the_digest_reads_every_module_a_shard_depends_on():
    names = _names()
    # reached only through other modules: the search's SDF, the filter's simulation and mass table,
    # the hand's skinning subset, and the hand model, which build_object receives as an argument
    for f in ("t2g_core/data/object_shard.py", "t2g_core/data/plan.py", "t2g_core/data/grasps/synthesise.py",
              "t2g_core/data/objects/bottle.py", "t2g_core/geometry/sdf.py", "t2g_core/metrics/simulation.py",
              "t2g_core/metrics/mass.py", "t2g_core/hand/subset.py", "t2g_core/hand/model.py",
              "t2g_core/domain/splits.py"):
        assert f in names, f


def test_the_digest_leaves_out_what_only_runs_or_reports_a_build():
    names = _names()
    for f in ("t2g_core/data/build.py", "t2g_core/data/ray_executor.py", "t2g_core/data/bank.py",
              "t2g_core/data/manifest.py", "t2g_core/errors.py", "t2g_core/metrics/diversity.py",
              "t2g_core/pipeline/text2grasp.py"):
        assert f not in names, f


def test_a_name_a_package_re_exports_resolves_to_its_defining_module():
    assert _defining_file("t2g_core.metrics", "simulation_displacement_cm").as_posix().endswith(
        "t2g_core/metrics/simulation.py")
    assert _defining_file("t2g_core.data.object_shard", "build_object").name == "object_shard.py"


def test_comments_docstrings_and_layout_leave_the_tokens_alone(tmp_path):
    a, b, c = (tmp_path / n for n in ("a.py", "b.py", "c.py"))
    a.write_text('def f(x):\n    return x * 2\n')
    b.write_text('def f(x):\n    """Twice x."""\n    # why: doubling\n\n    return x * 2  # twice\n')
    c.write_text('def f(x):\n    return x * 3\n')
    assert _code_tokens(a) == _code_tokens(b)
    assert _code_tokens(a) != _code_tokens(c)
