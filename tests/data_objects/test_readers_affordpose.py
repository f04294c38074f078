"""AffordPose reader on tiny fixtures written in the dataset's format."""
import json
from collections import Counter

import numpy as np
import pytest

from t2g_core import InputError
from t2g_core.data.readers import find_affordpose_files, read_affordpose
from t2g_core.geometry.obj_text import parse_obj

# A 4 cm cube: bottom vertices carry label 5 (wrap-grasp), top ones label 1 (handle-grasp).
CUBE_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]) * 0.04
CUBE_F = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                   [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])
CUBE_L = np.array([5, 5, 5, 5, 1, 1, 1, 1])


def obj_lines(v, f, labels=None):
    vs = [f"v {x} {y} {z}" + (f" {labels[i]}" if labels is not None else "") + "\n" for i, (x, y, z) in enumerate(v)]
    return vs + [f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f]


def majority(face):
    label, n = Counter(CUBE_L[face].tolist()).most_common(1)[0]
    return label if n >= 2 else CUBE_L[face[0]]


def write_sample(tmp_path, **override):
    data = {
        "rhand_mesh": obj_lines([[0.1, 0, 0], [0.11, 0, 0], [0.1, 0.01, 0]], [[0, 1, 2]]),
        "dofs": [0.1] * 16,
        "rhand_trans": [24.2, -6.3, -60.8],
        "rhand_quat": [0.75, -0.63, -0.09, -0.21],
        "object_mesh": obj_lines(CUBE_V, CUBE_F, CUBE_L),
        "trans_obj": [0, 0, 0],
        "quat_obj": [1, 0, 0, 0],
        "afford_name": "Handle-grasp",
        "class_name": "mug",
    }
    data.update(override)
    data = {k: v for k, v in data.items() if v is not None}
    path = tmp_path / "mug" / "101" / "101_Handle-grasp" / "1.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data))
    return path


def test_reads_object_parts_hand_and_extras(tmp_path):
    sample = read_affordpose(write_sample(tmp_path))
    obj = sample.object
    assert obj.category == "mug"
    assert obj.part_names == ("handle", "body")  # labels 1 and 5, in label order
    np.testing.assert_allclose(obj.vertices, CUBE_V)
    np.testing.assert_array_equal(obj.faces, CUBE_F)
    expected = [obj.part_names.index({1: "handle", 5: "body"}[majority(f)]) for f in CUBE_F]
    np.testing.assert_array_equal(obj.face_labels, expected)
    assert sample.part_affordances == ("handle_grasp", "wrap_grasp")
    assert sample.affordance == "handle_grasp" and sample.class_name == "mug"
    g = sample.grasp
    assert g.hand_vertices.shape == (3, 3) and g.hand_faces.tolist() == [[0, 1, 2]]
    assert not g.has_mano()
    assert g.extras["dofs"].shape == (16,) and g.extras["rhand_trans"][0] == pytest.approx(24.2)
    assert find_affordpose_files(tmp_path) == [write_sample(tmp_path)]


def test_unknown_class_gets_numbered_parts_and_overrides_apply(tmp_path):
    path = write_sample(tmp_path, class_name="earphone")
    sample = read_affordpose(path)
    assert sample.object.category is None
    assert sample.object.part_names == ("part_1", "part_5")
    renamed = read_affordpose(write_sample(tmp_path, class_name="knife"), part_map={"knife": {1: "handle", 5: "blade"}})
    assert renamed.object.part_names == ("handle", "blade") and renamed.object.category == "knife"


def test_mano_parameters_are_read_by_alias_or_override(tmp_path):
    pose, betas, transl = np.linspace(-1, 1, 48), np.arange(10) / 10, [0.01, 0.02, 0.03]
    g = read_affordpose(write_sample(tmp_path, pose=pose.tolist(), shape=betas.tolist(), trans=transl)).grasp
    assert g.has_mano()
    np.testing.assert_allclose(g.pose, pose)
    np.testing.assert_allclose(g.betas, betas)
    np.testing.assert_allclose(g.transl, transl)
    # 45 finger values plus a separate global rotation, under custom key names.
    path = write_sample(tmp_path, fingers=pose[3:].tolist(), root=pose[:3].tolist())
    g = read_affordpose(path, mano_keys={"pose": ["fingers"], "global_orient": ["root"]}).grasp
    np.testing.assert_allclose(g.pose, pose)


def test_separate_obj_file_with_labels(tmp_path):
    obj = tmp_path / "object.obj"
    obj.write_text("".join(obj_lines(CUBE_V, CUBE_F, CUBE_L)))
    sample = read_affordpose(write_sample(tmp_path, object_mesh=None), obj_path=obj)
    assert len(sample.object.faces) == 12 and sample.object.part_names == ("handle", "body")


@pytest.mark.parametrize("override,match", [
    ({"object_mesh": None}, "object_mesh"),
    ({"object_mesh": obj_lines(CUBE_V, CUBE_F)}, "label"),
    ({"object_mesh": 3}, "OBJ text"),
    ({"pose": [0.0] * 47}, "47 values"),
    ({"object_mesh": obj_lines(CUBE_V * 1000, CUBE_F, CUBE_L)}, "scale=0.001"),
])
def test_bad_samples_are_input_errors(tmp_path, override, match):
    with pytest.raises(InputError, match=match):
        read_affordpose(write_sample(tmp_path, **override))


def test_not_json_and_missing_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(InputError, match="JSON"):
        read_affordpose(bad)
    with pytest.raises(InputError, match="not found"):
        read_affordpose(tmp_path / "none.json")


def test_obj_parser_polygons_slashes_and_negative_indices():
    text = ("# quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
            "f 1/1/1 2/2/1 3/3/1 4/4/1\nf -4//1 -2//1 -1//1\n")
    mesh = parse_obj(text)
    assert mesh.vertex_labels is None
    assert sorted(map(tuple, mesh.faces.tolist())) == [(0, 1, 2), (0, 2, 3), (0, 2, 3)]
    with pytest.raises(InputError, match="outside"):
        parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(InputError, match="non-number"):
        parse_obj("v 0 0 x\nf 1 1 1\n")
