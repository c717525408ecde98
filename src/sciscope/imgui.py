"""``import sciscope.imgui as psim``: imgui for user callbacks, under both spellings.

polyscope's ``psim`` spells Dear ImGui the C++ way: ``psim.Button``, ``psim.SliderFloat``,
``psim.ImGuiWindowFlags_NoTitleBar``, ``psim.ImGuiKey_A``. imgui-bundle, which draws
sciscope's UI, spells it the Python way: ``imgui.button``, ``imgui.WindowFlags_.no_title_bar``,
``imgui.Key.a``. This module answers both: imgui-bundle's own names as they are, and each
CamelCase name as the imgui-bundle call or constant it names, adapted where polyscope's
binding differs (sizes and positions as plain tuples, vectors returned as tuples,
``Selectable`` returning only whether it was clicked). Importing ``sciscope`` alone does
not load imgui-bundle.
"""

from __future__ import annotations

import enum
import functools
import re
from typing import Any

from imgui_bundle import imgui as _imgui

# Names whose snake_case spelling is not the mechanical one.
_RENAMED = {
    "ColorConvertHSVtoRGB": "color_convert_hsv_to_rgb",
    "ColorConvertRGBtoHSV": "color_convert_rgb_to_hsv",
    "ColorConvertU32ToFloat4": "color_convert_u32_to_float4",
    "ColorConvertFloat4ToU32": "color_convert_float4_to_u32",
}

_WORD_START = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])")


def snake_case(name: str) -> str:
    """``SliderFloat3`` -> ``slider_float3``, ``GetIO`` -> ``get_io``."""
    return _RENAMED.get(name) or _WORD_START.sub("_", name).lower()


def _constant(module: Any, prefix: str, name: str) -> Any:
    """``ImGuiWindowFlags_NoTitleBar`` -> ``imgui.WindowFlags_.no_title_bar``;
    ``ImGuiKey_A`` -> ``imgui.Key.a``; ``ImGuiKey_0`` -> ``imgui.Key._0``."""
    kind, _, member = name[len(prefix):].partition("_")
    if kind == "Mod":  # ImGuiMod_Ctrl: imgui.Key.mod_ctrl
        kind, member = "Key", "Mod" + member
    enum = getattr(module, kind + "_", None) or getattr(module, kind, None)
    if enum is None:
        raise AttributeError(name)
    if not member:  # the enum itself: ImGuiCol_, ImGuiKey
        return enum
    for spelling in (snake_case(member), "_" + member.lower(), member.lower()):
        if hasattr(enum, spelling):
            return getattr(enum, spelling)
    raise AttributeError(name)


def _vec2(value: Any) -> Any:
    """A 2-tuple or list of numbers as an ImVec2 (polyscope's sizes and positions)."""
    if isinstance(value, (tuple, list)) and len(value) == 2:
        return _imgui.ImVec2(float(value[0]), float(value[1]))
    return value


def _plain(value: Any) -> Any:
    """Vectors as polyscope's binding returns them: tuples."""
    if isinstance(value, list) or type(value) in (_imgui.ImVec2, _imgui.ImVec4):
        return tuple(value) if isinstance(value, list) else \
            tuple(getattr(value, c) for c in "xyzw"[:2 if type(value) is _imgui.ImVec2 else 4])
    return value


class _Fields:
    """An imgui-bundle struct (``IO``, ``Style``) read and written under polyscope's
    CamelCase field names: ``io.MousePos`` as a tuple, ``style.FramePadding = (4, 4)``,
    ``style.ScaleAllSizes(2)``; imgui-bundle's own names keep working."""

    __slots__ = ("_target",)

    def __init__(self, target: Any) -> None:
        object.__setattr__(self, "_target", target)

    def _field(self, name: str) -> str:
        if hasattr(self._target, name):
            return name
        if hasattr(self._target, snake_case(name)):
            return snake_case(name)
        raise AttributeError(f"imgui {type(self._target).__name__} has no field {name!r} "
                             f"(nor {snake_case(name)!r})")

    def __getattr__(self, name: str) -> Any:
        value = getattr(self._target, self._field(name))
        if callable(value):
            return _adapted(name, value) if name[:1].isupper() else value
        return _plain(value)

    def __setattr__(self, name: str, value: Any) -> None:
        field = self._field(name)
        current = getattr(self._target, field)
        if type(current) in (_imgui.ImVec2, _imgui.ImVec4) and type(value) is not type(current):
            value = type(current)(*(float(v) for v in value))
        setattr(self._target, field, value)


class _StyleFields(_Fields):
    """``Style`` with polyscope's whole-palette ``GetColors()`` / ``SetColors(colors)``:
    a list of RGBA tuples indexed by ``ImGuiCol_*``."""

    __slots__ = ()

    def GetColors(self) -> list:  # noqa: N802 (polyscope's spelling)
        return [_plain(self._target.color_(i)) for i in range(int(_imgui.Col_.count))]

    def SetColors(self, colors: Any) -> None:  # noqa: N802 (polyscope's spelling)
        for i, rgba in enumerate(colors):
            self._target.set_color_(i, _imgui.ImVec4(*(float(c) for c in rgba)))


def _takes_spec(func: Any) -> bool:
    """Whether imgui-bundle's ``func`` takes an implot ``spec`` (its signature says so)."""
    return "spec:" in (getattr(func, "__doc__", "") or "")


def _flags_to_spec(args: tuple, kwargs: dict) -> tuple:
    """implot under imgui-bundle takes an item's flags in ``spec=Spec(flags=...)`` where
    polyscope's takes ``flags``: a flags enum among the arguments, or ``flags=``, moves
    into the spec (for a function that :func:`_takes_spec`)."""
    if "spec" in kwargs:
        return args, kwargs
    flags = kwargs.pop("flags", None)
    kept = []
    for a in args:
        if isinstance(a, enum.Flag) and type(a).__name__.endswith("Flags_") \
                and "implot" in type(a).__module__:
            flags = a
        else:
            kept.append(a)
    if flags is not None:
        from imgui_bundle import implot

        kwargs["spec"] = implot.Spec(flags=int(flags))
    return tuple(kept), kwargs


def _adapted(name: str, func: Any) -> Any:
    """``func`` (imgui-bundle's) called the way polyscope's ``name`` is called."""
    params = _vec2_params(func)
    takes_spec = _takes_spec(func)

    @functools.wraps(func)
    def call(*args: Any, **kwargs: Any) -> Any:
        if params:
            args = tuple(_vec2(a) if i in params else a for i, a in enumerate(args))
            kwargs = {k: _vec2(v) if k in params else v for k, v in kwargs.items()}
        if takes_spec:
            args, kwargs = _flags_to_spec(args, kwargs)
        result = func(*args, **kwargs)
        if name == "Selectable":
            return result[0]  # polyscope's: whether it was clicked
        if type(result) is _imgui.Style:
            return _StyleFields(result)
        if type(result) is _imgui.IO:
            return _Fields(result)
        if type(result) is tuple and len(result) == 2:
            return result[0], _plain(result[1])  # (changed, vector) as polyscope's tuple
        return _plain(result)

    return call


def _vec2_params(func: Any) -> set:
    """The positions and names of ``func``'s ImVec2 parameters, from its signature line."""
    doc = (getattr(func, "__doc__", "") or "").split("\n", 1)[0]
    inside = doc[doc.find("(") + 1:doc.rfind(") ->")]
    found: set = set()
    for i, param in enumerate(p.strip() for p in re.split(r",\s*(?![^\[]*\])", inside)):
        pname, _, annotation = param.partition(":")
        if "ImVec2" in annotation and "Sequence" not in annotation:
            found.update((i, pname.strip()))
    return found


def polyscope_names(namespace: dict, module: Any, prefix: str):
    """A module's ``__getattr__`` and ``__dir__``: ``module``'s own names and polyscope's
    spellings of them (CamelCase calls, ``prefix``-named constants), each looked up once
    and kept in ``namespace`` (the module's globals)."""

    def lookup(name: str) -> Any:
        if hasattr(module, name):  # imgui-bundle's own names, ImVec2, its enums, ...
            value = getattr(module, name)
        elif name.startswith(prefix):
            value = _constant(module, prefix, name)
        elif name[:1].isupper() and hasattr(module, snake_case(name)):
            value = _adapted(name, getattr(module, snake_case(name)))
        else:
            raise AttributeError(f"module {module.__name__!r} has no attribute {name!r} "
                                 f"(nor {snake_case(name)!r})")
        namespace[name] = value
        return value

    def names() -> list[str]:
        return sorted(set(namespace) | set(dir(module)))

    return lookup, names


__getattr__, __dir__ = polyscope_names(globals(), _imgui, "ImGui")
