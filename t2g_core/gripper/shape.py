"""The drawn gripper: its three boxes at a grasp width, for markers and pictures (metres)."""
from __future__ import annotations

import numpy as np

from t2g_core.gripper.config import GripperConfig

def gripper_parts(width: float, config: GripperConfig = GripperConfig()) -> list[tuple[np.ndarray, np.ndarray]]:
    """(centre (3,), size (3,)) in the grasp frame of the -x finger, the +x finger (pads ``width``
    apart) and the palm, in that order (the gripper closed at the grasp, not the swept
    volume of the collision check)."""
    t, depth = config.finger_thickness, config.finger_depth
    finger_z = config.tip_z - 0.5 * depth
    side = 0.5 * float(width) + 0.5 * t
    finger = np.array([t, config.finger_width, depth])
    palm = np.asarray(config.palm_size, dtype=np.float64)
    return [(np.array([-side, 0.0, finger_z]), finger), (np.array([side, 0.0, finger_z]), finger),
            (np.array([0.0, 0.0, -config.palm_offset - 0.5 * palm[2]]), palm)]


def gripper_mesh(pose: np.ndarray, width: float, config: GripperConfig = GripperConfig()
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The three boxes of ``gripper_parts`` as one triangle mesh at a grasp frame (4, 4): vertices
    (24, 3) m in the frame the pose is given in, faces (36, 3) outward."""
    import trimesh

    verts, faces = [], []
    for k, (centre, size) in enumerate(gripper_parts(width, config)):
        box = trimesh.creation.box(extents=size)
        verts.append(box.vertices + centre)
        faces.append(box.faces + 8 * k)
    local = np.concatenate(verts)
    pose = np.asarray(pose, dtype=np.float64)
    return local @ pose[:3, :3].T + pose[:3, 3], np.concatenate(faces).astype(np.int64)
