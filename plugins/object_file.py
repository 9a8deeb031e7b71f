"""``task.object``: the user's articulated object, from a URDF or an MJCF file, as one checked URDF.

``file`` (``urdf`` is the same key under its older name) is read by its root element: ``<robot>``
as URDF, ``<mujoco>`` as MJCF, converted once by :func:`plugins.mjcf.mjcf_to_urdf` (``angle``
decides its angle unit); ``joint`` names the acted joint. Either way the result is checked and
prepared by :func:`plugins.articulated.check_urdf`; ``hold`` and ``passive`` decide the other
joints (:mod:`plugins.held_joints`: the held ones are made rigid at their values), and its
:class:`~plugins.articulated.Layout`
read off its geometry by :func:`plugins.object_model.layout` (``closed``, ``front`` and ``link``
override what it reads).
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from pathlib import Path

from mpl.core.checks import ConfigError
from plugins.articulated import (
    ArticulatedObject,
    Layout,
    check_urdf,
    robot_name,
    urdf_assets,
    with_dynamics,
    without_visual_elements,
    write_urdf,
)
from plugins.held_joints import held_values, hold_urdf
from plugins.mjcf import MjcfFile, mjcf_assets, mjcf_to_urdf, root_element
from plugins.object_model import layout

#: The keys of ``task.object``.
KEYS = ("angle", "closed", "file", "front", "hold", "joint", "link", "passive", "urdf")


@dataclass(frozen=True)
class UserObject:
    """``task.object`` read: the checked URDF, its acted joint, the MJCF file it was converted
    from (None for a URDF) and its layout."""

    root: ET.Element
    joint: str
    native: MjcfFile | None
    layout: Layout

    @functools.cached_property
    def _bare(self) -> ET.Element:
        """The URDF without its visuals, which no consumer of the environments' files reads: made
        once, where every environment drawn would copy them and drop them again."""
        return without_visual_elements(self.root)

    def articulated(self, friction: float, damping: float) -> ArticulatedObject:
        """The object with ``friction`` and ``damping`` on its acted joint."""
        text = with_dynamics(self._bare, self.joint, friction, damping)
        return ArticulatedObject(write_urdf(text), self.joint, robot_name(text), self.native, self.layout)


def object_path(spec: dict) -> tuple[str, Path] | None:
    """The key (``task.object.file`` or its alias ``task.object.urdf``) and the file it names;
    None for the generated object."""
    unknown = set(spec) - set(KEYS)
    if unknown:
        raise ConfigError(f"task.object: unknown keys {sorted(unknown)}; allowed: {list(KEYS)}")
    given = {k: spec[k] for k in ("file", "urdf") if spec.get(k) is not None}
    if len(given) == 2 and Path(given["file"]).expanduser() != Path(given["urdf"]).expanduser():
        raise ConfigError(f"task.object.file and task.object.urdf (its alias) name different files: {given}; give one")
    if not given:
        return None
    key, value = next(iter(given.items()))
    path = Path(value).expanduser()
    if not path.is_file():
        raise ConfigError(f"task.object.{key}: no such file {str(path)!r}")
    return f"task.object.{key}", path


def user_object(spec: dict) -> UserObject | None:
    """``task.object`` read (see the module docstring); None for the generated object."""
    found = object_path(spec)
    if found is None:
        if spec.get("hold") or spec.get("passive"):
            raise ConfigError("task.object.hold and task.object.passive name joints of a task.object.file; the "
                              "generated object has one joint, the acted one: leave them empty (null and [])")
        return None
    key, path = found
    joint = spec.get("joint")
    if not isinstance(joint, str):
        raise ConfigError(f"task.object.joint must name the file's acted joint, got {joint!r}")
    source = f"{key} {str(path)!r}"
    tag = root_element(path, key)
    native: MjcfFile | None = None
    if tag == "robot":
        root = check_urdf(path.read_text(), joint, source, path.parent)
    elif tag in ("mujoco", "mujocoinclude"):
        text, native = mjcf_to_urdf(path, spec.get("angle", "auto"), joint)
        root = check_urdf(text, joint, source, path.parent)
    else:
        raise ConfigError(f"{source}: root element <{tag}>; expected <robot> (URDF) or <mujoco> (MJCF)")
    held = held_values(spec, root, joint, source)
    if native is not None:
        native = replace(native, held=tuple(sorted(held.items())))
    # The layout is the file's own, read with its other joints at rest: a door held open is no part of the front.
    plain = UserObject(root, joint, None, Layout()).articulated(0.0, 0.0)
    found_layout = layout(plain, spec.get("link"), spec.get("closed", "auto"), spec.get("front", "auto"), source)
    return UserObject(hold_urdf(root, held), joint, native, found_layout)


def object_assets(spec: dict) -> tuple[str, ...]:
    """The files ``task.object`` makes a reader read (the task's ``assets``, which cached results
    are keyed by): none for the generated object; the file and those it names (a URDF's meshes, an
    MJCF file's includes and assets)."""
    found = object_path(spec)
    if found is None:
        return ()
    key, path = found
    if root_element(path, key) == "robot":
        return urdf_assets(path, ET.parse(path).getroot())
    return mjcf_assets(path)
