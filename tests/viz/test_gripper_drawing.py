"""``--gripper`` pictures: the gripper boxes appear in the PNG and as GLB nodes, only for valid grasps."""
import numpy as np
import trimesh
from PIL import Image

from t2g_core.grasp_set import GraspSet
from t2g_core.gripper import GripperGrasps, gripper_mesh
from t2g_core.viz.grasps import export_grasps_glb, render_grasps


def _grasps(valid: bool) -> GraspSet:
    hand = trimesh.creation.icosphere(1, 0.01)
    cloud = np.asarray(trimesh.creation.box((0.04, 0.04, 0.04)).sample(500, seed=0))
    pose = np.eye(4)
    pose[:3, 3] = [0.0, 0.0, 0.0]
    n = 2
    return GraspSet(
        pose=np.zeros((n, 48)), betas=np.zeros((n, 10)), transl=np.zeros((n, 3)), fingers=np.ones((n, 5), np.int8),
        vertices=np.repeat(np.asarray(hand.vertices)[None] + [0.0, 0.0, -0.06], n, axis=0),
        faces=np.asarray(hand.faces), joints=np.zeros((n, 21, 3)),
        scores={"contact_part": np.array(["body"] * n, dtype=object), "penetration_cm": np.zeros(n)},
        prompt="grasp the body", part="body", points=cloud, point_labels=np.zeros(len(cloud), np.int64),
        point_part_names=("body",),
        gripper=GripperGrasps(np.repeat(pose[None], n, axis=0), np.full(n, 0.045), np.array([valid, False]),
                              np.array(["ok" if valid else "collision", "collision"], dtype=object),
                              np.ones(n, bool)),
    )


def _blue(path) -> int:
    img = np.asarray(Image.open(path).convert("RGB")).astype(int)
    return int(((img[..., 2] - img[..., 0] > 80) & (img[..., 2] > 150)).sum())


def test_png_draws_the_gripper_only_when_asked_and_valid(tmp_path, monkeypatch):
    monkeypatch.setenv("T2G_RENDER", "matplotlib")
    gs = _grasps(valid=True)
    plain = render_grasps(gs, tmp_path / "plain.png", top=1, cell=160)
    drawn = render_grasps(gs, tmp_path / "gripper.png", top=1, cell=160, gripper=True)
    invalid = render_grasps(_grasps(valid=False), tmp_path / "invalid.png", top=1, cell=160, gripper=True)
    assert _blue(drawn) > 50 + _blue(plain)
    assert _blue(invalid) < 50 + _blue(plain)


def test_glb_has_a_gripper_node_per_valid_grasp(tmp_path):
    out = export_grasps_glb(_grasps(valid=True), tmp_path / "g.glb", top=2, gripper=True)
    scene = trimesh.load(out, force="scene")
    names = set(scene.geometry)
    # named by the JSON's ranks (from 0)
    assert "gripper_0" in names and "gripper_1" not in names and {"grasp_0", "grasp_1"} <= names
    verts, faces = gripper_mesh(np.eye(4), 0.045)
    assert len(scene.geometry["gripper_0"].vertices) == len(verts) and faces.shape == (36, 3)
