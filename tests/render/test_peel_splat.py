"""Big point clouds, tube networks and arrows splatted in the layers of 'pretty'
transparency: the peeled raster picture, the same layer count, listed elements and other
peeled structures among them."""

from __future__ import annotations

import numpy as np
import pytest

import sciscope as ps
from sciscope.render import splat as splat_module
from sciscope.render.engine import get_engine

from .test_splat import _assert_same_picture, _cloud, _walk, splat_mode  # noqa: F401

pytestmark = pytest.mark.render


def _peel():
    return get_engine().frame_graph.peel


def _transparent_cloud(n: int = 3000) -> ps.PointCloud:
    pc = _cloud(n=n)
    pc.set_transparency(0.5)
    assert ps.get_transparency_mode() == "pretty"
    ps.look_at((0, 0.5, 3.0), (0, 0, 0))
    return pc


def _peeled(monkeypatch, least: int) -> tuple[np.ndarray, int]:
    """A frame peeled with clouds of ``least`` points splatted, from unknown layers (so
    that its counts choose how many it draws), and the layers it found."""
    monkeypatch.setattr(splat_module, "SPLAT_MIN_ELEMENTS", least)
    _peel().layers_found = None
    shot = ps.screenshot_to_buffer(transparent_bg=False)
    return shot, _peel().layers_found


def _raster_and_splat_layers(monkeypatch) -> tuple[np.ndarray, np.ndarray, int, int]:
    raster, raster_layers = _peeled(monkeypatch, 10**12)
    assert not _peel().splats.active
    splat, splat_layers = _peeled(monkeypatch, 1)
    assert _peel().splats.active
    assert not get_engine().frame_graph.splats.active  # (the opaque scene splats nothing)
    return raster, splat, raster_layers, splat_layers


@pytest.mark.parametrize("case", ["plain", "scalar", "quads", "ortho", "ground", "mesh",
                                  "opaque mesh"])
def test_splatted_layers_draw_the_peeled_raster_picture(offscreen_256, monkeypatch, case):
    pc = _transparent_cloud()
    ps.set_ground_plane_mode("tile" if case == "ground" else "none")
    if case == "scalar":
        pc.add_scalar_quantity("s", np.random.default_rng(5).normal(size=3000), enabled=True)
    elif case == "quads":
        pc.set_point_render_mode("quad")
    elif case == "ortho":
        ps.set_view_projection_mode("orthographic")
    elif case in ("mesh", "opaque mesh"):  # a plane through the cloud, peeled with it
        v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
        mesh = ps.register_surface_mesh("plane", v, [[0, 1, 2], [0, 2, 3]],
                                        color=(0.9, 0.2, 0.1))
        if case == "mesh":
            mesh.set_transparency(0.5)
    raster, splat, raster_layers, splat_layers = _raster_and_splat_layers(monkeypatch)
    _assert_same_picture(raster, splat)
    assert splat_layers == raster_layers


def test_splatted_layers_count_the_layers_behind_as_the_raster_passes(offscreen_256,
                                                                      monkeypatch):
    # Room for every layer, so that the count comes from the fragments counted, not the
    # passes allowed.
    ps.set_transparency_render_passes(40)
    _transparent_cloud()
    ps.set_ground_plane_mode("none")
    raster, splat, raster_layers, splat_layers = _raster_and_splat_layers(monkeypatch)
    assert 3 < raster_layers < 40
    assert splat_layers == raster_layers
    assert _peel().passes_drawn == splat_layers
    _assert_same_picture(raster, splat)


def test_wide_points_of_a_splatted_layer_are_rasterized_from_the_list(offscreen_256,
                                                                      monkeypatch):
    pc = _transparent_cloud()
    ps.set_ground_plane_mode("none")
    radii = np.full(3000, 0.03)
    radii[::100] = 0.4  # wider than the splat's largest footprint at 256 px
    pc.add_scalar_quantity("r", radii)
    pc.set_point_radius_quantity("r", autoscale=False)
    raster, splat, raster_layers, splat_layers = _raster_and_splat_layers(monkeypatch)
    renderer = next(r for r in get_engine().frame_graph.renderers.values()
                    if r.structure is pc)
    assert _peel().splats.state(renderer).listed_count(3) == 30
    _assert_same_picture(raster, splat)
    assert splat_layers == raster_layers


@pytest.mark.parametrize("case", ["tubes", "tubes ortho", "arrows", "tubes and a cloud"])
def test_splatted_tube_and_arrow_layers_draw_the_peeled_raster_picture(offscreen_256,
                                                                       monkeypatch, case):
    rng = np.random.default_rng(7)
    ps.set_ground_plane_mode("none")
    ps.look_at((0, 0.3, 2.0), (0, 0, 0))
    if case == "arrows":  # on a transparent cloud of tiny spheres
        pc = ps.register_point_cloud("anchors", rng.normal(size=(1500, 3)) * 0.4)
        pc.set_radius(0.004, relative=False)
        pc.add_vector_quantity("v", rng.normal(size=(1500, 3)) * 0.08, enabled=True,
                               radius=0.01, length=0.1)
        pc.set_transparency(0.5)
    else:
        cn = _walk()
        cn.add_scalar_quantity("s", rng.normal(size=cn.n_nodes()), enabled=True)
        cn.set_transparency(0.5)
        if case == "tubes ortho":
            ps.set_view_projection_mode("orthographic")
        elif case == "tubes and a cloud":
            _cloud(n=2000).set_transparency(0.5)
    raster, splat, raster_layers, splat_layers = _raster_and_splat_layers(monkeypatch)
    _assert_same_picture(raster, splat, min_covered=500)
    assert splat_layers == raster_layers
    renderers = get_engine().frame_graph.renderers.values()
    splatted = [r for r in renderers for r in (r, *r.drawers.values())
                if id(r) in _peel().splats.active]
    kinds = {type(r).__name__ for r in splatted}
    assert kinds == {"arrows": {"PointCloudRenderer", "VectorDrawer"},
                     "tubes and a cloud": {"CurveNetworkRenderer", "PointCloudRenderer"}
                     }.get(case, {"CurveNetworkRenderer"})


def test_simple_transparency_does_not_splat_a_cloud(offscreen_256, monkeypatch):
    _transparent_cloud()
    ps.set_transparency_mode("simple")
    monkeypatch.setattr(splat_module, "SPLAT_MIN_ELEMENTS", 1)
    ps.screenshot_to_buffer()
    assert not _peel().splats.active
    assert not get_engine().frame_graph.splats.active
