import json

import numpy as np
import pytest
import trimesh

from t2g_core.errors import InputError
from t2g_core.geometry.mesh_io import load_mesh, load_points, part_key, save_mesh, sidecar_path, vertex_to_face_labels
from t2g_core.geometry.part_mesh import PartMesh


def _face_centres_by_label(mesh: PartMesh, label: int) -> np.ndarray:
    c = mesh.vertices[mesh.faces].mean(axis=1)[mesh.face_labels == label]
    return c[np.lexsort(c.T)]


@pytest.mark.parametrize("ext", ["ply", "obj", "stl", "glb"])
def test_round_trip_keeps_geometry_and_labels(tmp_path, box_mesh, ext):
    path = save_mesh(box_mesh, tmp_path / f"obj.{ext}")
    assert sidecar_path(path).is_file()
    back = load_mesh(path)
    assert back.part_names == box_mesh.part_names
    assert back.category == "bottle"
    assert back.faces.shape == box_mesh.faces.shape
    assert len(back.vertices) == len(box_mesh.vertices)  # STL/GLB vertices are welded again
    assert back.to_trimesh().is_watertight
    for k in range(2):
        np.testing.assert_allclose(_face_centres_by_label(back, k), _face_centres_by_label(box_mesh, k), atol=1e-6)


@pytest.mark.parametrize("ext", ["ply", "obj", "glb"])
def test_labels_survive_without_sidecar(tmp_path, box_mesh, ext):
    path = save_mesh(box_mesh, tmp_path / f"obj.{ext}")
    sidecar_path(path).unlink()
    back = load_mesh(path)
    assert back.face_labels is not None and len(back.part_names) == 2
    assert np.array_equal(np.bincount(back.face_labels), np.bincount(box_mesh.face_labels)) or \
        np.array_equal(np.bincount(back.face_labels), np.bincount(box_mesh.face_labels)[::-1])
    if ext != "ply":  # groups carry names
        assert set(back.part_names) == {"body", "cap"}


def test_stl_without_sidecar_is_unlabelled(tmp_path, box_mesh):
    path = save_mesh(box_mesh, tmp_path / "a.stl")
    sidecar_path(path).unlink()
    back = load_mesh(path)
    assert back.face_labels is None and back.part_names == ()


def test_ply_vertex_labels_become_face_labels_by_majority(tmp_path):
    box = trimesh.creation.box((0.05, 0.05, 0.05))
    vlab = (box.vertices[:, 2] > 0).astype(np.int32)
    box.vertex_attributes["part"] = vlab
    path = tmp_path / "v.ply"
    path.write_bytes(trimesh.exchange.ply.export_ply(box))
    back = load_mesh(path)
    expected = (np.sum(vlab[box.faces], axis=1) >= 2).astype(np.int64)
    assert np.array_equal(back.face_labels, expected)
    assert back.part_names == ("part_0", "part_1")


def test_obj_affordpose_vertex_labels_and_sidecar(tmp_path):
    text = "v 0 0 0 1\nv 0.1 0 0 1\nv 0 0.1 0 0\nv 0 0 0.1 0\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n"
    path = tmp_path / "a.obj"
    path.write_text(text)
    (tmp_path / "a.parts.json").write_text(json.dumps({"part_names": ["body", "Handle"], "category": "mug"}))
    m = load_mesh(path)
    assert m.part_names == ("body", "handle") and m.category == "mug"
    assert m.face_labels.tolist() == [1, 0, 1, 0]


def test_obj_groups_become_parts_and_polygons_are_split(tmp_path):
    text = ("v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\n"
            "o Pump Head\nf 1/1/1 2/2/2 3/3/3 4/4/4\ng body\nf 1 2 5\nf -1 -4 -5\n")
    path = tmp_path / "g.obj"
    path.write_text(text)
    m = load_mesh(path)
    assert len(m.faces) == 4
    assert m.part_names == ("pump_head", "body")
    assert m.face_labels.tolist() == [0, 0, 1, 1]
    assert m.faces[3].tolist() == [4, 1, 0]  # negative indices are relative to the end


def test_single_obj_object_is_not_a_part(tmp_path):
    (tmp_path / "c.obj").write_text("o Cube\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nf 1 2 3\n")
    assert load_mesh(tmp_path / "c.obj").face_labels is None


def test_multi_geometry_glb_from_elsewhere(tmp_path):
    scene = trimesh.Scene()
    a, b = trimesh.creation.box((0.05, 0.05, 0.05)), trimesh.creation.icosphere(1, 0.02)
    scene.add_geometry(a, node_name="Body", geom_name="g0")
    lift = trimesh.transformations.translation_matrix([0, 0, 0.05])
    scene.add_geometry(b, node_name="Cap", geom_name="g1", transform=lift)
    path = tmp_path / "s.glb"
    path.write_bytes(scene.export(file_type="glb"))
    m = load_mesh(path)
    assert set(m.part_names) == {"body", "cap"}
    cap = m.part_names.index("cap")
    assert m.vertices[np.unique(m.faces[m.face_labels == cap])][:, 2].min() > 0.02  # transform applied


def test_vertex_to_face_majority():
    faces = np.array([[0, 1, 2], [1, 2, 3], [0, 2, 3]])
    labels = np.array([0, 1, 1, 2])
    assert vertex_to_face_labels(faces, labels).tolist() == [1, 1, 0]


def test_part_key():
    assert part_key("Pump Head") == "pump_head" and part_key("  handle ") == "handle"


def test_load_points_npy_and_ply(tmp_path):
    pts = np.random.default_rng(0).normal(size=(200, 3)) * 0.05
    np.save(tmp_path / "p.npy", pts)
    np.testing.assert_allclose(load_points(tmp_path / "p.npy"), pts)
    (tmp_path / "p.ply").write_bytes(trimesh.PointCloud(pts).export(file_type="ply"))
    np.testing.assert_allclose(load_points(tmp_path / "p.ply"), pts, atol=1e-6)


def test_load_points_refuses_a_mesh_a_folder_and_a_transposed_array(tmp_path):
    trimesh.creation.box((0.1, 0.1, 0.1)).export(tmp_path / "m.ply")  # 8 corners: no sample of its surface
    with pytest.raises(InputError, match=r"a triangle mesh \(12 faces\), not a point cloud.*--mesh"):
        load_points(tmp_path / "m.ply")
    with pytest.raises(InputError, match="a folder"):
        load_points(tmp_path)
    with pytest.raises(InputError, match="a folder"):
        load_mesh(tmp_path)
    np.save(tmp_path / "t.npy", np.zeros((3, 500)))
    with pytest.raises(InputError, match=r"looks transposed; save points.T"):
        load_points(tmp_path / "t.npy")


@pytest.mark.parametrize("name,content,match", [
    ("x.xyz", b"0 0 0", "unsupported"),
    ("x.npy", None, "no such file"),
    ("x.ply", b"not a ply", "cannot read"),
])
def test_load_points_errors(tmp_path, name, content, match):
    if content is not None:
        (tmp_path / name).write_bytes(content)
    with pytest.raises(InputError, match=match):
        load_points(tmp_path / name)


def test_load_points_rejects_wrong_shape_and_pickles(tmp_path):
    np.save(tmp_path / "a.npy", np.zeros((10, 2)))
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        load_points(tmp_path / "a.npy")
    np.save(tmp_path / "o.npy", np.array([{"a": 1}], dtype=object), allow_pickle=True)
    with pytest.raises(InputError, match="plain numpy"):
        load_points(tmp_path / "o.npy")


def test_load_mesh_errors(tmp_path, box_mesh):
    with pytest.raises(InputError, match="unsupported"):
        load_mesh(tmp_path / "a.off")
    with pytest.raises(InputError, match="no such file"):
        load_mesh(tmp_path / "a.ply")
    (tmp_path / "bad.obj").write_text("v 0 0 zero\n")
    with pytest.raises(InputError, match="cannot parse"):
        load_mesh(tmp_path / "bad.obj")
    (tmp_path / "pts.obj").write_text("v 0 0 0\nv 1 0 0\n")
    with pytest.raises(InputError, match="no faces"):
        load_mesh(tmp_path / "pts.obj")
    path = save_mesh(box_mesh, tmp_path / "b.ply")
    sidecar_path(path).write_text("{broken")
    with pytest.raises(InputError, match="not valid JSON"):
        load_mesh(path)
    sidecar_path(path).write_text(json.dumps({"part_names": ["body"]}))
    with pytest.raises(InputError, match="part names"):
        load_mesh(path)
    with pytest.raises(InputError, match="cannot write"):
        save_mesh(box_mesh, tmp_path / "b.off")


def test_ply_polygon_labels_are_refused(tmp_path):
    header = ("ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 2\nproperty list uchar int vertex_indices\nproperty int label\nend_header\n")
    body = "0 0 0\n0.1 0 0\n0.1 0.1 0\n0 0.1 0\n0 0 0.1\n4 0 1 2 3 7\n3 0 1 4 9\n"
    (tmp_path / "q.ply").write_text(header + body)
    with pytest.raises(InputError, match="triangulate"):
        load_mesh(tmp_path / "q.ply")


def test_obj_groups_follow_the_file_order_and_negative_indices_count_back_from_there(tmp_path):
    from t2g_core.geometry.obj_text import parse_obj

    text = ("o body\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"
            "o cap\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\nf 5 6 7\no body\nf 1 3 4\n")
    obj = parse_obj(text)
    assert obj.faces.tolist() == [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 5, 6], [0, 2, 3]]
    assert obj.face_groups.tolist() == [0, 0, 1, 1, 0] and obj.group_names == ("body", "cap")
    (tmp_path / "m.obj").write_text(text)
    mesh = load_mesh(tmp_path / "m.obj")
    assert mesh.part_names == ("body", "cap") and mesh.face_labels.tolist() == [0, 0, 1, 1, 0]
