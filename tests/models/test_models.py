"""Model shapes, condition sharing, fusion variants, configs and checkpoints (weights_only)."""
import dataclasses

import pytest
import torch

from t2g_core.errors import InputError
from t2g_core.models.blocks import Attention
from t2g_core.models.checkpoint import build_model, default_config, load_checkpoint, read_checkpoint, save_checkpoint
from t2g_core.models.config import apply_overrides, from_dict
from t2g_core.models.fusion import AddFusion, FusionConfig, MultiModalAttention

def test_diffusion_and_vae_shapes_with_shared_conditions(tiny_model, random_text):
    pts = torch.randn(2, 64, 3) * 0.05
    for kind in ("diffusion", "vae"):
        m = tiny_model(kind)
        cond = m.encode(pts, random_text(3), cloud_index=torch.tensor([0, 1, 1]))  # 3 (cloud, prompt) pairs
        assert cond.shape == (3, 4, 16)
        g = torch.randn(5, 66)
        idx = torch.tensor([0, 0, 1, 2, 2])
        if kind == "diffusion":
            out = m(g, torch.randint(0, 100, (5,)), cond, idx)
        else:
            out, mu, logvar = m(g, cond, idx)
            assert mu.shape == logvar.shape == (5, m.cfg.latent_dim)
            assert m.sample(cond[:1], 7).shape == (7, 66)
        assert out.shape == (5, 66)
        out.sum().backward()


def test_shared_keys_values_equal_repeated_context():
    torch.manual_seed(0)
    att = Attention(16, 2)
    x, ctx = torch.randn(4, 3, 16), torch.randn(2, 5, 16)
    idx = torch.tensor([1, 0, 1, 1])
    assert torch.allclose(att(x, ctx, idx), att(x, ctx[idx]), atol=1e-6)


def test_few_contexts_attended_one_at_a_time_equal_the_gathered_keys(monkeypatch):
    from t2g_core.models import blocks

    torch.manual_seed(1)
    att = Attention(16, 2)
    x = torch.randn(7, 3, 16, requires_grad=True)
    ctx = torch.randn(3, 5, 16, requires_grad=True)  # row 2: a context no query uses
    idx = torch.tensor([1, 0, 1, 1, 0, 1, 1])  # a guided sampling run: prompt and part-free rows
    wrt = [x, ctx, *att.parameters()]

    def run():
        out = att(x, ctx, idx)
        return out, torch.autograd.grad(out.square().sum(), wrt)

    grouped, g_grouped = run()
    monkeypatch.setattr(blocks, "GROUPED_CONTEXTS", 0)  # every row gets its context's keys copied
    gathered, g_gathered = run()
    torch.testing.assert_close(grouped, gathered, rtol=0, atol=1e-6)
    for a, b in zip(g_grouped, g_gathered):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-5)
    monkeypatch.setattr(blocks, "GROUPED_CONTEXTS", 4)
    with pytest.raises(IndexError):
        att(x, ctx, torch.tensor([0, 1, 2, 3, 0, 1, 2]))  # row 3 does not exist
    groups = blocks.context_rows(idx, 3)  # found once, as a sampling run does
    assert isinstance(groups, blocks.ContextGroups) and [len(r) for r in groups.rows] == [2, 5, 0]
    torch.testing.assert_close(att(x, ctx, groups), grouped, rtol=0, atol=0)
    with pytest.raises(ValueError):
        att(x[:5], ctx, groups)  # groups of another batch
    assert blocks.context_rows(None, 3) is None and blocks.context_rows(idx, 1) is idx


def test_prepared_denoiser_groups_its_conditions_once(monkeypatch):
    from t2g_core.models import blocks
    from t2g_core.models.diffusion.denoiser import Denoiser

    torch.manual_seed(2)
    net = Denoiser(blocks.TransformerConfig(dim=16, num_tokens=2, layers=2, heads=2)).eval()
    cond, idx = torch.randn(2, 5, 16), torch.tensor([0, 0, 0, 1, 1, 1])  # prompt and part-free rows
    g_t, steps = torch.randn(6, 66), torch.tensor([9, 5, 0])
    prepared = net.prepare(cond, steps, idx)
    assert isinstance(prepared.cond_index, blocks.ContextGroups)
    calls = []
    monkeypatch.setattr(blocks.ContextGroups, "of", classmethod(lambda cls, *a: calls.append(a)))
    with torch.no_grad():
        got = net.denoise(g_t, 1, prepared)
    assert not calls  # no search for a context's rows inside the steps
    monkeypatch.undo()
    with torch.no_grad():
        want = net(g_t, steps[1].expand(6), cond, idx)
    torch.testing.assert_close(got, want, rtol=1e-5, atol=1e-6)


def test_segnet_outputs_two_logits_per_point(tiny_model, random_text):
    m = tiny_model("segnet")
    out = m(torch.randn(3, 64, 3) * 0.05, random_text(3))
    assert out.shape == (3, 64, 2)


def test_segnet_axis_flips_draw_frame_signs_in_training_only(tiny_model, random_text):
    m = tiny_model("segnet")
    m.cfg.axis_flips = True
    pts, text = torch.randn(4, 64, 3) * 0.05 * torch.tensor([3.0, 1.5, 1.0]), random_text(4)
    m.eval()
    with torch.no_grad():
        a, b = m(pts, text), m(pts, text)
        torch.testing.assert_close(a, b, rtol=0, atol=0)  # evaluation keeps the frame's own signs
        m.train()
        torch.manual_seed(3)
        trained = [m(pts, text) for _ in range(4)]
    # some of the 4 x 4 clouds were seen in another frame, and their logits changed with it
    assert any(not torch.allclose(t, a, atol=1e-5) for t in trained)
    m.cfg.axis_flips = False
    with torch.no_grad():
        torch.testing.assert_close(m(pts, text), a, rtol=0, atol=1e-6)  # off: training mode sees the same frame


def test_fusions_respect_the_text_padding_mask(tiny_model):
    torch.manual_seed(0)
    pts, tokens = torch.randn(1, 4, 16), torch.randn(1, 6, 16)
    mask = torch.tensor([[True, True, True, False, False, False]])
    changed = tokens.clone()
    changed[0, 3:] = 100.0  # padding content must not matter
    for fusion in (MultiModalAttention(16, FusionConfig(heads=2)), AddFusion(16, FusionConfig(kind="add"))):
        a, b = fusion(pts, tokens, mask), fusion(pts, changed, mask)
        assert a.shape == (1, 4, 16) and torch.allclose(a, b, atol=1e-5)
    add = tiny_model("diffusion")
    assert isinstance(add.condition.fusion, MultiModalAttention)
    swapped = build_model("diffusion", apply_overrides(add.cfg, ["condition.fusion.kind=add"]))
    assert isinstance(swapped.condition.fusion, AddFusion)


def test_config_overrides_and_dict_roundtrip():
    cfg = apply_overrides(default_config("diffusion"), ["denoiser.layers=2", "condition.point.sa1_widths=8,16",
                                                        "condition.point.use_normals=true", "schedule.beta_end=0.05"])
    assert cfg.denoiser.layers == 2 and cfg.condition.point.sa1_widths == (8, 16)
    assert cfg.condition.point.use_normals is True and cfg.schedule.beta_end == 0.05
    assert from_dict(type(cfg), dataclasses.asdict(cfg)) == cfg
    for bad in (["denoiser.nope=1"], ["layers"], ["denoiser.layers=two"], ["condition=3"]):
        with pytest.raises(InputError):
            apply_overrides(cfg, bad)


@pytest.mark.parametrize("kind", ["diffusion", "vae", "segnet"])
def test_checkpoint_roundtrip_with_weights_only(kind, tmp_path, tiny_model):
    m = tiny_model(kind)
    if kind != "segnet":
        m.normalizer.mean.fill_(0.5)
    path = tmp_path / f"{kind}.pt"
    meta = {"hand": "openhand", "vocabulary": {"mug": ["body", "handle"]}, "metrics": {"val_loss": 0.1}}
    save_checkpoint(path, m, meta)
    raw = torch.load(path, weights_only=True)  # plain tensors and Python types only
    assert raw["kind"] == kind and raw["meta"]["hand"] == "openhand"
    loaded, got = load_checkpoint(path)
    assert got["kind"] == kind and got["vocabulary"] == meta["vocabulary"] and not loaded.training
    for (k, a), b in zip(m.state_dict().items(), loaded.state_dict().values()):
        assert torch.equal(a, b), k
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write left no temporary


def test_unreadable_checkpoints_are_input_errors(tmp_path):
    with pytest.raises(InputError, match="not found"):
        read_checkpoint(tmp_path / "missing.pt")
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"not a checkpoint")
    with pytest.raises(InputError):
        read_checkpoint(junk)
    torch.save({"format": 99}, tmp_path / "other.pt")
    with pytest.raises(InputError, match="not a Text2Grasp checkpoint"):
        read_checkpoint(tmp_path / "other.pt")


def test_checkpoints_of_another_version_are_input_errors(tmp_path, tiny_model):
    path = tmp_path / "segnet.pt"
    save_checkpoint(path, tiny_model("segnet"), {})
    ckpt = torch.load(path, weights_only=True)
    ckpt["config"]["condition"]["point"]["a_newer_field"] = True  # as a later version would write it
    torch.save(ckpt, tmp_path / "newer.pt")
    with pytest.raises(InputError, match="newer.pt holds a segnet config .*a_newer_field"):
        load_checkpoint(tmp_path / "newer.pt")
    ckpt = torch.load(path, weights_only=True)
    ckpt["config"]["head_width"] = 12  # the weights are 8 wide
    torch.save(ckpt, tmp_path / "edited.pt")
    with pytest.raises(InputError, match="weights in .*edited.pt do not fit"):
        load_checkpoint(tmp_path / "edited.pt")
