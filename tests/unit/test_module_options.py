"""Polyscope's module-level messages, options, view-center and placement functions."""

from __future__ import annotations

import logging
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sciscope as ps
from sciscope import _logging, _output
from sciscope.core.scene import scene


@pytest.fixture
def restore_options():
    """Put back the module-level settings a test changes (the scene fixture does not)."""
    saved_output = dict(_output._state)
    saved_verbosity = dict(_logging._verbosity)
    saved_prefix = dict(_logging._prefix)
    saved_warn = dict(_logging._warn_invalid)
    level = _logging.log.level
    yield
    _output._state.clear()
    _output._state.update(saved_output)
    _logging._verbosity.update(saved_verbosity)
    _logging._prefix.update(saved_prefix)
    _logging._warn_invalid.update(saved_warn)
    _logging.log.setLevel(level)
    ps.set_errors_throw_exceptions(True)


# --- messages -----------------------------------------------------------------------------

def _messages(caplog) -> list[str]:
    return [r.getMessage() for r in caplog.records if r.name == "sciscope"]


def test_info_prints_with_prefix_below_the_verbosity(restore_options, caplog):
    ps.set_print_prefix("PFX: ")
    with caplog.at_level(logging.DEBUG, logger="sciscope"):
        ps.info("shown")
        ps.info("too detailed", verbosity=2)  # default verbosity 2: levels 0 and 1 print
        ps.set_verbosity(3)
        ps.info("now shown", verbosity=2)
    assert _messages(caplog) == ["PFX: shown", "PFX: now shown"]


def test_info_prints_to_stdout_without_logging_handlers():
    code = textwrap.dedent("""
        import sciscope as ps
        ps.set_print_prefix("<p> ")
        ps.info("to stdout")
        ps.warning("careful", "the detail")
        ps.set_verbosity(0)
        ps.warning("not shown")
        ps.info("level zero prints while the verbosity is above zero only")
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines() == ["<p> to stdout"]
    assert out.stderr.splitlines() == ["<p> [WARNING] careful --- the detail"]


def test_warning_is_silenced_by_verbosity_zero(restore_options, caplog):
    with caplog.at_level(logging.DEBUG, logger="sciscope"):
        ps.warning("first")
        ps.set_verbosity(0)
        ps.warning("second", "detail")
    assert [m for m in _messages(caplog) if "WARNING" in m] == ["[sciscope] [WARNING] first"]


def test_error_raises_while_errors_throw(restore_options, caplog):
    with pytest.raises(RuntimeError, match="^it broke$"):
        ps.error("it broke")
    ps.set_errors_throw_exceptions(False)
    with caplog.at_level(logging.DEBUG, logger="sciscope"):
        assert ps.error("reported") is None
    assert _messages(caplog) == ["[sciscope] [ERROR] reported"]


def test_terminating_error_shuts_down_then_raises_or_exits(restore_options, caplog):
    ps.register_point_cloud("p", np.zeros((3, 3)))
    _output._state["initialized"] = True
    with pytest.raises(RuntimeError, match="fatal"):
        ps.terminating_error("fatal")
    assert not ps.is_initialized() and ps.get_all_structures() == []
    ps.register_point_cloud("p", np.zeros((3, 3)))
    ps.set_errors_throw_exceptions(False)
    with caplog.at_level(logging.DEBUG, logger="sciscope"), pytest.raises(SystemExit) as exc:
        ps.terminating_error("the end")
    assert exc.value.code == 1
    assert "[sciscope] [ERROR] the end" in _messages(caplog)
    assert ps.get_all_structures() == []


@pytest.mark.parametrize("call", [
    lambda: ps.info(3), lambda: ps.info("x", verbosity="high"), lambda: ps.warning(None),
    lambda: ps.warning("x", detail=1), lambda: ps.error(b"x"), lambda: ps.terminating_error(2),
])
def test_messages_reject_bad_arguments(call):
    with pytest.raises((TypeError, ValueError)):
        call()


def test_invalid_value_warning_for_nan_scalars(restore_options, caplog):
    pc = ps.register_point_cloud("p", np.zeros((4, 3)))
    with caplog.at_level(logging.DEBUG, logger="sciscope"):
        pc.add_scalar_quantity("fine", np.arange(4.0))
        pc.add_scalar_quantity("holes", np.array([0.0, np.nan, 1.0, 2.0]))
    warned = [m for m in _messages(caplog) if "NaN" in m]
    assert len(warned) == 1 and "'holes'" in warned[0]
    caplog.clear()
    ps.set_warn_for_invalid_values(False)
    with caplog.at_level(logging.DEBUG, logger="sciscope"):
        pc.add_scalar_quantity("holes", np.array([0.0, np.nan, 1.0, 2.0]))
    assert not [m for m in _messages(caplog) if "NaN" in m]
    with pytest.raises(TypeError):
        ps.set_warn_for_invalid_values("no")
    assert _logging.get_warn_for_invalid_values() is False


# --- options that only store --------------------------------------------------------------

@pytest.mark.parametrize("setter, key", [
    (ps.set_use_prefs_file, "use_prefs_file"),
    (ps.set_enable_render_error_checks, "render_error_checks"),
    (ps.set_allow_headless_backends, "allow_headless"),
])
def test_boolean_options_are_stored_and_checked(restore_options, setter, key):
    setter(False)
    assert _output._state[key] is False
    with pytest.raises(TypeError):
        setter(1)
    assert _output._state[key] is False
    setter(True)
    assert _output._state[key] is True


def test_screenshot_extension_is_checked(restore_options):
    ps.set_screenshot_extension("JPG")
    assert _output._state["screenshot_extension"] == ".jpg"
    for bad in (".gif", "exr", ""):
        with pytest.raises(ValueError, match="'ext'"):
            ps.set_screenshot_extension(bad)
    with pytest.raises(TypeError):
        ps.set_screenshot_extension(None)
    assert _output._state["screenshot_extension"] == ".jpg"


def test_egl_device_index_is_checked():
    with pytest.raises(ValueError, match="'i'"):
        ps.set_egl_device_index(-2)
    with pytest.raises(TypeError):
        ps.set_egl_device_index(1.5)


# --- headless ----------------------------------------------------------------------------

def _no_display(monkeypatch):
    for var in ("DISPLAY", "WAYLAND_DISPLAY", "RENDERCANVAS_BACKEND", "WGPU_GUI_BACKEND",
                "RENDERCANVAS_FORCE_OFFSCREEN", "WGPU_FORCE_OFFSCREEN"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setattr(sys, "platform", "linux")


def test_init_refuses_headless_when_disallowed(restore_options, monkeypatch):
    _no_display(monkeypatch)
    assert ps.is_headless()
    ps.set_allow_headless_backends(False)
    with pytest.raises(RuntimeError, match="set_allow_headless_backends"):
        ps.init()
    with pytest.raises(RuntimeError, match="no display"):
        ps.init("auto")
    assert not ps.is_initialized()


def test_is_headless_follows_display_and_backend(restore_options, monkeypatch):
    monkeypatch.setenv("DISPLAY", ":42")
    monkeypatch.setattr(sys, "platform", "linux")
    assert not ps.is_headless()
    _output._state["backend"] = "offscreen"
    assert ps.is_headless()


def test_backend_name_before_any_device():
    assert ps.get_render_engine_backend_name().startswith("wgpu")


# --- autocenter / autoscale --------------------------------------------------------------

def test_structures_are_placed_only_when_asked():
    pts = np.random.default_rng(0).uniform(0, 4, (50, 3)) + 10.0
    pc = ps.register_point_cloud("plain", pts)
    np.testing.assert_array_equal(pc.get_transform(), np.eye(4))

    ps.set_autocenter_structures(True)
    centered = ps.register_point_cloud("centered", pts)
    low, high = centered.bounding_box()
    np.testing.assert_allclose((low + high) / 2, 0.0, atol=1e-6)
    assert centered.length_scale() == pytest.approx(pc.length_scale())

    ps.set_autoscale_structures(True)
    both = ps.register_point_cloud("both", pts)
    low, high = both.bounding_box()
    np.testing.assert_allclose((low + high) / 2, 0.0, atol=1e-6)
    assert both.length_scale() == pytest.approx(1.0)

    ps.set_autocenter_structures(False)
    scaled = ps.register_surface_mesh("scaled", pts[:3], np.array([[0, 1, 2]]))
    assert scaled.length_scale() == pytest.approx(1.0)
    t = scaled.get_transform()
    np.testing.assert_allclose(t[:3, 3], 0.0)  # scaled about the origin, not moved


def test_placement_skips_empty_structures_and_checks_input():
    ps.set_autocenter_structures(True)
    ps.set_autoscale_structures(True)
    empty = ps.register_point_cloud("empty", np.zeros((0, 3)))
    np.testing.assert_array_equal(empty.get_transform(), np.eye(4))
    with pytest.raises(TypeError):
        ps.set_autocenter_structures("yes")
    with pytest.raises(TypeError):
        ps.set_autoscale_structures(None)
    assert scene.autocenter_structures and scene.autoscale_structures


# --- removal ------------------------------------------------------------------------------

def test_remove_everything_clears_every_kind():
    from sciscope._selection import set_selection
    from sciscope.core.pick import PickResult

    ps.register_point_cloud("p", np.zeros((2, 3)))
    ps.create_group("g")
    ps.add_scene_slice_plane()
    ps.add_transformation_gizmo("t")
    ps.add_scalar_image_quantity("img", np.zeros((4, 5)))
    set_selection(PickResult(is_hit=True, structure_type="Point Cloud", structure_name="p"))
    assert ps.have_selection()
    ps.set_background_color((0.2, 0.3, 0.4))
    ps.remove_everything()
    assert ps.get_all_structures() == [] and not ps.has_group("g")
    assert ps.get_all_slice_planes() == [] and ps.get_all_transformation_gizmos() == []
    assert not ps.has_floating_quantity("img")
    assert not ps.have_selection() and ps.get_selection() is None
    assert ps.get_background_color()[:3] == pytest.approx((0.2, 0.3, 0.4))  # options stay


def test_shutdown_refuses_mid_frame(monkeypatch):
    from sciscope.app.state import _state

    ps.register_point_cloud("p", np.zeros((2, 3)))
    monkeypatch.setattr(_state, "in_callback", True)
    with pytest.raises(RuntimeError, match="allow_mid_frame_shutdown"):
        ps.shutdown()
    assert len(ps.get_all_structures()) == 1
    with pytest.raises(TypeError):
        ps.shutdown(allow_mid_frame_shutdown="yes")


# --- view center ---------------------------------------------------------------------------

@pytest.fixture
def camera_on_axis():
    """The camera at (0, 0, 5) looking at the origin, turntable navigation."""
    ps.register_point_cloud("p", np.array([[-1.0, -1, -1], [1, 1, 1]]))
    ps.set_navigation_style("turntable")
    ps.look_at((0, 0, 5), (0, 0, 0))
    yield
    ps.set_navigation_style("turntable")


def test_view_center_raw_moves_only_the_center(camera_on_axis):
    view = ps.get_camera_view_matrix()
    ps.set_view_center_raw((1.0, 2.0, 3.0))
    np.testing.assert_allclose(ps.get_view_center(), (1, 2, 3))
    np.testing.assert_array_equal(ps.get_camera_view_matrix(), view)
    with pytest.raises(ValueError, match="'pos'"):
        ps.set_view_center_raw((np.nan, 0, 0))
    with pytest.raises(ValueError):
        ps.set_view_center_raw((1, 2))
    np.testing.assert_allclose(ps.get_view_center(), (1, 2, 3))


def test_view_center_and_project_keeps_the_center_on_the_line_of_sight(camera_on_axis):
    view = ps.get_camera_view_matrix()
    ps.set_view_center_and_project((3.0, 0.0, 1.0))  # 5 from the camera
    np.testing.assert_allclose(ps.get_view_center(), (0, 0, 0), atol=1e-12)
    np.testing.assert_array_equal(ps.get_camera_view_matrix(), view)
    ps.set_navigation_style("free")
    ps.set_view_center_and_project((3.0, 0.0, 1.0))  # no constraint outside turntable
    np.testing.assert_allclose(ps.get_view_center(), (3, 0, 1))


def test_view_center_and_look_at_turns_the_camera(camera_on_axis):
    ps.set_view_center_and_look_at((5.0, 0.0, 0.0))
    np.testing.assert_allclose(ps.get_view_center(), (5, 0, 0))
    np.testing.assert_allclose(ps.get_view_camera_position(), (0, 0, 5), atol=1e-9)
    look = -ps.get_camera_view_matrix()[2, :3]
    np.testing.assert_allclose(look, np.array([1.0, 0, -1]) / np.sqrt(2), atol=1e-9)
    with pytest.raises(ValueError, match="camera position"):
        ps.set_view_center_and_look_at((0, 0, 5))
    with pytest.raises(TypeError):
        ps.set_view_center_and_look_at((1, 0, 0), fly_to="no")
    np.testing.assert_allclose(ps.get_view_center(), (5, 0, 0))


def test_view_center_and_look_at_in_planar_and_none_styles(camera_on_axis):
    ps.set_navigation_style("planar")  # the camera slides to face the point along z
    ps.set_view_center_and_look_at((2.0, 1.0, 0.0))
    np.testing.assert_allclose(ps.get_view_camera_position(), (2, 1, 5), atol=1e-9)
    np.testing.assert_allclose(-ps.get_camera_view_matrix()[2, :3], (0, 0, -1), atol=1e-9)
    ps.set_navigation_style("none")
    view = ps.get_camera_view_matrix()
    ps.set_view_center_and_look_at((7.0, 0.0, 0.0))
    np.testing.assert_allclose(ps.get_view_center(), (7, 0, 0))
    np.testing.assert_array_equal(ps.get_camera_view_matrix(), view)


def test_buffer_resolution_and_aspect():
    ps.set_window_size(300, 200)
    assert ps.get_view_buffer_resolution() == (300, 200)
    assert ps.get_aspect_ratio_width_over_height() == pytest.approx(1.5)


def test_update_scene_extents_recomputes_now():
    ps.register_point_cloud("p", np.array([[0.0, 0, 0], [2, 2, 2]]))
    ps.get_bounding_box()
    scene._extents = (np.full(3, -9.0), np.full(3, 9.0), 99.0)  # a stale cache
    ps.update_scene_extents()
    low, high = ps.get_bounding_box()
    np.testing.assert_allclose(low, 0.0)
    np.testing.assert_allclose(high, 2.0)
    ps.set_automatically_compute_scene_extents(False)
    scene._extents = (np.full(3, -9.0), np.full(3, 9.0), 99.0)
    ps.update_scene_extents()  # polyscope leaves fixed extents alone
    assert ps.get_length_scale() == 99.0


def test_have_selection_follows_the_selection():
    from sciscope._selection import set_selection
    from sciscope.core.pick import PickResult

    assert ps.have_selection() is False
    set_selection(PickResult(is_hit=True, structure_type="Point Cloud", structure_name="p"))
    assert ps.have_selection() is True
    ps.reset_selection()
    assert ps.have_selection() is False


# --- imgui submodules ------------------------------------------------------------------------

def test_imgui_and_implot_import_as_submodules():
    code = textwrap.dedent("""
        import sys
        import sciscope
        assert "imgui_bundle" not in sys.modules, "import sciscope loaded imgui_bundle"
        import sciscope.imgui as psim
        import sciscope.implot
        from sciscope.imgui import ImVec2
        from imgui_bundle import imgui, implot
        assert sciscope.imgui is psim and psim.ImVec2 is ImVec2 is imgui.ImVec2
        assert psim.button is imgui.button and sciscope.implot.plot_line is implot.plot_line
        print("OK")
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "OK"


def test_imgui_attribute_access_still_works():
    code = "import sciscope, imgui_bundle; " \
           "assert sciscope.imgui.text is imgui_bundle.imgui.text; " \
           "assert sciscope.implot.begin_plot is imgui_bundle.implot.begin_plot; print('OK')"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "OK"
