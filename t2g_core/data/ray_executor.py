"""Run ``t2g data build`` jobs on a Ray cluster (``--executor ray``), for builds that outgrow one machine.

Ray is an optional extra (``pip install text2grasp_ros[ray]``). Each Ray
task builds one object with one torch thread, exactly as a local worker
does, and hands its shard back to the driver, which writes it: so the
dataset folder needs to exist only where ``t2g data build`` runs, and the
shards are identical to a local build's for the same seed. With no
``address`` Ray starts a local instance with ``workers`` CPUs; with one
(``auto``, ``ray://host:10001``) it joins that cluster, whose nodes need
this package installed (and the MANO file at the same path, for
``--hand mano``).
"""
from __future__ import annotations

from typing import Callable

from t2g_core.errors import InputError

_KITS: dict = {}  # per Ray worker process: (hand, mano_path) -> HandKit


def _build_remote(job, preset, seed: int, key: str, hand: str, mano_path: str | None):
    import torch

    from t2g_core.data.object_shard import build_object
    from t2g_core.data.grasps.scene import hand_kit
    from t2g_core.hand import load_hand

    torch.set_num_threads(1)  # the local workers' arithmetic: identical shards
    kit = _KITS.get((hand, mano_path))
    if kit is None:
        kit = _KITS[(hand, mano_path)] = hand_kit(load_hand(hand, mano_path=mano_path))
    return build_object(kit, job, preset, seed, key)


def run_on_ray(todo: list, preset, seed: int, key: str, hand: str, mano_path: str | None, workers: int,
               address: str | None, done: Callable) -> None:
    """Build the objects of ``todo`` as Ray tasks; ``done(shard)`` runs on the driver for each,
    in completion order. An interrupt cancels the tasks still pending (finished shards stay)."""
    try:
        import ray
    except ImportError:
        raise InputError("--executor ray needs Ray: pip install 'text2grasp_ros[ray]' (or ray>=2.9)") from None
    started = not ray.is_initialized()
    if started:
        kwargs = {"address": address} if address else {"num_cpus": max(1, workers)}
        ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
    task = ray.remote(num_cpus=1, max_retries=2)(_build_remote)
    pending = [task.remote(job, preset, seed, key, hand, mano_path) for job in todo]
    try:
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            done(ray.get(ready[0]))
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()
