"""Offscreen OpenGL rendering with pyrender (EGL, works headless on the CPU through Mesa).

``PYOPENGL_PLATFORM`` must be chosen before PyOpenGL is first imported, so the
caller (``render.py``) sets it to ``egl`` when unset before importing this module.
"""
from __future__ import annotations

import numpy as np
import pyrender
import trimesh
from PIL import Image

from t2g_core.viz.camera import Camera
from t2g_core.viz.scene import MeshItem, SceneItems

CREASE_ANGLE = np.radians(35.0)  # edges sharper than this stay sharp under smooth shading
# Mesa's EGL context has no MSAA: render larger and downsample, up to 2x per side
# within a pixel budget (software rasterising costs time per pixel).
SUPERSAMPLE_MAX = 2.0
SUPERSAMPLE_PIXELS = 400_000


def _smooth(item: MeshItem) -> tuple[trimesh.Trimesh, np.ndarray]:
    """Mesh split at creases with per-vertex normals, and the original face index of each of its faces."""
    mesh = trimesh.Trimesh(item.vertices, item.faces, process=False)
    if item.vertex_rgba is not None:
        mesh.visual.vertex_colors = (item.vertex_rgba * 255).round().astype(np.uint8)
    smooth = trimesh.graph.smooth_shade(mesh, angle=CREASE_ANGLE, facet_minarea=None)
    comps = smooth.metadata.get("original_components")
    order = np.hstack(comps).astype(np.int64) if comps else np.arange(len(item.faces))
    return smooth, order


def _linear(rgba: np.ndarray) -> np.ndarray:
    """sRGB colours (..., 4) to the linear ones pyrender's shader expects (it gamma-encodes its output)."""
    out = np.array(rgba, dtype=np.float64)
    out[..., :3] = out[..., :3] ** 2.2
    return out


def _material(rgba: np.ndarray) -> pyrender.MetallicRoughnessMaterial:
    return pyrender.MetallicRoughnessMaterial(
        baseColorFactor=_linear(rgba).tolist(),
        metallicFactor=0.0,
        roughnessFactor=0.65,
        alphaMode="BLEND" if rgba[3] < 1.0 else "OPAQUE",
        doubleSided=True,  # open meshes (a MANO-like wrist) show their inside
    )


def _mesh_node(item: MeshItem) -> pyrender.Mesh | None:
    if len(item.faces) == 0:
        return None
    smooth, order = _smooth(item)
    pos = np.asarray(smooth.vertices, dtype=np.float32)
    nrm = np.asarray(smooth.vertex_normals, dtype=np.float32)
    faces = np.asarray(smooth.faces)
    if item.vertex_rgba is not None:
        colours = _linear(np.asarray(smooth.visual.vertex_colors) / 255.0).astype(np.float32)
        alpha = float(colours[:, 3].min())
        prim = pyrender.Primitive(positions=pos, normals=nrm, color_0=colours, indices=faces,
                                  material=_material(np.array([1.0, 1.0, 1.0, alpha])))
        return pyrender.Mesh([prim])
    # One primitive per distinct face colour keeps part boundaries crisp.
    face_rgba = item.face_rgba[order]
    uniq, inverse = np.unique(face_rgba, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    prims = [pyrender.Primitive(positions=pos, normals=nrm, indices=faces[inverse == k], material=_material(rgba))
             for k, rgba in enumerate(uniq)]
    return pyrender.Mesh(prims)


def _points_node(points: np.ndarray, rgba: np.ndarray, towards_camera: np.ndarray) -> pyrender.Mesh:
    """GL points lit like a surface facing the camera (without normals pyrender's shader lights them at random)."""
    normals = np.broadcast_to(towards_camera.astype(np.float32), points.shape)
    prim = pyrender.Primitive(positions=points.astype(np.float32), normals=normals,
                              color_0=_linear(rgba).astype(np.float32), mode=pyrender.constants.GLTF.POINTS,
                              material=_material(np.ones(4)))
    return pyrender.Mesh([prim])


class GLRenderer:
    """Renders ``SceneItems`` through one reusable offscreen context of a fixed size (w, h) pixels."""

    def __init__(self, size: tuple[int, int]):
        self.size = size
        ss = float(np.clip(np.sqrt(SUPERSAMPLE_PIXELS / (size[0] * size[1])), 1.0, SUPERSAMPLE_MAX))
        self._r = pyrender.OffscreenRenderer(int(round(size[0] * ss)), int(round(size[1] * ss)),
                                             point_size=max(2.0, 3.0 * ss * min(size) / 400))
        self._meshes: tuple[SceneItems | None, list[pyrender.Mesh]] = (None, [])

    def render(self, items: SceneItems, camera: Camera, background: tuple[float, ...]) -> np.ndarray:
        """(h, w, 3) uint8 image of the items seen by ``camera``, lit from the camera."""
        scene = pyrender.Scene(bg_color=list(background), ambient_light=[0.22, 0.22, 0.22])
        if self._meshes[0] is not items:  # the views of one scene share its (smoothed) meshes
            self._meshes = (items, [n for n in map(_mesh_node, items.meshes) if n is not None])
        for node in self._meshes[1]:
            scene.add(node)
        for cloud in items.clouds:
            if len(cloud.points):
                scene.add(_points_node(cloud.points, cloud.rgba, camera.direction))
        cam = pyrender.PerspectiveCamera(yfov=camera.yfov, aspectRatio=camera.aspect, znear=camera.znear,
                                         zfar=camera.zfar)
        scene.add(cam, pose=camera.pose)
        scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=1.7), pose=camera.pose)
        # A weaker key light from the upper left gives the shapes some relief.
        up = trimesh.transformations.rotation_matrix(np.radians(-35.0), camera.pose[:3, 0], camera.pose[:3, 3])
        left = trimesh.transformations.rotation_matrix(np.radians(-30.0), camera.pose[:3, 1], camera.pose[:3, 3])
        scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=0.9), pose=left @ up @ camera.pose)
        colour, _ = self._r.render(scene)
        img = Image.fromarray(np.ascontiguousarray(colour[..., :3]))
        return np.asarray(img.resize(self.size, Image.LANCZOS))

    def close(self) -> None:
        """Free the GL context."""
        self._r.delete()
