"""The synthesiser's pieces: synergy map, subset hand, part shapes, approaches, npz files."""
from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh
from smplx.lbs import batch_rodrigues

from t2g_core.data.grasps.approach import CONE_DEG, frame_rotations, palm_frames, sample_approaches
from t2g_core.data.grasps.optimise import HandState, mano_parameters, pose_world
from t2g_core.data.grasps.part_shape import part_shape, suitable_types
from t2g_core.data.grasps.scene import hand_kit
from t2g_core.data.grasps.synergy import DIP_COUPLING, PARAMS, synergy_to_angles, synergy_vector
from t2g_core.domain.npz_io import load_npz, save_npz
from t2g_core.hand.base import DIGIT_JOINTS


@pytest.fixture(scope="module")
def kit(hand):
    return hand_kit(hand)


def test_synergy_couples_dip_to_pip_and_respects_limits(kit):
    a = synergy_to_angles(synergy_vector({"index_pip": 0.9, "middle_mcp": 0.4, "thumb_twist": 0.2})[None])[0]
    mcp, pip, dip = (j - 1 for j in DIGIT_JOINTS["index"])
    assert a[pip, 2] == pytest.approx(0.9) and a[dip, 2] == pytest.approx(DIP_COUPLING * 0.9)
    assert a[DIGIT_JOINTS["middle"][0] - 1, 2] == pytest.approx(0.4)
    assert a[DIGIT_JOINTS["thumb"][0] - 1, 0] == pytest.approx(0.2)
    assert a[:, 0].abs().sum() == pytest.approx(0.2)  # only the thumb CMC twists
    assert len(PARAMS) == 17 and bool((kit.q_lower < kit.q_upper).all())


def test_subset_hand_and_parameters_reproduce_the_full_hand(kit):
    g = torch.Generator().manual_seed(0)
    b = 4
    q = torch.rand(b, 17, generator=g) * 0.6
    betas = torch.randn(b, 10, generator=g) * 0.5
    rot = batch_rodrigues(torch.randn(b, 3, generator=g))
    centre, position = torch.randn(b, 3, generator=g) * 0.05, torch.randn(b, 3, generator=g) * 0.1
    world = pose_world(kit, q, betas, rot, centre, position)
    pose, transl = mano_parameters(kit, HandState(rot, centre, position, q, betas))
    full = kit.hand(pose, betas, transl)
    assert torch.allclose(full.vertices[:, torch.as_tensor(kit.subset.ids)], world.vertices, atol=1e-5)
    assert torch.allclose(full.joints, world.joints, atol=1e-5)


def test_part_shapes_pick_grasp_types_by_size():
    def shape(mesh):
        n = 6000
        pts = np.asarray(mesh.sample(n, seed=1))
        return part_shape(pts, pts, float(np.sqrt(mesh.area / n)))

    rod = shape(trimesh.creation.cylinder(radius=0.015, height=0.12))
    assert abs(rod.axis[2]) > 0.99 and not rod.loop and "power_small" in suitable_types(rod)
    ring = shape(trimesh.creation.torus(major_radius=0.03, minor_radius=0.005))
    assert ring.loop and "hook" in suitable_types(ring)
    plate = shape(trimesh.creation.box((0.10, 0.03, 0.004)))
    assert not plate.loop and set(suitable_types(plate)) == {"pinch", "lateral"}
    vee = trimesh.util.concatenate([trimesh.creation.box((0.10, 0.01, 0.004)).apply_transform(
        trimesh.transformations.rotation_matrix(a, [0, 0, 1])) for a in (0.3, -0.3)])
    assert not shape(vee).loop  # open blades leave no hole
    body = shape(trimesh.creation.cylinder(radius=0.035, height=0.09))
    assert set(suitable_types(body)) == {"power_large"} and abs(body.axis[2]) > 0.99


def test_approaches_face_the_part_with_a_clear_line_of_sight():
    rng = np.random.default_rng(1)
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.05)
    pts, face = trimesh.sample.sample_surface(mesh, 500, seed=2)
    normals = mesh.face_normals[face]
    targets, dirs = sample_approaches(mesh, pts, normals, 64, rng)
    _, _, tri = trimesh.proximity.closest_point(mesh, targets)
    assert np.all(np.sum(dirs * mesh.face_normals[tri], axis=1) >= np.cos(np.radians(CONE_DEG)) - 1e-6)
    assert not np.asarray(mesh.ray.intersects_any(targets + 1e-3 * dirs, dirs)).any()
    palm, fingers = palm_frames(dirs, rng)
    assert np.allclose(np.sum(palm * fingers, axis=1), 0, atol=1e-9) and np.allclose(palm, -dirs)
    rot = frame_rotations(np.array([0, -1.0, 0]), np.array([-1.0, 0, 0]), palm, fingers)
    assert np.allclose(rot @ np.array([0, -1.0, 0]), palm, atol=1e-9)


def test_npz_files_are_byte_reproducible_and_refuse_pickles(tmp_path):
    arrays = {"a": np.arange(5, dtype=np.int8), "b": np.array(["x", "yz"])}
    save_npz(tmp_path / "one.npz", arrays)
    save_npz(tmp_path / "two.npz", arrays)
    assert (tmp_path / "one.npz").read_bytes() == (tmp_path / "two.npz").read_bytes()
    back = load_npz(tmp_path / "one.npz")
    assert np.array_equal(back["a"], arrays["a"]) and list(back["b"]) == ["x", "yz"]
    with pytest.raises(ValueError):
        save_npz(tmp_path / "bad.npz", {"o": np.array([{"k": 1}], dtype=object)})


def test_the_energy_keeps_the_back_of_the_hand_off_the_object(kit):
    """The dorsal term: a flat hand lying on a box with its back costs more than with its palm."""
    from t2g_core.data.grasps.energy import EnergyWeights, grasp_energy
    from t2g_core.data.grasps.init import batch_spec
    from t2g_core.data.grasps.scene import object_scene
    from t2g_core.data.grasps.types import GRASP_TYPES
    from t2g_core.geometry.part_mesh import PartMesh
    from t2g_core.geometry.sampling import sample_surface
    from t2g_core.hand.regions import palm_normal

    assert not kit.palmar[kit.subset.ids.numpy()[kit.dorsal_rows.numpy()]].any()
    assert 0 < len(kit.dorsal_rows) < len(kit.subset.ids)
    box = trimesh.creation.box((0.3, 0.3, 0.05))
    mesh = PartMesh(box.vertices, box.faces, np.zeros(len(box.faces), np.int64), ("body",), "box")
    surf = sample_surface(mesh, 4096, seed=0)
    scene = object_scene(mesh, surf.points, surf.labels, 1, surf.points[:512], resolution=48)
    q = torch.zeros(2, 17)
    betas = torch.zeros(2, 10)
    local = pose_world(kit, q, betas, torch.eye(3).expand(2, 3, 3), torch.zeros(2, 3), torch.zeros(2, 3))
    palm = torch.as_tensor(palm_normal(kit.hand(torch.zeros(1, 48)).joints[0, :16].detach().numpy()),
                           dtype=torch.float32)
    # Turn each hand so its palm faces down (-z) or up (+z), then lay its lowest skin 1 mm above the top.
    rots = []
    for target in (torch.tensor([0.0, 0.0, -1.0]), torch.tensor([0.0, 0.0, 1.0])):
        axis = torch.linalg.cross(palm, target)
        angle = torch.atan2(axis.norm(), palm @ target)
        rots.append(batch_rodrigues((axis / axis.norm() * angle)[None])[0])
    rot = torch.stack(rots)
    centre = local.vertices.mean(1)
    world = pose_world(kit, q, betas, rot, centre, torch.zeros(2, 3))
    lift = 0.025 + 0.001 - world.vertices[..., 2].amin(1)
    world = pose_world(kit, q, betas, rot, centre, torch.stack([torch.zeros(2), torch.zeros(2), lift], 1))
    spec = batch_spec(kit, np.zeros(2, dtype=np.int64), [GRASP_TYPES["power_large"]] * 2)
    terms = grasp_energy(kit, scene, spec, world, q, torch.as_tensor(surf.points[None, :192], dtype=torch.float32).expand(2, -1, -1),
                         torch.zeros(2), EnergyWeights())
    palm_down, back_down = terms["dorsal"].tolist()
    assert back_down > 10 * max(palm_down, 1e-6)
