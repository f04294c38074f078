"""Training on a tiny synthetic dataset: losses fall, checkpoints load with weights_only, resume is exact."""
import json

import pytest
import torch

from t2g_core.data.dataset import ViewOptions
from t2g_core.errors import InputError
from t2g_core.models.checkpoint import load_checkpoint
from t2g_core.training.trainer import TrainOptions, learning_rate, train


def options(kind, data, out, overrides, **kw):
    kw.setdefault("epochs", 4)
    kw.setdefault("batch_size", 16)
    kw.setdefault("lr", 3e-3)
    kw.setdefault("view", ViewOptions(rotate=kind != "segnet", partial_prob=0.0, text_style="template"))
    # The toy grasps are random poses, not hands on an object: the joint term and text dropout
    # are tested on their own below.
    kw.setdefault("joint_loss_weight", 0.0)
    kw.setdefault("text_dropout", 0.0)
    return TrainOptions(kind=kind, data=data, out=out, overrides=overrides[kind], show_progress=False, **kw)


@pytest.mark.parametrize("kind, kw", [
    ("diffusion", {}),
    ("vae", {}),
    ("segnet", {"epochs": 30, "batch_size": 4, "lr": 1e-3}),
])
def test_training_lowers_the_loss_and_writes_a_loadable_model(kind, kw, tiny_data, model_overrides, tmp_path):
    summary = train(options(kind, tiny_data, tmp_path, model_overrides, **kw))
    log = summary["epochs"]
    assert log[-1]["train_loss"] < 0.8 * log[0]["train_loss"], [e["train_loss"] for e in log]
    assert all("val_loss" in e and e["steps"] > 0 and e["step_s"] > 0 for e in log)
    if kind == "segnet":
        assert log[-1]["val_miou"] > 0.6, [e["val_miou"] for e in log]
    assert json.loads((tmp_path / "log.json").read_text())["epochs"] == log
    raw = torch.load(tmp_path / "model.pt", weights_only=True)
    assert "optimizer" not in raw
    model, meta = load_checkpoint(tmp_path / "model.pt")
    assert meta["kind"] == kind and meta["hand"] == "openhand"
    manifest = json.loads((tiny_data / "manifest.json").read_text())
    assert meta["dataset_hash"] == manifest["hash"] and meta["dataset_build_key"] == manifest["build_key"]
    assert meta["vocabulary"] == {"knife": ["blade", "handle"], "mug": ["body", "handle"]}
    assert meta["text_encoder"] == {"name": "minilm", "dim": 384}
    assert "val_loss" in meta["metrics"]
    if kind != "segnet":
        assert len(meta["normalizer"]["mean"]) == 66
        assert torch.allclose(model.normalizer.std, torch.tensor(meta["normalizer"]["std"]))


def test_resume_continues_exactly_where_it_stopped(tiny_data, model_overrides, tmp_path):
    view = ViewOptions(rotate=True, partial_prob=0.5, text_style="template")
    full = train(options("diffusion", tiny_data, tmp_path / "full", model_overrides, epochs=2, view=view))
    train(options("diffusion", tiny_data, tmp_path / "split", model_overrides, epochs=1, view=view))
    resumed = train(options("diffusion", tiny_data, tmp_path / "split", model_overrides, epochs=2, view=view, resume=True))
    assert [e["epoch"] for e in resumed["epochs"]] == [0, 1]
    assert resumed["epochs"][1]["train_loss"] == pytest.approx(full["epochs"][1]["train_loss"], rel=1e-6)
    a = torch.load(tmp_path / "full" / "last.pt", weights_only=True)
    b = torch.load(tmp_path / "split" / "last.pt", weights_only=True)
    for k, v in a["state_dict"].items():
        assert torch.allclose(v, b["state_dict"][k], atol=1e-6), k
    assert b["meta"]["epoch"] == 1 and "optimizer" in b and len(b["rng"]) == 1


def test_cosine_schedule_runs_from_lr_to_min_lr_by_step(tmp_path):
    opts = TrainOptions(kind="diffusion", data=tmp_path, out=tmp_path, lr=1e-3, lr_schedule="cosine", min_lr=1e-5)
    rates = [learning_rate(opts, step, 11) for step in range(11)]
    assert rates[0] == pytest.approx(1e-3) and rates[-1] == pytest.approx(1e-5)
    assert rates[5] == pytest.approx((1e-3 + 1e-5) / 2)
    assert all(a > b for a, b in zip(rates, rates[1:]))
    assert learning_rate(TrainOptions(kind="vae", data=tmp_path, out=tmp_path, lr=2e-4), 7, 11) == 2e-4


def test_ema_weights_are_validated_saved_and_resumed_exactly(tiny_data, model_overrides, tmp_path):
    cosine = train(options("diffusion", tiny_data, tmp_path / "cosine", model_overrides, epochs=2,
                           lr_schedule="cosine", min_lr=1e-4))
    assert cosine["epochs"][0]["lr"] == pytest.approx(3e-3) and cosine["epochs"][1]["lr"] < 3e-3
    # (the schedule spans the run's epochs, so the split run below keeps the lr constant)
    kw = dict(epochs=2, ema=0.9)
    full = train(options("diffusion", tiny_data, tmp_path / "full", model_overrides, **kw))
    split = tmp_path / "split"
    train(options("diffusion", tiny_data, split, model_overrides, **{**kw, "epochs": 1}))
    # model.pt holds the averaged weights (the first epoch is always the best so far), not the raw ones
    best, first = torch.load(split / "model.pt", weights_only=True), torch.load(split / "last.pt", weights_only=True)
    weights = [k for k in best["state_dict"] if k.endswith("weight")]
    for k in weights:
        torch.testing.assert_close(best["state_dict"][k], first["ema"]["module." + k], atol=0, rtol=0, msg=k)
    assert any(not torch.equal(best["state_dict"][k], first["state_dict"][k]) for k in weights)
    resumed = train(options("diffusion", tiny_data, split, model_overrides, **kw, resume=True))
    assert resumed["epochs"][1]["val_loss"] == pytest.approx(full["epochs"][1]["val_loss"], rel=1e-6)
    last, again = torch.load(tmp_path / "full" / "last.pt", weights_only=True), torch.load(split / "last.pt", weights_only=True)
    for k, v in last["ema"].items():
        torch.testing.assert_close(again["ema"][k], v, atol=1e-6, rtol=0, msg=k)
    assert last["meta"]["ema"] == 0.9
    plain = tmp_path / "plain"
    train(options("diffusion", tiny_data, plain, model_overrides, epochs=1))
    with pytest.raises(InputError, match="without --ema"):
        train(options("diffusion", tiny_data, plain, model_overrides, **kw, resume=True))
    for bad in ({"ema": 1.0}, {"lr_schedule": "step"}, {"min_lr": 1.0}):
        with pytest.raises(InputError, match="ema|lr-schedule|min-lr"):
            train(options("diffusion", tiny_data, tmp_path / "bad", model_overrides, epochs=1, **bad))


def test_init_starts_from_a_checkpoint_with_its_config_and_weights(tiny_data, model_overrides, tmp_path):
    first = tmp_path / "first"
    train(options("diffusion", tiny_data, first, model_overrides, epochs=1))
    # A vanishing lr: the fine-tuning run's weights stay those it started from.
    tuned = tmp_path / "tuned"
    opts = options("diffusion", tiny_data, tuned, {"diffusion": ()}, epochs=1, lr=1e-12,
                   view=ViewOptions(rotate=True, partial_prob=0.5, text_style="template"), init=first / "model.pt")
    train(opts)
    a, b = torch.load(first / "model.pt", weights_only=True), torch.load(tuned / "model.pt", weights_only=True)
    assert a["config"] == b["config"]  # the tiny config came from the checkpoint, not the defaults
    for k, v in a["state_dict"].items():
        torch.testing.assert_close(b["state_dict"][k], v, atol=1e-9, rtol=0, msg=k)
    with pytest.raises(InputError, match="holds a diffusion model"):
        train(options("vae", tiny_data, tmp_path / "bad", model_overrides, epochs=1, init=first / "model.pt"))


def test_joint_term_measures_hand_joint_distance_in_cm2(tiny_data, model_overrides):
    from t2g_core.hand import load_hand
    from t2g_core.hand.subset import VertexSubset, spread_vertex_ids
    from t2g_core.models.checkpoint import build_model, default_config
    from t2g_core.models.config import apply_overrides
    from t2g_core.models.grasp_codec import GraspNormalizer
    from t2g_core.training.objectives import DiffusionObjective

    hand = load_hand("openhand")
    model = build_model("diffusion", apply_overrides(default_config("diffusion"), list(model_overrides["diffusion"])))
    grasps = torch.zeros(3, 66)
    grasps[:, 3:48] = 0.2 * torch.randn(3, 45, generator=torch.Generator().manual_seed(0))
    model.normalizer = GraspNormalizer.fit(torch.cat([grasps, grasps + 0.1]))
    objective = DiffusionObjective(model, VertexSubset(hand, spread_vertex_ids(hand, num=0)), joint_weight=0.1)
    moved = grasps.clone()
    moved[:, 58:61] += torch.tensor([0.01, 0.0, 0.0])  # 1 cm of wrist offset moves every joint 1 cm
    err = objective._joint_error_cm2(model.normalizer.normalize(moved), grasps)
    torch.testing.assert_close(err, torch.ones(3), atol=1e-3, rtol=0)
    bent = grasps.clone()
    bent[:, 3:6] += 0.5  # a bent index finger moves some joints only
    err = objective._joint_error_cm2(model.normalizer.normalize(bent), grasps)
    assert (err > 0.01).all() and (err < 10).all()
    with pytest.raises(ValueError, match="needs a hand"):
        DiffusionObjective(model, None, joint_weight=0.1)


def test_training_with_the_joint_term_records_it(tiny_data, model_overrides, tmp_path):
    summary = train(options("diffusion", tiny_data, tmp_path, model_overrides, epochs=6, lr=1e-3,
                            joint_loss_weight=0.03))
    log = [e["val_loss"] for e in summary["epochs"]]
    assert log[-1] < 0.9 * log[0], log  # the toy grasps' joints are noisy targets: a slow fall
    _, meta = load_checkpoint(tmp_path / "model.pt")
    assert meta["joint_loss_weight"] == 0.03
    vae = train(options("vae", tiny_data, tmp_path / "vae", model_overrides, epochs=1, joint_loss_weight=0.03))
    assert load_checkpoint(tmp_path / "vae" / "model.pt")[1]["joint_loss_weight"] == 0.0  # diffusion only
    assert vae["epochs"][0]["train_loss"] > 0
    with pytest.raises(InputError, match="joint-loss-weight"):
        train(options("diffusion", tiny_data, tmp_path / "bad", model_overrides, epochs=1, joint_loss_weight=-1.0))


def test_text_dropout_swaps_whole_pairs_for_the_part_free_prompt(tiny_data, model_overrides, tmp_path):
    from t2g_core.models.diffusion.model import NULL_PROMPT
    from t2g_core.models.text_encoder import TextBatch
    from t2g_core.training.objectives import prepare_grasps

    class Recorder:
        def encode(self, prompts):
            self.prompts = list(prompts)
            return TextBatch(torch.zeros(len(prompts), 1, 2), torch.ones(len(prompts), 1, dtype=torch.bool),
                             torch.zeros(len(prompts), 2))

    batch = {"cloud_index": torch.arange(400) // 2, "prompts": [f"grasp part {i // 2}" for i in range(400)],
             "points": torch.zeros(200, 4, 3), "normals": torch.zeros(200, 4, 3), "grasps": torch.zeros(400, 66)}
    enc = Recorder()
    torch.manual_seed(0)
    out = prepare_grasps(batch, enc, torch.device("cpu"), text_dropout=0.25)
    assert len(enc.prompts) == 200 and out.grasp_pair.tolist() == (torch.arange(400) // 2).tolist()
    dropped = sum(p == NULL_PROMPT for p in enc.prompts)
    assert 30 <= dropped <= 70  # about a quarter of the 200 pairs
    assert all(p in (NULL_PROMPT, f"grasp part {i}") for i, p in enumerate(enc.prompts))
    prepare_grasps(batch, enc, torch.device("cpu"))
    assert NULL_PROMPT not in enc.prompts
    summary = train(options("diffusion", tiny_data, tmp_path, model_overrides, epochs=1, text_dropout=0.2))
    assert summary["epochs"][0]["train_loss"] > 0
    assert load_checkpoint(tmp_path / "model.pt")[1]["text_dropout"] == 0.2
    with pytest.raises(InputError, match="text-dropout"):
        train(options("diffusion", tiny_data, tmp_path / "bad", model_overrides, epochs=1, text_dropout=1.0))


def test_soft_dice_weighs_a_small_part_like_a_large_one():
    from t2g_core.training.objectives import soft_dice_loss

    masks = torch.zeros(2, 100, dtype=torch.bool)
    masks[0, :50] = True  # a large part
    masks[1, :2] = True  # a part of 2 points in 100
    missed = (~masks).float()  # marks everything but the part
    # The per-point loss of missing the small part is 25x smaller; the Dice loss is the same (about 1).
    per_cloud = torch.stack([soft_dice_loss(missed[i:i + 1], masks[i:i + 1]) for i in range(2)])
    assert per_cloud.tolist() == pytest.approx([1.0, 1.0], abs=0.02)
    assert soft_dice_loss(masks.float(), masks).item() == pytest.approx(0.0, abs=1e-6)
    # A cloud without the part (a partial view) costs nothing when nothing is marked.
    assert soft_dice_loss(torch.zeros(1, 100), torch.zeros(1, 100, dtype=torch.bool)).item() == 0.0


def test_segnet_objective_adds_the_weighted_dice_loss():
    from t2g_core.models.text_encoder import TextBatch
    from t2g_core.training.objectives import PartBatch, SegNetObjective, soft_dice_loss

    from types import SimpleNamespace

    class Logits(torch.nn.Module):  # a stand-in TextSegNet: fixed logits per point
        cfg = SimpleNamespace(condition=SimpleNamespace(point=SimpleNamespace(use_normals=False)))

        def __init__(self, logits):
            super().__init__()
            self.logits = logits

        def forward(self, points, text, normals=None):
            return self.logits

    torch.manual_seed(0)
    logits = torch.randn(3, 20, 2)
    masks = torch.rand(3, 20) < 0.2
    batch = PartBatch(torch.zeros(3, 20, 3), torch.zeros(3, 20, 3), masks,
                      TextBatch(torch.zeros(3, 1, 2), torch.ones(3, 1, dtype=torch.bool), torch.zeros(3, 2)))
    base, _ = SegNetObjective(Logits(logits))(batch)
    weighted, stats = SegNetObjective(Logits(logits), dice_weight=2.0)(batch)
    dice = soft_dice_loss(logits.softmax(-1)[..., 1], masks)
    assert dice > 0.1
    assert weighted.item() == pytest.approx(base.item() + 2.0 * dice.item(), rel=1e-6)
    assert stats["loss"] == pytest.approx(weighted.item())
    with pytest.raises(ValueError, match="dice_weight"):
        SegNetObjective(Logits(logits), dice_weight=-0.5)


def test_segnet_training_with_the_dice_term_records_it(tiny_data, model_overrides, tmp_path):
    summary = train(options("segnet", tiny_data, tmp_path, model_overrides, epochs=2, batch_size=4, lr=1e-3,
                            dice_weight=1.0))
    assert load_checkpoint(tmp_path / "model.pt")[1]["dice_weight"] == 1.0
    assert load_checkpoint(tmp_path / "model.pt")[1]["kind"] == "segnet"
    with pytest.raises(InputError, match="dice-weight"):
        train(options("segnet", tiny_data, tmp_path / "bad", model_overrides, epochs=1, dice_weight=-1.0))
