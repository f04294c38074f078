"""The parallel-jaw gripper's geometry and grasp margins (metres), Franka-Hand-like by default."""
from __future__ import annotations

from dataclasses import asdict, dataclass, fields

import numpy as np

from t2g_core.errors import InputError


@dataclass(frozen=True)
class GripperConfig:
    """A two-finger gripper in its grasp frame (x closing, z approach; origin between the finger contacts).

    max_width: widest opening between the finger pads. finger_depth: length of each finger along z,
    from the palm face to the tip. finger_width: finger extent along y. finger_thickness: finger
    extent along x. palm_offset: distance along -z from the grasp centre to the palm face (the tips
    reach ``finger_depth - palm_offset`` past the centre). palm_size: the palm box (x, y, z).
    width_margin: added to the contact distance to give the grasp width. clearance: per side, how
    much wider than the grasp the fingers open before closing (capped at max_width).
    approach_distance: how far back along -z the palm travels in the swept-volume check.
    contact_distance: a fingertip this close to the cloud counts as in contact.
    force_n: the force each finger closes with in the simulation check; friction: of the finger pads.
    lever_fallback: a grasp from the hand's own frame whose closing line passes farther than this
    from the cloud's centroid gives way to the first working part-normal one, when that one's
    passes at most half as far.
    min_part_confidence: with the segmenter's part probabilities, a candidate counts as on the
    part only where their mean around its centre (``convert.closing_confidence``) is at least this
    (0: the nearest point's label decides alone), so a centre on the part's doubtful edge tries the
    next candidate instead of being returned as ``ok``.
    rotations_deg, tilts_deg, depths: the candidates tried when the hand's own frame does not fit
    (turned about the approach axis; approach tilted about the closing axis; degrees; moved
    along the approach towards the object, m).
    """

    max_width: float = 0.08
    finger_depth: float = 0.054
    finger_width: float = 0.02
    finger_thickness: float = 0.01
    palm_offset: float = 0.045
    palm_size: tuple[float, float, float] = (0.20, 0.06, 0.06)
    width_margin: float = 0.005
    clearance: float = 0.01
    approach_distance: float = 0.05
    contact_distance: float = 0.02
    force_n: float = 70.0
    friction: float = 1.0
    lever_fallback: float = 0.06
    min_part_confidence: float = 0.6
    rotations_deg: tuple[float, ...] = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, -60.0, 75.0, -75.0, 90.0)
    tilts_deg: tuple[float, ...] = (0.0, 25.0, -25.0, 50.0, -50.0)
    depths: tuple[float, ...] = (0.0, 0.01, 0.02)

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            values = value if isinstance(value, tuple) else (value,)
            lowest = -180.0 if f.name.endswith("_deg") else 0.0
            if not values or not all(isinstance(v, (int, float)) and lowest <= v < float("inf") for v in values):
                raise InputError(f"gripper {f.name} must be finite and >= {lowest:g}, got {value!r}")
        if len(self.palm_size) != 3:
            raise InputError(f"gripper palm_size must be (x, y, z) in metres, got {self.palm_size!r}")
        if not 0 < self.palm_offset < self.finger_depth:
            raise InputError(f"gripper palm_offset ({self.palm_offset} m) must lie between 0 and finger_depth "
                             f"({self.finger_depth} m), else the fingers do not reach the grasp centre")
        if self.max_width <= 0 or self.finger_width <= 0 or self.finger_thickness <= 0:
            raise InputError("gripper max_width, finger_width and finger_thickness must be > 0")

    def to_json(self) -> dict:
        """The fields as JSON-native values (tuples as lists), metres and degrees."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}

    @property
    def tip_z(self) -> float:
        """z of the fingertips in the grasp frame (m): how far they reach past the grasp centre."""
        return self.finger_depth - self.palm_offset

    def opening(self, widths) -> np.ndarray:
        """Pre-grasp opening (m) for grasp widths (m): ``clearance`` wider per side, at most max_width."""
        return np.minimum(np.asarray(widths, dtype=np.float64) + 2.0 * self.clearance, self.max_width)
