"""``HandModel``: one differentiable interface over every hand (open hand, MANO).

Skinning is smplx's MANO layer (not reimplemented); this module adds the
fingertips, the closed skin, vertex regions, anatomical joint limits,
self-collision proxies and named poses. Units: metres; pose: MANO's 48-d
axis-angle (see ``base.py``).
"""
from __future__ import annotations

import contextlib
import io

import numpy as np
import smplx
import torch
import trimesh
from smplx.utils import Struct

from t2g_core.errors import InputError
from t2g_core.hand import collision, limits
from t2g_core.hand.assets import HandArrays
from t2g_core.hand.base import FINGERS, NUM_BETAS, NUM_POSE, CollisionProxies, HandOutput


class HandModel(torch.nn.Module):
    """A right hand on MANO's joint tree; batched, differentiable, on any device.

    ``forward(pose (B, 48), betas (B, 10), transl (B, 3)) -> HandOutput`` with
    vertices (B, V, 3) and joints (B, 21, 3) in metres: the 16 MANO joints
    then the fingertips (thumb, index, middle, ring, little). The module has
    no parameters, only buffers, so ``.to(device)`` moves everything.
    """

    def __init__(self, arrays: HandArrays) -> None:
        super().__init__()
        self.name = arrays.name
        with contextlib.redirect_stdout(io.StringIO()):  # smplx prints a note on 10 betas
            self.layer = smplx.MANO(
                model_path=arrays.name, data_struct=Struct(**arrays.model), is_rhand=True,
                use_pca=False, flat_hand_mean=True, num_betas=NUM_BETAS,
                create_global_orient=False, create_hand_pose=False, create_betas=False,
                create_transl=False, create_body_pose=False,
            )
        self.register_buffer("faces", torch.as_tensor(arrays.faces, dtype=torch.long))
        self.register_buffer("tip_anchor_ids", torch.as_tensor(arrays.tip_anchor_ids))
        self.register_buffer("palm_vertex_ids", torch.as_tensor(arrays.palm_ids))
        for name in FINGERS:
            self.register_buffer(f"_tips_{name}", torch.as_tensor(arrays.tip_ids[name]))
            self.register_buffer(f"_finger_{name}", torch.as_tensor(arrays.finger_ids[name]))

        v = arrays.model["v_template"]
        rest_joints = arrays.model["J_regressor"] @ v
        rest_tips = v[arrays.tip_anchor_ids]
        self.register_buffer("rest_joints", torch.as_tensor(rest_joints, dtype=torch.float32))
        frames = limits.anatomical_frames(rest_joints, rest_tips)
        lower, upper = limits.joint_limits()
        self.register_buffer("frames", torch.as_tensor(frames, dtype=torch.float32))
        self.register_buffer("limit_lower", torch.as_tensor(lower, dtype=torch.float32))
        self.register_buffer("limit_upper", torch.as_tensor(upper, dtype=torch.float32))

        skin = trimesh.Trimesh(v, arrays.faces, process=False)
        layout = collision.proxy_layout(np.concatenate([rest_joints, rest_tips]), skin)
        self.register_buffer("proxy_start", torch.as_tensor(layout.start))
        self.register_buffer("proxy_end", torch.as_tensor(layout.end))
        self.register_buffer("proxy_fraction", torch.as_tensor(layout.fraction, dtype=torch.float32))
        self.register_buffer("proxy_radius", torch.as_tensor(layout.radius, dtype=torch.float32))
        self.register_buffer("proxy_segment", torch.as_tensor(layout.segment))
        self.register_buffer("proxy_pairs", torch.as_tensor(layout.pairs))
        self._named: dict[str, torch.Tensor] = {}

    # ------------------------------------------------------------------ mesh facts
    @property
    def faces_np(self) -> np.ndarray:
        """(F, 3) int64 faces of the closed skin, outward oriented."""
        return self.faces.cpu().numpy()

    @property
    def num_vertices(self) -> int:
        return int(self.layer.v_template.shape[0])

    @property
    def tip_vertex_ids(self) -> dict[str, torch.Tensor]:
        """Per finger (FINGERS order), the vertices of its distal pad and tip."""
        return {n: getattr(self, f"_tips_{n}") for n in FINGERS}

    @property
    def finger_vertex_ids(self) -> dict[str, torch.Tensor]:
        """Per finger, all vertices of its phalanges."""
        return {n: getattr(self, f"_finger_{n}") for n in FINGERS}

    # ------------------------------------------------------------------ forward
    def forward(self, pose: torch.Tensor, betas: torch.Tensor | None = None,
                transl: torch.Tensor | None = None) -> HandOutput:
        """Posed hand: pose (B, 48) axis-angle rad, betas (B, 10), transl (B, 3) m; None = zeros."""
        dtype = self.layer.v_template.dtype
        pose = _batch(pose, NUM_POSE, "pose").to(dtype)
        b = pose.shape[0]
        betas = pose.new_zeros(b, NUM_BETAS) if betas is None else _batch(betas, NUM_BETAS, "betas", b)
        transl = pose.new_zeros(b, 3) if transl is None else _batch(transl, 3, "transl", b)
        out = self.layer(betas=betas.to(dtype), global_orient=pose[:, :3], hand_pose=pose[:, 3:],
                         transl=transl.to(dtype))
        tips = out.vertices[:, self.tip_anchor_ids]
        return HandOutput(vertices=out.vertices, joints=torch.cat([out.joints, tips], dim=1))

    def rest_root_joint(self, betas: torch.Tensor) -> torch.Tensor:
        """(B, 3) m: the root joint for ``betas`` (B, 10) at zero pose and zero transl, in the
        model's dtype. MANO turns the hand about this point, so rotating a grasp needs it
        (``geometry.views.rotate_grasps``). It is linear in the betas (the regressor's root row
        applied to the shaped template), so no skinning is run."""
        reg = self.layer.J_regressor[0]                                        # (V,)
        dirs = torch.einsum("v,vck->ck", reg, self.layer.shapedirs)            # (3, 10)
        return reg @ self.layer.v_template + _batch(betas, NUM_BETAS, "betas").to(dirs.dtype) @ dirs.T

    # ------------------------------------------------------------------ anatomy
    def pose_to_anatomical(self, pose: torch.Tensor) -> torch.Tensor:
        """(B, 15, 3) (twist, spread, bend) radians of joints 1..15 (frames: ``limits.py``)."""
        return limits.pose_to_anatomical(pose, self.frames)

    def anatomical_to_pose(self, angles: torch.Tensor,
                           global_orient: torch.Tensor | None = None) -> torch.Tensor:
        """(B, 48) pose from (B, 15, 3) anatomical angles (radians) and global_orient (B, 3)."""
        return limits.anatomical_to_pose(angles, self.frames, global_orient)

    def limit_loss(self, pose: torch.Tensor) -> torch.Tensor:
        """(B,) squared hinge (rad^2) on anatomical angles beyond the joint limits; 0 inside."""
        return limits.limit_loss(pose, self.frames, self.limit_lower, self.limit_upper)

    def clamp_pose(self, pose: torch.Tensor) -> torch.Tensor:
        """(B, 48) pose with every anatomical angle clamped into the joint limits."""
        return limits.clamp_pose(pose, self.frames, self.limit_lower, self.limit_upper)

    # ------------------------------------------------------------------ collisions
    def collision_proxies(self, output: HandOutput) -> CollisionProxies:
        """Spheres along the digit bones of a posed hand (``collision.py``)."""
        return collision.collision_proxies(
            output.joints, self.proxy_start, self.proxy_end, self.proxy_fraction,
            self.proxy_radius, self.proxy_segment, self.proxy_pairs)

    def self_collision_loss(self, output: HandOutput) -> torch.Tensor:
        """(B,) summed squared overlap (m^2) of sphere proxies on non-adjacent bones."""
        return collision.self_collision_loss(self.collision_proxies(output))

    # ------------------------------------------------------------------ poses
    def named_pose(self, name: str) -> torch.Tensor:
        """(48,) pose "flat", "fist" or "pinch" for this hand, on the model's device."""
        from t2g_core.hand.poses import make_named_pose

        if name not in self._named:
            self._named[name] = make_named_pose(self, name).detach()
        return self._named[name].to(self.frames.device).clone()


def _batch(x: torch.Tensor, width: int, what: str, batch: int | None = None) -> torch.Tensor:
    if not torch.is_tensor(x):
        raise InputError(f"{what} must be a torch tensor of shape (B, {width})")
    if x.ndim == 1:
        x = x[None]
    if x.ndim != 2 or x.shape[1] != width or (batch is not None and x.shape[0] != batch):
        want = f"({batch if batch is not None else 'B'}, {width})"
        raise InputError(f"{what} has shape {tuple(x.shape)}, expected {want}")
    return x
