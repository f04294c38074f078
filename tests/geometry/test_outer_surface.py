"""outer_surface: a mesh of overlapping closed pieces becomes the one surface a camera sees."""
import numpy as np
import trimesh

from t2g_core.geometry.outer_surface import outer_surface
from t2g_core.geometry.part_mesh import PartMesh
from t2g_core.geometry.sampling import sample_surface


def _pieces(*meshes: trimesh.Trimesh) -> PartMesh:
    labels = np.concatenate([np.full(len(m.faces), i) for i, m in enumerate(meshes)])
    whole = trimesh.util.concatenate(meshes)
    return PartMesh(np.asarray(whole.vertices), np.asarray(whole.faces), labels, ("body", "handle"), "mug")


def _box(centre, size=0.04):
    return trimesh.creation.box([size] * 3, transform=trimesh.transformations.translation_matrix(centre))


def test_faces_buried_in_another_piece_are_gone_and_labels_stay_on_their_part():
    mesh = _pieces(_box([0, 0, 0]), _box([0.03, 0, 0]))  # the second pushed 1 cm into the first
    solid = outer_surface(mesh)
    tm = solid.to_trimesh()
    assert tm.is_watertight and tm.body_count == 1
    assert np.isclose(tm.volume, 0.04**3 * 2 - 0.01 * 0.04**2)
    before, after = sample_surface(mesh, 4000, seed=0), sample_surface(solid, 4000, seed=0)
    # the walls at x = 1 and 2 cm lie inside the other piece; the outer faces there have |y| or |z| = 2 cm
    buried = lambda p: (p[:, 0] > 0.009) & (p[:, 0] < 0.021) & (np.abs(p[:, 1:]).max(1) < 0.0195)  # noqa: E731
    assert buried(before.points).sum() > 100  # sampled as if seen
    assert not buried(after.points).any()
    x = after.points[:, 0]
    assert (after.labels[x < 0.005] == 0).all() and (after.labels[x > 0.025] == 1).all()


def test_one_body_or_an_open_piece_comes_back_unchanged():
    one = _pieces(_box([0, 0, 0]))
    assert outer_surface(one) is one
    open_box = _box([0.03, 0, 0])
    open_box.update_faces(np.arange(len(open_box.faces)) > 0)  # a face missing: no inside
    mixed = _pieces(_box([0, 0, 0]), open_box)
    assert outer_surface(mixed) is mixed
