"""A plain trainer for TextGraspDiff, TextSegNet and the CVAE baseline.

One job: ``train(TrainOptions(kind=..., data=..., out=...))``. It runs as one
process or under ``torchrun`` (DistributedDataParallel, gloo on the CPU, NCCL
on CUDA; ``batch_size`` is per process). Rank 0 writes into ``out``:

- ``last.pt``: resumable state (model, optimizer, epoch, RNG of every rank,
  log), written atomically after every ``checkpoint_every`` epochs;
- ``model.pt``: weights + meta (``t2g_core.models.checkpoint``) of the epoch
  with the best validation metric (the last epoch without a val split); with
  ``ema`` > 0 the moving average of the weights, which validation also uses;
- ``log.json``: per epoch train loss, validation metrics, seconds, step time.

The frozen text encoder runs once per distinct prompt, all of them before the
first step when the views draw from a fixed set (``training.prompts``);
validation views are fixed, so they are drawn once (``MemoDataset``).

``resume=True`` continues from ``last.pt`` after an interruption; with the same
seed the continued run matches an uninterrupted one (data randomness is a
function of seed, epoch and item; the loss RNG state is saved).
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, replace
from pathlib import Path

import torch
from torch.nn.parallel import DistributedDataParallel
from torch.optim.swa_utils import AveragedModel, get_ema_multi_avg_fn
from torch.utils.data import DataLoader, DistributedSampler, RandomSampler, SequentialSampler
from tqdm.auto import tqdm

from t2g_core.data.dataset import (
    GraspDataset, PartSegDataset, SplitData, collate_grasps, collate_parts, read_manifest,
)
from t2g_core.domain.atomic_file import atomic_path
from t2g_core.errors import InputError
from t2g_core.hand import load_hand
from t2g_core.hand.subset import VertexSubset, spread_vertex_ids
from t2g_core.models.checkpoint import MODEL_KINDS, build_model, default_config, read_checkpoint, save_checkpoint
from t2g_core.models.config import apply_overrides, from_dict
from t2g_core.models.diffusion.model import NULL_PROMPT
from t2g_core.models.grasp_codec import GraspNormalizer
from t2g_core.models.text_encoder import load_text_encoder
from t2g_core.training import distributed
from t2g_core.training.memo_dataset import MemoDataset
from t2g_core.training.options import LR_SCHEDULES, TrainOptions
from t2g_core.training.objectives import OBJECTIVES, prepare_grasps, prepare_parts
from t2g_core.training.prompts import training_prompts


def _atomic_json(obj: object, path: Path) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2) + "\n")


def _rng_state(device: torch.device) -> dict:
    state = {"torch": torch.get_rng_state()}
    if device.type == "cuda":
        state["cuda"] = torch.cuda.get_rng_state(device)
    return state


def learning_rate(opts: TrainOptions, step: int, total_steps: int) -> float:
    """The learning rate of optimiser step ``step`` (0-based) of ``total_steps``: a function of the step alone,
    so a resumed run follows the same schedule."""
    if opts.lr_schedule == "constant" or total_steps <= 1:
        return opts.lr
    progress = min(step / (total_steps - 1), 1.0)
    return opts.min_lr + 0.5 * (opts.lr - opts.min_lr) * (1.0 + math.cos(math.pi * progress))


def _set_rng_state(state: dict, device: torch.device) -> None:
    torch.set_rng_state(state["torch"])
    if device.type == "cuda" and "cuda" in state:
        torch.cuda.set_rng_state(state["cuda"], device)


class Trainer:
    def __init__(self, opts: TrainOptions, ctx: distributed.DistContext):
        if opts.kind not in MODEL_KINDS:
            raise InputError(f"unknown model kind {opts.kind!r}; choose one of {', '.join(MODEL_KINDS)}")
        if opts.epochs < 1 or opts.batch_size < 1 or opts.lr <= 0:
            raise InputError("epochs and batch size must be >= 1 and the learning rate > 0")
        if opts.lr_schedule not in LR_SCHEDULES:
            raise InputError(f"unknown --lr-schedule {opts.lr_schedule!r}; choose one of {', '.join(LR_SCHEDULES)}")
        if not 0 <= opts.min_lr <= opts.lr or not 0 <= opts.ema < 1:
            raise InputError("--min-lr takes a value in [0, --lr] and --ema a decay in [0, 1) (0: off)")
        self.opts, self.ctx = opts, ctx
        self.out = Path(opts.out)
        self.grasps = opts.kind != "segnet"
        torch.manual_seed(opts.seed + ctx.rank)

        self.text_encoder = load_text_encoder(opts.text_encoder, path=opts.text_encoder_path)
        init = self._init_checkpoint()
        cfg = default_config(opts.kind) if init is None else from_dict(MODEL_KINDS[opts.kind][0], init["config"])
        enc = self.text_encoder
        cfg = replace(cfg, condition=replace(cfg.condition, text_encoder=enc.name, text_dim=enc.dim))
        cfg = apply_overrides(cfg, list(opts.overrides))
        self.cfg = cfg
        self.view = replace(opts.view, num_points=cfg.condition.num_points)

        self.train_split = SplitData.load(opts.data, "train")
        has_val = (Path(opts.data) / "val.npz").is_file()
        self.val_split = SplitData.load(opts.data, "val") if has_val else None
        self.train_set = self._dataset(self.train_split, opts.seed)
        # Validation views are drawn once (epoch 0, a fixed seed) so epochs compare.
        self.val_set = MemoDataset(self._dataset(self.val_split, opts.seed + 1)) if has_val else None
        if not 0 <= opts.text_dropout < 1 or opts.joint_loss_weight < 0 or opts.dice_weight < 0:
            raise InputError("--text-dropout takes a share in [0, 1), --joint-loss-weight and --dice-weight "
                             "values >= 0")
        diffusion = opts.kind == "diffusion"  # the other kinds ignore both
        self.joint_loss_weight = opts.joint_loss_weight if diffusion else 0.0
        self.text_dropout = opts.text_dropout if diffusion else 0.0
        prompts = training_prompts([s for s in (self.train_split, self.val_split) if s is not None], self.view)
        if prompts and self.text_dropout:
            prompts.append(NULL_PROMPT)
        if prompts:
            self.text_encoder.preload(prompts)
        self.model = build_model(opts.kind, cfg)
        if self.grasps:
            self.model.normalizer = GraspNormalizer.fit(self.train_set.stats_vectors())
        if init is not None:
            self.model.load_state_dict(init["state_dict"])  # its normaliser too: the weights expect it
        self.model.to(ctx.device)
        joints = self._joint_subset()
        objective = self._objective(self.model, joints)
        self.objective = DistributedDataParallel(objective) if ctx.distributed else objective
        # Every rank holds the same averaged weights: DDP makes the steps equal.
        self.ema = AveragedModel(self.model, multi_avg_fn=get_ema_multi_avg_fn(opts.ema), use_buffers=True) \
            if opts.ema > 0 else None
        self.val_objective = objective if self.ema is None else self._objective(self.ema.module, joints)
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=opts.lr)
        self.log: list[dict] = []
        self.best: float | None = None
        self.start_epoch = 0

    def _joint_subset(self) -> VertexSubset | None:
        """The hand that poses the joint term's 21 joints (None without the term)."""
        if self.joint_loss_weight == 0:
            return None
        hands = self.train_split.hand_names()
        if len(hands) != 1:
            raise InputError(f"--joint-loss-weight needs grasps of one hand; {self.opts.data} has {hands}")
        hand = load_hand(hands[0])
        # the 21 joints come from the full model whatever the subset; the fingertip subset is the cheapest
        return VertexSubset(hand, spread_vertex_ids(hand, num=0)).to(self.ctx.device)

    def _objective(self, model, joints: VertexSubset | None):
        if self.opts.kind == "segnet":
            return OBJECTIVES["segnet"](model, self.opts.dice_weight)
        if joints is None:
            return OBJECTIVES[self.opts.kind](model)
        return OBJECTIVES["diffusion"](model, joints, self.joint_loss_weight)

    def _init_checkpoint(self) -> dict | None:
        if self.opts.init is None:
            return None
        init = read_checkpoint(self.opts.init)
        if init["kind"] != self.opts.kind:
            raise InputError(f"--init {self.opts.init} holds a {init['kind']} model, not {self.opts.kind}")
        name = init["config"]["condition"]["text_encoder"]
        if name != self.text_encoder.name:
            raise InputError(f"--init {self.opts.init} was trained with the {name!r} text encoder; "
                             f"train with --text-encoder {name}")
        return init

    # ------------------------------------------------------------------ data
    def _dataset(self, split: SplitData, seed: int):
        if self.grasps:
            return GraspDataset(split, self.view, grasps_per_cloud=self.opts.grasps_per_cloud, seed=seed,
                                canonical=self.cfg.canonical_frame)
        return PartSegDataset(split, self.view, seed=seed)

    def _loader(self, dataset, epoch: int, shuffle: bool) -> DataLoader:
        dataset.set_epoch(epoch if shuffle else 0)
        if self.ctx.distributed:
            sampler = DistributedSampler(
                dataset, self.ctx.world_size, self.ctx.rank, shuffle=shuffle, seed=self.opts.seed
            )
            sampler.set_epoch(epoch)
        elif shuffle:
            sampler = RandomSampler(dataset, generator=torch.Generator().manual_seed(self.opts.seed * 100_003 + epoch))
        else:
            sampler = SequentialSampler(dataset)
        per_step = max(1, self.opts.batch_size // self.opts.grasps_per_cloud) if self.grasps else self.opts.batch_size
        return DataLoader(
            # Memoised items live in this process: workers would draw them again.
            dataset, batch_size=per_step, sampler=sampler,
            num_workers=0 if isinstance(dataset, MemoDataset) else self.opts.workers,
            collate_fn=collate_grasps if self.grasps else collate_parts,
            pin_memory=self.ctx.device.type == "cuda",
        )

    def _prepare(self, raw: dict, train: bool):
        if not self.grasps:
            return prepare_parts(raw, self.text_encoder, self.ctx.device)
        return prepare_grasps(raw, self.text_encoder, self.ctx.device, self.text_dropout if train else 0.0)

    # ------------------------------------------------------------------ checkpoints
    def _meta(self, epoch: int, metrics: dict) -> dict:
        manifest = read_manifest(self.opts.data)
        meta = {
            "hand": ",".join(self.train_split.hand_names()),
            "dataset_hash": manifest.get("hash"),
            "dataset_build_key": manifest.get("build_key"),
            "metrics": metrics,
            "vocabulary": self.train_split.vocabulary(),
            "text_encoder": {"name": self.text_encoder.name, "dim": self.text_encoder.dim},
            "epoch": epoch,
            "seed": self.opts.seed,
            "view": asdict(self.view),
            "grasps_per_cloud": self.opts.grasps_per_cloud,
            "joint_loss_weight": self.joint_loss_weight,
            "text_dropout": self.text_dropout,
            "dice_weight": self.opts.dice_weight if self.opts.kind == "segnet" else 0.0,
            "lr": self.opts.lr, "lr_schedule": self.opts.lr_schedule, "min_lr": self.opts.min_lr, "ema": self.opts.ema,
        }
        if self.grasps:
            norm = self.model.normalizer
            meta["normalizer"] = {"mean": norm.mean.tolist(), "std": norm.std.tolist()}
        return meta

    def _save(self, epoch: int, metrics: dict, improved: bool) -> None:
        rng = distributed.gather_objects(self.ctx, _rng_state(self.ctx.device))
        if not self.ctx.is_main:
            return
        self.out.mkdir(parents=True, exist_ok=True)
        meta = self._meta(epoch, metrics)
        if improved:
            save_checkpoint(self.out / "model.pt", self.model if self.ema is None else self.ema.module, meta)
        if (epoch + 1) % self.opts.checkpoint_every == 0 or epoch + 1 == self.opts.epochs:
            extra = {"optimizer": self.optimizer.state_dict(), "rng": rng, "log": self.log, "best": self.best}
            if self.ema is not None:
                extra["ema"] = self.ema.state_dict()
            save_checkpoint(self.out / "last.pt", self.model, meta, extra=extra)
        _atomic_json({"kind": self.opts.kind, "epochs": self.log}, self.out / "log.json")

    def _resume(self) -> None:
        path = self.out / "last.pt"
        if not path.is_file():
            if self.ctx.is_main:
                print(f"t2g train: nothing to resume in {self.out}; starting fresh", flush=True)
            return
        ckpt = read_checkpoint(path)
        if ckpt["kind"] != self.opts.kind:
            raise InputError(f"{path} holds a {ckpt['kind']} model, not {self.opts.kind}")
        self.model.load_state_dict(ckpt["state_dict"])
        self.optimizer.load_state_dict(ckpt["optimizer"])
        if self.ema is not None:
            if "ema" not in ckpt:
                raise InputError(f"{path} was trained without --ema; resume it without --ema")
            self.ema.load_state_dict(ckpt["ema"])
        self.log, self.best = list(ckpt["log"]), ckpt["best"]
        self.start_epoch = int(ckpt["meta"]["epoch"]) + 1
        if len(ckpt["rng"]) == self.ctx.world_size:
            _set_rng_state(ckpt["rng"][self.ctx.rank], self.ctx.device)

    # ------------------------------------------------------------------ loop
    def _train_epoch(self, epoch: int) -> dict:
        self.objective.train()
        loader = self._loader(self.train_set, epoch, shuffle=True)
        bar = tqdm(
            loader, total=len(loader), unit="step", dynamic_ncols=True,
            desc=f"{self.opts.kind} {epoch + 1}/{self.opts.epochs}",
            disable=not (self.ctx.is_main and self.opts.show_progress),
        )
        total, steps, step_time = 0.0, 0, 0.0
        first_step, total_steps = epoch * len(loader), self.opts.epochs * len(loader)
        for i, raw in enumerate(bar):
            t0 = time.perf_counter()
            batch = self._prepare(raw, train=True)
            loss, stats = self.objective(batch)
            self.optimizer.zero_grad(set_to_none=True)
            loss.backward()
            for group in self.optimizer.param_groups:
                group["lr"] = learning_rate(self.opts, first_step + i, total_steps)
            self.optimizer.step()
            if self.ema is not None:
                self.ema.update_parameters(self.model)
            step_time += time.perf_counter() - t0
            total, steps = total + stats["loss"], steps + 1
            bar.set_postfix(loss=f"{total / steps:.4f}")
        loss_sum, n, t_sum = distributed.sum_across(self.ctx, [total, steps, step_time])
        return {"train_loss": loss_sum / max(n, 1), "steps": int(n), "step_s": t_sum / max(n, 1),
                "lr": learning_rate(self.opts, first_step, total_steps)}

    @torch.no_grad()
    def _validate(self) -> dict:
        if self.val_set is None:
            return {}
        objective = self.val_objective
        objective.eval()
        loss_sum, iou_sum, n_batches, n_items = 0.0, 0.0, 0, 0
        for i, raw in enumerate(self._loader(self.val_set, 0, shuffle=False)):
            batch = self._prepare(raw, train=False)
            gen = torch.Generator().manual_seed(self.opts.seed * 7919 + i * 31 + self.ctx.rank)
            loss, _ = objective(batch, generator=gen)
            loss_sum, n_batches = loss_sum + loss.item(), n_batches + 1
            if not self.grasps:
                iou = objective.iou(batch)
                iou_sum, n_items = iou_sum + iou.sum().item(), n_items + iou.numel()
        totals = [loss_sum, iou_sum, n_batches, n_items]
        loss_sum, iou_sum, n_batches, n_items = distributed.sum_across(self.ctx, totals)
        metrics = {"val_loss": loss_sum / max(n_batches, 1)}
        if not self.grasps:
            metrics["val_miou"] = iou_sum / max(n_items, 1)
        return metrics

    def _improved(self, metrics: dict) -> bool:
        if not metrics:
            return True
        score = metrics["val_miou"] if "val_miou" in metrics else -metrics["val_loss"]
        if self.best is None or score > self.best:
            self.best = score
            return True
        return False

    def fit(self) -> dict:
        if self.opts.resume:
            self._resume()
        for epoch in range(self.start_epoch, self.opts.epochs):
            t0 = time.perf_counter()
            row = {"epoch": epoch, **self._train_epoch(epoch)}
            if not math.isfinite(row["train_loss"]):
                raise RuntimeError(f"training diverged at epoch {epoch} (loss {row['train_loss']}); lower --lr")
            val = self._validate()
            row.update(val, seconds=time.perf_counter() - t0)
            self.log.append(row)
            self._save(epoch, val, self._improved(val))
            if self.ctx.is_main and self.opts.show_progress:
                shown = ", ".join(f"{k} {v:.4g}" for k, v in row.items() if isinstance(v, float))
                print(f"t2g train {self.opts.kind}: epoch {epoch + 1}/{self.opts.epochs}: {shown}", flush=True)
        distributed.barrier(self.ctx)
        return {"kind": self.opts.kind, "out": str(self.out), "epochs": self.log,
                "model": str(self.out / "model.pt"), "world_size": self.ctx.world_size, "rank": self.ctx.rank}


def train(opts: TrainOptions) -> dict:
    """Run one training job; returns {kind, out, epochs (the log), model, world_size, rank}."""
    ctx = distributed.setup(opts.device)
    try:
        return Trainer(opts, ctx).fit()
    finally:
        distributed.teardown(ctx)
