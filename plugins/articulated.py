"""Articulated objects described once, as URDF: every simulator and planner loads the same file.

An :class:`ArticulatedObject` is a URDF file plus the name of *the acted joint* (the one the task
drives to its goal and observes). Its root link is fixed at the pose the task draws for the
environment. The task writes the URDF: :func:`cabinet_urdf` generates the default cabinet from
its geometry, or a user's file is taken as it is; either way the acted joint's ``<dynamics>``
carry the environment's friction and damping (:func:`with_dynamics`) and the text is stored in a
file named by its content (:func:`write_urdf`), so equal descriptions share one file.

Only what every consumer (SAPIEN, MuJoCo, PyBullet, Pinocchio/coal) loads alike is accepted:
collision geometry of :data:`plugins.shapes.SHAPES` (meshes become convex pieces), and an acted
joint that is revolute or prismatic; :func:`check_urdf` raises one
:class:`~mpl.core.checks.ConfigError` naming anything else.
"""

from __future__ import annotations

import copy
import functools
import hashlib
import re
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from mpl.core.atomic import atomic_path
from mpl.core.checks import ConfigError
from plugins.shapes import prepare_collisions, resolve_mesh

#: Joint types whose position the task can drive to a goal.
ACTED_TYPES = ("revolute", "prismatic")


@dataclass(frozen=True)
class Layout:
    """How an object's file stands to the task's conventions, read from its geometry
    (:func:`plugins.object_model.layout`).

    The task's *opening* of the acted joint is 0 closed and positive open: the joint's value is
    ``zero + sign * opening`` (``zero`` its closed limit, ``sign`` -1 where it opens towards
    negative values), up to ``span``. The task's *object frame* has +x out of the object's front
    and its origin at the bottom centre of the front of its static part's bounding box; in the
    file's root frame it is turned by ``yaw`` about the vertical and stands at ``rot_z(yaw) @
    origin``. ``link`` names the pushed link, None to take the largest moving part. The default
    (identity) is the generated cabinets' layout."""

    zero: float = 0.0
    sign: float = 1.0
    span: float | None = None
    yaw: float = 0.0
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    link: str | None = None

    def value(self, opening: float) -> float:
        """The acted joint's value at ``opening``."""
        return self.zero + self.sign * opening

    def opening(self, value: np.ndarray) -> np.ndarray:
        """The openings at the acted joint's values ``value``."""
        return self.sign * (value - self.zero)

    def root(self, position: np.ndarray, yaw: float) -> tuple[np.ndarray, float]:
        """The root frame's position and yaw in the world where the object frame stands at
        ``position`` and ``yaw`` (the same values for the identity layout)."""
        return np.asarray(position) - rot_z(yaw) @ np.asarray(self.origin), yaw - self.yaw


@dataclass(frozen=True)
class ArticulatedObject:
    """A URDF file and the name of its acted joint; ``name`` is the URDF's robot name. ``native``
    is the file the URDF was converted from, for a simulator that reads it itself (an MJCF file,
    :class:`plugins.mjcf.MjcfFile`, for MuJoCo), else None; ``layout`` how its acted joint opens
    and where its front is (:class:`Layout`)."""

    urdf: Path
    joint: str
    name: str
    native: object | None = None
    layout: Layout = Layout()

    def text(self) -> str:
        """The URDF's text, read once (the files are written once, named by their content)."""
        return self._text

    @functools.cached_property
    def _text(self) -> str:
        return self.urdf.read_text()

    @functools.cached_property
    def tree(self) -> ET.Element:
        """The URDF parsed, once: for reading only (every reader of the object shares it)."""
        return ET.fromstring(self.text())


class ObjectPose(Protocol):
    """Where an object's root frame stands: a position and a rotation about the vertical."""

    position: np.ndarray
    yaw: float


class ObjectEnvironment(Protocol):
    """One drawn environment as a simulator builds it: the object's URDF and its root pose;
    ``objects`` is the object as it truly is, in the form of the task's ``estimate`` (what the
    simulator's privileged ``truth()`` reports)."""

    seed: int
    object: ArticulatedObject
    object_pose: ObjectPose
    objects: Any  # (the attribute ``object`` above would shadow the builtin in an annotation)


class ArticulatedTask(Protocol):
    """What a simulator of an articulated-object task needs of the task: the environments it
    draws, the acted joint's value at the start, the robot's estimate and the hemisphere of the
    observed end-effector quaternions."""

    reference_orientation: np.ndarray
    estimate: object

    @property
    def initial_object_joints(self) -> np.ndarray:
        """The acted joint's value at the start of every episode (one number)."""

    def sample_environment(self, seed: int) -> ObjectEnvironment: ...


def rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _num(value: float) -> str:
    return repr(float(value))  # round-trips exactly: every consumer parses the same float64


def _vec(values) -> str:
    return " ".join(_num(v) for v in values)


def _box_link(name: str, center, size, inertial: str = "", more: tuple = ()) -> str:
    """A link of one box (``center``, ``size``), then the boxes ``more`` ((center, size) pairs)."""
    boxes = "".join(f'\n    <collision><origin xyz="{_vec(c)}"/><geometry><box size="{_vec(z)}"/></geometry></collision>'
                    for c, z in ((center, size), *more))
    return f'  <link name="{name}">{inertial}{boxes}\n  </link>\n'


def box_inertial(mass: float, center, size) -> str:
    """A solid box's ``<inertial>`` about its centre: I_xx = m (b^2 + c^2) / 12 with the full
    edge lengths (the formula MuJoCo and PhysX use for a box of that mass)."""
    sq = np.square(np.asarray(size, dtype=float))
    ixx, iyy, izz = (mass * (sq[1] + sq[2]) / 12, mass * (sq[0] + sq[2]) / 12, mass * (sq[0] + sq[1]) / 12)
    return (f'\n    <inertial><origin xyz="{_vec(center)}"/><mass value="{_num(mass)}"/>'
            f'<inertia ixx="{_num(ixx)}" iyy="{_num(iyy)}" izz="{_num(izz)}" ixy="0" ixz="0" iyz="0"/></inertial>')


def cabinet_urdf(geometry, door_mass: float, friction: float, damping: float, joint: str = "door_hinge") -> str:
    """The cabinet of :class:`plugins.cabinet.CabinetGeometry` as URDF: a fixed body box and a
    door box of ``door_mass`` on a revolute hinge about the cabinet's -z (0 closed, pi/2 open)."""
    g = geometry
    door_size = 2 * g.door_half_size
    return (
        '<?xml version="1.0"?>\n<robot name="cabinet">\n'
        + _box_link("body", g.body_center, g.body_size)
        + _box_link("door", g.door_center_in_door, door_size, box_inertial(door_mass, g.door_center_in_door, door_size),
                    more=tuple(g.handle_boxes))
        + f'  <joint name="{joint}" type="revolute">\n    <parent link="body"/><child link="door"/>\n'
        f'    <origin xyz="{_vec(g.hinge_origin)}"/><axis xyz="0 0 -1"/>\n'
        f'    <limit lower="0" upper="{_num(np.pi / 2)}" effort="0" velocity="0"/>\n'
        f'    <dynamics damping="{_num(damping)}" friction="{_num(friction)}"/>\n  </joint>\n</robot>\n'
    )


def drawer_urdf(geometry, drawer_mass: float, friction: float, damping: float, joint: str = "drawer_slide") -> str:
    """The cabinet of :class:`plugins.drawer.DrawerGeometry` as URDF: a fixed body box and a
    drawer of ``drawer_mass`` (its front panel first, then the tray behind it, inside the body
    when closed) on a prismatic joint along the cabinet's +x (0 closed, positive open)."""
    g = geometry
    front, tray = g.front_box, g.tray_box
    return (
        '<?xml version="1.0"?>\n<robot name="cabinet">\n'
        + _box_link("body", g.body_center, g.body_size)
        + _box_link("drawer", front[0], front[1], box_inertial(drawer_mass, *front), more=(tray, *g.handle_boxes))
        + f'  <joint name="{joint}" type="prismatic">\n    <parent link="body"/><child link="drawer"/>\n'
        f'    <origin xyz="{_vec(g.slide_origin)}"/><axis xyz="1 0 0"/>\n'
        f'    <limit lower="0" upper="{_num(g.drawer_depth)}" effort="0" velocity="0"/>\n'
        f'    <dynamics damping="{_num(damping)}" friction="{_num(friction)}"/>\n  </joint>\n</robot>\n'
    )


def slide_urdf(geometry, door_mass: float, friction: float, damping: float, joint: str = "door_slide") -> str:
    """The cabinet of :class:`plugins.slide.SlideGeometry` as URDF: a fixed body box and a door
    box of ``door_mass`` in front of it on a prismatic joint along the cabinet's +y (0 closed,
    over the front's -y half; positive open, towards +y)."""
    g = geometry
    center, size = g.door_box
    return (
        '<?xml version="1.0"?>\n<robot name="cabinet">\n'
        + _box_link("body", g.body_center, g.body_size)
        + _box_link("door", center, size, box_inertial(door_mass, center, size))
        + f'  <joint name="{joint}" type="prismatic">\n    <parent link="body"/><child link="door"/>\n'
        f'    <origin xyz="{_vec(g.slide_origin)}"/><axis xyz="0 1 0"/>\n'
        f'    <limit lower="0" upper="{_num(g.travel)}" effort="0" velocity="0"/>\n'
        f'    <dynamics damping="{_num(damping)}" friction="{_num(friction)}"/>\n  </joint>\n</robot>\n'
    )


def _acted_joint(obj: ArticulatedObject) -> ET.Element:
    return next(j for j in obj.tree.findall("joint") if j.get("name") == obj.joint)


def moved_links(obj: ArticulatedObject) -> frozenset[str]:
    """The links the acted joint moves: its child and every link below it (a handle, a knob)."""
    children: dict[str, list[str]] = {}
    for joint in obj.tree.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is not None and child is not None:
            children.setdefault(parent.get("link", ""), []).append(child.get("link", ""))
    acted = _acted_joint(obj).find("child")
    todo, out = [acted.get("link", "") if acted is not None else ""], set()
    while todo:
        link = todo.pop()
        out.add(link)
        todo += children.get(link, [])
    return frozenset(out)


def rigid_groups(obj: ArticulatedObject) -> list[frozenset[str]]:
    """The object's links in groups that its fixed joints join rigidly, those of two links or more.

    Links of one group cannot move against each other: their contacts would only cost the
    solver. MuJoCo welds such bodies into one and never collides them; the other simulators are
    told to do the same (a drawer held shut beside its neighbour touched it at every step)."""
    group: dict[str, set[str]] = {}  # each link's group, one set shared by its members
    for joint in obj.tree.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if joint.get("type") == "fixed" and parent is not None and child is not None:
            a, b = (group.setdefault(link.get("link", ""), {link.get("link", "")}) for link in (parent, child))
            if a is not b:
                a |= b
                for link in b:
                    group[link] = a
    unique = {id(g): g for g in group.values()}
    return [frozenset(g) for g in unique.values() if len(g) > 1]


def acted_type(obj: ArticulatedObject) -> str:
    """The acted joint's URDF type (one of :data:`ACTED_TYPES`)."""
    return _acted_joint(obj).get("type", "")


def acted_dynamics(obj: ArticulatedObject) -> tuple[float, float]:
    """The acted joint's ``<dynamics>`` (friction, damping), 0 where not stated."""
    dynamics = _acted_joint(obj).find("dynamics")
    friction, damping = (float(0.0 if dynamics is None else dynamics.get(k, 0.0)) for k in ("friction", "damping"))
    return friction, damping


def acted_limits(obj: ArticulatedObject) -> tuple[float, float]:
    """The acted joint's ``<limit>`` (lower, upper); one ConfigError if it has none."""
    limit = _acted_joint(obj).find("limit")
    lower, upper = ("", "") if limit is None else (limit.get("lower", "0"), limit.get("upper", ""))
    try:
        return float(lower), float(upper)
    except ValueError:
        raise ConfigError(f"task.object.joint: {obj.joint!r} in {obj.urdf} has no <limit upper=...>") from None


def check_urdf(text: str, joint: str, source: str, folder: Path) -> ET.Element:
    """The parsed URDF if every consumer can load it with ``joint`` acted on (its meshes, found
    from ``folder``, made convex pieces: :func:`plugins.shapes.prepare_collisions`); else one ConfigError."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ConfigError(f"{source}: not a readable URDF ({exc})") from None
    if root.tag != "robot":
        raise ConfigError(f"{source}: not a URDF (root element <{root.tag}>, expected <robot>)")
    joints = {j.get("name", ""): j for j in root.findall("joint")}
    movable = sorted(name for name, j in joints.items() if j.get("type") in (*ACTED_TYPES, "continuous"))
    if joint not in joints and not movable:
        raise ConfigError(f"{source}: no movable joint (revolute, prismatic or continuous); an articulated object needs one to act on")
    if joint not in joints:
        raise ConfigError(f"task.object.joint: no joint {joint!r} in {source}; its movable joints: {movable}")
    kind = joints[joint].get("type")
    if kind not in ACTED_TYPES:
        raise ConfigError(f"task.object.joint: {joint!r} in {source} is {kind!r}; the acted joint must be one of {list(ACTED_TYPES)}")
    if not root.findall("link/collision"):
        raise ConfigError(f"{source}: no link has collision geometry")
    return prepare_collisions(root, folder, source)


def urdf_assets(path: Path, root: ET.Element) -> tuple[str, ...]:
    """The files a URDF at ``path`` makes a reader read: itself and every mesh it names that is
    there (``<mesh filename>``, found as :func:`plugins.shapes.resolve_mesh` finds it)."""
    meshes = set()
    for mesh in root.iter("mesh"):
        try:
            meshes.add(str(resolve_mesh(mesh.get("filename", ""), path.parent, str(path), "<mesh>").resolve()))
        except ConfigError:
            pass  # a visual mesh that is not there: nothing reads it (a collision one is refused by check_urdf)
    return tuple(sorted({str(path.resolve()), *meshes}))


def without_visual_elements(root: ET.Element) -> ET.Element:
    """A copy of the URDF ``root`` without its links' ``<visual>`` elements."""
    root = copy.deepcopy(root)
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    return root


def with_dynamics(root: ET.Element, joint: str, friction: float, damping: float) -> str:
    """The URDF text with ``joint``'s ``<dynamics>`` set to ``friction`` and ``damping`` (visuals dropped)."""
    root = without_visual_elements(root)
    element = next(j for j in root.findall("joint") if j.get("name") == joint)
    dynamics = element.find("dynamics")
    if dynamics is None:
        dynamics = ET.SubElement(element, "dynamics")
    dynamics.set("damping", _num(damping))
    dynamics.set("friction", _num(friction))
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def cache_dir() -> Path:
    return Path(tempfile.gettempdir()) / "mpl-urdf"


def write_urdf(text: str) -> Path:
    """A file holding ``text``, named by its content (written once, atomically)."""
    path = cache_dir() / f"{hashlib.sha256(text.encode()).hexdigest()[:20]}.urdf"
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            tmp.write_text(text)
    return path


def robot_name(text: str) -> str:
    match = re.search(r"<robot\b[^>]*\bname=\"([^\"]*)\"", text)
    return match.group(1) if match else "object"
