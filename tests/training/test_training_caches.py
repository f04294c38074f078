"""What makes training fast stays invisible in its results: the text encoder runs before the first
step only, validation views are drawn once, and an interrupted run resumes from its last checkpoint."""
import pytest
import torch

from t2g_core.data.dataset import GraspDataset, SplitData, ViewOptions
from t2g_core.training import distributed
from t2g_core.training.memo_dataset import MemoDataset
from t2g_core.training.prompts import training_prompts
from t2g_core.training.trainer import Trainer, TrainOptions, train

MIXED = ViewOptions(rotate=True, partial_prob=0.5, text_style="mixed", prompt_pool=3)


def options(kind, data, out, overrides, **kw):
    kw.setdefault("epochs", 2)
    kw.setdefault("batch_size", 16)
    kw.setdefault("lr", 3e-3)
    kw.setdefault("view", MIXED)
    return TrainOptions(kind=kind, data=data, out=out, overrides=overrides[kind], show_progress=False, **kw)


def test_training_prompts_are_every_prompt_the_views_draw(tiny_data):
    split = SplitData.load(tiny_data, "train")
    assert training_prompts([split], ViewOptions(text_style="mixed", prompt_pool=0)) is None  # unbounded
    listed = set(training_prompts([split], MIXED))
    assert len(listed) <= 4 * (1 + MIXED.prompt_pool)
    ds = GraspDataset(split, ViewOptions(**{**MIXED.__dict__, "num_points": 32, "rotate": False}), seed=3)
    drawn = set()
    for epoch in range(6):
        ds.set_epoch(epoch)
        drawn |= {p for i in range(len(ds)) for p in ds[i]["prompts"]}
    assert drawn <= listed and any(not p.startswith("Grasp the ") for p in drawn)
    templates = set(training_prompts([split], ViewOptions(text_style="template")))
    assert templates == {p for p in listed if p.startswith("Grasp the ")} and len(templates) == 4


def test_training_prompts_list_the_rewrites_the_views_draw(tiny_data):
    split = SplitData.load(tiny_data, "train")
    opts = ViewOptions(**{**MIXED.__dict__, "num_points": 32, "rotate": False, "text_augment": 0.5})
    listed = set(training_prompts([split], opts))
    plain = set(training_prompts([split], MIXED))
    assert plain < listed
    ds = GraspDataset(split, opts, seed=3)
    drawn = set()
    for epoch in range(6):
        ds.set_epoch(epoch)
        drawn |= {p for i in range(len(ds)) for p in ds[i]["prompts"]}
    assert drawn <= listed and drawn - plain and drawn & plain


@pytest.mark.parametrize("kind", ["diffusion", "segnet"])
def test_no_step_waits_for_the_text_encoder(kind, tiny_data, model_overrides, tmp_path, monkeypatch):
    trainer = Trainer(options(kind, tiny_data, tmp_path, model_overrides), distributed.setup("cpu"))
    enc = trainer.text_encoder

    def refuse(self, prompts):
        raise AssertionError(f"encoder ran during training for {prompts}")

    monkeypatch.setattr(type(enc), "_encode", refuse)
    log = trainer.fit()["epochs"]
    assert len(log) == 2 and all(e["steps"] > 0 for e in log)


def test_memo_dataset_returns_the_base_items_drawing_each_once(tiny_data):
    split = SplitData.load(tiny_data, "val")
    base = GraspDataset(split, ViewOptions(num_points=64, rotate=False, partial_prob=0.5), seed=1)
    calls = []
    real = type(base).__getitem__
    base.__class__ = type("Counting", (GraspDataset,), {"__getitem__": lambda s, i: calls.append(i) or real(s, i)})
    memo = MemoDataset(base)
    memo.set_epoch(0)
    first = [memo[i] for i in range(len(memo))]
    again = [memo[i] for i in range(len(memo))]
    assert calls == list(range(len(memo))) and all(a is b for a, b in zip(first, again))
    fresh = GraspDataset(split, ViewOptions(num_points=64, rotate=False, partial_prob=0.5), seed=1)
    for i, item in enumerate(first):
        assert torch.equal(item["points"], fresh[i]["points"]) and item["prompts"] == fresh[i]["prompts"]
    memo.set_epoch(1)  # another epoch: other views
    assert not torch.equal(memo[0]["points"], first[0]["points"]) and calls[-1] == 0


def test_an_interrupted_run_resumes_from_its_last_checkpoint(tiny_data, model_overrides, tmp_path, monkeypatch):
    full = train(options("diffusion", tiny_data, tmp_path / "full", model_overrides, epochs=3))
    steps_per_epoch = full["epochs"][0]["steps"]
    real_step, taken = torch.optim.Adam.step, []

    def crash_in_epoch_3(self, *a, **k):
        if len(taken) == 2 * steps_per_epoch + 1:
            raise KeyboardInterrupt  # the process dies during the third epoch
        taken.append(1)
        return real_step(self, *a, **k)

    monkeypatch.setattr(torch.optim.Adam, "step", crash_in_epoch_3)
    with pytest.raises(KeyboardInterrupt):
        train(options("diffusion", tiny_data, tmp_path / "cut", model_overrides, epochs=3))
    monkeypatch.setattr(torch.optim.Adam, "step", real_step)
    resumed = train(options("diffusion", tiny_data, tmp_path / "cut", model_overrides, epochs=3, resume=True))
    assert [e["epoch"] for e in resumed["epochs"]] == [0, 1, 2]
    for a, b in zip(full["epochs"], resumed["epochs"]):
        assert b["train_loss"] == pytest.approx(a["train_loss"], rel=1e-6)
        assert b["val_loss"] == pytest.approx(a["val_loss"], rel=1e-6)
    a = torch.load(tmp_path / "full" / "last.pt", weights_only=True)["state_dict"]
    b = torch.load(tmp_path / "cut" / "last.pt", weights_only=True)["state_dict"]
    for k, v in a.items():
        torch.testing.assert_close(b[k], v, atol=1e-6, rtol=1e-5, msg=k)
