"""The dataset an evaluation reads: the one named, else the preset's own, built on first use."""
from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import TextIO

from t2g_core.eval.objects import ENV_DATA, resolve_data_dir
from t2g_core.eval.presets import EvalPreset, get_preset as get_eval_preset


def preset_data_dir(preset: EvalPreset | str, data_dir: str | os.PathLike | None = None, *, workers: int = 2,
                    progress: bool = True, log: TextIO | None = None) -> Path:
    """The folder of the dataset ``preset`` (an ``EvalPreset`` or its name) evaluates.

    ``data_dir``, else ``$T2G_DATA``, must hold a built dataset (InputError
    otherwise). Without either, the preset's ``data_dir`` is used; when it
    holds no dataset and the preset names a ``data_build``, that build
    preset is built there first, restored from its shipped grasp bank when
    there is one (``t2g_core.data.bank``; resumable, with a progress bar unless
    ``progress`` is False) and a line on ``log`` (default stderr) says where.
    """
    log = log or sys.stderr
    preset = get_eval_preset(preset) if isinstance(preset, str) else preset
    named = data_dir or os.environ.get(ENV_DATA)
    if named:
        return resolve_data_dir(named)
    folder = Path(preset.data_dir)
    if preset.data_build is not None and not (folder / "test.npz").is_file():
        from t2g_core.data.bank import shipped_bank
        from t2g_core.data.build import build_dataset
        from t2g_core.data.presets import get_preset

        print(f"eval preset {preset.name}: no dataset at {folder}; building the {preset.data_build!r} "
              f"data preset there first (once; a few minutes)", file=log, flush=True)
        manifest = build_dataset(get_preset(preset.data_build), folder, workers=workers, progress=progress,
                                 bank=shipped_bank(preset.data_build))
        grasps = sum(c["grasps"] for c in manifest["counts"].values())
        restored = manifest["timing"]["objects_restored_from_bank"]
        how = f"{restored} objects restored from the shipped grasp bank, " if restored else ""
        print(f"built {folder}: {grasps} grasps ({how}{manifest['timing']['wall_time_s']:.0f} s) "
              f"(rebuild: t2g data build --preset {preset.data_build} --out {folder})", file=log, flush=True)
    return resolve_data_dir(folder)
