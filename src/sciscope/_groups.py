"""create_group / get_group / remove_group / remove_all_groups, as polyscope names them."""

from __future__ import annotations

from .core.groups import Group
from .core.scene import scene


def create_group(name: str) -> Group:
    """Create an empty root group. ``Group.set_enabled`` then sets its members' enabled
    flags, as polyscope's groups do.

    Raises
    ------
    TypeError
        When ``name`` is not a non-empty string.
    ValueError
        When a group of that name exists.
    """
    return scene.groups.create(name)


def get_group(name: str) -> Group:
    """The group named ``name``; raises ValueError when there is none."""
    return scene.groups.get(name)


def has_group(name: str) -> bool:
    return scene.groups.has(name)


def remove_group(group: Group | str, error_if_absent: bool = True) -> None:
    """Remove a group, given as the group or its name; its structures stay registered and
    its child groups become roots."""
    if isinstance(group, Group):
        if not scene.groups.has(group.name) or scene.groups.get(group.name) is not group:
            if error_if_absent:
                raise ValueError(f"'group': {group.name!r} is not a group of this scene")
            return
        group = group.name
    scene.groups.remove(group, error_if_absent)


def remove_all_groups() -> None:
    """Remove every group (structures stay registered)."""
    scene.groups.clear()
