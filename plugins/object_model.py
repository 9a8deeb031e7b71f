"""An articulated object's URDF as Pinocchio and coal see it, and what is read off its geometry.

:func:`load_object` builds the kinematics and collision shapes (meshes as their convex pieces'
hulls, capsules added apart) that the planner collides the Panda with. :func:`layout` reads,
from the same model, what the task needs to drive any file alike (:class:`plugins.articulated.Layout`):

- **closed limit**: of the acted joint's two limits, the one where the parts it moves stand
  nearest the object's static part, the shapes fixed to its root (the mean distance of their
  bounding boxes' corners from the static part's bounding box: 0 inside it);
  ``task.object.closed=lower|upper`` overrides;
- **front**: the normal of the pushed part's largest face, turned to the side it opens towards
  (for a part that opens along that face, a sliding door, away from the static part's bounding
  box's centre); ``task.object.front=+x|-x|+y|-y`` overrides. The object frame's origin is the
  bottom centre of the static part's front.

:attr:`ObjectModel.leaf` is the face a push presses on (:func:`pushed_leaf`): of the pushed part
(the link ``task.object.link``, else every part the acted joint moves) the shape with the
largest face, a handle being smaller than its door, and of that shape's faces the largest one
whose normal opposes the way it moves towards closed: a door's or a drawer's outer face, a
sliding door's free edge.
"""

from __future__ import annotations

import functools
import itertools
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace

import coal
import numpy as np
import pinocchio as pin

from mpl.core.checks import ConfigError, choice
from plugins.articulated import ArticulatedObject, Layout, acted_limits, acted_type, rot_z
from plugins.held_joints import rest_positions
from plugins.panda import use_convex_hulls
from plugins.shapes import capsules, without_capsules

#: ``task.object.closed`` values.
CLOSED = ("auto", "lower", "upper")
#: ``task.object.front`` values: the file's root axis the object's front faces (auto: read from it).
FRONTS: dict[str, float | None] = {"auto": None, "+x": 0.0, "-x": np.pi, "+y": np.pi / 2, "-y": -np.pi / 2}
#: A face moves towards closed when its normal is within this angle's cosine of opposing the motion.
_OPPOSING = -0.5
#: Closer than this (m), the two limits cannot be told apart by their distance from the static part.
_AMBIGUOUS = 1e-3


@dataclass(frozen=True)
class ObjectModel:
    """One URDF as Pinocchio sees it: kinematics, collision geometry, the acted joint (its values
    are the task's openings, mapped by ``layout``); ``rest`` the configuration with every joint
    at its rest value (:mod:`plugins.held_joints`), where the worlds start the passive ones."""

    model: pin.Model
    geom: pin.GeometryModel
    joint: int
    moving: frozenset[int]
    prismatic: bool
    rest: tuple[float, ...]
    layout: Layout = Layout()

    def placements(self, value: float) -> list[pin.SE3]:
        """Every collision object's placement in the object's root frame, the acted joint at
        opening ``value``, every other joint at its rest value."""
        return self.raw_placements(self.layout.value(value))

    def raw_placements(self, joint_value: float) -> list[pin.SE3]:
        """:meth:`placements` with the acted joint at ``joint_value`` as the file numbers it."""
        data, gdata = self._data
        pin.forwardKinematics(self.model, data, self._configuration(joint_value))
        pin.updateGeometryPlacements(self.model, data, self.geom, gdata)
        placements = list(self._static_placements)
        for i in self.moving:
            placements[i] = gdata.oMg[i].copy()
        return placements

    @functools.cached_property
    def _static_placements(self) -> list[pin.SE3]:
        """Every collision object's placement at rest: those the acted joint does not move stand
        there at any value (copied once; of a cabinet's 36 shapes, 4 to 10 move)."""
        data, gdata = self.model.createData(), self.geom.createData()
        pin.forwardKinematics(self.model, data, np.array(self.rest))
        pin.updateGeometryPlacements(self.model, data, self.geom, gdata)
        return [gdata.oMg[i].copy() for i in range(self.geom.ngeoms)]

    @functools.cached_property
    def _data(self) -> tuple[pin.Data, pin.GeometryData]:
        """Work space for :meth:`placements`, made once (a plan places the object at every waypoint)."""
        return self.model.createData(), self.geom.createData()

    def link_of(self, index: int) -> str:
        """The link that collision object ``index`` belongs to."""
        return self.model.frames[self.geom.geometryObjects[index].parentFrame].name

    def _configuration(self, joint_value: float) -> np.ndarray:
        """The object's configuration: the acted joint at ``joint_value``, every other at rest."""
        q = np.array(self.rest)
        q[self.model.joints[self.joint].idx_q] = joint_value
        return q

    def joint_placement(self) -> pin.SE3:
        """The acted joint's frame in the root frame, the object closed."""
        data = self.model.createData()
        pin.forwardKinematics(self.model, data, self._configuration(self.layout.value(0.0)))
        return data.oMi[self.joint].copy()

    @functools.cached_property
    def leaf(self) -> Leaf:
        """The pushed leaf (:func:`pushed_leaf`)."""
        return pushed_leaf(self)

    @functools.cached_property
    def reliefs(self) -> np.ndarray:
        """What stands out of the pushed face (a handle): per other shape the acted joint moves
        whose box stands out of it, its extent over the face and how far out, in the face's
        numbers (distance from the hinge's edge, height from the bottom edge): rows of
        (distance lo, hi, height lo, hi, out), (n, 5)."""
        leaf = self.leaf
        placements = self.placements(0.0)
        to_leaf = placements[leaf.index].inverse()
        rows = []
        for i in sorted(self.moving - {leaf.index}):
            corners = box_corners(to_leaf * placements[i], *bounding_box(self.geom.geometryObjects[i].geometry)).T
            face = (corners - leaf.center) * leaf.signs
            distance = face[:, leaf.width] + leaf.half[leaf.width]
            height = face[:, leaf.height] + leaf.half[leaf.height]
            out = float(face[:, leaf.normal].max() - leaf.half[leaf.normal])
            if out > 1e-3:
                rows.append((distance.min(), distance.max(), height.min(), height.max(), out))
        return np.array(rows).reshape(-1, 5)


def bounding_box(geometry: coal.CollisionGeometry) -> tuple[np.ndarray, np.ndarray]:
    """A shape's box (centre, half-sizes) in its own frame: a box itself, any other its local AABB."""
    if isinstance(geometry, coal.Box):
        return np.zeros(3), np.asarray(geometry.halfSide)
    geometry.computeLocalAABB()
    box = geometry.aabb_local
    return np.asarray(box.center()), (np.asarray(box.max_) - np.asarray(box.min_)) / 2


def _joint_axis(joint: pin.JointModel) -> np.ndarray:
    """A revolute joint's axis in its own frame."""
    name = joint.shortname()
    if name.startswith("JointModelR") and name[-1] in "XYZ":
        return np.eye(3)[("XYZ").index(name[-1])]
    if hasattr(joint, "extract"):
        joint = joint.extract()
    if hasattr(joint, "axis"):
        return np.asarray(joint.axis, dtype=float)
    raise ConfigError(f"planner: the acted joint's axis is unknown for a {name}")


@dataclass(frozen=True)
class Leaf:
    """The pushed leaf (a door, a drawer's front, a sliding door's edge): collision object
    ``index``, its box of half-sizes ``half`` about ``center`` in its frame; along axis ``normal``
    (times its sign) points out of the face a closing push touches (its outer face, ``face`` +1;
    the one opposite is ``face`` -1), ``width`` away from the acted joint's origin (a hinge, a
    slide's origin edge), ``height`` up."""

    index: int
    normal: int
    width: int
    height: int
    signs: np.ndarray
    half: np.ndarray
    center: np.ndarray

    @property
    def size(self) -> tuple[float, float]:
        """The face's extent: from the hinge, and along the hinge."""
        return 2 * float(self.half[self.width]), 2 * float(self.half[self.height])

    def point(self, distance: float, height: float, face: int = 1) -> np.ndarray:
        """A point on the face, ``distance`` from the hinge edge and ``height`` from the bottom."""
        local = np.zeros(3)
        local[self.normal] = face * self.half[self.normal]
        local[self.width] = distance - self.half[self.width]
        local[self.height] = height - self.half[self.height]
        return self.center + self.signs * local

    def outward(self, face: int = 1) -> np.ndarray:
        return face * self._outer

    @functools.cached_property
    def _outer(self) -> np.ndarray:
        """The outer face's normal, made once (asked for at every hand target)."""
        return self.signs[self.normal] * np.eye(3)[self.normal]

    @functools.cached_property
    def _along(self) -> np.ndarray:
        """:meth:`along`, made once."""
        return self.signs[self.width] * np.eye(3)[self.width]

    def along(self) -> np.ndarray:
        """The leaf's direction away from the hinge (the slide's origin edge)."""
        return self._along


def _part(obj: ObjectModel) -> list[int]:
    """The collision objects of the pushed part: those of link ``layout.link``, else every one
    the acted joint moves."""
    link = obj.layout.link
    if link is None:
        parts = sorted(obj.moving)
        if not parts:
            raise ConfigError("task.object.joint: the acted joint moves no collision geometry to push")
        return parts
    parts = [i for i in sorted(obj.moving) if obj.link_of(i) == link]
    if not parts:
        links = sorted({obj.link_of(i) for i in obj.moving})
        raise ConfigError(f"task.object.link: {link!r} is not a link with collision geometry that the acted joint moves; those: {links}")
    return parts


def _areas(half: np.ndarray) -> np.ndarray:
    """The area of a box's face across each axis."""
    return 4 * np.array([half[1] * half[2], half[0] * half[2], half[0] * half[1]])


def pushed_leaf(obj: ObjectModel) -> Leaf:
    """See the module docstring; one ConfigError if no face of the pushed part moves towards closed."""
    span = obj.layout.span or 1.0
    closed, near = obj.placements(0.0), obj.placements(1e-3 * span)
    faces = [(area, i, k, s) for i in _part(obj)
             for area, k, s in _closing_faces(closed[i], near[i], *bounding_box(obj.geom.geometryObjects[i].geometry))]
    if not faces:
        links = sorted({obj.link_of(i) for i in _part(obj)})
        raise ConfigError(f"task.object.link: no face of {links} moves towards closed as a push would move it; name the part "
                          "to push with task.object.link")
    _, index, normal, sign = max(faces, key=lambda face: face[0])  # the first of equal ones
    center, half = bounding_box(obj.geom.geometryObjects[index].geometry)
    rot, hinge = closed[index].rotation, obj.joint_placement()
    # A hinge's axis gives the leaf's height; a slide's (along the face's normal or the face) does not: up does.
    axis = np.array([0.0, 0.0, 1.0]) if obj.prismatic else hinge.rotation @ _joint_axis(obj.model.joints[obj.joint])
    rest = [k for k in range(3) if k != normal]
    height = max(rest, key=lambda k: abs(rot[:, k] @ axis))
    width = next(k for k in rest if k != height)
    up = rot[2, height] if abs(rot[2, height]) > 0.5 else rot[:, height] @ axis
    away = rot[:, width] @ (closed[index].act(center) - hinge.translation)
    signs = np.zeros(3)
    signs[[normal, width, height]] = np.sign([sign, away, up])
    signs[signs == 0] = 1.0  # a slide's origin on the face's centre line: measure from either edge
    return Leaf(index, normal, width, height, signs, half, center)


def _closing_faces(closed: pin.SE3, near: pin.SE3, center: np.ndarray, half: np.ndarray) -> list[tuple[float, int, float]]:
    """Of a box's six faces, those (area, axis, sign) whose normal opposes their motion towards
    closed (from placement ``near`` to ``closed``)."""
    faces = []
    for k in range(3):
        for s in (1.0, -1.0):
            local = center.copy()
            local[k] += s * half[k]
            motion = closed.act(local) - near.act(local)
            length = float(np.linalg.norm(motion))
            if length > 1e-12 and (closed.rotation[:, k] * s) @ motion / length < _OPPOSING:
                faces.append((float(_areas(half)[k]), k, s))
    return faces


#: The signs of a box's eight corners, (3, 8).
_CORNERS = np.array(list(itertools.product((-1.0, 1.0), repeat=3))).T


def box_corners(placement: pin.SE3, center: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The corners, (3, 8), of the box ``center`` +- ``half`` in a frame placed at ``placement``."""
    return placement.rotation @ (center[:, None] + half[:, None] * _CORNERS) + placement.translation[:, None]


def _box_corners(obj: ObjectModel, indices, placements: list[pin.SE3]) -> np.ndarray:
    """The corners of the boxes of collision objects ``indices`` at ``placements``, (8 n, 3)."""
    return np.hstack([box_corners(placements[i], *bounding_box(obj.geom.geometryObjects[i].geometry)) for i in indices]).T


def _outside(points: np.ndarray, low: np.ndarray, high: np.ndarray) -> float:
    """The mean distance of ``points`` from the box [low, high] (0 for a point inside)."""
    return float(np.mean(np.linalg.norm(np.maximum(0.0, np.maximum(low - points, points - high)), axis=1)))


def _static(obj: ObjectModel) -> list[int]:
    """The object's static part: the collision objects fixed to its root (not those of its other joints)."""
    return [i for i, g in enumerate(obj.geom.geometryObjects) if g.parentJoint == 0]


def _reference(obj: ObjectModel) -> list[int]:
    """What the front and the object frame are read against: the static part, else (a file with
    no shape on its root) every collision object."""
    return _static(obj) or list(range(obj.geom.ngeoms))


def closed_limit(obj: ObjectModel, lower: float, upper: float, closed: str, source: str) -> float:
    """The acted joint's closed limit (see the module docstring)."""
    if closed != "auto":
        return lower if closed == "lower" else upper
    static = _static(obj)
    if not static:
        raise ConfigError(f"task.object.closed: {source} has no static part to tell the closed limit by; give one of {list(CLOSED[1:])}")
    corners = _box_corners(obj, static, obj.raw_placements(0.0))
    low, high = corners.min(axis=0), corners.max(axis=0)
    out = [_outside(_box_corners(obj, sorted(obj.moving), obj.raw_placements(v)), low, high) for v in (lower, upper)]
    if abs(out[0] - out[1]) < _AMBIGUOUS:
        raise ConfigError(f"task.object.closed: in {source} the moving part stands as near the static part at both limits "
                          f"({lower:g}, {upper:g}); give one of {list(CLOSED[1:])}")
    return lower if out[0] < out[1] else upper


def _front_yaw(obj: ObjectModel, leaf: Leaf, front: str, source: str) -> float:
    """The yaw of the object's front in its root frame (see the module docstring)."""
    given = FRONTS[front]
    if given is not None:
        return given
    placement = obj.placements(0.0)[leaf.index]
    normal = placement.rotation[:, int(np.argmax(_areas(leaf.half)))].copy()
    centre = placement.act(leaf.center)
    opens = obj.placements(obj.layout.span or 0.0)[leaf.index].act(leaf.center) - centre
    if abs(normal @ opens) > 0.1 * np.linalg.norm(opens):  # the side it opens towards
        normal *= np.sign(normal @ opens)
    else:  # it opens along its face (a sliding door): the side away from the root's shapes
        corners = _box_corners(obj, _reference(obj), obj.placements(0.0))
        normal *= 1.0 if normal @ (centre - (corners.min(axis=0) + corners.max(axis=0)) / 2) >= 0 else -1.0
    if np.hypot(normal[0], normal[1]) < 0.5:
        raise ConfigError(f"task.object.front: the pushed part of {source} faces up or down; give one of {list(FRONTS)[1:]}")
    yaw = float(np.arctan2(normal[1], normal[0]))
    quarter = round(yaw / (np.pi / 2))
    return quarter * np.pi / 2 if abs(yaw - quarter * np.pi / 2) < 1e-6 else yaw


def _origin(obj: ObjectModel, yaw: float) -> tuple[float, float, float]:
    """The bottom centre of the static part's front, in the root frame turned by ``yaw``."""
    corners = _box_corners(obj, _reference(obj), obj.placements(0.0)) @ rot_z(yaw)  # rows: rot_z(yaw).T @ corner
    low, high = corners.min(axis=0), corners.max(axis=0)
    return float(high[0]), float((low[1] + high[1]) / 2), float(low[2])


def layout(obj: ArticulatedObject, link: str | None, closed: str, front: str, source: str) -> Layout:
    """The :class:`~plugins.articulated.Layout` of ``obj`` read from its geometry (see the
    module docstring); ``link``, ``closed`` and ``front`` are ``task.object``'s keys."""
    choice("task.object.closed", closed, CLOSED)
    choice("task.object.front", front, FRONTS)
    if link is not None and not isinstance(link, str):
        raise ConfigError(f"task.object.link must name a link of the object or be null, got {link!r}")
    model = load_object(obj)
    lower, upper = acted_limits(obj)
    zero = closed_limit(model, lower, upper, closed, source)
    sign = 1.0 if zero == lower else -1.0
    partial = Layout(zero, sign, upper - lower, link=link)
    model = replace(model, layout=partial)
    yaw = _front_yaw(model, model.leaf, front, source)
    return Layout(zero, sign, upper - lower, yaw, _origin(model, yaw), link)


def _object_model(text: str) -> tuple[pin.Model, pin.GeometryModel]:
    """The URDF ``text``'s kinematics and collision geometry in coal: Pinocchio's, its meshes
    (convex pieces, see :mod:`plugins.shapes`) as convex hulls, and its capsules added here:
    Pinocchio's parser drops every collision of a link that has one, so it reads the text without them."""
    readable = without_capsules(text)
    model = pin.buildModelFromXML(readable)
    geom = pin.buildGeomFromUrdfString(model, readable, pin.GeometryType.COLLISION)
    use_convex_hulls(geom)
    for k, (link, origin, radius, length) in enumerate(capsules(ET.fromstring(text))):
        frame_id = model.getFrameId(link, pin.FrameType.BODY)
        frame = model.frames[frame_id]
        placement = frame.placement * pin.SE3(origin[:3, :3], origin[:3, 3])
        geom.addGeometryObject(pin.GeometryObject(f"{link}_capsule_{k}", frame.parentJoint, frame_id, placement,
                                                  coal.Capsule(radius, length)))
    return model, geom


@functools.lru_cache(maxsize=64)
def load_object(obj: ArticulatedObject) -> ObjectModel:
    """``obj``'s model, its collision objects named ``<robot name>/<Pinocchio's name>``."""
    model, geom = _object_model(obj.text())
    for g in geom.geometryObjects:
        g.name = f"{obj.name}/{g.name}"
    joint = model.getJointId(obj.joint)
    subtree = set(model.subtrees[joint])
    moving = frozenset(i for i, g in enumerate(geom.geometryObjects) if g.parentJoint in subtree)
    rest = pin.neutral(model)
    for name, value in rest_positions(obj.tree, obj.joint).items():
        other = model.joints[model.getJointId(name)]
        if other.nq == 1:  # a continuous joint's rest (0) is its neutral (cos, sin) already
            rest[other.idx_q] = value
    return ObjectModel(model, geom, joint, moving, acted_type(obj) == "prismatic", tuple(rest), obj.layout)
