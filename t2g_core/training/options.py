"""What one training job does (``TrainOptions``): torch-free, so ``t2g train``'s flags can show its defaults."""
from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path

from t2g_core.data.view_options import ViewOptions


@dataclass
class TrainOptions:
    """What to train and how (defaults: the paper's Adam, lr 1e-4, batch 64).

    batch_size: grasps per step for diffusion/vae (``batch_size // grasps_per_cloud``
    clouds), clouds per step for segnet; per process. overrides: model config
    ``key=value`` strings (``t2g_core.models.config.apply_overrides``);
    ``view.num_points`` is replaced by the model's ``condition.num_points``.
    joint_loss_weight: > 0 adds the hand-joint distance term of ``objectives.DiffusionObjective``
    (per cm^2) to the parameter loss. text_dropout: the share of training prompts replaced by the
    part-free ``NULL_PROMPT``, so that sampling can use classifier-free guidance. Both are the
    shipped TextGraspDiff's settings and apply to diffusion only (the other kinds ignore them).
    dice_weight: segnet only: the weight of a soft Dice term of the named part beside the
    per-point NLL (``objectives.SegNetObjective``; 0 = off).
    init: a model checkpoint (``model.pt``) to start from, config and weights
    (fine-tuning, e.g. with other view options); ``resume`` continues a run instead.
    lr_schedule: ``constant`` or ``cosine`` (per step from ``lr`` down to ``min_lr`` at the last
    step). ema: the decay of an exponential moving average of the weights (0 = off, e.g. 0.999);
    with it, validation and ``model.pt`` use the averaged weights.
    """

    kind: str
    data: Path
    out: Path
    epochs: int = 20
    batch_size: int = 64
    lr: float = 1e-4
    lr_schedule: str = "constant"
    min_lr: float = 0.0
    ema: float = 0.0
    device: str = "cpu"
    resume: bool = False
    init: Path | None = None
    seed: int = 0
    workers: int = 0
    view: ViewOptions = field(default_factory=ViewOptions)
    grasps_per_cloud: int = 8
    joint_loss_weight: float = 0.03
    text_dropout: float = 0.1
    dice_weight: float = 0.0
    text_encoder: str = "minilm"
    text_encoder_path: str | None = None
    overrides: tuple[str, ...] = ()
    checkpoint_every: int = 1
    show_progress: bool = True


LR_SCHEDULES = ("constant", "cosine")


def train_defaults() -> dict:
    """``TrainOptions``' default value of every field that has one (the CLI's flag defaults)."""
    return {f.name: f.default for f in fields(TrainOptions) if f.default is not MISSING}
