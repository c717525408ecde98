"""Ground reflections ('tile_reflection') and shadows ('shadow_only') for every structure type."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps

from .pixels import save_on_failure

pytestmark = pytest.mark.render

UP = {"y_up": np.array([0.0, 1.0, 0.0]), "z_up": np.array([0.0, 0.0, 1.0])}


def _world(up_dir: str, x: float, h: float, z: float) -> np.ndarray:
    """A point at in-plane coordinates (x, z) and height h along the up axis."""
    return np.array([x, z, h]) if up_dir == "z_up" else np.array([x, h, z])


def _cube(up_dir: str, half: float = 0.3) -> np.ndarray:
    corners = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], float)
    return np.array([_world(up_dir, *c) for c in corners * half])


def _add_structure(kind: str, up_dir: str) -> None:
    if kind == "points":
        g = np.linspace(-0.25, 0.25, 5)
        pts = np.array([_world(up_dir, x, 0.0, z) for x in g for z in g])
        ps.register_point_cloud("s", pts, radius=0.05)
    elif kind == "mesh":
        verts = np.array([_world(up_dir, x, 0.0, z) for x, z in
                          [(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3)]])
        ps.register_surface_mesh("s", verts, [[0, 1, 2, 3]])
    elif kind == "curve":
        nodes = np.array([_world(up_dir, *c) for c in
                          [(-0.3, 0, 0), (0.3, 0, 0), (0, 0, -0.3), (0, 0, 0.3)]])
        ps.register_curve_network("s", nodes, np.array([[0, 1], [2, 3]]), radius=0.08)
    elif kind == "volume":
        ps.register_volume_mesh("s", _cube(up_dir), hexes=np.array([[0, 1, 3, 2, 4, 5, 7, 6]]))
    else:
        raise AssertionError(kind)


def _shadow_view(up_dir: str) -> None:
    """Ground 1 unit below the structure, seen from above and aside, its center at (64, 64)."""
    ps.set_up_dir(up_dir)
    ps.set_ground_plane_mode("shadow_only")
    ps.set_ground_plane_height(-1.0)
    ps.look_at(_world(up_dir, 2.0, 3.0, 2.0), _world(up_dir, 0.0, -1.0, 0.0))


@pytest.mark.parametrize("kind", ["points", "mesh", "curve", "volume"])
def test_every_structure_type_casts_a_shadow(offscreen_128, kind):
    _add_structure(kind, "y_up")
    _shadow_view("y_up")
    img = ps.screenshot_to_buffer(transparent_bg=True)
    # Under the structure: a translucent black shadow; far from it: nothing drawn at all.
    assert img[64, 64, 3] > 20
    assert img[64, 64, :3].max() < 10
    assert img[120, 4, 3] == 0 and img[4, 120, 3] == 0
    # On an opaque background the shadow darkens the ground.
    opaque = ps.screenshot_to_buffer(transparent_bg=False)
    assert opaque[64, 64, :3].mean() < opaque[120, 4, :3].mean() - 20


def test_shadow_follows_the_structure_and_z_up(offscreen_128):
    _add_structure("points", "z_up")
    _shadow_view("z_up")
    assert ps.get_ground_plane_height() == -1.0
    img = ps.screenshot_to_buffer(transparent_bg=True)
    assert img[64, 64, 3] > 20
    ps.get_point_cloud("s").set_enabled(False)
    ps.register_point_cloud("anchor", np.array([_world("z_up", 3.0, 0.0, 3.0)]))
    ps.look_at(_world("z_up", 2.0, 3.0, 2.0), _world("z_up", 0.0, -1.0, 0.0))
    gone = ps.screenshot_to_buffer(transparent_bg=True)
    assert gone[64, 64, 3] == 0


def test_shadow_darkness_and_blur(offscreen_128):
    _add_structure("mesh", "y_up")
    _shadow_view("y_up")
    alphas = {}
    for darkness in (0.0, 0.25, 0.5):
        ps.set_shadow_darkness(darkness)
        alphas[darkness] = int(ps.screenshot_to_buffer(transparent_bg=True)[64, 64, 3])
    assert alphas[0.0] == 0
    assert alphas[0.5] > alphas[0.25] + 20
    assert ps.get_shadow_darkness() == 0.5
    # Blur softens the shadow's edge: more partially covered pixels.
    edges = {}
    for n in (0, 4):
        ps.set_shadow_blur_iters(n)
        a = ps.screenshot_to_buffer(transparent_bg=True)[..., 3].astype(int)
        edges[n] = int(((a > 0) & (a < alphas[0.5] - 5)).sum())
    assert ps.get_shadow_blur_iters() == 4
    assert edges[4] > edges[0]


def test_shadow_options_reject_bad_values():
    with pytest.raises(ValueError, match="val"):
        ps.set_shadow_darkness(1.5)
    with pytest.raises(TypeError, match="n"):
        ps.set_shadow_blur_iters(1.5)
    with pytest.raises(ValueError, match="n"):
        ps.set_shadow_blur_iters(-1)
    assert ps.get_shadow_darkness() == 0.25 and ps.get_shadow_blur_iters() == 2


@pytest.mark.parametrize("kind", ["sphere", "culled_cube"])
def test_tile_reflection_mirrors_a_red_structure(offscreen_128, artifacts_dir, kind):
    if kind == "sphere":
        ps.register_point_cloud("s", np.array([[0.0, 0.0, 0.0]]), color=(1, 0, 0))
        ps.get_point_cloud("s").set_radius(0.3, relative=False)
    else:
        # Back faces culled: the mirrored view must keep the scene pass's winding.
        quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2],
                 [1, 3, 7, 5]]
        ps.register_surface_mesh("s", _cube("y_up", 0.25), quads, color=(1, 0, 0),
                                 back_face_policy="cull")
    ps.set_length_scale(2.0)  # one point alone has a tiny length scale (and ground)
    ps.set_ground_plane_height(-0.6)
    ps.look_at((0.0, 0.5, 4.0), (0.0, -0.3, 0.0))

    def red_tint():
        img = ps.screenshot_to_buffer(transparent_bg=True).astype(int)
        return (img[..., 0] - img[..., 1] > 25) & (img[..., 3] == 255)

    ps.set_ground_plane_mode("tile")
    sphere = red_tint()
    ps.set_ground_plane_mode("tile_reflection")
    mirrored = red_tint() & ~sphere
    assert sphere.sum() > 50
    assert mirrored.sum() > 20
    rows_sphere, cols_sphere = np.nonzero(sphere)
    rows_mirror, cols_mirror = np.nonzero(mirrored)
    # Below the sphere, in the same columns.
    assert rows_mirror.min() > rows_sphere.max() - 2
    assert abs(cols_mirror.mean() - cols_sphere.mean()) < 3
    # Dimmed: the mirror is much less saturated than the sphere.
    img = ps.screenshot_to_buffer(transparent_bg=True).astype(int)
    save_on_failure(img.astype(np.uint8), artifacts_dir, f"ground_reflection_{kind}")
    assert (img[..., 0] - img[..., 1])[mirrored].max() < (img[..., 0] - img[..., 1])[sphere].max()


@pytest.mark.parametrize("policy", ["identical", "cull"])
def test_reflection_keeps_back_face_culling(offscreen_128, policy):
    # An upward-facing red square: its mirror image shows the underside, which a
    # culling mesh does not draw.
    verts = np.array([[-0.4, 0.0, -0.4], [0.4, 0.0, -0.4], [0.4, 0.0, 0.4], [-0.4, 0.0, 0.4]])
    faces = [[0, 3, 2, 1]]  # counter-clockwise seen from +y
    ps.register_surface_mesh("s", verts, faces, color=(1, 0, 0), back_face_policy=policy)
    ps.set_length_scale(2.0)
    ps.set_ground_plane_height(-0.6)
    ps.set_ground_plane_mode("tile_reflection")
    ps.look_at((0.0, 1.0, 3.0), (0.0, -0.4, 0.0))
    img = ps.screenshot_to_buffer(transparent_bg=True).astype(int)
    top = img[..., 0] - img[..., 1] > 100  # the square itself, seen from above
    assert top.sum() > 50
    tint = (img[..., 0] - img[..., 1] > 25) & ~top
    rows = np.nonzero(top)[0]
    below = tint[rows.max() + 3:]
    if policy == "cull":
        assert below.sum() == 0
    else:
        assert below.sum() > 20


@pytest.mark.parametrize("mode", ["shadow_only", "tile_reflection"])
def test_light_and_mirror_passes_cull_a_closed_mesh_hidden_side(offscreen_128, monkeypatch,
                                                                mode):
    """A closed sphere's shadow and reflection passes draw only the side their camera can
    see, once the scene view's analysis knows its orientation: the same picture (but at
    a silhouette pixel or two, which the rasterizer's fill rule gave a back face)."""
    import trimesh

    from sciscope.render import surface_mesh
    from sciscope.render.engine import get_engine

    monkeypatch.setattr(surface_mesh, "CULL_MIN_TRIANGLES", 0)  # analyze the small sphere
    m = trimesh.creation.icosphere(subdivisions=3)
    mesh = ps.register_surface_mesh("sphere", np.asarray(m.vertices) * 0.5 + [0, 0.8, 0],
                                    np.asarray(m.faces))
    ps.set_ground_plane_mode(mode)
    ps.look_at((0.3, 1.6, 2.5), (0, 0.4, 0))
    ps.screenshot_to_buffer()
    r = next(x for x in get_engine().frame_graph.renderers.values() if x.structure is mesh)
    culls = r.stats["hidden_side_culls"]
    img = ps.screenshot_to_buffer()
    assert r.stats["hidden_side_culls"] >= culls + 2  # the scene pass and the other one
    monkeypatch.setattr(type(r), "_side_hidden_from", lambda self, frame, view, near: "none")
    ref = ps.screenshot_to_buffer()
    assert (ref[..., 3] > 0).sum() > 1000
    diff = np.abs(img.astype(int) - ref.astype(int)).max(-1)
    assert (diff > 3).sum() <= 2, (diff > 3).sum()
