"""Random seeds a user may give: integers from 0 to 2**63 - 1, or None for a random draw."""
from __future__ import annotations

import numpy as np

from t2g_core.errors import InputError

SEED_BITS = 63
MAX_SEED = 2**SEED_BITS  # torch generators take seeds below it; numpy's any non-negative one


def check_seed(seed: object) -> int | None:
    """``seed`` as an int in [0, 2**63), or None (a random draw); InputError for anything else."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < MAX_SEED:
        raise InputError(f"seed must be an integer from 0 to 2**{SEED_BITS} - 1, or None for a random one; "
                         f"got {seed!r}")
    return int(seed)
