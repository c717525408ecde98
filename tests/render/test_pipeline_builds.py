"""A first frame builds its pipelines on worker threads and draws the same picture."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import sciscope as ps
from sciscope.render.engine import get_engine

pytestmark = pytest.mark.render


def _forget_pipelines(shared, shader: str) -> None:
    """As in a new process: no pipeline of ``shader`` (or of its variants) made yet."""
    for key in [k for k in shared._pipelines if str(k[0]).split("?")[0] == shader]:
        del shared._pipelines[key]


def _record_builds(monkeypatch, events: list) -> None:
    """Append ("made", label, thread) for each render pipeline made and ("submitted",) for
    each build handed to a worker."""
    from sciscope.render import pipeline_builds

    device = get_engine().device
    create, submit = device.create_render_pipeline, pipeline_builds.submit

    def recording(**kwargs):
        events.append(("made", kwargs.get("label"), threading.current_thread().name))
        return create(**kwargs)

    monkeypatch.setattr(device, "create_render_pipeline", recording)
    monkeypatch.setattr(pipeline_builds, "submit",
                        lambda build: (events.append(("submitted",)), submit(build))[1])


def _record_asks(monkeypatch, events: list, shader: str) -> None:
    """Append ("asked", "soon" | "now") for each scene-pass pipeline of ``shader`` asked
    for (built or not)."""
    shared = get_engine().frame_graph.shared
    asked = type(shared).pipeline

    def pipeline(self, key, build, soon=False):
        if str(key[0]).startswith(shader) and not key[5]:  # not the pick pass
            events.append(("asked", "soon" if soon else "now"))
        return asked(self, key, build, soon)

    monkeypatch.setattr(type(shared), "pipeline", pipeline)


def _record_calls(monkeypatch, events: list, owner, name: str) -> None:
    """Append (name,) each time ``owner.name`` is called."""
    original = getattr(owner, name)
    monkeypatch.setattr(owner, name, lambda *args: (events.append((name,)), original(*args))[1])


def test_first_frame_pipelines_come_from_worker_threads(offscreen_128, monkeypatch):
    device = get_engine().device
    create = device.create_render_pipeline
    made_on = []

    def recording(**kwargs):
        made_on.append((kwargs.get("label"), threading.current_thread().name))
        return create(**kwargs)

    monkeypatch.setattr(device, "create_render_pipeline", recording)
    graph = get_engine().frame_graph  # as in a new process: none of these pipelines made
    graph.composite._pipelines.clear()
    graph.ground._pipelines.clear()
    _forget_pipelines(graph.shared, "curve_network.wgsl")
    nodes = np.array([[0, 0, 0], [1, 0.2, 0], [1, 1, 0.3], [0, 1, 0]], float)
    cn = ps.register_curve_network("c", nodes, "loop", radius=0.07, enabled=True)
    cn.set_material("mud")
    first = ps.screenshot_to_buffer(transparent_bg=True)  # a frame with a composite pass
    workers = {label for label, thread in made_on if thread.startswith("sciscope-pipeline")}
    assert {"composite", "ground", "curve_network.wgsl"} <= workers, made_on
    monkeypatch.setattr(device, "create_render_pipeline", create)
    again = ps.screenshot_to_buffer(transparent_bg=True)
    assert np.array_equal(first, again)
    assert (first[..., :3].astype(int).sum(-1) > 0).sum() > 500



def test_a_new_splatted_clouds_module_is_prefetched(offscreen_128, monkeypatch):
    from sciscope.render import frame as frame_module
    from sciscope.render import shader, splat

    monkeypatch.setattr(splat, "SPLAT_MIN_ELEMENTS", 1)
    device = get_engine().device
    for key in [k for k in shader._modules if k[0] == id(device) and "point_splat" in k[1]]:
        del shader._modules[key]
    create = device.create_shader_module
    made = []
    prefetched = []
    prefetch = shader.prefetch_module

    def recording(**kwargs):
        made.append(kwargs.get("label"))
        return create(**kwargs)

    def prefetch_recorded(device, entry):
        prefetched.append((entry, len(made)))
        prefetch(device, entry)

    monkeypatch.setattr(device, "create_shader_module", recording)
    monkeypatch.setattr(frame_module, "prefetch_module", prefetch_recorded)
    pts = np.random.default_rng(3).normal(size=(400, 3))
    ps.register_point_cloud("p", pts, radius=0.02)
    ps.screenshot_to_buffer(transparent_bg=False)
    assert get_engine().frame_graph.splats.active, "the cloud was not splatted"
    # Asked for when the renderer was made, before any splat module existed; made once.
    asked = [made_so_far for entry, made_so_far in prefetched if "point_splat" in entry]
    assert asked, prefetched
    assert not any("point_splat" in label for label in made[:asked[0]]), made
    assert sum("point_splat" in label for label in made) == 1, made


def test_threads_asking_for_one_module_compile_it_once():
    import time

    from sciscope.render import shader

    device = get_engine().device
    calls = []

    class SlowDevice:  # the real device, slow to compile, so that the threads meet
        features = device.features

        def create_shader_module(self, **kwargs):
            calls.append(kwargs["label"])
            time.sleep(0.05)
            return device.create_shader_module(**kwargs)

    slow = SlowDevice()
    results = []
    threads = [threading.Thread(target=lambda: results.append(
        shader.shader_module(slow, "composite.wgsl"))) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert calls == ["composite.wgsl"]
    assert len(results) == 4 and all(r is results[0] for r in results)
    shader._modules.pop((id(slow), "composite.wgsl"))


def test_a_new_volume_grid_starts_its_cube_pipeline_before_its_sync(offscreen_128,
                                                                    monkeypatch):
    """The grid draws its cubes outside the pass's gathered draws: its pipeline is started
    on a worker before the first sync instead of being built in the draw."""
    from sciscope.render.volume_grid import VolumeGridRenderer

    _forget_pipelines(get_engine().frame_graph.shared, VolumeGridRenderer.shader)
    events = []
    _record_builds(monkeypatch, events)
    _record_calls(monkeypatch, events, VolumeGridRenderer, "sync")
    grid = ps.register_volume_grid("g", (6, 6, 6), (-1, -1, -1), (1, 1, 1))
    grid.add_scalar_quantity("x", np.linspace(0, 1, 216).reshape(6, 6, 6),
                             defined_on="nodes", enabled=True)
    first = ps.screenshot_to_buffer(transparent_bg=False)
    made = [e for e in events if e[0] == "made" and e[1] == VolumeGridRenderer.shader]
    assert made and all(thread.startswith("sciscope-pipeline") for _, _, thread in made)
    assert events.index(("submitted",)) < events.index(("sync",)), events
    monkeypatch.undo()
    assert np.array_equal(first, ps.screenshot_to_buffer(transparent_bg=False))
    assert (np.abs(first[..., :3].astype(int) - first[0, 0, :3]).sum(-1) > 30).sum() > 500


def test_a_point_batch_builds_its_pipeline_on_a_worker_before_its_clouds_sync(offscreen_128,
                                                                            monkeypatch):
    """Many small clouds share one draw (point_batch.py): its pipeline is asked for before
    the clouds' renderers are made and built on a worker, not on the drawing thread in the
    draw."""
    from sciscope.render import point_batch
    from sciscope.render.point_cloud import PointCloudRenderer

    _forget_pipelines(get_engine().frame_graph.shared, "point_batch.wgsl")
    events = []
    _record_builds(monkeypatch, events)
    _record_asks(monkeypatch, events, "point_batch.wgsl")
    _record_calls(monkeypatch, events, PointCloudRenderer, "__init__")
    _record_calls(monkeypatch, events, point_batch.PointBatch, "_upload_geometry")
    rng = np.random.default_rng(3)
    for i in range(point_batch.MIN_CLOUDS + 2):
        ps.register_point_cloud(f"c{i}", rng.normal(size=(30, 3)) * 0.2 + [i - 5, 0, 0])
    first = ps.screenshot_to_buffer(transparent_bg=False)
    made = [e for e in events if e[0] == "made" and e[1] == "point_batch.wgsl"]
    assert len(made) == 1 and made[0][2].startswith("sciscope-pipeline"), events
    assert events.index(("asked", "soon")) < events.index(("__init__",)), events
    assert events.index(("submitted",)) < events.index(("_upload_geometry",)), events
    assert get_engine().frame_graph.point_batches.taken  # drawn by the batch
    monkeypatch.undo()
    assert np.array_equal(first, ps.screenshot_to_buffer(transparent_bg=False))
    assert (np.abs(first[..., :3].astype(int) - first[0, 0, :3]).sum(-1) > 30).sum() > 200


@pytest.mark.parametrize("what", ["vertex scalar", "face scalar", "one color"])
def test_a_new_mesh_starts_its_draw_pipeline_before_its_sync(offscreen_128, monkeypatch,
                                                             what):
    """A mesh whose first frame's culled side is known (small: never analyzed) starts its
    opaque pipeline on a worker before its first sync (its uploads), and that pipeline
    is the one its draw uses: no other one is built for it."""
    from sciscope.render.surface_mesh import SurfaceMeshRenderer

    _forget_pipelines(get_engine().frame_graph.shared, "surface_mesh.wgsl")
    events = []
    _record_builds(monkeypatch, events)
    _record_asks(monkeypatch, events, "surface_mesh.wgsl")
    _record_calls(monkeypatch, events, SurfaceMeshRenderer, "sync")
    verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0.2], [0, 1, 0.1]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    mesh = ps.register_surface_mesh("m", verts, faces)
    if what == "vertex scalar":
        mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    elif what == "face scalar":
        mesh.add_scalar_quantity("f", np.array([0.0, 1.0]), defined_on="faces", enabled=True)
    first = ps.screenshot_to_buffer(transparent_bg=False)
    made = [e for e in events if e[0] == "made" and str(e[1]).startswith("surface_mesh.wgsl")]
    assert len(made) == 1, events  # the one started before the sync, drawn with
    assert events.index(("asked", "soon")) < events.index(("sync",)), events
    monkeypatch.undo()
    assert np.array_equal(first, ps.screenshot_to_buffer(transparent_bg=False))
    assert (np.abs(first[..., :3].astype(int) - first[0, 0, :3]).sum(-1) > 30).sum() > 300


@pytest.mark.parametrize("what", ["cloud", "cloud with a scalar", "tubes", "lines",
                                  "tubes with an edge scalar"])
def test_new_clouds_and_curves_start_their_draw_pipelines_before_their_sync(
        offscreen_128, monkeypatch, what):
    """A small (rasterized) opaque cloud or curve network starts its draws' pipelines on
    workers before its first sync, and draws with exactly those: none other is built."""
    from sciscope.render.curve_network import CurveNetworkRenderer
    from sciscope.render.point_cloud import PointCloudRenderer

    kind = PointCloudRenderer if what.startswith("cloud") else CurveNetworkRenderer
    _forget_pipelines(get_engine().frame_graph.shared, kind.shader)
    events = []
    _record_builds(monkeypatch, events)
    _record_asks(monkeypatch, events, kind.shader)
    _record_calls(monkeypatch, events, kind, "sync")
    nodes = np.array([[0, 0, 0], [1, 0.2, 0], [1, 1, 0.3], [0, 1, 0], [0.5, 0.5, 0.5]], float)
    if kind is PointCloudRenderer:
        cloud = ps.register_point_cloud("p", nodes, radius=0.08)
        if what.endswith("scalar"):
            cloud.add_scalar_quantity("z", nodes[:, 2], enabled=True)
        draws = 1
    else:
        curve = ps.register_curve_network("c", nodes, "loop", radius=0.03)
        if what == "lines":
            curve.set_render_mode("line")
        if what.endswith("scalar"):
            curve.add_scalar_quantity("e", np.arange(5.0), defined_on="edges", enabled=True)
        draws = 1 if what == "lines" else 2
    first = ps.screenshot_to_buffer(transparent_bg=False)
    made = [e for e in events if e[0] == "made" and str(e[1]).startswith(kind.shader)]
    assert len(made) == draws, events  # the ones started before the sync, drawn with
    assert all(thread.startswith("sciscope-pipeline") for _, _, thread in made), events
    assert events.index(("asked", "soon")) < events.index(("sync",)), events
    monkeypatch.undo()
    assert np.array_equal(first, ps.screenshot_to_buffer(transparent_bg=False))
    assert (np.abs(first[..., :3].astype(int) - first[0, 0, :3]).sum(-1) > 30).sum() > 100


def test_a_new_closed_mesh_starts_its_analysis_before_its_sync(offscreen_128, monkeypatch):
    """A closed mesh whose first frame finds its hidden side (on a CPU adapter) learns
    that it is closed and starts its pieces and its facing-out pipeline before its first
    sync, so both run beside the sync's uploads; the frame still culls its hidden side."""
    import trimesh

    from sciscope.render import surface_mesh
    from sciscope.render.device import on_a_gpu
    from sciscope.render.surface_mesh import SurfaceMeshRenderer

    if on_a_gpu(surface_mesh.SIDE_ANALYSIS_IN_BACKGROUND):
        pytest.skip("GPU adapters find the hidden side on a worker, after the first frame")
    shared = get_engine().frame_graph.shared
    _forget_pipelines(shared, "surface_mesh.wgsl")
    events = []
    pieces, sync, asked = (surface_mesh.vertex_pieces_soon, SurfaceMeshRenderer.sync,
                           type(shared).pipeline)

    def pipeline(self, key, build, soon=False):
        if str(key[0]).startswith("surface_mesh.wgsl") and not key[5] and soon:
            events.append(("asked", key[2] if len(key) > 2 else None))
        return asked(self, key, build, soon)

    monkeypatch.setattr(surface_mesh, "vertex_pieces_soon",
                        lambda *a: (events.append(("pieces",)), pieces(*a))[1])
    monkeypatch.setattr(type(shared), "pipeline", pipeline)
    monkeypatch.setattr(SurfaceMeshRenderer, "sync",
                        lambda self, frame: (events.append(("sync",)), sync(self, frame))[1])
    sphere = trimesh.creation.icosphere(subdivisions=5)  # 20,480 faces: analyzed
    assert len(sphere.faces) >= surface_mesh.CULL_MIN_TRIANGLES
    ps.register_surface_mesh("sphere", sphere.vertices, sphere.faces)
    first = ps.screenshot_to_buffer(transparent_bg=False)
    sync_at = events.index(("sync",))
    assert events.index(("pieces",)) < sync_at, events
    assert any(e[0] == "asked" for e in events[:sync_at]), events
    renderer = get_engine().frame_graph.renderers[id(ps.get_surface_mesh("sphere"))]
    assert renderer.stats["hidden_side_culls"] >= 1
    assert np.array_equal(first, ps.screenshot_to_buffer(transparent_bg=False))


def test_a_pretty_first_frame_builds_its_peeling_pipelines_on_workers(offscreen_128,
                                                                      monkeypatch):
    """A translucent mesh in 'pretty' mode starts its peeling draw's pipeline before its
    first sync, and the layers' blends, the ground (under the layers: the mesh is above
    it) and the composite are built on workers too: the first frame makes none of them on
    the drawing thread."""
    from sciscope.render.surface_mesh import SurfaceMeshRenderer

    device = get_engine().device
    graph = get_engine().frame_graph
    graph.composite._pipelines.clear()
    graph.ground._pipelines.clear()
    graph.peel._pipelines.clear()
    _forget_pipelines(graph.shared, "surface_mesh.wgsl")
    events = []
    create, sync = device.create_render_pipeline, SurfaceMeshRenderer.sync

    def recording(**kwargs):
        events.append(("made", str(kwargs.get("label")), threading.current_thread().name))
        return create(**kwargs)

    monkeypatch.setattr(device, "create_render_pipeline", recording)
    monkeypatch.setattr(SurfaceMeshRenderer, "sync",
                        lambda self, frame: (events.append(("sync",)), sync(self, frame))[1])
    verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0.2], [0, 1, 0.1]], float)
    mesh = ps.register_surface_mesh("m", verts, np.array([[0, 1, 2], [0, 2, 3]]))
    mesh.add_scalar_quantity("z", verts[:, 2], enabled=True)
    mesh.set_transparency(0.5)
    ps.set_transparency_mode("pretty")
    first = ps.screenshot_to_buffer(transparent_bg=False)
    made = [e for e in events if e[0] == "made"]
    labels = {label.split("?")[0] for _, label, _ in made}
    assert {"surface_mesh.wgsl", "peel under", "peel over", "ground",
            "composite"} <= labels, made
    on_main = [label for _, label, thread in made if not thread.startswith("sciscope-pipeline")]
    assert on_main == [], made
    mesh_builds = [i for i, e in enumerate(events) if e[0] == "made"
                   and e[1].startswith("surface_mesh.wgsl")]
    assert len(mesh_builds) == 1, events  # the one started before the sync, drawn with
    assert get_engine().frame_graph.peel.passes_drawn >= 1
    monkeypatch.setattr(device, "create_render_pipeline", create)
    assert np.array_equal(first, ps.screenshot_to_buffer(transparent_bg=False))
    assert (np.abs(first[..., :3].astype(int) - first[0, 0, :3]).sum(-1) > 30).sum() > 300


def test_a_pipeline_built_late_keeps_the_format_it_was_asked_for(offscreen_128, monkeypatch):
    """A frame first meant to draw straight into the 8-bit output switches to the HDR
    target once it finds a translucent structure; a pipeline asked for before that and
    built on a worker after it is still built for the format of its cache key (a bundle
    of a later frame with that format would otherwise get a pipeline of another)."""
    from sciscope.render import pipeline_builds
    from sciscope.render.frame import FrameContext

    device = get_engine().device
    shared = get_engine().frame_graph.shared
    _forget_pipelines(shared, "surface_mesh.wgsl")
    switched = threading.Event()
    submit, create = pipeline_builds.submit, device.create_render_pipeline
    built_for = {}

    def late(build):  # every build waits until the frame has switched its format
        return submit(lambda: (switched.wait(5), build())[1])

    def recording(**kwargs):
        pipeline = create(**kwargs)
        built_for[id(pipeline)] = kwargs["fragment"]["targets"][0]["format"]
        return pipeline

    def setattr_noting_switch(self, name, value):
        if name == "color_format" and "after_submit" in vars(self):
            switched.set()
        object.__setattr__(self, name, value)

    monkeypatch.setattr(pipeline_builds, "submit", late)
    monkeypatch.setattr(device, "create_render_pipeline", recording)
    monkeypatch.setattr(FrameContext, "__setattr__", setattr_noting_switch)
    verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0.2], [0, 1, 0.1]], float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    ps.register_surface_mesh("opaque", verts, faces)
    ps.register_surface_mesh("translucent", verts + 0.5, faces).set_transparency(0.5)
    ps.set_transparency_mode("simple")
    image = ps.screenshot_to_buffer(transparent_bg=False)
    assert switched.is_set()  # (the frame did switch)
    switched.set()
    checked = 0
    for key, pipeline in list(shared._pipelines.items()):
        if str(key[0]).startswith("surface_mesh.wgsl"):
            pipeline = pipeline_builds.resolved(pipeline)
            assert built_for.get(id(pipeline), key[-1]) == key[-1], key
            checked += id(pipeline) in built_for
    assert checked >= 2  # the one started before the switch and the one drawn after it
    assert (np.abs(image[..., :3].astype(int) - image[0, 0, :3]).sum(-1) > 30).sum() > 300
