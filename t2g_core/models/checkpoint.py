"""Checkpoints: plain dicts of tensors and Python types, loadable with ``torch.load(weights_only=True)``.

Layout: ``{"format", "kind", "config" (asdict of the model config),
"state_dict", "meta", ...extra}``. ``meta`` records what a user needs to
trust the model: ``hand``, ``dataset_hash`` (manifest "hash"),
``dataset_build_key`` (manifest "build_key"; see ``trained_on``), ``normalizer``
({"mean", "std"} lists, also in the state dict), ``metrics``, ``vocabulary``
(category -> parts trained on), ``text_encoder`` ({"name", "dim"}),
``epoch``, ``view`` options and ``seed``. Training adds optimizer and RNG
state (``extra``) to its resumable ``last.pt``.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import torch
from torch import nn

from t2g_core.domain.atomic_file import atomic_path
from t2g_core.errors import InputError
from t2g_core.models.config import from_dict
from t2g_core.models.diffusion.model import TextGraspDiff, TextGraspDiffConfig
from t2g_core.models.segnet import TextSegNet, TextSegNetConfig
from t2g_core.models.vae import GraspCVAE, GraspCVAEConfig

FORMAT = 1
MODEL_KINDS: dict[str, tuple[type, type]] = {
    "diffusion": (TextGraspDiffConfig, TextGraspDiff),
    "segnet": (TextSegNetConfig, TextSegNet),
    "vae": (GraspCVAEConfig, GraspCVAE),
}


def default_config(kind: str):
    """The default config dataclass of model ``kind``: it works in the canonical frame (the dataclass
    field defaults to off, which is what a saved config without the field means)."""
    if kind not in MODEL_KINDS:
        raise InputError(f"unknown model kind {kind!r}; choose one of {', '.join(MODEL_KINDS)}")
    return dataclasses.replace(MODEL_KINDS[kind][0](), canonical_frame=True)


def build_model(kind: str, cfg) -> nn.Module:
    """A fresh model of ``kind`` from its config dataclass or its ``asdict`` dict."""
    if kind not in MODEL_KINDS:
        raise InputError(f"unknown model kind {kind!r}; choose one of {', '.join(MODEL_KINDS)}")
    cfg_cls, model_cls = MODEL_KINDS[kind]
    return model_cls(from_dict(cfg_cls, cfg) if isinstance(cfg, dict) else cfg)


def trained_on(meta: dict, manifest: dict) -> bool | None:
    """Whether a checkpoint (its ``meta``) was trained on the dataset of ``manifest``: the same split
    files (hash), or the same build (build key: the same code, preset, seed and hand, so the same
    objects and grasps; a build restored on another CPU differs in the last bits of its regenerated
    clouds, hence in its hash). None when the checkpoint records neither."""
    if not meta.get("dataset_hash") and not meta.get("dataset_build_key"):
        return None
    if meta.get("dataset_hash") and meta["dataset_hash"] == manifest.get("hash"):
        return True
    return bool(meta.get("dataset_build_key")) and meta["dataset_build_key"] == manifest.get("build_key")


def atomic_save(obj: dict, path: str | Path) -> None:
    """``torch.save`` to a temporary file beside ``path``, then rename over it."""
    with atomic_path(path) as tmp:
        torch.save(obj, tmp)


def save_checkpoint(path: str | Path, model: nn.Module, meta: dict, *, extra: dict | None = None) -> None:
    """Write ``model`` (weights on the CPU), its config and ``meta`` (plain types) atomically."""
    payload = {
        "format": FORMAT,
        "kind": model.kind,
        "config": dataclasses.asdict(model.cfg),
        "state_dict": {k: v.detach().cpu().clone() for k, v in model.state_dict().items()},
        "meta": meta,
    }
    payload.update(extra or {})
    atomic_save(payload, path)


def read_checkpoint(path: str | Path) -> dict:
    """The raw checkpoint dict (CPU tensors), read with ``weights_only=True``."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"checkpoint not found: {path}")
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # corrupt file or one holding arbitrary objects
        raise InputError(f"cannot read checkpoint {path}: {exc}") from exc
    if not isinstance(ckpt, dict) or ckpt.get("format") != FORMAT or ckpt.get("kind") not in MODEL_KINDS:
        raise InputError(f"{path} is not a Text2Grasp checkpoint (format {FORMAT})")
    try:  # a config this version cannot build: made by another version, or edited
        from_dict(MODEL_KINDS[ckpt["kind"]][0], ckpt.get("config", {}))
    except (TypeError, ValueError, AttributeError) as exc:
        raise InputError(f"{path} holds a {ckpt['kind']} config this version of text2grasp_ros cannot build "
                         f"({exc}); load it with the version that trained it, or train it again") from exc
    return ckpt


def model_from_checkpoint(ckpt: dict) -> nn.Module:
    """Rebuild and load the model of a ``read_checkpoint`` dict (on the CPU, train mode)."""
    model = build_model(ckpt["kind"], ckpt["config"])
    model.load_state_dict(ckpt["state_dict"])
    return model


def load_checkpoint(path: str | Path, device: str | torch.device = "cpu") -> tuple[nn.Module, dict]:
    """(model in eval mode on ``device``, meta) of any model kind; ``meta`` also carries
    ``kind`` and ``config``."""
    ckpt = read_checkpoint(path)
    try:
        model = model_from_checkpoint(ckpt).to(device).eval()
    except RuntimeError as exc:  # weights that do not fit the config they came with
        raise InputError(f"the weights in {path} do not fit its own {ckpt['kind']} config: "
                         f"{str(exc).splitlines()[0]}") from exc
    meta = dict(ckpt.get("meta", {}), kind=ckpt["kind"], config=ckpt["config"])
    return model, meta
