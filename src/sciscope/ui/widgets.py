"""Generic option widgets: one imgui widget per option field, applied through public setters.

A field ``name`` of ``owner.options`` gets a widget when ``owner`` has ``set_<name>``; the
widget reads the current value from the options object and hands a new value to that
setter, so validation runs exactly as for a script (there is no UI copy of any value).
The widget kind follows the value: bool -> checkbox, number -> drag (slider when the field
declares a ``range``), 3/4 floats named like a color -> color edit, two floats -> range
(a ``*location``: an x, y pair),
enum strings -> combo over the field's ``choices`` or its ``Literal`` alias.
"""

from __future__ import annotations

import dataclasses
import logging
import sys
from collections.abc import Callable, Sequence
from typing import Any, Literal, get_args, get_origin

from imgui_bundle import imgui

from ..core import typing as core_typing
from ..core.materials import material_names
from ..core.options import Scaled
from .colormap import colormap_combo

log = logging.getLogger("sciscope")

#: fields drawn elsewhere (the tree row) or not editable from a panel
SKIP_FIELDS = ("enabled", "transform")
ERROR_COLOR = imgui.ImVec4(1.0, 0.45, 0.4, 1.0)

#: the setter's error per widget id, shown under the widget until a value is accepted
errors: dict[str, str] = {}


def label_of(name: str) -> str:
    """The widget label of an option field: ``point_render_mode`` -> ``point render mode``."""
    return name.replace("_", " ")


def apply(key: str, setter: Callable[..., Any], *args: Any) -> bool:
    """Call a public setter; a rejected value is remembered for display, not raised."""
    try:
        setter(*args)
    except (ValueError, TypeError) as exc:
        errors[key] = str(exc)
        log.debug("sciscope UI: %s rejected: %s", key, exc)
        return False
    errors.pop(key, None)
    return True


def _literal_args(alias: Any) -> tuple[str, ...] | None:
    if get_origin(alias) is Literal:
        return tuple(str(a) for a in get_args(alias))
    return None


def enum_choices(owner: Any, field: dataclasses.Field) -> tuple[str, ...] | None:
    """Allowed strings of an enum option: ``choices`` metadata, else its ``Literal`` alias.

    The alias is found from the field's annotation or, for a field annotated ``str``, from
    the CamelCase of its name (``back_face_policy`` -> ``BackFacePolicy``), looked up in the
    owner's module, the options' module and :mod:`sciscope.core.typing`; last, the one
    alias ending in that name whose values hold the current value (``CurveRenderMode``).
    """
    choices = field.metadata.get("choices")
    if choices:
        return tuple(choices)
    if field.name == "material":
        return tuple(material_names())
    direct = _literal_args(field.type)
    if direct:
        return direct
    camel = "".join(part.capitalize() for part in field.name.split("_"))
    names = ([field.type] if isinstance(field.type, str) else []) + [camel]
    spaces = [vars(sys.modules[type(owner).__module__]),
              vars(sys.modules[type(owner.options).__module__]), vars(core_typing)]
    for name in names:
        for space in spaces:
            found = _literal_args(space.get(name))
            if found:
                return found
    # A prefixed alias (``render_mode`` -> ``CurveRenderMode``): the one holding the value.
    value = getattr(owner.options, field.name)
    matches = {args for space in spaces for name, alias in space.items()
               if name.endswith(camel) and (args := _literal_args(alias)) and value in args}
    return matches.pop() if len(matches) == 1 else None


def _gated(name: str, options: Any, names: Sequence[str]) -> bool:
    """Hide ``isoline_*`` options while ``isolines_enabled`` is off (any ``X_enabled``)."""
    for gate in names:
        if gate.endswith("_enabled") and gate != name and gate != "enabled":
            stem = gate[: -len("_enabled")].rstrip("s")
            if name.startswith(stem) and not getattr(options, gate):
                return True
    return False


def draw_options(owner: Any, skip: Sequence[str] = SKIP_FIELDS) -> None:
    """Draw a widget for every option of ``owner`` that has a public ``set_<name>``."""
    options = owner.options
    fields = dataclasses.fields(options)
    names = [f.name for f in fields]
    for field in fields:
        if field.name in skip or _gated(field.name, options, names):
            continue
        setter = getattr(owner, f"set_{field.name}", None)
        if callable(setter):
            draw_field(owner, field, setter)


def _number_widget(label: str, value: float, field: dataclasses.Field) -> tuple[bool, float]:
    lo_hi = field.metadata.get("range")
    if lo_hi is not None:
        return imgui.slider_float(label, float(value), float(lo_hi[0]), float(lo_hi[1]), "%.3g")
    speed = max(abs(float(value)) * 0.01, 0.01)
    return imgui.drag_float(label, float(value), speed, 0.0, 0.0, "%.4g")


def draw_field(owner: Any, field: dataclasses.Field, setter: Callable[..., Any]) -> None:
    """Draw the widget of one option field and apply a change through ``setter``."""
    name = field.name
    value = getattr(owner.options, name)
    label = label_of(name)
    key = f"{id(owner)}/{name}"
    if value is None:  # e.g. an automatic isoline period: start from the value in use
        effective = getattr(owner, f"effective_{name}", None)
        value = effective() if callable(effective) else None
    if name == "cmap":
        picked = colormap_combo(label, str(value))
        if picked is not None:
            apply(key, setter, picked)
    elif isinstance(value, bool):
        changed, new = imgui.checkbox(label, value)
        if changed:
            apply(key, setter, new)
    elif isinstance(value, Scaled):
        speed = max(value.value, 1e-4) * 0.01
        changed, new = imgui.drag_float(label, float(value.value), speed, 0.0, 1e9, "%.4g")
        if changed:
            apply(key, setter, max(new, 0.0), value.relative)
    elif isinstance(value, int) and not isinstance(value, bool):
        lo_hi = field.metadata.get("range") or (0, 16)
        changed, new = imgui.slider_int(label, int(value), int(lo_hi[0]), int(lo_hi[1]))
        if changed:
            apply(key, setter, new)
    elif isinstance(value, float):
        changed, new = _number_widget(label, value, field)
        if changed:
            apply(key, setter, new)
    elif isinstance(value, str):
        choices = enum_choices(owner, field)
        if choices:
            picked = combo(label, value, choices)
            if picked is not None:
                apply(key, setter, picked)
        else:
            imgui.label_text(label, value)
    elif isinstance(value, tuple) and len(value) in (3, 4) and "color" in name:
        draw_color(label, value, lambda c: apply(key, setter, c))
    elif isinstance(value, tuple) and len(value) == 2 and name.endswith("location"):
        changed, xy = imgui.drag_float2(label, [float(value[0]), float(value[1])], 1.0,
                                        -1.0, 1e5, "%.0f")
        if changed:  # a drag below 0 asks for automatic placement
            apply(key, setter, (-1.0, -1.0) if min(xy) < 0 else (xy[0], xy[1]))
    elif isinstance(value, tuple) and len(value) == 2:
        lo, hi = float(value[0]), float(value[1])
        speed = max(abs(hi - lo), 1e-6) * 0.005
        changed, new_lo, new_hi = imgui.drag_float_range2(label, lo, hi, speed, 0.0, 0.0,
                                                          "%.4g", None)
        if changed:
            apply(key, setter, (new_lo, new_hi))
    else:
        return
    doc = field.metadata.get("doc")
    if doc:
        imgui.set_item_tooltip(doc)
    if key in errors:
        imgui.push_text_wrap_pos(0.0)
        imgui.text_colored(ERROR_COLOR, errors[key])
        imgui.pop_text_wrap_pos()


def combo(label: str, current: str, choices: Sequence[str]) -> str | None:
    """A combo over ``choices``; returns the newly picked string, or None."""
    picked = None
    if imgui.begin_combo(label, current):
        for choice in choices:
            selected = choice == current
            if imgui.selectable(choice, selected)[0] and not selected:
                picked = choice
            if selected:
                imgui.set_item_default_focus()
        imgui.end_combo()
    return picked


def draw_color(label: str, value: Sequence[float], on_change: Callable[[tuple], Any]) -> None:
    """A color edit for an RGB or RGBA tuple of floats in [0, 1]."""
    flags = imgui.ColorEditFlags_.no_inputs
    if len(value) == 4:
        changed, col = imgui.color_edit4(label, imgui.ImVec4(*value),
                                         flags | imgui.ColorEditFlags_.alpha_bar)
        if changed:
            on_change((col.x, col.y, col.z, col.w))
    else:
        changed, col = imgui.color_edit3(label, list(value), flags)
        if changed:
            on_change(tuple(float(c) for c in col))
