"""core/options.py: per-tier versions, change detection, passive defaults."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import sciscope as ps
from sciscope.core.options import TIERS, Options, Scaled, option


@dataclass
class _Opts(Options):
    color: tuple[float, float, float] = option((0.5, 0.5, 0.5), doc="uniform one")
    mode: str = option("sphere", tier="pipeline", doc="pipeline one")
    count: int = option(1, tier="data", doc="data one")
    items: list = option([1, 2], doc="mutable default")
    matrix: np.ndarray | None = option(None, doc="array option")


def _versions(o: Options) -> dict[str, int]:
    return {t: o.version(t) for t in TIERS}


def test_initial_versions_are_zero():
    assert _versions(_Opts()) == {"uniform": 0, "pipeline": 0, "data": 0}


def test_uniform_setter_bumps_only_uniform():
    o = _Opts()
    o.set("color", (1.0, 0.0, 0.0))
    assert _versions(o) == {"uniform": 1, "pipeline": 0, "data": 0}
    assert o.color == (1.0, 0.0, 0.0)


def test_pipeline_setter_bumps_only_pipeline():
    o = _Opts()
    o.set("mode", "quad")
    assert _versions(o) == {"uniform": 0, "pipeline": 1, "data": 0}
    o.set("count", 3)
    assert _versions(o) == {"uniform": 0, "pipeline": 1, "data": 1}


def test_unchanged_value_does_not_bump():
    o = _Opts()
    o.set("color", (0.5, 0.5, 0.5))
    o.set("mode", "sphere")
    assert _versions(o) == {"uniform": 0, "pipeline": 0, "data": 0}
    o.set("mode", "quad")
    o.set("mode", "quad")
    assert o.version("pipeline") == 1


def test_array_options_compare_by_value():
    o = _Opts()
    o.set("matrix", np.eye(4))
    assert o.version("uniform") == 1
    o.set("matrix", np.eye(4))
    assert o.version("uniform") == 1
    o.set("matrix", 2 * np.eye(4))
    assert o.version("uniform") == 2
    o.set("matrix", np.eye(3))
    assert o.version("uniform") == 3


def test_tuples_holding_arrays_and_nan_values_count_as_changed():
    """A tuple whose elements compare elementwise is the same only as the same object;
    NaN never equals itself, so writing it again bumps the version."""
    o = _Opts()
    pair = (np.zeros(3), np.ones(3))
    o.set("color", pair)
    o.set("color", pair)
    assert o.version("uniform") == 1
    o.set("color", (np.zeros(3), np.ones(3)))
    assert o.version("uniform") == 2
    o.set("count", float("nan"))
    o.set("count", float("nan"))
    assert o.version("data") == 2
    o.set("count", 2)
    o.set("count", 2.0)  # another type, the same value
    assert o.version("data") == 3


def test_mutable_defaults_are_not_shared():
    a, b = _Opts(), _Opts()
    a.items.append(3)
    assert b.items == [1, 2]


def test_unknown_option_raises():
    o = _Opts()
    with pytest.raises(AttributeError, match="nope"):
        o.set("nope", 1)
    assert _versions(o) == {"uniform": 0, "pipeline": 0, "data": 0}


def test_set_passive_changes_untouched_defaults():
    o = _Opts()
    o.set_passive("color", (0.1, 0.2, 0.3))
    assert o.color == (0.1, 0.2, 0.3)
    assert o.version("uniform") == 1
    o.set_passive("color", (0.4, 0.5, 0.6))  # still not user-set
    assert o.color == (0.4, 0.5, 0.6)


def test_set_passive_does_not_override_user_values():
    o = _Opts()
    o.set("color", (1.0, 0.0, 0.0))
    o.set_passive("color", (0.0, 1.0, 0.0))
    assert o.color == (1.0, 0.0, 0.0)
    assert o.version("uniform") == 1


def test_user_set_to_the_default_still_counts_as_user_set():
    o = _Opts()
    o.set("mode", "sphere")  # same as default
    o.set_passive("mode", "quad")
    assert o.mode == "sphere"


def test_user_false_set_is_passive():
    o = _Opts()
    o.set("color", (0.2, 0.2, 0.2), user=False)
    o.set_passive("color", (0.3, 0.3, 0.3))
    assert o.color == (0.3, 0.3, 0.3)


def test_option_metadata():
    assert _Opts.field_info("mode") == {"tier": "pipeline", "doc": "pipeline one"}
    assert _Opts.field_info("color")["tier"] == "uniform"
    assert "color" in _Opts.field_names() and "mode" in _Opts.field_names()
    with pytest.raises(KeyError):
        _Opts.field_info("nope")
    with pytest.raises(ValueError, match="tier"):
        option(1, tier="gpu")


def test_scaled():
    assert Scaled(0.5).resolve(4.0) == 2.0
    assert Scaled(0.5, relative=False).resolve(4.0) == 0.5
    assert Scaled(0.5) == Scaled(0.5, True)
    assert Scaled(0.5) != Scaled(0.5, False)


# --- through the public setters ------------------------------------------------------------


def test_structure_setters_bump_the_right_tier():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    before = _versions(pc.options)
    pc.set_color((1.0, 0.0, 0.0))
    after = _versions(pc.options)
    assert after["uniform"] == before["uniform"] + 1
    assert after["pipeline"] == before["pipeline"]
    pc.set_material("wax")
    pc.set_transparency(0.5)
    pc.set_point_render_mode("quad")
    final = _versions(pc.options)
    assert final["pipeline"] == after["pipeline"] + 3
    assert final["uniform"] == after["uniform"]


def test_structure_setters_with_the_same_value_do_not_bump():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    pc.set_color((1.0, 0.0, 0.0))
    pc.set_point_render_mode("quad")
    before = _versions(pc.options)
    pc.set_color((1.0, 0.0, 0.0))
    pc.set_point_render_mode("quad")
    pc.set_material("clay")
    pc.set_transparency(1.0)
    pc.set_radius(0.005)
    pc.set_transform(np.eye(4))
    assert _versions(pc.options) == before


def test_register_color_is_user_set_palette_is_passive():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    assert "color" not in pc.options._user_set
    pc.options.set_passive("color", (0.0, 0.0, 0.0))
    assert pc.get_color() == (0.0, 0.0, 0.0)
    pc2 = ps.register_point_cloud("pc2", np.zeros((3, 3)), color=(1.0, 0.0, 0.0))
    pc2.options.set_passive("color", (0.0, 0.0, 0.0))
    assert pc2.get_color() == (1.0, 0.0, 0.0)


def test_quantity_setters_bump_tiers():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    q = pc.add_scalar_quantity("s", np.arange(3.0))
    before = _versions(q.options)
    q.set_cmap("magma")
    q.set_vminmax((0.0, 5.0))
    after = _versions(q.options)
    assert after["pipeline"] == before["pipeline"] + 1
    assert after["uniform"] == before["uniform"] + 1
    q.set_cmap("magma")
    q.set_vminmax((0.0, 5.0))
    assert _versions(q.options) == after


def test_datatype_default_cmap_is_passive():
    pc = ps.register_point_cloud("pc", np.zeros((3, 3)))
    q = pc.add_scalar_quantity("s", np.arange(3.0), datatype="symmetric")
    assert "cmap" not in q.options._user_set
    q2 = pc.add_scalar_quantity("t", np.arange(3.0), cmap="reds")
    assert "cmap" in q2.options._user_set


def test_options_repr_lists_every_field_and_compares_by_identity():
    """Options classes share the base's repr (dataclasses generate none for them)."""
    from sciscope.structures.point_cloud import PointCloudOptions

    opts = PointCloudOptions()
    opts.set("radius_quantity", "r")
    text = repr(opts)
    assert text.startswith("PointCloudOptions(enabled=True, ")
    assert "radius_quantity='r'" in text and "point_render_mode='sphere'" in text
    assert all(f"{name}=" in text for name in PointCloudOptions.field_names())
    assert opts == opts and opts != PointCloudOptions() and len({opts, opts}) == 1
