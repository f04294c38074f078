"""Running the trained models on a user's cloud: grasps (TextGraspDiff, CVAE) and part masks (TextSegNet).

Clouds come in metres in any frame. They are subsampled to the model's point
count and centred at the centroid of the given points; the models work in
that centred frame (turned into its canonical frame for models with
``canonical_frame``) and the grasps are turned and moved back, so the grasps
returned are in the input frame.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
from scipy.spatial import cKDTree

from t2g_core.geometry.views import resample_indices, rotate_grasps, translate_grasps
from t2g_core.domain.schema import SLICES
from t2g_core.errors import InputError
from t2g_core.models.canonical import canonical_rotation, principal_axes
from t2g_core.models.diffusion import sampler
from t2g_core.models.diffusion.model import NULL_PROMPT
from t2g_core.models.grasp_codec import binarize_fingers
from t2g_core.models.text_encoder import TextEncoder


# The canonical frame of a cloud is that of up to this many of its points (a fixed sample of a
# larger one): steady against subsampling noise, and a bounded cost for a million-point cloud.
FRAME_POINTS = 20_000


def frame_sample(points: np.ndarray) -> np.ndarray:
    """The points (M, 3) of ``points`` (N, 3) that its canonical frame is computed from: all of
    them up to ``FRAME_POINTS``, else that many drawn with a fixed seed (the same for any call)."""
    if len(points) <= FRAME_POINTS:
        return points
    return points[np.random.default_rng(0).integers(0, len(points), FRAME_POINTS)]


def check_cloud(points, what: str = "points") -> np.ndarray:
    """``points`` as a finite (N, 3) float64 array with N >= 1; InputError otherwise."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 1:
        raise InputError(f"{what} must be an (N, 3) array of metres, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise InputError(f"{what} contain NaN or infinite values; drop them first")
    return p


def prepare_cloud(
    points, *, num_points: int, normals=None, seed: int | None = None, device="cpu"
) -> tuple[torch.Tensor, torch.Tensor | None, np.ndarray, np.ndarray]:
    """Subsample and centre a cloud for the models.

    -> points (1, n, 3) float32 centred, normals (1, n, 3) or None, centroid (3,)
    m in the input frame, indices (n,) of the chosen input points.
    """
    p = check_cloud(points)
    idx = resample_indices(len(p), num_points, np.random.default_rng(seed))
    centroid = p.mean(0)
    pts = torch.as_tensor(p[idx] - centroid, dtype=torch.float32, device=device).unsqueeze(0)
    nrm = None
    if normals is not None:
        n = check_cloud(normals, "normals")
        if n.shape != p.shape:
            raise InputError(f"normals must match points, got {n.shape} for {p.shape}")
        nrm = torch.as_tensor(n[idx], dtype=torch.float32, device=device).unsqueeze(0)
    return pts, nrm, centroid, idx


def _check_text_encoder(model, text_encoder: TextEncoder) -> None:
    cfg = model.cfg.condition
    if text_encoder.name != cfg.text_encoder or text_encoder.dim != cfg.text_dim:
        raise InputError(
            f"this model was trained with the {cfg.text_encoder!r} text encoder ({cfg.text_dim}-d), "
            f"not {text_encoder.name!r} ({text_encoder.dim}-d)"
        )


def _model_device(model) -> torch.device:
    return next(model.parameters()).device


@torch.no_grad()
def generate_grasps(
    model,
    text_encoder: TextEncoder,
    points,
    prompt: str,
    num: int,
    *,
    normals=None,
    seed: int | None = None,
    steps: int | None = None,
    eta: float = 0.0,
    guidance: float | None = None,
    hand=None,
) -> np.ndarray:
    """``num`` grasp vectors (num, 66) float32 for ``prompt`` on a cloud (N, 3) m, in the input frame,
    finger-use dims thresholded to {0, 1}. Works for TextGraspDiff and the CVAE; ``steps``
    and ``eta`` (diffusion only: ``sampler.sample``) set the reverse process, ``guidance`` its
    classifier-free guidance (None: the model's ``cfg.guidance``). Deterministic for a ``seed``.

    A model with ``canonical_frame`` samples in the cloud's canonical frame; turning its grasps
    back needs ``hand`` (the hand model the grasps are for: its root joint depends on the betas).
    """
    if num < 1:
        raise InputError(f"num must be >= 1, got {num}")
    _check_text_encoder(model, text_encoder)
    device = _model_device(model)
    p = check_cloud(points)
    pts, nrm, centroid, _ = prepare_cloud(
        p, num_points=model.cfg.condition.num_points, normals=normals, seed=seed, device=device
    )
    canonical = getattr(model.cfg, "canonical_frame", False)
    if canonical:
        if hand is None:
            raise ValueError("this model samples in the canonical frame: pass the hand model (hand=...)")
        # the frame of the given cloud, not of the subsample: a subsample's noise can turn a
        # frame whose first two variances are close (a mug about as wide as it is tall)
        to_canon = canonical_rotation(frame_sample(p) - centroid)
        turn = torch.as_tensor(to_canon.T, dtype=pts.dtype, device=device)
        pts = pts @ turn
        nrm = None if nrm is None else nrm @ turn
    generator = None if seed is None else torch.Generator(device=device).manual_seed(int(seed))
    w = (model.cfg.guidance if guidance is None else guidance) if model.kind == "diffusion" else 1.0
    # guided: one point-cloud encoding for both prompts, the user's and the part-free one
    prompts = [prompt] if w == 1.0 else [prompt, NULL_PROMPT]
    index = None if w == 1.0 else torch.zeros(2, dtype=torch.long, device=device)
    cond = model.encode(pts, text_encoder.encode_each(prompts).to(device), normals=nrm, cloud_index=index)
    if model.kind == "diffusion":
        g = sampler.sample(model, cond[:1], num, generator=generator, steps=steps, eta=eta, guidance=w,
                           null_cond=cond[1:] if w != 1.0 else None)
    else:
        g = model.sample(cond, num, generator=generator)
    g = g.double().cpu().numpy()
    if canonical:
        betas = torch.as_tensor(g[:, SLICES["betas"]], dtype=torch.float32, device=device)
        g = rotate_grasps(g, to_canon.T, hand.rest_root_joint(betas).double().cpu().numpy())
    g = translate_grasps(g, centroid)
    return binarize_fingers(g).astype(np.float32)


@torch.no_grad()
def segment_parts(
    model, text_encoder: TextEncoder, points, prompts: Sequence[str], *, normals=None, seed: int | None = None,
    frame_points=None,
) -> np.ndarray:
    """Probabilities (P, N) that each input point lies on the part each of the P ``prompts`` names.

    The network labels a subsample of the cloud (the same one for every
    prompt), all prompts in one batched call; every input point takes the
    value of its nearest subsampled point. A model with ``canonical_frame`` sees the
    subsample in the frame of the given points (``frame_sample``), or of ``frame_points``
    (M, 3) m, the larger cloud ``points`` were drawn from, when given: a subsample's own frame turns with
    its noise where the shape's first two variances are close.
    """
    if not prompts:
        raise InputError("give at least one prompt to segment")
    _check_text_encoder(model, text_encoder)
    device = _model_device(model)
    p = check_cloud(points)
    pts, nrm, _, idx = prepare_cloud(
        p, num_points=model.cfg.condition.num_points, normals=normals, seed=seed, device=device
    )
    k = len(prompts)
    frame = {}  # the canonical frame, for a model that has one
    if getattr(model.cfg, "canonical_frame", False):
        whole = frame_sample(p if frame_points is None else check_cloud(frame_points, "frame_points"))
        axes = principal_axes(torch.as_tensor(whole - whole.mean(0), dtype=pts.dtype, device=device)[None])
        frame["axes"] = axes.expand(k, -1, -1)
    logits = model(pts.expand(k, -1, -1), text_encoder.encode(list(prompts)).to(device),
                   normals=None if nrm is None else nrm.expand(k, -1, -1), **frame)
    prob = logits.softmax(-1)[..., 1].double().cpu().numpy()  # (P, n)
    _, nearest = cKDTree(p[idx]).query(p)
    return prob[:, nearest]


def segment_part(
    model, text_encoder: TextEncoder, points, prompt: str, *, normals=None, seed: int | None = None,
    frame_points=None,
) -> np.ndarray:
    """Probability (N,) that each input point lies on the part ``prompt`` names (``segment_parts``)."""
    return segment_parts(model, text_encoder, points, [prompt], normals=normals, seed=seed,
                         frame_points=frame_points)[0]
