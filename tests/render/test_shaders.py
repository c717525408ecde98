"""Every entry shader composes and compiles in every variant it is used with."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.materials import BUILTIN_MATERIALS
from sciscope.render.engine import get_engine
from sciscope.render.shader import EARLY_DEPTH_FEATURE, compose, variant

pytestmark = pytest.mark.render

ENTRIES = ["point_cloud.wgsl", "surface_mesh.wgsl", "curve_network.wgsl", "ground.wgsl",
           "composite.wgsl", "volume_grid.wgsl", "render_image.wgsl", "vectors.wgsl",
           "point_splat.wgsl", "curve_splat.wgsl", "vector_splat.wgsl"]
#: the splat entries' variants (render/splat.py)
SPLAT_VARIANTS = [variant(entry, *defines)
                  for entry in ("point_splat.wgsl", "curve_splat.wgsl", "vector_splat.wgsl")
                  for defines in ((), ("PACKED_HITS",), ("SPLAT_TOGETHER",),
                                  ("PACKED_HITS", "SPLAT_TOGETHER"))]
#: entries whose impostors are rasterized at their nearest depth, with early depth tests
EARLY_DEPTH_ENTRIES = ("point_cloud.wgsl", "point_batch.wgsl", "point_splat.wgsl",
                       "curve_network.wgsl", "vectors.wgsl")


@pytest.mark.parametrize("entry", [*ENTRIES, "point_batch.wgsl"])
@pytest.mark.parametrize("early_depth", [False, True])
def test_entry_composes_without_directives_left(entry, early_depth):
    code = compose(entry, early_depth)
    assert "#include" not in code and "#struct" not in code and "#early" not in code
    assert "#if" not in code and "#else" not in code and "#endif" not in code
    if entry in EARLY_DEPTH_ENTRIES:
        assert ("@early_depth_test(greater_equal)" in code) == early_depth
    if early_depth and EARLY_DEPTH_FEATURE not in get_engine().device.features:
        return  # the device cannot compile the attribute
    # Each shared struct is declared once.
    assert code.count("struct CameraUniforms") <= 1
    get_engine().device.create_shader_module(code=code)


@pytest.mark.parametrize("entry", SPLAT_VARIANTS)
def test_splat_variants_compose_and_compile(entry):
    code = compose(entry)
    packed = "PACKED_HITS" in entry
    assert ("atomic<u64>" in code) == packed
    assert ("fn cs_id" in code) != packed  # one pass with packed hits
    assert ("var<workgroup> w_work" in code) == ("SPLAT_TOGETHER" in entry)
    if packed and not {"shader-int64", "shader-int64-atomic-all-ops"} <= \
            get_engine().device.features:
        return
    get_engine().device.create_shader_module(code=code)


def test_conditional_lines_follow_the_defines(monkeypatch):
    from sciscope.render import shader

    text = "a\n#if X\nb\n#if !Y\nc\n#else\nd\n#endif\n#else\ne\n#endif\nf"
    monkeypatch.setattr(shader, "read_source", lambda path: text)
    assert compose("t.wgsl").split() == ["a", "e", "f"]
    assert compose(variant("t.wgsl", "X")).split() == ["a", "b", "c", "f"]
    assert compose(variant("t.wgsl", "X", "Y")).split() == ["a", "b", "d", "f"]
    for broken in ("#if X\na", "a\n#endif", "#else"):
        monkeypatch.setattr(shader, "read_source", lambda path, text=broken: text)
        with pytest.raises(ValueError, match="#"):
            compose("t.wgsl")


def test_point_cloud_variants_render(offscreen_128):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.random.default_rng(0).normal(size=(50, 3)))
    pc.add_scalar_quantity("s", np.arange(50.0))
    pc.add_color_quantity("c", np.random.default_rng(1).random((50, 3)))
    pc.add_scalar_quantity("r", np.linspace(0.5, 1, 50))
    for mode, quantity, radii, material in itertools.product(
        ("sphere", "quad"), (None, "s", "c"), (False, True), ("clay", "flat")
    ):
        pc.set_point_render_mode(mode)
        pc.set_material(material)
        for q in pc.quantities.values():
            q.set_enabled(False)
        if quantity:
            pc.get_quantity(quantity).set_enabled(True)
        if radii:
            pc.set_point_radius_quantity("r")
        else:
            pc.clear_point_radius_quantity()
        assert ps.screenshot_to_buffer()[..., 3].any()


@pytest.mark.parametrize("material", BUILTIN_MATERIALS)
def test_every_material_renders(offscreen_128, material):
    ps.set_ground_plane_mode("none")
    pc = ps.register_point_cloud("p", np.zeros((1, 3)), material=material)
    pc.set_radius(0.5, relative=False)
    ps.look_at((0, 0, 3), (0, 0, 0))
    img = ps.screenshot_to_buffer()
    assert img[64, 64, 3] == 255


def test_mesh_location_variants_render(offscreen_128):
    ps.set_ground_plane_mode("none")
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    mesh = ps.register_surface_mesh("m", V, [[0, 1, 2, 3]])
    counts = mesh.element_counts()
    for loc, n in counts.items():
        mesh.add_scalar_quantity(f"s_{loc}", np.arange(n, dtype=float), defined_on=loc,
                                 enabled=True)
        assert ps.screenshot_to_buffer()[..., 3].any()
    for loc in ("vertices", "faces"):
        mesh.add_color_quantity(f"c_{loc}", np.ones((counts[loc], 4)) * 0.5, defined_on=loc,
                                enabled=True)
        assert ps.screenshot_to_buffer()[..., 3].any()
