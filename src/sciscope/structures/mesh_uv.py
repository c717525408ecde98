"""UV maps on surface meshes: parameterization quantities and texture-mapped quantities.

:class:`MeshParameterizationMethods` gives :class:`~sciscope.structures.SurfaceMesh`
polyscope's ``add_parameterization_quantity`` and the ``defined_on='texture'`` forms of
``add_scalar_quantity`` and ``add_color_quantity``.
"""

from __future__ import annotations

from typing import Any

from ..core.validation import check_name
from ..quantities import (
    ColorQuantity,
    ParameterizationQuantity,
    ScalarQuantity,
    TextureColorQuantity,
    TextureScalarQuantity,
)
from ..quantities.texture import check_not_texture, resolve_param


class MeshParameterizationMethods:
    """Mixin of :class:`~sciscope.structures.SurfaceMesh` (UV-based quantities)."""

    def add_parameterization_quantity(self, name: str, values: Any,
                                      defined_on: str = "vertices", coords_type: str = "unit",
                                      **options: Any) -> ParameterizationQuantity:
        """Add (or replace) (n, 2) UV coordinates per vertex or corner, drawn as a pattern.

        Keyword options follow polyscope: ``enabled``, ``viz_style``, ``checker_size``,
        ``checker_colors``, ``grid_colors``, ``cmap``, ``island_labels``,
        ``create_curve_network_from_seams``; sciscope adds ``grid_line_width``,
        ``alt_darkness`` and ``angle_shift``.

        Raises
        ------
        ValueError, TypeError
            For malformed UVs or options; the mesh is left unchanged then.
        """
        check_name("name", name)
        if defined_on not in ("vertices", "corners"):
            raise ValueError(f"add_parameterization_quantity: 'defined_on' must be 'vertices' "
                             f"or 'corners', got {defined_on!r}")
        q = ParameterizationQuantity(self, name, values, defined_on,
                                     self.element_count(defined_on), coords_type)
        options = dict(options)
        seams = options.pop("create_curve_network_from_seams", None)
        if seams is not None and not isinstance(seams, str):
            raise TypeError("'create_curve_network_from_seams' must be a curve network name")
        self._attach(q, q._configure(options, "add_parameterization_quantity"))
        if seams is not None:
            q.create_curve_network_from_seams(seams)
        return q

    def add_scalar_quantity(self, name: str, values: Any, defined_on: str | None = None,
                            datatype: str = "standard", param_name: Any = None,
                            image_origin: str = "upper_left", **options: Any) -> ScalarQuantity:
        """Add (or replace) a scalar quantity; NaN values are drawn in the missing color.

        With ``defined_on='texture'``, ``values`` is an (H, W) image sampled per fragment
        through the UVs of the parameterization named ``param_name``; ``image_origin``
        ('upper_left' or 'lower_left') says where row 0 lies and the ``filter_mode``
        option ('linear' or 'nearest') how texels are read. Other options as on every
        structure (``cmap``, ``vminmax``, isolines...).
        """
        if defined_on != "texture":
            check_not_texture(param_name, image_origin)
            return super().add_scalar_quantity(name, values, defined_on, datatype, **options)
        check_name("name", name)
        q = TextureScalarQuantity(self, name, values, resolve_param(self, param_name),
                                  image_origin, datatype)
        return self._attach(q, q._configure(dict(options), "add_scalar_quantity"))

    def add_color_quantity(self, name: str, values: Any, defined_on: str | None = None,
                           param_name: Any = None, image_origin: str = "upper_left",
                           **options: Any) -> ColorQuantity:
        """Add (or replace) an RGB/RGBA color quantity (floats in [0, 1] or uint8).

        With ``defined_on='texture'``, ``values`` is an (H, W, 3|4) image mapped through
        the parameterization named ``param_name`` (see :meth:`add_scalar_quantity`).
        """
        if defined_on != "texture":
            check_not_texture(param_name, image_origin)
            return super().add_color_quantity(name, values, defined_on, **options)
        check_name("name", name)
        q = TextureColorQuantity(self, name, values, resolve_param(self, param_name),
                                 image_origin)
        return self._attach(q, q._configure(dict(options), "add_color_quantity"))
