"""The generic option widgets, in an imgui frame without a GPU: choices, setters, errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import sciscope as ps

imgui = pytest.importorskip("imgui_bundle").imgui


@pytest.fixture
def imgui_frame():
    """An imgui frame inside a window, in a context of its own (nothing is rendered)."""
    previous = imgui.get_current_context()
    ctx = imgui.create_context()
    imgui.set_current_context(ctx)
    io = imgui.get_io()
    io.set_ini_filename("")
    io.backend_flags |= imgui.BackendFlags_.renderer_has_textures
    io.display_size = imgui.ImVec2(800, 600)
    io.delta_time = 1 / 60
    imgui.new_frame()
    imgui.begin("test")
    yield
    imgui.end()
    imgui.render()
    imgui.destroy_context(ctx)
    if previous is not None:
        imgui.set_current_context(previous)


def _field(obj, name):
    return next(f for f in dataclasses.fields(obj.options) if f.name == name)


def _demo_structures():
    rng = np.random.default_rng(0)
    pc = ps.register_point_cloud("pc", rng.normal(size=(20, 3)))
    pc.add_scalar_quantity("s", rng.normal(size=20), enabled=True)
    pc.add_color_quantity("c", rng.random((20, 3)))
    pc.add_vector_quantity("v", rng.normal(size=(20, 3)))
    verts = rng.normal(size=(4, 3))
    mesh = ps.register_surface_mesh("m", verts, [[0, 1, 2], [0, 2, 3]])
    mesh.add_scalar_quantity("f", np.arange(2.0), defined_on="faces")
    mesh.add_parameterization_quantity("uv", rng.random((4, 2)))
    curve = ps.register_curve_network("cn", verts, [[0, 1], [1, 2], [2, 3]])
    return pc, mesh, curve


def test_enum_choices_come_from_the_literal_aliases():
    from sciscope.core.materials import material_names
    from sciscope.ui.widgets import enum_choices

    pc, mesh, curve = _demo_structures()
    assert enum_choices(pc, _field(pc, "point_render_mode")) == ("sphere", "quad")
    assert "cull" in enum_choices(mesh, _field(mesh, "back_face_policy"))
    assert enum_choices(mesh, _field(mesh, "material")) == tuple(material_names())
    assert enum_choices(curve, _field(curve, "render_mode")) == ("tube", "line")
    scalar = pc.get_quantity("s")
    assert enum_choices(scalar, _field(scalar, "isoline_style")) == ("stripe", "contour")


def test_apply_goes_through_the_setter_and_keeps_bad_values_out():
    from sciscope.ui import widgets

    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    before = pc.options.radius
    assert not widgets.apply("k", pc.set_radius, -1.0)
    assert pc.options.radius == before
    assert "rad" in widgets.errors["k"]
    assert widgets.apply("k", pc.set_radius, 0.5)
    assert pc.options.radius.value == 0.5 and "k" not in widgets.errors


def test_isoline_options_wait_for_isolines_enabled():
    from sciscope.ui.widgets import _gated

    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    q = pc.add_scalar_quantity("s", np.arange(3.0))
    names = q.options.field_names()
    assert _gated("isoline_darkness", q.options, names)
    assert not _gated("cmap", q.options, names)
    q.set_isolines_enabled(True)
    assert not _gated("isoline_darkness", q.options, names)


def test_every_structure_and_quantity_draws(imgui_frame):
    from sciscope.ui.structure_panel import StructurePanel
    from sciscope.ui.view_panel import ViewPanel

    pc, mesh, curve = _demo_structures()
    panel = StructurePanel()
    for item in (pc, mesh, curve, *pc.quantities.values(), *mesh.quantities.values()):
        panel.expand(item)
    ViewPanel().update()
    panel.update()  # opens every node: every options dataclass is drawn generically
    assert set(panel.checkbox_rects) == {"Point Cloud/pc", "Surface Mesh/m",
                                         "Curve Network/cn"}
