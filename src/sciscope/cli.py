"""Command line: ``sciscope demo`` and ``sciscope view FILE...``.

Both open a window when a display exists; with ``--output`` (or ``--headless``, or when
there is no display) they write a PNG instead and print its absolute path.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from typing import Any

EXIT_OK, EXIT_FAILURE, EXIT_USAGE = 0, 1, 2
DEFAULT_VIEW_OUTPUT = "sciscope-view.png"
DEFAULT_DEMO_OUTPUT = "sciscope-demo.png"


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(p) for p in text.lower().split("x"))
    except ValueError:
        msg = f"expected WIDTHxHEIGHT, e.g. 1280x720, got {text!r}"
        raise argparse.ArgumentTypeError(msg) from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"width and height must be in [1, 16384], got {text!r}")
    return w, h


def _png_path(text: str) -> str:
    if os.path.splitext(text)[1].lower() not in (".png", ".jpg", ".jpeg", ".bmp", ".tga"):
        raise argparse.ArgumentTypeError(f"expected an image path ending in .png, got {text!r}")
    return text


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="sciscope", description="View 3D geometry data: meshes, point clouds, volumes.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"sciscope {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    demo = sub.add_parser("demo", help="show a demo scene made from generated data",
                          description="Show a demo scene (torus, point coil, polygon sphere).")
    _add_output_options(demo, DEFAULT_DEMO_OUTPUT)

    view = sub.add_parser("view", help="view mesh, point cloud and volume files",
                          description="Load each file and show it: VTK files (.vtu, .vtk, "
                          ".vti, ...) through pyvista, .mesh/.msh/... through meshio, "
                          "the rest (.ply, .obj, .stl, .glb, ...) through trimesh.")
    view.add_argument("files", nargs="+", metavar="FILE", help="mesh, point cloud or volume files")
    _add_output_options(view, DEFAULT_VIEW_OUTPUT)
    parser.epilog = _commands_summary(sub)
    return parser


def _add_output_options(command: argparse.ArgumentParser, default_output: str) -> None:
    """The window-or-image options that ``demo`` and ``view`` share."""
    command.add_argument("--screenshot", "--output", "-o", dest="output", type=_png_path,
                         metavar="PNG", help="render headless, write the image to PNG and "
                         "exit (--output is an alias)")
    command.add_argument("--headless", action="store_true",
                         help=f"never open a window; write {default_output} (or --screenshot)")
    command.add_argument("--size", type=_size, default=(1280, 720), metavar="WxH",
                         help="window / image size in pixels (default 1280x720)")


def _commands_summary(sub: Any) -> str:
    """Every command's options, one line each, for ``sciscope --help``."""
    lines = ["commands and their options (see `sciscope COMMAND --help`):"]
    for command in sub.choices.values():
        usage = command.format_usage().split(":", 1)[1].split()
        lines.append(f"  {' '.join(usage)}")
        for action in command._actions:
            if action.help and action.option_strings and "--help" not in action.option_strings:
                metavar = f" {action.metavar}" if action.metavar else ""
                flags = ", ".join(action.option_strings)
                lines.append(f"      {flags}{metavar}: {action.help}")
            elif action.help and not action.option_strings:
                lines.append(f"      {action.metavar}: {action.help}")
    return "\n".join(lines)


def _error(message: str) -> None:
    print(f"sciscope: error: {message}", file=sys.stderr)


# --- loading ----------------------------------------------------------------------------

def _unique_name(base: str, taken: set[str]) -> str:
    name, i = base, 2
    while name in taken:
        name, i = f"{base} ({i})", i + 1
    taken.add(name)
    return name


def _register_geometry(geom: Any, name: str) -> str | None:
    """Register one trimesh object; returns a note when it is skipped."""
    import numpy as np
    import trimesh

    import sciscope as ps

    if isinstance(geom, trimesh.Trimesh):
        if len(geom.faces) == 0:
            if len(geom.vertices) == 0:
                return f"{name}: empty mesh, skipped"
            ps.register_point_cloud(name, np.asarray(geom.vertices))
            return None
        mesh = ps.register_surface_mesh(name, np.asarray(geom.vertices), np.asarray(geom.faces))
        visual = getattr(geom, "visual", None)
        kind = getattr(visual, "kind", None)
        if kind == "vertex":
            colors = np.asarray(visual.vertex_colors)[:, :3]
            mesh.add_color_quantity("vertex colors", colors, defined_on="vertices", enabled=True)
        elif kind == "face":
            colors = np.asarray(visual.face_colors)[:, :3]
            mesh.add_color_quantity("face colors", colors, defined_on="faces", enabled=True)
        return None
    if isinstance(geom, trimesh.PointCloud):
        if len(geom.vertices) == 0:
            return f"{name}: empty point cloud, skipped"
        cloud = ps.register_point_cloud(name, np.asarray(geom.vertices))
        colors = getattr(geom, "colors", None)
        if colors is not None and len(colors) == len(geom.vertices):
            cloud.add_color_quantity("colors", np.asarray(colors)[:, :3], enabled=True)
        return None
    return f"{name}: {type(geom).__name__} is not a mesh or point cloud, skipped"


#: extensions read by pyvista (meshio when pyvista is absent), and by meshio
VTK_EXTENSIONS = (".vtk", ".vtu", ".vtp", ".vts", ".vtr", ".vti", ".vtm")
MESHIO_EXTENSIONS = (".mesh", ".meshb", ".msh", ".inp", ".xdmf", ".xmf", ".med", ".exo",
                     ".e", ".su2", ".bdf", ".nas", ".ele", ".node", ".ugrid")


def _read_volume_format(path: str, name: str) -> bool:
    """Read a VTK / meshio format through pyvista or meshio and ``sciscope.register`` it
    (volumes become VolumeMesh / VolumeGrid, multi-block files a group); False for other
    extensions."""
    import importlib.util

    import sciscope as ps

    ext = os.path.splitext(path)[1].lower()
    if ext in VTK_EXTENSIONS and importlib.util.find_spec("pyvista") is not None:
        import pyvista

        ps.register(pyvista.read(path), name)
        return True
    if ext in VTK_EXTENSIONS + MESHIO_EXTENSIONS:
        from .adapters import require

        ps.register(require("meshio").read(path), name)
        return True
    return False


def load_files(paths: Sequence[str]) -> int:
    """Register every mesh, point cloud and volume found in ``paths``; returns how many."""
    import trimesh

    taken: set[str] = set()
    count = 0
    for path in paths:
        base = os.path.basename(path)
        if os.path.splitext(path)[1].lower() in VTK_EXTENSIONS + MESHIO_EXTENSIONS:
            _read_volume_format(path, _unique_name(base, taken))
            count += 1
            continue
        loaded = trimesh.load(path)
        if isinstance(loaded, trimesh.Scene):
            items = list(loaded.dump()) if loaded.geometry else []
            multi = len(items) > 1
            pieces = [(f"{base}:{i}" if multi else base, g) for i, g in enumerate(items)]
        else:
            pieces = [(base, loaded)]
        for name, geom in pieces:
            note = _register_geometry(geom, _unique_name(name, taken))
            if note is None:
                count += 1
            else:
                print(f"sciscope: {note}", file=sys.stderr)
    return count


# --- output -----------------------------------------------------------------------------

def _present(output: str | None, headless: bool, default_output: str) -> int:
    """Open the window, or write the image when asked to or when there is no display."""
    import sciscope as ps

    from .app import window

    if output is None and not headless:
        if window.has_display():
            try:
                window.show()
                return EXIT_OK
            except RuntimeError as exc:  # a display is set but no window opens there
                print(f"sciscope: {exc}", file=sys.stderr)
        print("sciscope: no window; writing an image instead", file=sys.stderr)
    path = os.path.abspath(output or default_output)
    ps.screenshot(path, transparent_bg=False)
    print(path)
    return EXIT_OK


def _cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    headless = True if (args.headless or args.output is not None) else None
    run_demo(args.output or DEFAULT_DEMO_OUTPUT, headless=headless, width=args.size[0],
             height=args.size[1])
    return EXIT_OK


def _cmd_view(args: argparse.Namespace) -> int:
    import sciscope as ps

    missing = [p for p in args.files if not os.path.exists(p)]
    if missing:
        for p in missing:
            _error(f"file not found: {p}")
        return EXIT_USAGE
    not_files = [p for p in args.files if not os.path.isfile(p)]
    if not_files:
        for p in not_files:
            _error(f"not a file: {p}")
        return EXIT_USAGE
    ps.set_window_size(*args.size)
    try:
        count = load_files(args.files)
    except (ValueError, TypeError, KeyError, OSError, NotImplementedError, ImportError) as exc:
        _error(f"could not read the input: {exc}")
        return EXIT_FAILURE
    if count == 0:
        _error("no mesh or point cloud found in the input")
        return EXIT_FAILURE
    return _present(args.output, args.headless, DEFAULT_VIEW_OUTPUT)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sciscope`` command; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        if args.command == "demo":
            return _cmd_demo(args)
        return _cmd_view(args)
    except RuntimeError as exc:  # no GPU adapter, no window
        _error(str(exc))
        return EXIT_FAILURE
    except KeyboardInterrupt:
        return 130
