"""Grasp types: pre-shapes in the synergy space and the contacts each type needs.

After the grasp taxonomy of Feix et al. (large/small-diameter power wrap, tip
pinch, tripod, lateral, hook, disk). A pre-shape is a hand posture in the
17-d synergy space of :mod:`t2g_core.data.grasps.synergy` (radians; a
positive finger spread turns towards the little finger); the
optimiser starts there and the pose prior pulls fingers that touch nothing
back towards it.

Contact groups name the hand regions that must touch the part:
``tip:<finger>`` (the pad of a fingertip), ``inner:<finger>`` (the palmar side
of the whole finger), ``side:index`` (the thumb-facing side of the index
middle phalanx) and ``palm``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2g_core.data.grasps.synergy import FOUR

PRECISION_PRESS = 0.003


@dataclass(frozen=True)
class GraspType:
    """One grasp type.

    name: key stored in the dataset (``g_type``).
    preshape: dict of synergy parameter -> radians (missing ones are 0).
    contacts: contact groups (see the module doc) the optimiser pulls onto the part.
    fingers: fingers that take part (the others relax to the pre-shape).
    min_fingers: how many of ``fingers`` must touch the object for the grasp to be kept.
    opposition: holds by opposing contacts (force-closure energy and the
    contact-balance filter apply); a hook only hangs.
    press: how far (m) the optimiser presses the contacts into the surface;
    fingertip grasps hold a 1 kg test object only with firmer contacts.
    start_curl: share of the pre-shape's bends the hand starts with (0: flat,
    so the palm reaches the part first; a hook must start curled).
    palm: the palm must touch the part too (power grasps wrap fingers and palm around it).
    Every opposition type with the thumb needs the thumb and another finger to touch.
    """

    name: str
    preshape: dict[str, float]
    contacts: tuple[str, ...]
    fingers: tuple[str, ...]
    min_fingers: int
    opposition: bool = True
    press: float = 0.0015
    start_curl: float = 0.0
    palm: bool = False


def _fingers(mcp: float | tuple[float, ...], pip: float | tuple[float, ...],
             spread: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)) -> dict[str, float]:
    mcp = (mcp,) * 4 if np.isscalar(mcp) else mcp
    pip = (pip,) * 4 if np.isscalar(pip) else pip
    out: dict[str, float] = {}
    for f, m, p, s in zip(FOUR, mcp, pip, spread):
        out.update({f"{f}_mcp": m, f"{f}_pip": p, f"{f}_spread": s})
    return out


def _thumb(twist: float, spread: float, cmc: float, mcp: float, ip: float) -> dict[str, float]:
    return {"thumb_twist": twist, "thumb_spread": spread, "thumb_cmc": cmc, "thumb_mcp": mcp, "thumb_ip": ip}


GRASP_TYPES: dict[str, GraspType] = {
    t.name: t
    for t in (
        GraspType(
            "power_large",
            {**_fingers(0.55, 0.5, (-0.12, 0.0, 0.1, 0.2)), **_thumb(0.5, 0.5, 0.4, 0.2, 0.2)},
            ("tip:thumb", "tip:index", "tip:middle", "tip:ring", "inner:index", "inner:middle", "palm"),
            ("thumb",) + FOUR, 3, palm=True,
        ),
        GraspType(
            "power_small",
            {**_fingers(0.8, 0.95, (-0.05, 0.0, 0.05, 0.1)), **_thumb(0.5, 0.4, 0.6, 0.35, 0.35)},
            ("tip:thumb", "tip:index", "tip:middle", "tip:ring", "inner:index", "inner:middle",
             "inner:ring", "palm"),
            ("thumb",) + FOUR, 3, start_curl=0.4, palm=True,
        ),
        GraspType(
            "pinch",
            {**_fingers((0.55, 0.8, 0.9, 1.0), (0.45, 1.0, 1.1, 1.2)), **_thumb(0.52, 0.52, 0.35, 0.35, 0.3)},
            ("tip:thumb", "tip:index"),
            ("thumb", "index"), 2, press=PRECISION_PRESS,
        ),
        GraspType(
            "tripod",
            {**_fingers((0.55, 0.55, 0.9, 1.0), (0.45, 0.45, 1.1, 1.2), (-0.1, 0.05, 0.0, 0.0)),
             **_thumb(0.52, 0.52, 0.4, 0.35, 0.3)},
            ("tip:thumb", "tip:index", "tip:middle"),
            ("thumb", "index", "middle"), 3, press=PRECISION_PRESS,
        ),
        GraspType(
            "lateral",
            {**_fingers(0.9, 1.3), **_thumb(0.1, 0.1, 0.1, 0.2, 0.15)},
            ("tip:thumb", "side:index"),
            ("thumb", "index"), 1, press=PRECISION_PRESS,
        ),
        GraspType(
            "hook",
            {**_fingers(0.25, 1.25), **_thumb(0.0, 0.0, 0.1, 0.1, 0.1)},
            ("inner:index", "inner:middle", "inner:ring"),
            FOUR, 2, opposition=False, start_curl=0.8,
        ),
        GraspType(
            "disk",
            {**_fingers(0.55, 0.45, (-0.3, -0.08, 0.15, 0.35)), **_thumb(0.5, 0.6, 0.3, 0.25, 0.25)},
            ("tip:thumb", "tip:index", "tip:middle", "tip:ring"),
            ("thumb",) + FOUR, 3, press=PRECISION_PRESS,
        ),
    )
}
