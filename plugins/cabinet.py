"""Cabinet geometry shared by every simulator and planner: one body and a left door.

Frames. The cabinet's local frame has its origin at the bottom centre of the body's front face,
+x pointing out of the front, +z up. The body fills x in [-depth, 0]. The door is a slab of
``door_thickness`` in front of the body; its hinge is the vertical edge at local y = -width/2
(the viewer's left), and it opens outwards: door angle 0 is closed, pi/2 is open with the door
sticking straight out of the front. The door's outer face is the one a closing push touches.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from mpl.core.checks import ConfigError, interval, number, vector
from mpl.method.interfaces import POSE_DIM, Goal, ObservationLayout, ProgressVariable, Task, UncertaintyAxis
from plugins.articulated import ArticulatedObject, cabinet_urdf, robot_name, rot_z, write_urdf
from plugins.object_file import UserObject, object_assets, user_object


@dataclass(frozen=True)
class Handle:
    """A bar handle on a leaf's outer face (``task.geometry.handle``): a bar ``length`` long, of
    square section ``thickness``, whose outer side stands ``standout`` out of the face, on a post at
    each end. It lies level, its centre ``below_top`` under the leaf's top edge (so that a hand
    closing on it from above stays clear of the leaf) and, on a door, ``inset`` in from the free
    edge (on a drawer, across the front's middle)."""

    length: float = 0.12
    thickness: float = 0.012
    standout: float = 0.04
    inset: float = 0.08
    below_top: float = 0.03

    def __post_init__(self) -> None:
        for name in ("length", "thickness", "standout", "inset", "below_top"):
            number(f"task.geometry.handle.{name}", getattr(self, name), 0, ends="(]")
        if self.standout <= self.thickness:
            raise ConfigError(f"task.geometry.handle.standout ({self.standout}) must exceed its thickness ({self.thickness}): "
                              "the posts stand the bar off the face")

    def boxes(self, face: float, across: np.ndarray, center: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """The bar's and the posts' boxes (centre, size) in the leaf's frame, whose x is the face's
        normal, the face at x = ``face``; ``center`` the bar's centre on the face, ``across`` the
        unit axis (y or z) it runs along."""
        t, out = self.thickness, self.standout
        bar = (center + np.array([face + out - t / 2, 0.0, 0.0]), np.array([t, t, t]) + (self.length - t) * across)
        post_size = np.array([out - t, t, t])
        posts = [(center + np.array([face + (out - t) / 2, 0.0, 0.0]) + side * (self.length - t) / 2 * across, post_size)
                 for side in (-1, 1)]
        return [bar, *posts]


@dataclass(frozen=True)
class CabinetBody:
    """The cabinet's body, a box ``depth`` x ``width`` x ``height`` (m) behind its front face (x =
    0); ``handle`` the leaf's (:class:`Handle`; None, the default: none)."""

    depth: float = 0.40
    width: float = 0.35
    height: float = 0.80
    handle: Handle | None = None

    def __post_init__(self) -> None:
        for name in ("depth", "width", "height"):
            number(f"task.geometry.{name}", getattr(self, name), 0, ends="(]")
        if isinstance(self.handle, dict):
            object.__setattr__(self, "handle", Handle(**self.handle))

    @property
    def body_size(self) -> np.ndarray:
        return np.array([self.depth, self.width, self.height])

    @property
    def body_center(self) -> np.ndarray:
        """Body box centre in the cabinet frame."""
        return np.array([-self.depth / 2, 0.0, self.height / 2])


@dataclass(frozen=True)
class CabinetGeometry(CabinetBody):
    """The body and its left door (hinged at y = -width / 2)."""

    door_bottom: float = 0.30
    door_height: float = 0.50
    door_thickness: float = 0.02

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("door_height", "door_thickness"):
            number(f"task.geometry.{name}", getattr(self, name), 0, ends="(]")
        number("task.geometry.door_bottom", self.door_bottom, 0)
        if self.door_bottom + self.door_height > self.height + 1e-9:
            raise ConfigError(f"task.geometry: the door (door_bottom + door_height = {self.door_bottom + self.door_height}) "
                              f"must lie within the body's height ({self.height})")

    @property
    def door_width(self) -> float:
        return self.width

    @property
    def hinge_origin(self) -> np.ndarray:
        """Bottom of the hinge axis in the cabinet frame."""
        return np.array([0.0, -self.width / 2, self.door_bottom])

    @property
    def door_half_size(self) -> np.ndarray:
        return np.array([self.door_thickness, self.door_width, self.door_height]) / 2

    @property
    def door_center_in_door(self) -> np.ndarray:
        """Door box centre in the door frame (origin on the hinge axis, bottom edge)."""
        return np.array([self.door_thickness / 2, self.door_width / 2, self.door_height / 2])

    @property
    def handle_boxes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The handle's boxes in the door frame (none without one)."""
        h = self.handle
        if h is None:
            return []
        return h.boxes(self.door_thickness, np.array([0.0, 1.0, 0.0]),
                       np.array([0.0, self.door_width - h.inset, self.door_height - h.below_top]))


@dataclass(frozen=True)
class CabinetPose:
    """Position of the cabinet frame in the world, and its rotation about the vertical."""

    position: np.ndarray
    yaw: float = 0.0

    def rotation(self) -> np.ndarray:
        return rot_z(self.yaw)

    def to_world(self, point: np.ndarray) -> np.ndarray:
        return self.rotation() @ np.asarray(point) + np.asarray(self.position)

    def translated(self, offset: np.ndarray) -> CabinetPose:
        return CabinetPose(np.asarray(self.position) + np.asarray(offset), self.yaw)


@dataclass(frozen=True)
class Cabinet:
    """A cabinet as the world holds it or as a hypothesis believes it: pose and geometry."""

    pose: CabinetPose
    geometry: CabinetGeometry  # or another task's geometry (plugins.drawer.DrawerGeometry)

    def translated(self, offset: np.ndarray) -> Cabinet:
        return Cabinet(self.pose.translated(offset), self.geometry)


@dataclass(frozen=True)
class Environment:
    """One drawn environment: the cabinet as it really is, and how its acted joint really moves."""

    seed: int
    cabinet: Cabinet
    friction: float
    damping: float
    #: The articulated object to build, its root link at ``cabinet.pose``.
    object: ArticulatedObject

    @property
    def object_pose(self) -> CabinetPose:
        """Where the articulated object's root frame stands in the world: the cabinet's pose
        for the generated objects, turned and moved by a user's object's layout
        (:meth:`plugins.articulated.Layout.root`)."""
        pose = self.cabinet.pose
        position, yaw = self.object.layout.root(pose.position, pose.yaw)
        return CabinetPose(position, yaw)

    @property
    def objects(self) -> Cabinet:
        """The cabinet as it really is, in the form of the task's estimate and its hypotheses."""
        return self.cabinet


def _unit_quaternion(key: str, quat: Sequence[float]) -> np.ndarray:
    q = np.asarray(vector(key, quat, 4))
    if np.linalg.norm(q) < 1e-9:
        raise ConfigError(f"{key} must be a quaternion (w, x, y, z), not all 0, got {list(quat)}")
    return q / np.linalg.norm(q)


class CabinetTask(ABC):
    """What the cabinet tasks share (:class:`CabinetDoorTask`, :class:`plugins.drawer.DrawerCloseTask`):
    a cabinet believed at a nominal pose, truly off it by U(+-uncertainty) m per axis; the acted
    joint's friction and damping drawn per environment; one acted joint observed, whose goal is 0.
    Subclasses set ``geometry``, ``success_threshold`` and the acted joint's initial value
    (:attr:`initial_object_joints`), and write the URDF (:meth:`articulated_object`).
    """

    observation_layout = ObservationLayout(ee_pose=POSE_DIM, joints=7, object_joints=1)
    geometry: Any  # this task's geometry (CabinetGeometry, plugins.drawer.DrawerGeometry)
    success_threshold: float
    #: ``task.object`` read (:func:`plugins.object_file.user_object`); None for the generated object.
    _user: UserObject | None = None
    #: The files the task reads (a user's URDF and its meshes); none for a generated cabinet.
    assets: tuple[str, ...] = ()

    def _set_common(self, nominal_position: Sequence[float], nominal_yaw: float, uncertainty: float,
                    friction: Sequence[float], damping: Sequence[float], reference_orientation: Sequence[float]) -> None:
        self.estimate = Cabinet(CabinetPose(np.asarray(vector("task.nominal_position", nominal_position, 3)),
                                            number("task.nominal_yaw", nominal_yaw)), self.geometry)
        self.uncertainty = number("task.uncertainty", uncertainty, 0)
        self.friction = interval("task.friction", friction)
        self.damping = interval("task.damping", damping)
        self.reference_orientation = _unit_quaternion("task.reference_orientation", reference_orientation)

    def _articulated(self, generated, joint: str, friction: float, damping: float) -> ArticulatedObject:
        """The user's ``task.object`` (read by :func:`plugins.object_file.user_object` into
        ``_user``) with the environment's ``friction`` and ``damping`` on its acted joint,
        else the generated object: ``generated()``'s URDF text with acted joint ``joint``."""
        if self._user is not None:
            return self._user.articulated(friction, damping)
        text = generated()
        return ArticulatedObject(write_urdf(text), joint, robot_name(text))

    def _opening_span(self, generated: float) -> float:
        """How far the acted joint opens: ``generated`` for the generated object, else the
        user's object's range (:attr:`plugins.articulated.Layout.span`)."""
        return generated if self._user is None or self._user.layout.span is None else self._user.layout.span

    @property
    @abstractmethod
    def initial_object_joints(self) -> np.ndarray:
        """The acted joint's value at the start of every episode (one number)."""

    @abstractmethod
    def articulated_object(self, geometry, friction: float = 0.0, damping: float = 0.0) -> ArticulatedObject:
        """The object of ``geometry`` as URDF, its acted joint with ``friction`` and ``damping``."""

    def position_error(self, rng: np.random.Generator) -> np.ndarray:
        """One draw of the translational error: U(-uncertainty, uncertainty) per axis."""
        return rng.uniform(-self.uncertainty, self.uncertainty, size=3)

    def shape_error(self, cabinet: Cabinet, rng: np.random.Generator) -> Cabinet:
        """Errors beyond the position's (none here; drawn after friction and damping)."""
        return cabinet

    def hypothesis(self, estimate: Cabinet, rng: np.random.Generator) -> Cabinet:
        """One cabinet hypothesis around ``estimate``, from the same errors as the world's."""
        return self.shape_error(estimate.translated(self.position_error(rng)), rng)

    def sample_environment(self, seed: int) -> Environment:
        rng = np.random.default_rng(np.random.SeedSequence([seed, 0xCAB]))
        cabinet = self.estimate.translated(self.position_error(rng))
        friction, damping = float(rng.uniform(*self.friction)), float(rng.uniform(*self.damping))
        cabinet = self.shape_error(cabinet, rng)
        return Environment(seed=seed, cabinet=cabinet, friction=friction, damping=damping,
                           object=self.articulated_object(cabinet.geometry, friction, damping))

    @property
    def goal(self) -> Goal:
        return Goal(object_joints=np.zeros(1), tolerance=self.success_threshold)

    @property
    def initial_distance(self) -> float:
        """The acted joint's distance to its goal in an episode that never touched the object."""
        return float(self.initial_object_joints[0])


class OpeningTask(CabinetTask):
    """What a task that opens its object shares (:class:`plugins.door_open.DoorOpenTask`,
    :class:`plugins.drawer.DrawerOpenTask`): the goal is the acted joint at :attr:`open_end`, the
    open end of its range, met from ``success_threshold`` on, so the distance to goal is the
    opening still to go; the progress variable is the closing task's, bounded by that end. Listed
    first among a task's bases, before the closing task whose object it opens."""

    @property
    @abstractmethod
    def open_end(self) -> float:
        """The acted joint's value wide open, as the task numbers it."""

    @property
    def goal(self) -> Goal:
        return Goal(object_joints=np.array([self.open_end]), tolerance=self.open_end - self.success_threshold)

    @property
    def initial_distance(self) -> float:
        return self.open_end - float(self.initial_object_joints[0])

    @property
    def progress(self) -> ProgressVariable:
        closing: ProgressVariable = super().progress  # type: ignore[misc]  # the closing task's, after this in the MRO
        return replace(closing, bounds=(0.0, self.open_end))


class CabinetDoorTask(CabinetTask):
    """Close a cabinet's left door by pushing it.

    **Description.** A Franka Panda on a fixed base faces a cabinet whose left door (hinged on the
    robot's left) stands open at pi/2. The robot must push the door closed through contact alone;
    the fingers stay closed and the hand is used as a paddle.

    **Randomisations (per environment seed).** The cabinet's true position is the nominal one plus
    an independent uniform error in [-uncertainty, +uncertainty] metres on each of x, y and z;
    the door hinge's friction and damping are drawn uniformly from ``friction`` and ``damping``.
    Off by default (the paper's setting): a yaw error U(+-yaw_uncertainty) rad about the vertical,
    and a width error U(+-width_uncertainty) m of the cabinet and its door. The robot knows its
    own state, believes the cabinet is at the nominal pose with the nominal geometry, and never
    sees the true pose, geometry or door dynamics; its hypotheses are drawn from the same errors.

    **Orientations.** Every end-effector quaternion that the method sees (observations and plan
    waypoints) is the one of its two signs in the hemisphere of ``reference_orientation``
    (:func:`mpl.core.geometry.hemisphere`), so that orientations that move smoothly have quaternions
    that move smoothly.

    **Success.** The door angle falls to ``success_threshold`` radians or below (distance to goal
    is the door angle: 0 closed, pi/2 untouched), within the episode's step limit.

    **What the method sees** (:class:`mpl.method.interfaces.Task`): observations of 15 numbers (the
    end-effector pose 7, the arm's joints 7, the door angle 1), the door angle as the progress
    variable, and the three error half-widths as uncertainty axes.
    """

    uncertainty_axes = {
        "uncertainty": UncertaintyAxis("cabinet position error (+- m)", "u", "cm", 100),
        "yaw_uncertainty": UncertaintyAxis("cabinet yaw error (+- rad)", "yaw", "rad"),
        "width_uncertainty": UncertaintyAxis("cabinet and door width error (+- m)", "width", "cm", 100),
    }

    def __init__(
        self,
        geometry: CabinetGeometry | dict,
        nominal_position: tuple[float, float, float],
        nominal_yaw: float,
        uncertainty: float,
        friction: tuple[float, float],
        damping: tuple[float, float],
        success_threshold: float,
        initial_door_angle: float = np.pi / 2,
        yaw_uncertainty: float = 0.0,
        width_uncertainty: float = 0.0,
        reference_orientation: Sequence[float] = (0.0, 1.0, 0.0, 0.0),
        door_mass: float = 2.0,
        object: dict | None = None,
    ) -> None:
        self.geometry = geometry if isinstance(geometry, CabinetGeometry) else CabinetGeometry(**geometry)
        self._set_common(nominal_position, nominal_yaw, uncertainty, friction, damping, reference_orientation)
        self.yaw_uncertainty = number("task.yaw_uncertainty", yaw_uncertainty, 0)
        # Below half the width, so that every drawn cabinet keeps a positive width.
        self.width_uncertainty = number("task.width_uncertainty", width_uncertainty, 0, self.geometry.width / 2, "[)")
        self.door_mass = number("task.door_mass", door_mass, 0, ends="(]")
        self._user = user_object(object or {})
        self.assets = object_assets(object or {})
        if self._user is not None and self.width_uncertainty > 0:
            raise ConfigError("task.width_uncertainty must be 0 with task.object.file: a user's object has no width to vary")
        self.initial_door_angle, self.success_threshold = self._angles(initial_door_angle, success_threshold)

    def _angles(self, initial: float, threshold: float) -> tuple[float, float]:
        """``task.initial_door_angle`` and ``task.success_threshold``, checked: the door starts
        open (within the hinge's range) and counts as closed at the threshold or below."""
        initial = number("task.initial_door_angle", initial, 0, self._opening_span(np.pi / 2), "(]")
        return initial, number("task.success_threshold", threshold, 0, initial, "()")

    def articulated_object(self, geometry: CabinetGeometry, friction: float = 0.0, damping: float = 0.0) -> ArticulatedObject:
        """The articulated object as URDF: the user's ``task.object.file``, or the cabinet of
        ``geometry``; its acted joint with ``friction`` and ``damping``."""
        return self._articulated(lambda: cabinet_urdf(geometry, self.door_mass, friction, damping), "door_hinge",
                                 friction, damping)

    def shape_error(self, cabinet: Cabinet, rng: np.random.Generator) -> Cabinet:
        """``cabinet`` with a yaw and a width error drawn, each only when its uncertainty is on
        (so the paper's setting draws exactly the numbers it always drew)."""
        if self.yaw_uncertainty > 0:
            yaw = cabinet.pose.yaw + rng.uniform(-self.yaw_uncertainty, self.yaw_uncertainty)
            cabinet = Cabinet(CabinetPose(cabinet.pose.position, yaw), cabinet.geometry)
        if self.width_uncertainty > 0:
            width = cabinet.geometry.width + rng.uniform(-self.width_uncertainty, self.width_uncertainty)
            cabinet = Cabinet(cabinet.pose, replace(cabinet.geometry, width=width))
        return cabinet

    @property
    def progress(self) -> ProgressVariable:
        return ProgressVariable("door angle", "rad", bounds=(0.0, self.initial_door_angle))

    @property
    def initial_object_joints(self) -> np.ndarray:
        """The door angle at the start (an untouched door's, a failed episode's distance)."""
        return np.array([self.initial_door_angle])


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Task)
    _tasks: list[type[Task]] = [CabinetDoorTask]
