"""Groups of structures (polyscope's ``create_group``): a tree that shows or hides its members.

A group holds structures and child groups and has no enabled flag of its own, as in
polyscope: ``set_enabled(v)`` sets the enabled flag of every structure in the group and in
all groups below it, and the group's enabled state is read back from those structures
(:meth:`Group.enabled_state`). A structure is drawn, picked and counted in the scene extents
when its own flag is on, so enabling one member of a disabled group shows it again.

Plain Python, no numpy and no GPU: the frame graph and the UI read this module.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from .validation import check_bool, check_name


class Group:
    """A named node of the group tree. Create one with ``sciscope.create_group(name)``."""

    def __init__(self, name: str, owner: GroupRegistry):
        self._name = name
        self._owner: GroupRegistry | None = owner
        self._show_child_details = True
        self._hide_descendants = False
        self._parent: Group | None = None
        self._child_groups: list[Group] = []
        self._child_structures: list[Any] = []

    # --- identity ---------------------------------------------------------------------
    def get_name(self) -> str:
        return self._name

    @property
    def name(self) -> str:
        return self._name

    @property
    def parent(self) -> Group | None:
        """The group this one is a child of, or None for a root group."""
        return self._parent

    def _live_owner(self) -> GroupRegistry:
        if self._owner is None:
            raise ValueError(f"group {self._name!r} was removed")
        return self._owner

    # --- children ---------------------------------------------------------------------
    def add_child_group(self, child_group: Group | str) -> None:
        """Make ``child_group`` (a group or its name) a child of this group, moving it from
        a previous parent.

        Raises
        ------
        TypeError
            When ``child_group`` is not a :class:`Group`.
        ValueError
            For a removed group, a group of another scene, this group itself or one of its
            ancestors (a cycle).
        """
        owner = self._live_owner()
        child_group = self._group_arg(child_group)
        if child_group._owner is not owner:
            raise ValueError(f"'child_group' {child_group.name!r} is not a group of this scene")
        node: Group | None = self
        while node is not None:
            if node is child_group:
                raise ValueError(f"'child_group' {child_group.name!r} cannot be added to "
                                 f"{self._name!r}: it is the group itself or an ancestor")
            node = node._parent
        if child_group._parent is self:
            return
        if child_group._parent is not None:
            child_group._parent._child_groups.remove(child_group)
        child_group._parent = self
        self._child_groups.append(child_group)
        owner.changed()

    def _group_arg(self, child_group: Any) -> Group:
        """A child_group argument as a Group: a Group, or the name of one of this scene."""
        return group_argument(self._live_owner(), child_group, "child_group")

    def add_child_structure(self, child_structure: Any) -> None:
        """Add a registered structure to this group (a structure may sit in several groups).

        Raises
        ------
        TypeError
            When ``child_structure`` is not a structure.
        ValueError
            When it is not registered in this group's scene (removed, replaced or unknown).
        """
        owner = self._live_owner()
        if not hasattr(child_structure, "type_name") or not hasattr(child_structure, "options"):
            raise TypeError("'child_structure' must be a registered structure, got "
                            f"{type(child_structure).__name__}")
        if getattr(child_structure, "_registry", None) is not owner.registry:
            raise ValueError(f"'child_structure' {child_structure.name!r} is not registered "
                             "in this scene")
        if any(s is child_structure for s in self._child_structures):
            return
        self._child_structures.append(child_structure)
        owner.changed()

    def remove_child_group(self, child_group: Group | str) -> None:
        """Detach a child group, given as a group or its name (it becomes a root group).

        Raises
        ------
        ValueError
            When ``child_group`` is not a child of this group.
        """
        child_group = self._group_arg(child_group)
        if child_group._parent is not self:
            raise ValueError(f"'child_group' {child_group.name!r} is not a child of "
                             f"{self._name!r}")
        self._child_groups.remove(child_group)
        child_group._parent = None
        self._live_owner().changed()

    def remove_child_structure(self, child_structure: Any) -> None:
        """Take a structure out of this group (the structure stays registered).

        Raises
        ------
        ValueError
            When ``child_structure`` is not in this group.
        """
        for i, s in enumerate(self._child_structures):
            if s is child_structure:
                del self._child_structures[i]
                self._live_owner().changed()
                return
        name = getattr(child_structure, "name", repr(child_structure))
        raise ValueError(f"'child_structure' {name!r} is not in group {self._name!r}")

    def child_groups(self) -> list[Group]:
        """The direct child groups, in the order they were added."""
        return list(self._child_groups)

    def child_structures(self) -> list[Any]:
        """The direct member structures that are still registered, in the order added."""
        reg = self._owner.registry if self._owner is not None else None
        return [s for s in self._child_structures if getattr(s, "_registry", None) is reg]

    def get_child_group_names(self) -> list[str]:
        """The names of the direct child groups (not their descendants)."""
        return [g.name for g in self._child_groups]

    def get_child_structure_names(self) -> list[str]:
        """The names of the direct member structures."""
        return [s.name for s in self.child_structures()]

    def get_num_child_structures(self) -> int:
        return len(self.child_structures())

    def get_num_child_groups(self) -> int:
        return len(self._child_groups)

    def get_num_descendant_structures(self) -> int:
        """Distinct structures in this group and all groups below it."""
        return len(self.descendant_structures())

    def descendant_structures(self) -> list[Any]:
        """Distinct registered structures in this group and all groups below it."""
        seen: dict[int, Any] = {}
        for group in self.descendants(include_self=True):
            for s in group.child_structures():
                seen.setdefault(id(s), s)
        return list(seen.values())

    def descendants(self, include_self: bool = False) -> Iterator[Group]:
        """Every group below this one, depth first."""
        if include_self:
            yield self
        for child in self._child_groups:
            yield from child.descendants(include_self=True)

    # --- options ----------------------------------------------------------------------
    def set_enabled(self, new_val: bool = True) -> None:
        """Enable (True) or disable (False) every structure in this group and in all groups
        below it, by setting each structure's own enabled flag (as polyscope does).

        A member enabled afterwards is shown again; the group keeps no flag of its own.

        Raises
        ------
        TypeError
            When ``new_val`` is not a bool.
        ValueError
            When the group was removed.
        """
        value = check_bool("new_val", new_val)
        self._live_owner()
        for structure in self.descendant_structures():
            if structure.is_enabled() != value:
                structure.set_enabled(value)

    def enabled_state(self) -> str:
        """What the members say, as the group's checkbox shows it: ``'enabled'`` (every
        structure below the group is enabled), ``'disabled'`` (none is), ``'mixed'`` or
        ``'empty'`` (no structure below it)."""
        flags = {bool(s.options.enabled) for s in self.descendant_structures()}
        if not flags:
            return "empty"
        if len(flags) == 2:
            return "mixed"
        return "enabled" if True in flags else "disabled"

    def get_enabled(self) -> bool:
        """True when at least one structure in this group or below it is enabled (so False
        for an empty group); :meth:`enabled_state` tells a mixed group from a full one."""
        return any(s.options.enabled for s in self.descendant_structures())

    def is_enabled(self) -> bool:
        """Same as :meth:`get_enabled`."""
        return self.get_enabled()

    def set_show_child_details(self, new_val: bool) -> None:
        """Whether the structure panel lists the members' options under this group."""
        self._show_child_details = check_bool("new_val", new_val)
        self._live_owner().changed()

    def get_show_child_details(self) -> bool:
        return self._show_child_details

    def set_hide_descendants_from_structure_lists(self, new_val: bool) -> None:
        """Whether the members are left out of the per-type structure lists of the UI."""
        self._hide_descendants = check_bool("new_val", new_val)
        self._live_owner().changed()

    def get_hide_descendants_from_structure_lists(self) -> bool:
        return self._hide_descendants

    def __repr__(self) -> str:
        return f"<Group {self._name!r}>"


def group_argument(groups: GroupRegistry, value: Any, argname: str) -> Group:
    """An argument ``argname`` as a Group: a Group, or the name of one in ``groups``.

    Raises
    ------
    TypeError
        When ``value`` is neither.
    ValueError
        When no group has that name.
    """
    if isinstance(value, str):
        if not groups.has(value):
            raise ValueError(f"'{argname}': no group named {value!r}")
        return groups.get(value)
    if not isinstance(value, Group):
        raise TypeError(f"'{argname}' must be a Group or a group name, got "
                        f"{type(value).__name__}")
    return value


class GroupRegistry:
    """The groups of one scene by name."""

    def __init__(self, registry: Any):
        self.registry = registry
        self._groups: dict[str, Group] = {}

    def changed(self) -> None:
        # The structure panel and anything else cached on the registry version redraw.
        self.registry.version += 1

    def create(self, name: str) -> Group:
        name = check_name("name", name)
        if name in self._groups:
            raise ValueError(f"'name': a group named {name!r} already exists")
        group = Group(name, self)
        self._groups[name] = group
        self.changed()
        return group

    def get(self, name: str) -> Group:
        name = check_name("name", name)
        try:
            return self._groups[name]
        except KeyError:
            raise ValueError(f"'name': no group named {name!r}") from None

    def has(self, name: str) -> bool:
        return check_name("name", name) in self._groups

    def remove(self, name: str, error_if_absent: bool = True) -> None:
        """Remove a group: its child groups become roots, its structures stay registered."""
        name = check_name("name", name)
        group = self._groups.get(name)
        if group is None:
            if error_if_absent:
                raise ValueError(f"'name': no group named {name!r}")
            return
        if group._parent is not None:
            group._parent._child_groups.remove(group)
        for child in group._child_groups:
            child._parent = None
        group._child_groups, group._child_structures = [], []
        group._parent, group._owner = None, None
        del self._groups[name]
        self.changed()

    def clear(self) -> None:
        for name in list(self._groups):
            self.remove(name)

    def __iter__(self) -> Iterator[Group]:
        return iter(list(self._groups.values()))

    def __len__(self) -> int:
        return len(self._groups)

    def roots(self) -> list[Group]:
        """Groups without a parent, in creation order."""
        return [g for g in self._groups.values() if g._parent is None]

    def groups_of(self, structure: Any) -> list[Group]:
        """The groups that list ``structure`` directly."""
        return [g for g in self._groups.values()
                if any(s is structure for s in g._child_structures)]

    def hide_any(self) -> bool:
        """Whether some group hides its descendants from the structure lists."""
        return any(g._hide_descendants for g in self._groups.values())

    def hidden_from_lists(self, structure: Any) -> bool:
        """True when a group holding ``structure`` (or one above it) hides its descendants."""
        for group in self.groups_of(structure):
            node: Group | None = group
            while node is not None:
                if node._hide_descendants:
                    return True
                node = node._parent
        return False

