"""Pictures and 3-D files of a GraspSet: the object cloud coloured by part, the top grasps."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from t2g_core.grasp_set import GraspSet
from t2g_core.gripper import GripperConfig, gripper_mesh
from t2g_core.viz import palette
from t2g_core.viz.export import export_glb
from t2g_core.viz.grid import render_grid
from t2g_core.viz.scene import Scene


def _cloud(gs: GraspSet) -> list[tuple[np.ndarray, np.ndarray]]:
    if gs.points is None:
        return []
    labels = gs.point_labels if gs.point_labels is not None else np.zeros(len(gs.points), np.int64)
    return [(gs.points, palette.part_colours(labels))]


GRIPPER_RGBA = (0.15, 0.45, 0.95, 0.75)


def _grippers(gs: GraspSet, rank: int) -> list:
    """The valid gripper grasp of ``rank`` as a mesh spec (none when it has none)."""
    grip = gs.gripper
    if grip is None or not grip.valid[rank]:
        return []
    verts, faces = gripper_mesh(grip.poses[rank], float(grip.widths[rank]), grip.config or GripperConfig())
    return [(verts, faces, GRIPPER_RGBA)]


def render_grasps(gs: GraspSet, out_path: str | Path, *, top: int = 4, cell: int = 320, view: str = "iso",
                  gripper: bool = False) -> Path:
    """PNG: the object cloud coloured by part, then the ``top`` grasps (best first) on it.

    Hands are coloured by rank (green best); each cell names the part the hand
    touches most and its penetration depth. ``gripper``: also draw each grasp's valid
    parallel-jaw gripper grasp (blue boxes) and name its status and width.
    """
    n = max(1, min(top, len(gs)))
    colours = palette.rank_colours(max(n, 2))
    cloud = _cloud(gs)
    cells = [Scene(points=cloud, title="object parts")]
    for r in range(n):
        sc = gs.scores
        title = (f"#{r}: on {sc['contact_part'][r]}, pen {float(sc['penetration_cm'][r]):.2f} cm"
                 if "contact_part" in sc and "penetration_cm" in sc else f"#{r}")
        meshes = [(gs.vertices[r], gs.faces, colours[r])]
        if gripper and gs.gripper is not None:
            meshes += _grippers(gs, r)
            grip = gs.gripper
            jaws = f"jaws {100 * float(grip.widths[r]):.1f} cm" if grip.valid[r] else f"jaws: {grip.status[r]}"
            title = f"#{r}: hand on {sc['contact_part'][r]}, {jaws}" if "contact_part" in sc else f"#{r}: {jaws}"
        cells.append(Scene(meshes=meshes, points=cloud, title=title))
    legend = ", ".join(f"{name} = {palette.colour_name(i)}" for i, name in enumerate(gs.point_part_names))
    title = f"{gs.prompt!r} -> {gs.part} of the {gs.category or 'object'}   ({legend})"
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    return render_grid([cells], out, cell_size=(cell, cell), view=view, title=title)


def export_grasps_glb(gs: GraspSet, out_path: str | Path, *, top: int = 4, gripper: bool = False) -> Path:
    """GLB with the object cloud and the ``top`` hands (rank colours), in the input frame; with
    ``gripper`` also their valid gripper grasps; nodes ``grasp_<rank>`` and ``gripper_<rank>``, the
    result JSON's ranks (from 0)."""
    n = max(1, min(top, len(gs)))
    colours = palette.rank_colours(max(n, 2))
    meshes = [(gs.vertices[r], gs.faces, colours[r]) for r in range(n)]
    names = [f"grasp_{r}" for r in range(n)]
    if gripper:
        for r in range(n):
            extra = _grippers(gs, r)
            meshes += extra
            names += [f"gripper_{r}"] * len(extra)
    return export_glb(meshes, out_path, points=_cloud(gs) or None, names=names)
