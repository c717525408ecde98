"""The radius option of structures drawn with a radius (points, curve tubes)."""

from __future__ import annotations

from ..core.options import Scaled
from ..core.validation import check_bool, check_number


class RadiusMethods:
    """Mixin for structures with a ``radius`` option stored as a :class:`Scaled` value."""

    def set_radius(self, rad: float, relative: bool = True) -> None:
        """Radius; relative to the scene length scale unless ``relative=False``."""
        r = check_number("rad", rad, low=0.0)
        self.options.set("radius", Scaled(r, check_bool("relative", relative)))

    def get_radius(self) -> float:
        """The radius in world units (as polyscope returns it)."""
        from ..core.scene import scene

        return self.options.radius.resolve(scene.length_scale)
