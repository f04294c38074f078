"""How training views are drawn (``ViewOptions``): torch-free, so the CLI can show the defaults cheaply.

``t2g_core.data.dataset`` draws the views; ``t2g train``'s flags default to these values.
"""
from __future__ import annotations

from dataclasses import dataclass

from t2g_core.errors import InputError

MODEL_POINTS = 2048
TEXT_STYLES = ("template", "personalised", "mixed")


@dataclass
class ViewOptions:
    """How training views are drawn; the defaults are ``t2g train``'s.

    partial_prob: share of single-view partial clouds (the rest are whole clouds).
    text_style: 'template', 'personalised' (train phrasings only) or 'mixed'
    (personalised with probability ``personalised_ratio``). prompt_pool: how many
    train phrasings per (category, part) personalised prompts draw from (a fixed
    set, so the text encoder's cache holds them all; 0 = any of them). text_augment:
    share of prompts replaced by one of their rewrites (``t2g_core.text.augment``:
    a generic object noun, a clause that names no part).

    Partial views only (artefacts off by default; ``DEPTH_CAMERA`` holds typical values):
    rest_pose_prob: share shown lying in a stable resting pose on a table, seen
    from 15-75 degrees above it, the points within 2 mm of the table hidden.
    density_jitter: 0-1, how unevenly the camera samples the surface
    (``views.uneven_density_mask``). holes: up to this many small holes of
    3-8 mm radius. patch_prob: chance of one missing patch of 1.5-3.5 cm radius.
    depth_noise: std (m) of the depth error at 0.5 m range, growing with range squared.
    hpr_exponent: the flipping radius exponent of hidden point removal
    (``views.hidden_point_removal``): larger keeps more of the truly visible
    points, thin parts above all, and lets more hidden ones through
    (``scripts/bench_view_visibility.py`` measures both).
    """

    num_points: int = MODEL_POINTS
    rotate: bool = True
    partial_prob: float = 0.25
    text_style: str = "mixed"
    personalised_ratio: float = 0.5
    prompt_pool: int = 128
    text_augment: float = 0.0
    rest_pose_prob: float = 0.0
    density_jitter: float = 0.0
    holes: int = 0
    patch_prob: float = 0.0
    depth_noise: float = 0.0
    hpr_exponent: float = 1.5

    def __post_init__(self):
        if self.text_style not in TEXT_STYLES:
            raise InputError(f"unknown text style {self.text_style!r}; choose one of {', '.join(TEXT_STYLES)}")
        shares = {k: getattr(self, k) for k in ("partial_prob", "personalised_ratio", "text_augment",
                                                "rest_pose_prob", "density_jitter", "patch_prob")}
        bad = [k for k, v in shares.items() if not 0.0 <= v <= 1.0]
        if bad:
            raise InputError(f"{', '.join(bad)} must lie in [0, 1]")
        if self.num_points < 1 or self.prompt_pool < 0:
            raise InputError("num_points must be positive and prompt_pool >= 0")
        if self.holes < 0 or not 0.0 <= self.depth_noise <= 0.02:
            raise InputError("holes must be >= 0 and depth_noise (m) within 0..0.02")
        if not 0.5 <= self.hpr_exponent <= 3.5:
            raise InputError("hpr_exponent must lie in 0.5..3.5")


# Depth-camera artefacts like a tabletop RGB-D camera's (RealSense / Kinect class at 0.4-1 m).
DEPTH_CAMERA = {"rest_pose_prob": 0.5, "density_jitter": 0.6, "holes": 4, "patch_prob": 0.3, "depth_noise": 0.001,
                "hpr_exponent": 2.2}
HOLE_RADIUS = (0.003, 0.008)  # m
PATCH_RADIUS = (0.015, 0.035)  # m
TABLE_CLEARANCE = 0.002  # m
MIN_KEPT = 0.3  # artefacts never leave fewer than this share of the visible points
