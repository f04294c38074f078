"""Which torch device the pipeline runs on: checked up front, and described for benchmark reports."""
from __future__ import annotations

import os
import platform

import torch

from t2g_core.errors import InputError


def check_device(device: str | torch.device) -> str:
    """``device`` ("cpu", "cuda", "cuda:N") as torch spells it; InputError when it is not one of those,
    or names a CUDA device this machine does not have."""
    try:
        dev = torch.device(device)
    except (RuntimeError, TypeError):
        raise InputError(f"device must be 'cpu', 'cuda' or 'cuda:N', got {device!r}") from None
    if dev.type == "cuda":
        if not torch.cuda.is_available():
            build = f"built with CUDA {torch.version.cuda}" if torch.version.cuda else "a CPU-only build"
            raise InputError(f"device {str(device)!r} asked for but CUDA is not available here (torch "
                             f"{torch.__version__}, {build}); use device 'cpu'")
        if dev.index is not None and dev.index >= torch.cuda.device_count():
            raise InputError(f"device {str(device)!r}: this machine has {torch.cuda.device_count()} CUDA device(s)")
    elif dev.type != "cpu":
        raise InputError(f"device must be 'cpu', 'cuda' or 'cuda:N', got {device!r}")
    return str(dev)


def describe_device(device: str) -> dict:
    """What a timing ran on: {"device", "name" (GPU or CPU model), "torch", "torch_threads", "cpu_count"}."""
    dev = torch.device(check_device(device))
    if dev.type == "cuda":
        name = torch.cuda.get_device_name(dev)
    else:
        name = _cpu_model() or platform.processor() or platform.machine()
    return {"device": str(dev), "name": name, "torch": torch.__version__, "torch_threads": torch.get_num_threads(),
            "cpu_count": os.cpu_count()}


def _cpu_model() -> str | None:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        return None
    return None
