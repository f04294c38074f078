"""`t2g eval --segmentation`: known IoUs with stand-in models on a synthetic split; the CLI on a small dataset."""
import json
from types import SimpleNamespace

import numpy as np
import pytest
import torch
from torch import nn

from t2g_core.cli import main
from t2g_core.data.dataset import SplitData
from t2g_core.domain.schema import GRASP_DIM
from t2g_core.domain.taxonomy import CATEGORY_BY_KEY
from t2g_core.errors import InputError
from t2g_core.eval.segmentation import CONDITIONS, TARGETS, evaluate_segmentation, first_per_category, mask_iou
from t2g_core.text.prompt_parse import parse_prompt

BIG, SMALL = 160, 96  # points on part 0 (a ball of radius 5 cm) and part 1 (a ball of 2 cm), 30 cm apart
NUM_POINTS = BIG + SMALL  # the stand-in models' point count: a full view holds every stored point


def _ball(rng, n, centre, radius):
    d = rng.normal(size=(n, 3))
    return centre + radius * d / np.linalg.norm(d, axis=1, keepdims=True)


def _split(categories=("mug", "mug", "knife")) -> SplitData:
    """Objects of two balls each: part 0 of the category (mug body, knife blade) is the big ball."""
    rng = np.random.default_rng(0)
    pts = np.stack([np.vstack([_ball(rng, BIG, [-0.15, 0, 0], 0.05), _ball(rng, SMALL, [0.15, 0, 0], 0.02)])
                    for _ in categories])
    labels = np.repeat(np.r_[np.zeros(BIG), np.ones(SMALL)][None], len(categories), 0).astype(np.int8)
    arrays = {
        "obj_ids": np.array([f"{c}_{i}" for i, c in enumerate(categories)]),
        "obj_category": np.array(categories),
        "obj_part_names": np.array([CATEGORY_BY_KEY[c].parts for c in categories]),
        "obj_points": pts.astype(np.float32), "obj_normals": np.zeros_like(pts, np.float32), "obj_labels": labels,
        "g_obj": np.zeros(0, np.int32), "g_vec": np.zeros((0, GRASP_DIM), np.float32),
        "g_part": np.zeros(0, np.int8), "g_intended_part": np.zeros(0, np.int8),
        "g_type": np.zeros(0, "<U1"), "g_hand": np.zeros(0, "<U1"),
    }
    return SplitData(arrays, "test")


class PartIndexEncoder:
    """Stand-in text encoder: a prompt -> the index of the part it names among its category's parts (k,)."""

    name, dim = "part-index", 1

    def encode(self, prompts):
        parsed = [parse_prompt(p) for p in prompts]
        return torch.tensor([CATEGORY_BY_KEY[q.category].parts.index(q.part) for q in parsed])


class OracleSegNet(nn.Module):
    """The true labels of the two-ball objects under any rotation, shift or crop: a point is on part 0
    when the points within 12 cm of it (its ball) spread over more than 5 cm."""

    cfg = SimpleNamespace(condition=SimpleNamespace(text_encoder="part-index", text_dim=1, num_points=NUM_POINTS))

    def __init__(self):
        super().__init__()
        self.dummy = nn.Parameter(torch.zeros(1))

    def forward(self, points, text, *, normals=None):  # points (k, n, 3), text (k,) -> logits (k, n, 2)
        d = torch.cdist(points, points)
        spread = torch.where(d < 0.12, d, torch.zeros_like(d)).amax(-1)  # (k, n)
        part = (spread <= 0.05).long()
        z = torch.where(part == text[:, None], 10.0, -10.0)
        return torch.stack([torch.zeros_like(z), z], -1)


class ConstantSegNet(OracleSegNet):
    """Every point on the named part (``on``) or on none."""

    def __init__(self, on: bool):
        super().__init__()
        self.on = on

    def forward(self, points, text, *, normals=None):
        z = torch.full(points.shape[:2], 10.0 if self.on else -10.0)
        return torch.stack([torch.zeros_like(z), z], -1)


def test_mask_iou():
    pred = np.array([[1, 1, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0]], bool)
    truth = np.array([[1, 0, 1, 0], [0, 0, 0, 0], [0, 1, 0, 0]], bool)
    np.testing.assert_allclose(mask_iou(pred, truth), [1 / 3, 1.0, 0.0])
    with pytest.raises(ValueError, match=r"\(P, N\)"):
        mask_iou(pred, truth[:, :3])


def test_oracle_scores_one_everywhere():
    res = evaluate_segmentation(OracleSegNet(), PartIndexEncoder(), _split(), progress=False)
    assert list(res["conditions"]) == list(CONDITIONS)
    for name, row in res["conditions"].items():
        assert row["target"] == TARGETS[name]
        assert row["n"] + row["skipped"] == 6, name  # 3 objects x 2 parts
        assert row["n"] >= 4 and row["mean_iou"] == 1.0 and row["std_iou"] == 0.0, (name, row)
    assert res["conditions"]["template"]["skipped"] == 0
    assert set(res["per_category"]) == {"mug", "knife"}
    assert res["per_category"]["knife"]["heldout"] == {"mean_iou": 1.0, "std_iou": 0.0, "n": 2}
    assert res["objects"] == ["mug_0", "mug_1", "knife_2"] and res["split"] == "test"


def test_constant_models_score_the_part_shares():
    split = _split()
    full = evaluate_segmentation(ConstantSegNet(True), PartIndexEncoder(), split, progress=False,
                                 conditions=("template", "rotated", "partial"))
    share = np.array([BIG, SMALL]) / NUM_POINTS  # all-on: IoU = |part| / |view| on the full cloud
    for name in ("template", "rotated"):
        row = full["conditions"][name]
        assert row["n"] == 6
        assert row["mean_iou"] == pytest.approx(share.mean()) and row["std_iou"] == pytest.approx(share.std())
        # Per part, each part scores its own share: the small part is where an all-on model fails.
        for cat in ("mug", "knife"):
            big, small = CATEGORY_BY_KEY[cat].parts
            per_part = full["per_part"][cat]
            assert per_part[big][name]["mean_iou"] == pytest.approx(share[0])
            assert per_part[small][name]["mean_iou"] == pytest.approx(share[1])
        assert full["per_part"]["mug"]["body"][name]["n"] == 2  # two mugs
    assert 0.0 < full["conditions"]["partial"]["mean_iou"] < 1.0
    none = evaluate_segmentation(ConstantSegNet(False), PartIndexEncoder(), split, progress=False,
                                 conditions=("template",))
    assert none["conditions"]["template"]["mean_iou"] == 0.0


def test_per_category_cap_and_determinism():
    split = _split(("mug", "knife", "mug", "knife", "mug"))
    np.testing.assert_array_equal(first_per_category(split.a["obj_category"], 2), [0, 1, 2, 3])
    runs = [evaluate_segmentation(OracleSegNet(), PartIndexEncoder(), split, max_per_category=1, seed=3,
                                  conditions=("partial",), progress=False) for _ in range(2)]
    assert runs[0] == runs[1] and runs[0]["objects"] == ["mug_0", "knife_1"]
    np.testing.assert_array_equal(first_per_category(split.a["obj_category"], None, ("knife",)), [1, 3])
    knives = evaluate_segmentation(OracleSegNet(), PartIndexEncoder(), split, categories=("knife",),
                                   conditions=("template",), progress=False)
    assert knives["objects"] == ["knife_1", "knife_3"] and set(knives["per_category"]) == {"knife"}


def test_cli_writes_json_and_markdown(seg_data, checkpoints, tmp_path, capsys):
    out = tmp_path / "seg"
    rc = main(["eval", "--segmentation", "--data", str(seg_data), "--checkpoints", str(checkpoints),
               "--objects", "1", "--no-progress", "--json", str(out / "seg.json"), "--markdown", str(out / "seg.md")])
    assert rc == 0
    res = json.loads((out / "seg.json").read_text())
    assert {"split", "seed", "threshold", "objects", "conditions", "per_category", "meta"} <= set(res)
    assert set(res["per_category"]) == {"mug", "knife"} and len(res["objects"]) == 2
    for name in CONDITIONS:
        row = res["conditions"][name]
        assert set(row) == {"mean_iou", "std_iou", "n", "skipped", "target"}
        assert row["n"] >= 3 and 0.0 <= row["mean_iou"] <= 1.0, name  # 4 (object, part) pairs in all
    text = (out / "seg.md").read_text()
    assert "| condition | mean IoU | std | n |" in text and "| template |" in text and "| knife |" in text
    assert set(res["per_part"]) == {"mug", "knife"} and set(res["per_part"]["knife"]) == {"blade", "handle"}
    blade = res["per_part"]["knife"]["blade"]["template"]["mean_iou"]
    assert "## Mean IoU per part" in text and f"| knife | blade | {blade:.3f} |" in text
    assert text in capsys.readouterr().out

    assert main(["eval", "--segmentation", "--data", str(seg_data), "--checkpoints", str(checkpoints),
                 "--split", "unseen", "--no-progress", "--json", "-"]) == 0
    captured = capsys.readouterr()
    unseen = json.loads(captured.out)  # stdout holds the JSON only
    assert unseen["split"] == "unseen" and list(unseen["per_category"]) == ["spatula"]
    assert "| heldout |" in captured.err


class RecordingEncoder(PartIndexEncoder):
    """PartIndexEncoder that keeps every prompt it was given."""

    def __init__(self):
        self.seen = []

    def encode(self, prompts):
        self.seen += list(prompts)
        return super().encode(prompts)


def test_more_phrasings_are_more_samples_and_keep_the_first():
    split = _split()
    one, three = RecordingEncoder(), RecordingEncoder()
    r1 = evaluate_segmentation(OracleSegNet(), one, split, conditions=("template", "heldout"), progress=False)
    r3 = evaluate_segmentation(OracleSegNet(), three, split, conditions=("template", "heldout"), phrasings=3,
                               progress=False)
    assert r3["phrasings"] == 3 and r1["phrasings"] == 1
    assert r3["conditions"]["template"]["n"] == r1["conditions"]["template"]["n"] == 6
    assert r3["conditions"]["heldout"]["n"] == 3 * r1["conditions"]["heldout"]["n"] == 18
    held1 = [p for p in one.seen if not p.startswith("Grasp the ")]
    held3 = [p for p in three.seen if not p.startswith("Grasp the ")]
    assert held3[::3] == held1  # the first phrasing of each part is the one a single-phrasing run draws
    assert len(set(held3)) > len(set(held1))
    with pytest.raises(InputError, match="phrasings"):
        evaluate_segmentation(OracleSegNet(), one, split, phrasings=0, progress=False)
