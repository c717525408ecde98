"""Per-structure slice plane settings (polyscope's ``set_ignore_slice_plane`` and friends)."""

from __future__ import annotations

from typing import Any

from ..core.validation import check_bool


class SlicePlaneMethods:
    """Mixed into ``Structure``: which scene slice planes cut it, and how."""

    #: polyscope's default of ``cull_whole_elements`` for this structure type
    default_cull_whole_elements = False

    def _slice_settings(self) -> dict:
        # Created on first use, so Structure.__init__ needs no change.
        settings = self.__dict__.get("_slice_plane_settings")
        if settings is None:
            settings = {"ignored": set(), "cull_whole": self.default_cull_whole_elements}
            self.__dict__["_slice_plane_settings"] = settings
        return settings

    def set_ignore_slice_plane(self, plane: Any, val: bool) -> None:
        """Make the slice plane ``plane`` (a plane or its name) leave this structure whole.

        Raises
        ------
        ValueError
            No slice plane of that name. ``TypeError`` for a non-bool ``val``.
        """
        from ..core.scene import scene

        p = scene.slice_planes.resolve(plane)
        val = check_bool("val", val)
        ignored = self._slice_settings()["ignored"]
        if val:
            ignored.add(p.get_name())
        else:
            ignored.discard(p.get_name())

    def get_ignore_slice_plane(self, plane: Any) -> bool:
        from ..core.scene import scene

        p = scene.slice_planes.resolve(plane)
        return p.get_name() in self._slice_settings()["ignored"]

    def ignored_slice_planes(self) -> set[str]:
        """Names of the slice planes this structure ignores."""
        return set(self._slice_settings()["ignored"])

    def set_cull_whole_elements(self, val: bool) -> None:
        """Cull whole elements (cells of a volume mesh) instead of cutting through them.

        Only volume meshes honor it; other structures keep per-pixel cuts, as in polyscope
        where unsupported structures ignore it.
        """
        self._slice_settings()["cull_whole"] = check_bool("val", val)

    def get_cull_whole_elements(self) -> bool:
        return bool(self._slice_settings()["cull_whole"])
