"""The object's solid as filled voxels, the sampling behind the solid intersection volume."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from t2g_core.geometry.inside import contains

DEFAULT_PITCH_M = 0.005  # the older references; newer ones use 0.001


@dataclass(frozen=True)
class FilledVoxels:
    """A filled voxel grid of an object, in the object's frame.

    occupancy: (I, J, K) bool, True for voxels whose centre lies inside the object;
    origin: (3,) m, centre of voxel (0, 0, 0); pitch: voxel edge, m.
    Voxel (i, j, k) has its centre at ``origin + pitch * (i, j, k)``.
    """

    occupancy: np.ndarray
    origin: np.ndarray
    pitch: float

    def centres_in_box(self, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
        """(N, 3) m: centres of occupied voxels inside the axis-aligned box [lower, upper] (m)."""
        shape = self.occupancy.shape
        start = np.clip(np.ceil((lower - self.origin) / self.pitch), 0, shape).astype(np.int64)
        stop = np.clip(np.floor((upper - self.origin) / self.pitch) + 1, 0, shape).astype(np.int64)
        block = self.occupancy[start[0] : stop[0], start[1] : stop[1], start[2] : stop[2]]
        return self.origin + self.pitch * (np.argwhere(block) + start)


def filled_voxels(mesh: trimesh.Trimesh, pitch_m: float) -> FilledVoxels:
    """Voxelise a watertight mesh (m) at ``pitch_m``, fill it, keep voxels whose centre is inside.

    trimesh's surface voxeliser (centres on multiples of the pitch) marks every
    voxel the surface passes through, so up to half a voxel layer of centres
    lies outside the object; those are dropped (Embree inside test) so that
    the count samples the object's solid without bias. Without the fill only
    a shell would be counted, the known bug of one reference implementation.
    """
    grid = mesh.voxelized(pitch_m).fill()
    occupancy = np.asarray(grid.matrix, dtype=bool).copy()
    cells = np.argwhere(occupancy)
    origin = np.asarray(grid.transform)[:3, 3].copy()
    outside = ~contains(mesh, origin + pitch_m * cells)
    occupancy[tuple(cells[outside].T)] = False
    return FilledVoxels(occupancy, origin, float(pitch_m))
