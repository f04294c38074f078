"""The frozen text encoder: offline load, shapes, padding mask, cache, part words in the tokens."""
import os

import pytest
import torch

from t2g_core.errors import InputError
from t2g_core.models.text_encoder import CLIPTextEncoder, load_text_encoder

HANDLE, BODY = "Grasp the handle of the mug", "Grasp the body of the mug"


@pytest.fixture(scope="module")
def encoder():
    return load_text_encoder("minilm")


def test_loads_offline_with_padded_batches(encoder):
    assert os.environ.get("HF_HUB_OFFLINE") == "1" and os.environ.get("TRANSFORMERS_OFFLINE") == "1"
    out = encoder.encode([HANDLE, "Hold the frying pan by its long handle, please"])
    b, length, d = out.tokens.shape
    assert (b, d) == (2, 384) and out.pooled.shape == (2, 384) and out.mask.dtype == torch.bool
    assert out.mask[1].all() and not out.mask[0].all()  # the short prompt is padded
    assert out.tokens[0][~out.mask[0]].abs().sum() == 0


def test_cache_encodes_each_distinct_prompt_once(encoder, monkeypatch):
    calls = []
    real = type(encoder)._encode
    monkeypatch.setattr(type(encoder), "_encode", lambda self, p: calls.append(list(p)) or real(self, p))
    a = encoder.encode(["Grasp the cap of the bottle", "Grasp the cap of the bottle"])
    b = encoder.encode(["Grasp the cap of the bottle"])
    assert torch.equal(a.tokens[0], b.tokens[0]) and torch.equal(a.tokens[0], a.tokens[1])
    assert sum(len(c) for c in calls) <= 1


def test_token_features_separate_parts_better_than_pooled(encoder, record_property):
    out = encoder.encode([HANDLE, BODY])
    pooled = torch.nn.functional.cosine_similarity(out.pooled[0], out.pooled[1], dim=0).item()
    # Same tokenised length: compare aligned tokens; the part word is the least similar one.
    assert out.mask.all()
    token = torch.nn.functional.cosine_similarity(out.tokens[0], out.tokens[1], dim=-1).min().item()
    record_property("pooled_cosine", pooled)
    record_property("token_cosine", token)
    print(f"handle vs body: pooled cosine {pooled:.3f}, part-token cosine {token:.3f}")
    assert token < pooled - 0.2


def test_bad_prompts_and_missing_clip_are_input_errors(encoder, tmp_path):
    with pytest.raises(InputError):
        encoder.encode(["  "])
    with pytest.raises(InputError):
        encoder.encode("not a list")
    with pytest.raises(InputError, match="no CLIP text model"):
        CLIPTextEncoder(tmp_path / "nowhere")
    with pytest.raises(InputError):
        load_text_encoder("bert")


def test_preload_encodes_in_batches_and_keeps_every_prompt(encoder, monkeypatch):
    prompts = [f"Grasp the part number {i} of the test object" for i in range(7)]
    calls = []
    real = type(encoder)._encode
    monkeypatch.setattr(type(encoder), "_encode", lambda self, p: calls.append(list(p)) or real(self, p))
    monkeypatch.setattr(encoder, "cache_size", 2)
    encoder.preload(prompts + prompts[:2], batch_size=3)
    assert [len(c) for c in calls] == [3, 3, 1] and encoder.cache_size >= 7  # grown to hold them all
    before = len(calls)
    out = encoder.encode(prompts[::-1])
    assert len(calls) == before and out.tokens.shape[0] == 7  # every one served from the cache
