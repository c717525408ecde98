"""Closed meshes seen from outside: the hidden side is culled and the picture stays."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import sciscope as ps
from sciscope.render import surface_mesh
from sciscope.render.engine import get_engine
from sciscope.render.hidden_side import is_closed, orientation

pytestmark = pytest.mark.render


@pytest.fixture(autouse=True)
def cull_small_meshes(monkeypatch):
    """The test meshes are small: analyze them as big ones are (after their first frame;
    test_the_first_frame_of_a_mid_size_mesh_is_already_culled covers the eager path)."""
    monkeypatch.setattr(surface_mesh, "CULL_MIN_TRIANGLES", 0)
    monkeypatch.setattr(surface_mesh, "EAGER_SIDE_MAX_TRIANGLES", -1)


def _sphere():
    m = trimesh.creation.icosphere(subdivisions=3)
    return np.asarray(m.vertices), np.asarray(m.faces)


def _culls(mesh) -> int:
    r = next(r for r in get_engine().frame_graph.renderers.values() if r.structure is mesh)
    return r.stats["hidden_side_culls"]


def _shot_and_reference(mesh):
    """A frame (culled when the view allows), then the same frame with a slice plane that
    cuts nothing, which turns culling off."""
    first = ps.screenshot_to_buffer()  # a new renderer: drawn whole, analyzed next frame
    assert _culls(mesh) == 0
    img = ps.screenshot_to_buffer()
    _assert_same_picture(img, first)
    culled = _culls(mesh)
    plane = ps.add_slice_plane("far away")
    plane.set_pose((0, 0, -100), (0, 0, 1))
    plane.set_draw_plane(False)  # far away, but some views would still see it
    plane.set_draw_widget(False)
    before = _culls(mesh)
    ref = ps.screenshot_to_buffer()
    assert _culls(mesh) == before
    ps.remove_all_slice_planes()
    return img, ref, culled


def _assert_same_picture(img, ref):
    # Silhouette pixels where a back face used to win the depth test by rounding may differ.
    differ = np.abs(img.astype(int) - ref.astype(int)).max(-1) > 2
    assert differ.sum() <= 3
    assert (ref[..., 3] > 0).sum() > 3000  # the mesh fills much of the view


@pytest.mark.parametrize("variant", ["outward", "inside_out", "mirrored"])
def test_closed_mesh_culls_its_hidden_side_with_the_same_picture(offscreen_128, variant):
    verts, faces = _sphere()
    if variant == "inside_out":
        faces = faces[:, ::-1]
    mesh = ps.register_surface_mesh("sphere", verts, faces, back_face_policy="different")
    if variant == "mirrored":  # a transform of negative determinant turns the winding
        mesh.set_transform(np.diag([-1.0, 1.0, 1.0, 1.0]))
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    img, ref, culled = _shot_and_reference(mesh)
    assert culled == 1
    _assert_same_picture(img, ref)


def test_no_culling_from_inside_or_for_open_meshes(offscreen_128):
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces, back_face_policy="different")
    ps.look_at((0.1, 0.1, 0.2), (0, 0, -1))  # inside the sphere: only back faces show
    ps.screenshot_to_buffer()
    img = ps.screenshot_to_buffer()  # analyzed by now
    assert _culls(mesh) == 0 and (img[..., 3] > 0).all()
    ps.look_at((0.0, 0.0, 1.0005), (0, 0, 0))  # the near plane cuts the front cap open
    ps.screenshot_to_buffer()
    assert _culls(mesh) == 0
    mesh.remove()
    open_mesh = ps.register_surface_mesh("open", verts, faces[1:])
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    img, ref, culled = _shot_and_reference(open_mesh)
    assert culled == 0
    np.testing.assert_array_equal(img, ref)


def _two_spheres(second_inside_out: bool):
    verts, faces = _sphere()
    second = faces[:, ::-1] if second_inside_out else faces
    return (np.vstack([verts - [1.5, 0, 0], 1.2 * verts + [1.5, 0, 0]]),
            np.vstack([faces, second + len(verts)]))


def test_a_mesh_with_one_inside_out_piece_is_not_culled(offscreen_128):
    """One closed mesh of two spheres, the bigger one inside out: no single side is
    hidden, so nothing is culled and both spheres keep their faces."""
    verts, faces = _two_spheres(second_inside_out=True)
    assert is_closed(faces) and orientation(faces, verts) == 0
    mesh = ps.register_surface_mesh("spheres", verts, faces, back_face_policy="different")
    ps.set_ground_plane_mode("none")  # the reference's far slice plane cuts the ground
    ps.look_at((0.0, 0.5, 6.0), (0, 0, 0))
    img, ref, culled = _shot_and_reference(mesh)
    assert culled == 0
    np.testing.assert_array_equal(img, ref)
    # The right sphere shows its back faces (darker: 'different'), the left its front.
    w = img.shape[1]
    left, right = (half[half[..., 3] > 0][:, :3].mean() for half in
                   (img[:, : w // 2], img[:, w // 2:]))
    assert right < 0.85 * left, (left, right)
    mesh.remove()
    verts, faces = _two_spheres(second_inside_out=False)
    assert orientation(faces, verts) == 1
    mesh = ps.register_surface_mesh("outward", verts, faces, back_face_policy="different")
    img, ref, culled = _shot_and_reference(mesh)
    assert culled == 1
    _assert_same_picture(img, ref)


def test_small_meshes_are_not_analyzed(offscreen_128, monkeypatch):
    monkeypatch.setattr(surface_mesh, "CULL_MIN_TRIANGLES", 20_000)
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces)
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    for _ in range(2):
        ps.screenshot_to_buffer()
    r = next(r for r in get_engine().frame_graph.renderers.values() if r.structure is mesh)
    assert _culls(mesh) == 0 and r._closed is None


def test_closed_and_orientation_tests():
    verts, faces = _sphere()
    assert is_closed(faces) and orientation(faces, verts) == 1
    assert orientation(faces[:, ::-1], verts) == -1
    assert not is_closed(faces[1:])  # a hole
    flipped = faces.copy()
    flipped[0] = flipped[0, ::-1]
    assert not is_closed(flipped)  # inconsistent winding
    assert not is_closed(np.concatenate([faces, faces[:1]]))  # a doubled triangle


def test_sums_in_chunks_equal_the_whole_mesh_sums(monkeypatch):
    """Closedness and volumes summed over chunks (cut small here: 13 of them) give the
    whole-array results, the volumes bit for bit."""
    from sciscope.render import hidden_side
    from sciscope.structures import polygons

    verts, faces = _sphere()
    p = verts.astype(np.float32)
    x, y, z = (p[faces[:, c]] for c in range(3))
    cross = np.cross(y - x, z - x)
    whole = (x[:, 0] * cross[:, 0]).astype(np.float64) + x[:, 1] * cross[:, 1] + \
        x[:, 2] * cross[:, 2]
    for module in (polygons, hidden_side):
        monkeypatch.setattr(module, "SUM_CHUNK_TRIANGLES", 100)
    np.testing.assert_array_equal(polygons.triangle_volumes(verts, faces), whole)
    assert is_closed(faces) and not is_closed(faces[1:])
    assert not is_closed(np.concatenate([faces, faces[:1]]))
    assert orientation(faces, verts) == 1 and orientation(faces[:, ::-1], verts) == -1


def test_one_piece_is_judged_by_its_whole_sum(monkeypatch):
    """A mesh known to be one piece is judged by the sum of its triangles' volumes, made
    in bands on the cast threads: the per-triangle volumes' sum, and no per-triangle
    array is made for it."""
    from concurrent.futures import Future

    from sciscope.core.validation import cast_threads
    from sciscope.render import hidden_side
    from sciscope.structures import polygons

    verts, faces = _sphere()
    pieces = np.zeros(len(verts), np.int32)
    total = polygons.triangle_volume_sum(verts, faces, *cast_threads())
    assert total == pytest.approx(polygons.triangle_volumes(verts, faces).sum(), rel=1e-9)
    assert total == pytest.approx(6 * 4 / 3 * np.pi, rel=0.02)  # a unit sphere's
    monkeypatch.setattr(polygons, "SUM_CHUNK_TRIANGLES", 100)  # bands of many chunks
    assert polygons.triangle_volume_sum(verts, faces, *cast_threads()) == \
        pytest.approx(total, rel=1e-9)

    def per_triangle(*args):
        raise AssertionError("per-triangle volumes made for one piece")

    monkeypatch.setattr(hidden_side, "triangle_volumes", per_triangle)
    assert orientation(faces, verts, pieces) == 1
    assert orientation(faces[:, ::-1], verts, pieces) == -1
    done = Future()
    done.set_result(pieces)
    assert orientation(faces, verts, done) == 1


@pytest.mark.parametrize("inside_out", [False, True])
def test_orientation_from_the_normals_volume_terms(inside_out):
    """The per-vertex terms kept with a mesh's normals judge each piece as the triangles
    do: their sum is 18 times the enclosed volume."""
    from sciscope.render.hidden_side import vertex_pieces
    from sciscope.structures.polygons import vertex_normals_and_volume

    verts, faces = _two_spheres(second_inside_out=inside_out)
    verts = np.vstack([verts, [[9.0, 9.0, 9.0]]])  # an unused vertex: a piece of its own
    pieces = vertex_pieces(faces, len(verts))
    normals, terms = vertex_normals_and_volume(verts, faces)
    expected = 0 if inside_out else 1
    assert orientation(faces, verts, pieces) == expected
    assert orientation(faces, verts, pieces, terms) == expected
    assert orientation(faces[:, ::-1], verts, pieces, -terms) == -expected
    one = _sphere()
    volume = vertex_normals_and_volume(*one)[1].sum() / 18
    assert volume == pytest.approx(4 / 3 * np.pi, rel=0.02)  # a unit sphere's


def test_ground_reflection_of_a_culled_mesh_is_whole(offscreen_128):
    """With the scene pass culling the sphere's far side, its ground reflection (drawn
    from the mirrored camera) is the same as without culling."""
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts + [0, 1.2, 0], faces)
    ps.set_ground_plane_mode("tile_reflection")
    ps.look_at((0.0, 1.5, 4.0), (0, 0.5, 0))
    img, ref, culled = _shot_and_reference(mesh)
    assert culled == 1
    _assert_same_picture(img, ref)


def test_the_first_frame_of_a_mid_size_mesh_is_already_culled(offscreen_128, monkeypatch):
    """Up to EAGER_SIDE_MAX_TRIANGLES the analysis runs before the first frame, which then
    culls the hidden side and shows what the whole draw shows."""
    monkeypatch.setattr(surface_mesh, "EAGER_SIDE_MAX_TRIANGLES", 10**6)
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("sphere", verts, faces, back_face_policy="different")
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    first = ps.screenshot_to_buffer()
    assert _culls(mesh) == 1
    plane = ps.add_slice_plane("far away")  # turns culling off: the reference
    plane.set_pose((0, 0, -100), (0, 0, 1))
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    ref = ps.screenshot_to_buffer()
    assert _culls(mesh) == 1
    _assert_same_picture(first, ref)


@pytest.mark.parametrize("inside_out", [False, True])
def test_the_first_frame_builds_the_side_culled_pipeline_while_it_analyzes(
        offscreen_128, monkeypatch, inside_out):
    """A closed mesh's 'back'-culled pipeline is started before its orientation is known;
    an inside-out one then draws with 'front' (and the same picture as the whole draw)."""
    monkeypatch.setattr(surface_mesh, "EAGER_SIDE_MAX_TRIANGLES", 10**6)
    verts, faces = _sphere()
    if inside_out:
        faces = faces[:, ::-1]
    mesh = ps.register_surface_mesh("sphere", verts, faces, back_face_policy="different")
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    first = ps.screenshot_to_buffer()
    assert _culls(mesh) == 1
    r = next(r for r in get_engine().frame_graph.renderers.values() if r.structure is mesh)
    opaque_culls = {key[3] for key in r._pipelines if key[0] == "opaque"}
    assert opaque_culls == ({"back", "front"} if inside_out else {"back"})
    plane = ps.add_slice_plane("far away")
    plane.set_pose((0, 0, -100), (0, 0, 1))
    plane.set_draw_plane(False)
    plane.set_draw_widget(False)
    _assert_same_picture(first, ps.screenshot_to_buffer())


def _renderer(mesh):
    return next(r for r in get_engine().frame_graph.renderers.values() if r.structure is mesh)


@pytest.mark.parametrize("variant", ["outward", "inside_out"])
def test_a_worker_finds_the_hidden_side_while_frames_draw_the_mesh_whole(
        offscreen_128, monkeypatch, variant):
    """As on a GPU: no frame waits for the analysis; the frames draw the whole mesh until
    the worker's answer is in, then cull the side it found, with the same picture. New
    positions are analyzed again the same way."""
    monkeypatch.setattr(surface_mesh, "SIDE_ANALYSIS_IN_BACKGROUND", True)
    verts, faces = _sphere()
    if variant == "inside_out":
        faces = faces[:, ::-1]
    mesh = ps.register_surface_mesh("sphere", verts, faces, back_face_policy="different")
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    whole = ps.screenshot_to_buffer()
    r = _renderer(mesh)
    assert _culls(mesh) == 0 and r._side_job is not None
    r._side_job[1].result(timeout=30)
    culled = ps.screenshot_to_buffer()
    assert _culls(mesh) >= 1 and r._side_job is None
    assert r._side_pipeline_ready == ("back" if variant == "outward" else "front")
    _assert_same_picture(culled, whole)
    # A new shape: drawn whole again until its own answer is in.
    mesh.update_vertex_positions(verts * 1.1)
    before = _culls(mesh)
    grown = ps.screenshot_to_buffer()
    assert _culls(mesh) == before and r._side_job is not None
    r._side_job[1].result(timeout=30)
    again = ps.screenshot_to_buffer()
    assert _culls(mesh) == before + 1
    _assert_same_picture(again, grown)


def test_a_worker_finds_an_open_mesh_has_no_hidden_side(offscreen_128, monkeypatch):
    monkeypatch.setattr(surface_mesh, "SIDE_ANALYSIS_IN_BACKGROUND", True)
    verts, faces = _sphere()
    mesh = ps.register_surface_mesh("open", verts, faces[1:])
    ps.look_at((0.5, 0.8, 3.0), (0, 0, 0))
    first = ps.screenshot_to_buffer()
    r = _renderer(mesh)
    assert r._side_job[1].result(timeout=30)[0] is False
    later = [ps.screenshot_to_buffer() for _ in range(2)]
    assert _culls(mesh) == 0 and r._side_job is None and r._shape_key[1] == 0
    for img in later:
        np.testing.assert_array_equal(img, first)


@pytest.mark.parametrize("chunk", [None, 37])
def test_vertex_pieces_label_each_piece_alone(chunk, monkeypatch):
    """Three spheres with their vertex ids shuffled together, and a vertex no triangle
    uses: one label a piece (its smallest vertex id), four labels in all; also with
    chunks that end mid-sphere, packed in place each round."""
    from sciscope.render import hidden_side

    if chunk is not None:
        monkeypatch.setattr(hidden_side, "SUM_CHUNK_TRIANGLES", chunk)
    verts, faces = _sphere()
    n = len(verts)
    faces = np.concatenate([faces, faces + n, faces + 2 * n])
    order = np.random.default_rng(7).permutation(3 * n + 1)  # new id of each old vertex
    labels = hidden_side.vertex_pieces(order[faces], 3 * n + 1)
    firsts = []
    for k in range(3):
        ids = order[k * n:(k + 1) * n]
        assert np.all(labels[ids] == labels[ids[0]])
        firsts.append(labels[ids[0]])
        assert labels[ids[0]] == ids.min()
    assert len(set(firsts) | {labels[order[3 * n]]}) == 4
    assert labels.max() < 3 * n + 1
