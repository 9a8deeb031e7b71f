"""The drawer-closing task: a cabinet whose drawer stands open, pushed shut along its slide.

Frames. As the door's cabinet (:mod:`plugins.cabinet`): the cabinet frame's origin is at the
bottom centre of the body's front face, +x out of the front, +z up; the body fills x in
[-depth, 0]. The drawer slides along +x: its front panel (``front_thickness`` thick) lies in
front of the body at x in [0, front_thickness] when closed; the tray behind it is inside the body.
Its opening (the acted prismatic joint) is 0 closed and positive open (m).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mpl.core.checks import ConfigError, number
from mpl.method.interfaces import ProgressVariable, Task, UncertaintyAxis
from plugins.articulated import ArticulatedObject, drawer_urdf
from plugins.cabinet import CabinetBody, CabinetTask, OpeningTask
from plugins.object_file import object_assets, user_object


@dataclass(frozen=True)
class DrawerGeometry(CabinetBody):
    """The body and its drawer: the front panel and the tray behind it."""

    width: float = 0.40
    height: float = 0.60
    drawer_bottom: float = 0.30
    drawer_width: float = 0.34
    drawer_height: float = 0.16
    drawer_depth: float = 0.34
    front_thickness: float = 0.02

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("drawer_width", "drawer_height", "drawer_depth", "front_thickness"):
            number(f"task.geometry.{name}", getattr(self, name), 0, ends="(]")
        number("task.geometry.drawer_bottom", self.drawer_bottom, 0)
        if self.drawer_bottom + self.drawer_height > self.height + 1e-9 or self.drawer_width > self.width + 1e-9:
            raise ConfigError(f"task.geometry: the drawer front ({self.drawer_width} wide, from {self.drawer_bottom} to "
                              f"{self.drawer_bottom + self.drawer_height} high) must lie within the body's front "
                              f"({self.width} wide, {self.height} high)")
        if self.drawer_depth > self.depth + 1e-9:
            raise ConfigError(f"task.geometry.drawer_depth ({self.drawer_depth}) must not exceed the body's depth ({self.depth})")

    @property
    def travel(self) -> float:
        """How far the slide opens (its upper limit)."""
        return self.drawer_depth

    @property
    def slide_origin(self) -> np.ndarray:
        """The drawer frame's origin when closed: the front's bottom corner on the cabinet's -y side."""
        return np.array([0.0, -self.drawer_width / 2, self.drawer_bottom])

    @property
    def front_box(self) -> tuple[np.ndarray, np.ndarray]:
        """The front panel's centre (in the drawer frame) and size."""
        size = np.array([self.front_thickness, self.drawer_width, self.drawer_height])
        return np.array([size[0] / 2, size[1] / 2, size[2] / 2]), size

    @property
    def handle_boxes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The handle's boxes in the drawer frame (none without one)."""
        if self.handle is None:
            return []
        return self.handle.boxes(self.front_thickness, np.array([0.0, 1.0, 0.0]),
                                 np.array([0.0, self.drawer_width / 2, self.drawer_height - self.handle.below_top]))

    @property
    def tray_box(self) -> tuple[np.ndarray, np.ndarray]:
        """The tray behind the front (1 cm inside it on each side), centre in the drawer frame and size."""
        size = np.array([self.drawer_depth, self.drawer_width - 0.02, self.drawer_height - 0.02])
        return np.array([-size[0] / 2, self.drawer_width / 2, self.drawer_height / 2]), size


class DrawerCloseTask(CabinetTask):
    """Close a cabinet's drawer by pushing it shut.

    **Description.** A Franka Panda on a fixed base faces a cabinet whose drawer stands open by
    ``initial_opening`` metres (the same in every environment). The robot must push the drawer
    shut through contact alone, on its front panel, along the slide; the fingers stay closed
    and the hand is used as a paddle.

    **Randomisations (per environment seed).** The cabinet's true position is the nominal one plus
    an independent uniform error in [-uncertainty, +uncertainty] metres on each of x, y and z;
    the slide's friction (N) and damping (N s/m) are drawn uniformly from ``friction`` and
    ``damping``. The robot knows its own state, believes the cabinet is at the nominal pose and
    never sees the true pose or the slide's dynamics; its hypotheses are drawn from the same error.

    **Success.** The drawer's opening falls to ``success_threshold`` metres or below (distance
    to goal is the opening: 0 closed, ``initial_opening`` untouched), within the episode's step limit.

    **What the method sees** (:class:`mpl.method.interfaces.Task`): observations of 15 numbers (the
    end-effector pose 7, the arm's joints 7, the drawer's opening 1), the opening as the progress
    variable, the position error's half-width as the uncertainty axis. End-effector quaternions
    are taken in the hemisphere of ``reference_orientation``, as the door's.
    """

    uncertainty_axes = {"uncertainty": UncertaintyAxis("cabinet position error (+- m)", "u", "cm", 100)}
    #: The generated object's geometry (``task.geometry``).
    geometry_type: type = DrawerGeometry

    def __init__(
        self,
        geometry: DrawerGeometry | dict,
        nominal_position: Sequence[float],
        nominal_yaw: float,
        uncertainty: float,
        friction: Sequence[float],
        damping: Sequence[float],
        success_threshold: float,
        initial_opening: float = 0.28,
        reference_orientation: Sequence[float] = (0.0, 1.0, 0.0, 0.0),
        drawer_mass: float = 2.0,
        object: dict | None = None,
    ) -> None:
        self.geometry = geometry if isinstance(geometry, CabinetBody) else self.geometry_type(**geometry)
        self._set_common(nominal_position, nominal_yaw, uncertainty, friction, damping, reference_orientation)
        self._user = user_object(object or {})
        self.assets = object_assets(object or {})
        self.initial_opening, self.success_threshold = self._openings(initial_opening, success_threshold)
        self.drawer_mass = number("task.drawer_mass", drawer_mass, 0, ends="(]")

    def _openings(self, initial: float, threshold: float) -> tuple[float, float]:
        """``task.initial_opening`` and ``task.success_threshold``, checked: the drawer starts
        open, and closed counts below that."""
        initial = number("task.initial_opening", initial, 0, self._opening_span(self.geometry.travel), "(]")
        return initial, number("task.success_threshold", threshold, 0, initial, "()")

    def articulated_object(self, geometry: CabinetBody, friction: float = 0.0, damping: float = 0.0) -> ArticulatedObject:
        """The user's ``task.object.file``, or the cabinet of ``geometry``, as URDF; its slide
        with ``friction`` and ``damping``."""
        return self._articulated(lambda: drawer_urdf(geometry, self.drawer_mass, friction, damping), "drawer_slide",
                                 friction, damping)

    @property
    def initial_object_joints(self) -> np.ndarray:
        return np.array([self.initial_opening])

    @property
    def progress(self) -> ProgressVariable:
        return ProgressVariable("drawer opening", "m", bounds=(0.0, self.initial_opening))


class DrawerOpenTask(OpeningTask, DrawerCloseTask):
    """Open a cabinet's closed drawer by pulling its handle.

    **Description.** The drawer-closing task's cabinet (:class:`DrawerCloseTask`), its drawer
    closed (``initial_opening`` 0 by default) and a handle on its front (``geometry.handle``). The
    robot must grasp the handle and pull the drawer out along its slide.

    **Randomisations (per environment seed).** As the drawer-closing task's.

    **Success.** The opening rises to ``success_threshold`` metres or above (null, the default:
    ``success_fraction`` of the travel, 80%) within the episode's step limit. The goal is the slide's travel (its upper limit) with
    a tolerance of the travel less ``success_threshold``: the distance to goal is the opening still
    to pull (an untouched drawer's: the travel less its initial opening).

    **What the method sees**: as the drawer-closing task's, with the opening bounded by the travel.
    """

    def __init__(self, *args: Any, success_fraction: float = 0.8, **kwargs: Any) -> None:
        self.success_fraction = number("task.success_fraction", success_fraction, 0, 1, "()")
        super().__init__(*args, **kwargs)

    @property
    def travel(self) -> float:
        """How far the slide opens: the generated drawer's depth, or the user's object's range."""
        return self._opening_span(self.geometry.travel)

    def _openings(self, initial: float, threshold: float | None) -> tuple[float, float]:
        """The drawer starts closed or part open, below ``success_threshold`` (None: ``success_fraction``
        of the travel), which lies below the travel."""
        initial = number("task.initial_opening", initial, 0, self.travel, "[)")
        threshold = self.success_fraction * self.travel if threshold is None else threshold
        return initial, number("task.success_threshold", threshold, initial, self.travel, "()")

    @property
    def open_end(self) -> float:
        return self.travel


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Task)
    _tasks: list[type[Task]] = [DrawerCloseTask, DrawerOpenTask]
