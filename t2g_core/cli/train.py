"""``t2g train {diffusion,segnet,vae} --data DIR --out DIR [...]``: train one model.

Runs unchanged under ``torchrun --nproc_per_node N .venv/bin/t2g train ...``.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from t2g_core.cli.output import write_json
from t2g_core.data.view_options import DEPTH_CAMERA, ViewOptions
from t2g_core.training.options import LR_SCHEDULES, train_defaults

VIEW = ViewOptions()  # the view defaults live in ViewOptions; the flags show them
TRAIN = train_defaults()  # and the job's in TrainOptions


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "train", help="train TextGraspDiff, TextSegNet or the CVAE baseline on a built dataset",
        description="Train one model. Writes DIR/model.pt (weights + meta), DIR/last.pt (resumable) "
        "and DIR/log.json. Under torchrun every process trains on its shard (batch size per process).",
    )
    p.add_argument("kind", choices=("diffusion", "segnet", "vae"))
    p.add_argument("--data", required=True, type=Path, help="dataset folder from `t2g data build`")
    p.add_argument("--out", required=True, type=Path, help="folder for checkpoints and log.json")
    p.add_argument("--epochs", type=int, default=TRAIN["epochs"])
    p.add_argument("--batch-size", type=int, default=TRAIN["batch_size"], help="grasps per step (segnet: clouds per step)")
    p.add_argument("--lr", type=float, default=TRAIN["lr"])
    p.add_argument("--lr-schedule", default=TRAIN["lr_schedule"], choices=LR_SCHEDULES,
                   help=f"constant, or cosine decay per step from --lr to --min-lr (default {TRAIN['lr_schedule']})")
    p.add_argument("--min-lr", type=float, default=TRAIN["min_lr"], help="the cosine schedule's final learning rate")
    p.add_argument("--ema", type=float, default=TRAIN["ema"],
                   help="decay of a moving average of the weights that validation and model.pt use, "
                   "e.g. 0.999 (default 0: off)")
    p.add_argument("--device", default="cpu", help="cpu or cuda")
    p.add_argument("--resume", action="store_true", help="continue from OUT/last.pt")
    p.add_argument("--init", type=Path, default=None,
                   help="start from this model.pt (its config and weights): fine-tune it, e.g. with other views")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=TRAIN["workers"], help="DataLoader worker processes")
    p.add_argument("--rotate", action=argparse.BooleanOptionalAction, default=VIEW.rotate,
                   help="random SO(3) rotations of object and grasps (default on)")
    # Defaults: what the product meets, depth-camera views and free phrasing (the paper's personalised text).
    p.add_argument("--partial-prob", type=float, default=VIEW.partial_prob, help="share of single-view partial clouds")
    p.add_argument("--text-style", default=VIEW.text_style, choices=("template", "personalised", "mixed"),
                   help="template prompts, train paraphrases, or a mix (default; --personalised-ratio)")
    p.add_argument("--personalised-ratio", type=float, default=VIEW.personalised_ratio,
                   help="share of personalised prompts for 'mixed'")
    p.add_argument("--prompt-pool", type=int, default=VIEW.prompt_pool,
                   help="train phrasings per (category, part) for personalised prompts (0 = all)")
    p.add_argument("--text-augment", type=float, default=VIEW.text_augment,
                   help="share of prompts rewritten with a generic object noun or a clause naming no part "
                   f"(default {VIEW.text_augment})")
    camera = ", ".join(f"{k}={v}" for k, v in DEPTH_CAMERA.items())
    p.add_argument("--depth-camera", action="store_true",
                   help=f"depth-camera artefacts on partial views ({camera}); the flags below override them")
    p.add_argument("--rest-pose-prob", type=float, default=None,
                   help=f"share of partial views lying in a stable pose on a table, seen from above "
                   f"(default {VIEW.rest_pose_prob})")
    p.add_argument("--density-jitter", type=float, default=None,
                   help=f"0-1: how unevenly partial views sample the surface (default {VIEW.density_jitter})")
    p.add_argument("--holes", type=int, default=None,
                   help=f"up to this many 3-8 mm holes per partial view (default {VIEW.holes})")
    p.add_argument("--patch-prob", type=float, default=None,
                   help=f"chance of a 1.5-3.5 cm missing patch per partial view (default {VIEW.patch_prob})")
    p.add_argument("--depth-noise", type=float, default=None,
                   help=f"depth noise std in metres at 0.5 m, growing with range squared (default {VIEW.depth_noise})")
    p.add_argument("--hpr-exponent", type=float, default=None,
                   help=f"hidden point removal radius exponent of partial views: larger keeps more of thin parts "
                   f"(default {VIEW.hpr_exponent})")
    p.add_argument("--grasps-per-cloud", type=int, default=TRAIN["grasps_per_cloud"],
                   help="grasps of one object sharing one augmented cloud in a batch (diffusion, vae; "
                   f"default {TRAIN['grasps_per_cloud']})")
    p.add_argument("--joint-loss-weight", type=float, default=TRAIN["joint_loss_weight"],
                   help="diffusion: weight of the hand-joint distance term (cm^2, weighted by the signal "
                   f"level) beside the parameter loss (default {TRAIN['joint_loss_weight']}; 0: off)")
    p.add_argument("--text-dropout", type=float, default=TRAIN["text_dropout"],
                   help="diffusion: share of training prompts replaced by the part-free prompt, for "
                   f"classifier-free guidance at sampling (default {TRAIN['text_dropout']})")
    p.add_argument("--dice-weight", type=float, default=TRAIN["dice_weight"],
                   help="segnet: weight of a soft Dice term of the named part beside the per-point loss, so "
                   f"small parts (a neck, a stem) weigh as much as large ones (default {TRAIN['dice_weight']}; "
                   "0: off)")
    p.add_argument("--text-encoder", default="minilm", choices=("minilm", "clip"))
    p.add_argument("--text-encoder-path", default=None,
                   help="local folder of a CLIP text model (with --text-encoder clip)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="model config override, e.g. denoiser.layers=2 or condition.fusion.kind=add (repeatable)")
    p.add_argument("--checkpoint-every", type=int, default=1, help="epochs between resumable checkpoints")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--json", default=None, help="write the training summary as JSON ('-' = stdout)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from t2g_core.training.trainer import TrainOptions, train

    artefacts = dict(DEPTH_CAMERA) if args.depth_camera else {}
    artefacts.update({k: getattr(args, k) for k in DEPTH_CAMERA if getattr(args, k) is not None})
    opts = TrainOptions(
        kind=args.kind, data=args.data, out=args.out, epochs=args.epochs, batch_size=args.batch_size,
        lr=args.lr, lr_schedule=args.lr_schedule, min_lr=args.min_lr, ema=args.ema, device=args.device,
        resume=args.resume, init=args.init, seed=args.seed, workers=args.workers,
        view=ViewOptions(rotate=args.rotate, partial_prob=args.partial_prob, text_style=args.text_style,
                         personalised_ratio=args.personalised_ratio, prompt_pool=args.prompt_pool,
                         text_augment=args.text_augment, **artefacts),
        grasps_per_cloud=args.grasps_per_cloud, joint_loss_weight=args.joint_loss_weight,
        text_dropout=args.text_dropout, dice_weight=args.dice_weight,
        text_encoder=args.text_encoder,
        text_encoder_path=args.text_encoder_path, overrides=tuple(args.overrides),
        checkpoint_every=args.checkpoint_every, show_progress=not args.no_progress,
    )
    summary = train(opts)
    if summary.get("rank", 0) == 0:
        write_json(summary, args.json)
        print(f"t2g train: model written to {summary['model']}")
    return 0
