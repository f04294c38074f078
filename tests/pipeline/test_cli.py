"""t2g synthesize / segment / demo write what they say."""
import json
import re

import numpy as np
import pytest

from t2g_core.cli import main


def test_synthesize_from_points_writes_png_glb_json(tmp_path, mug_cloud, capsys):
    pts = tmp_path / "cloud.npy"
    np.save(pts, mug_cloud)
    js = tmp_path / "r.json"
    code = main(["synthesize", "--points", str(pts), "--prompt", "grasp the handle of the mug", "--num", "3",
                 "--seed", "0", "--out", str(tmp_path / "o"), "--json", str(js)])
    assert code == 0
    for name in ("grasps.png", "grasps.glb", "grasps.json"):
        assert (tmp_path / "o" / name).stat().st_size > 1000
    d = json.loads(js.read_text())
    assert d["part"] == "handle" and len(d["grasps"]) == 3
    # The summary says how many touch with the palm and pads, as the scores in the JSON do.
    palmar = [g["scores"]["palmar_share"] for g in d["grasps"]]
    want = round(100 * np.mean([p is not None and p >= 0.9 for p in palmar]))
    assert f"; {want} % touch with the palm and finger pads" in capsys.readouterr().out


def test_synthesize_makes_gripper_grasps_for_the_gripper_asked_for(tmp_path, mug_cloud, capsys):
    pts = tmp_path / "cloud.npy"
    np.save(pts, mug_cloud)
    base = ["synthesize", "--points", str(pts), "--prompt", "grasp the handle of the mug", "--num", "3",
            "--seed", "0", "--out", str(tmp_path / "o")]
    assert main(base + ["--gripper-max-width", "0.005", "--json", str(tmp_path / "narrow.json")]) == 0
    narrow = json.loads((tmp_path / "narrow.json").read_text())
    assert {g["gripper"]["status"] for g in narrow["grasps"]} <= {"too_wide", "no_contact"}
    assert main(base + ["--gripper-max-width", "-1"]) == 2 and "max_width" in capsys.readouterr().err


def test_a_cloud_in_millimetres_takes_units_mm_and_gives_the_same_grasps_in_metres(tmp_path, mug_cloud, capsys):
    m, mm = tmp_path / "m.npy", tmp_path / "mm.npy"
    np.save(m, mug_cloud)
    np.save(mm, mug_cloud * 1000.0)
    base = ["synthesize", "--prompt", "grasp the handle of the mug", "--num", "3", "--seed", "0",
            "--out", str(tmp_path / "o")]
    assert main(base + ["--points", str(mm)]) == 2
    assert "millimetres" in capsys.readouterr().err  # without --units it says what the file looks like
    assert main(base + ["--points", str(m), "--json", str(tmp_path / "m.json")]) == 0
    assert main(base + ["--points", str(mm), "--units", "mm", "--json", str(tmp_path / "mm.json")]) == 0
    a, b = (json.loads((tmp_path / f"{n}.json").read_text())["grasps"] for n in ("m", "mm"))
    np.testing.assert_allclose([g["transl"] for g in b], [g["transl"] for g in a], atol=1e-4)


def test_synthesize_bad_prompt_exits_2(tmp_path, mug_cloud, capsys):
    pts = tmp_path / "cloud.npy"
    np.save(pts, mug_cloud)
    code = main(["synthesize", "--points", str(pts), "--prompt", "grasp the blade of the mug", "--out", str(tmp_path)])
    assert code == 2 and "blade" in capsys.readouterr().err


def test_segment_from_mesh(tmp_path):
    from t2g_core.data.objects import generate_object
    from t2g_core.geometry.mesh_io import save_mesh

    mesh = tmp_path / "mug.ply"
    save_mesh(generate_object("mug", 5), mesh)
    code = main(["segment", "--mesh", str(mesh), "--prompt", "grasp the handle of the mug", "--out",
                 str(tmp_path / "s"), "--json", str(tmp_path / "s.json")])
    assert code == 0
    d = json.loads((tmp_path / "s.json").read_text())
    assert d["num_points"] == 4096 and (tmp_path / "s" / "segment.png").exists()
    mask, points = np.load(tmp_path / "s" / "mask.npy"), np.load(tmp_path / "s" / "points.npy")
    assert mask.shape == (4096,) and points.shape == (4096, 3) and d["points_file"].endswith("points.npy")


def test_a_mesh_of_overlapping_pieces_is_sampled_on_its_outer_surface_only(tmp_path):
    import trimesh

    body = trimesh.creation.cylinder(radius=0.04, height=0.09)
    handle = trimesh.creation.box([0.05, 0.012, 0.06], transform=trimesh.transformations.translation_matrix(
        [0.05, 0, 0]))  # pushed 1.5 cm into the body's wall, as in many CAD assets
    trimesh.util.concatenate([body, handle]).export(tmp_path / "mug.stl")
    code = main(["segment", "--mesh", str(tmp_path / "mug.stl"), "--prompt", "grasp the handle of the mug",
                 "--out", str(tmp_path / "s"), "--json", str(tmp_path / "s.json")])
    assert code == 0
    points = np.load(tmp_path / "s" / "points.npy")
    inside_body = np.hypot(points[:, 0], points[:, 1]) < 0.04 * np.cos(np.pi / 32) - 1e-4  # 32-gon's chords
    assert not (inside_body & (np.abs(points[:, 2]) < 0.045 - 1e-4)).any()  # none on the buried handle end


def test_segment_gives_one_mask_entry_per_input_row(tmp_path, mug_cloud):
    holes = mug_cloud.astype(np.float64).copy()
    holes[::7] = np.nan  # a depth camera's holes
    holes[3] = np.inf
    np.save(tmp_path / "c.npy", holes)
    args = ["segment", "--points", str(tmp_path / "c.npy"), "--prompt", "grasp the handle of the mug",
            "--seed", "0", "--out", str(tmp_path / "s")]
    assert main(args) == 0
    mask = np.load(tmp_path / "s" / "mask.npy")
    finite = np.isfinite(holes).all(1)
    assert mask.shape == (len(holes),) and not mask[~finite].any() and mask[finite].any()
    np.save(tmp_path / "f.npy", holes[finite])  # the same points without the holes: the same labels
    assert main(args[:2] + [str(tmp_path / "f.npy")] + args[3:-1] + [str(tmp_path / "f")]) == 0
    np.testing.assert_array_equal(np.load(tmp_path / "f" / "mask.npy"), mask[finite])
    assert not (tmp_path / "s" / "points.npy").exists()  # the rows of the user's own file


def test_a_cloud_in_centimetres_is_told_from_one_in_millimetres(tmp_path, mug_cloud, capsys):
    knife = mug_cloud * np.array([0.22 / np.ptp(mug_cloud[:, 0]), 1.0, 1.0])  # stretched to 22 cm long
    base = ["synthesize", "--prompt", "grasp the handle of the mug", "--out", str(tmp_path / "o")]
    # 22 units: a 22 cm knife rather than a 2.2 cm one, though both are named; 220 units: mm only
    for scale, unit, other in ((100.0, "cm", "; if it is in millimetres, divide by 1000"), (1000.0, "mm", "")):
        np.save(tmp_path / f"{unit}.npy", knife * scale)
        assert main(base + ["--points", str(tmp_path / f"{unit}.npy")]) == 2
        err = capsys.readouterr().err
        assert re.search(rf"\(a 22(\.\d)? cm object\): divide by {scale:g} to get metres{re.escape(other)} "
                         rf"\(here: --units {unit}\)", err), err


def test_bad_numbers_and_outputs_are_refused_before_any_work(tmp_path, mug_cloud, capsys):
    np.save(tmp_path / "c.npy", mug_cloud)
    (tmp_path / "taken").write_text("a file")
    base = ["synthesize", "--points", str(tmp_path / "c.npy"), "--prompt", "grasp the handle of the mug"]
    for extra, pattern in ((["--seed", "-1"], "--seed: must be at least 0"), (["--top", "0"], "--top: must be at least 1"),
                           (["--num", "x"], "--num: expected an integer"),
                           (["--seed", str(2**63)], "--seed: must be below 2\\*\\*63")):
        with pytest.raises(SystemExit) as exit_info:
            main(base + extra)
        assert exit_info.value.code == 2
        assert re.search(pattern, capsys.readouterr().err)
    assert main(base + ["--out", str(tmp_path / "taken")]) == 2
    assert "is a file; give a folder" in capsys.readouterr().err
    assert main(["segment", "--points", str(tmp_path / "c.npy"), "--prompt", "  ", "--out", str(tmp_path / "s")]) == 2
    assert "prompt" in capsys.readouterr().err and not (tmp_path / "s").exists()
    assert main(base + ["--guidance", "200", "--out", str(tmp_path / "g")]) == 2
    assert "guidance must be a number from 0 to 100" in capsys.readouterr().err and not (tmp_path / "g").exists()
    assert main(base + ["--dorsal-weight", "-3", "--out", str(tmp_path / "d")]) == 2
    assert "dorsal_weight must be a number from 0 to 1000" in capsys.readouterr().err and not (tmp_path / "d").exists()
    assert main(base + ["--candidates-per-grasp", "9", "--out", str(tmp_path / "k")]) == 2
    assert "candidates_per_grasp must be an integer from 1 to 8" in capsys.readouterr().err
    assert not (tmp_path / "k").exists()


def test_synthesize_takes_a_preset_and_refuses_absent_cuda(tmp_path, mug_cloud, capsys):
    import pytest
    import torch

    from t2g_core.cli import build_parser
    from t2g_core.cli.synthesize import load_pipeline
    from t2g_core.pipeline import PipelineConfig

    pts = tmp_path / "cloud.npy"
    np.save(pts, mug_cloud)
    base = ["synthesize", "--points", str(pts), "--prompt", "grasp the handle of the mug", "--out", str(tmp_path)]
    assert load_pipeline(build_parser().parse_args(base)).config == PipelineConfig()  # fast
    paper = load_pipeline(build_parser().parse_args(base + ["--preset", "paper"]))
    assert paper.config == PipelineConfig().for_preset("paper")
    with pytest.raises(SystemExit):
        build_parser().parse_args(base + ["--preset", "turbo"])
    if not torch.cuda.is_available():
        assert main(base + ["--device", "cuda"]) == 2
        assert "CUDA is not available" in capsys.readouterr().err
