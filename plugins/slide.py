"""The sliding-door task: a cabinet whose door slid open along its front, pushed shut on its edge.

Frames. As the door's cabinet (:mod:`plugins.cabinet`): the cabinet frame's origin is at the
bottom centre of the body's front face, +x out of the front, +z up; the body fills x in
[-depth, 0]. The door (``door_thickness`` thick) runs on a track ``gap`` in front of the body,
along +y: closed, it covers the front's -y half (the viewer's left); its opening (the acted
prismatic joint, 0 closed, positive open, in m) slides it over the other half. A closing push
presses on its +y edge (:mod:`plugins.object_model`: the face that moves towards closed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mpl.core.checks import ConfigError, number
from mpl.method.interfaces import ProgressVariable, Task
from plugins.articulated import ArticulatedObject, slide_urdf
from plugins.cabinet import CabinetBody
from plugins.drawer import DrawerCloseTask


@dataclass(frozen=True)
class SlideGeometry(CabinetBody):
    """The body and its sliding door."""

    width: float = 0.60
    height: float = 0.60
    door_bottom: float = 0.10
    door_height: float = 0.40
    door_width: float = 0.30
    door_thickness: float = 0.03
    gap: float = 0.03
    opening: float = 0.28

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("door_height", "door_width", "door_thickness", "opening"):
            number(f"task.geometry.{name}", getattr(self, name), 0, ends="(]")
        for name in ("door_bottom", "gap"):
            number(f"task.geometry.{name}", getattr(self, name), 0)
        if self.door_bottom + self.door_height > self.height + 1e-9 or self.door_width > self.width / 2 + 1e-9:
            raise ConfigError(f"task.geometry: the door ({self.door_width} wide, from {self.door_bottom} to "
                              f"{self.door_bottom + self.door_height} high) must cover at most half the body's front "
                              f"({self.width} wide, {self.height} high)")

    @property
    def travel(self) -> float:
        """How far the door slides open (its slide's upper limit)."""
        return self.opening

    @property
    def slide_origin(self) -> np.ndarray:
        """The door frame's origin when closed: its back bottom corner on the cabinet's -y side."""
        return np.array([self.gap, -self.width / 2, self.door_bottom])

    @property
    def door_box(self) -> tuple[np.ndarray, np.ndarray]:
        """The door's centre (in the door frame) and size."""
        size = np.array([self.door_thickness, self.door_width, self.door_height])
        return size / 2, size


class SlideCloseTask(DrawerCloseTask):
    """Close a cabinet's sliding door by pushing its edge along the slide.

    **Description.** A Franka Panda on a fixed base faces a cabinet whose door stands slid open
    by ``initial_opening`` metres along the cabinet's front (the same in every environment). The
    robot must push it shut through contact alone, on its free (+y) edge; the fingers stay closed
    and the hand is used as a paddle.

    **Randomisations, success and what the method sees** are the drawer's
    (:class:`plugins.drawer.DrawerCloseTask`): a position error of U(+-uncertainty) m per axis,
    the slide's friction and damping drawn per environment; success is an opening of
    ``success_threshold`` m or below; observations of 15 numbers, the door's opening last.
    """

    geometry_type = SlideGeometry

    def articulated_object(self, geometry: CabinetBody, friction: float = 0.0, damping: float = 0.0) -> ArticulatedObject:
        """The user's ``task.object.file``, or the cabinet of ``geometry``, as URDF; its slide
        with ``friction`` and ``damping`` (the door weighs ``drawer_mass``)."""
        return self._articulated(lambda: slide_urdf(geometry, self.drawer_mass, friction, damping), "door_slide",
                                 friction, damping)

    @property
    def progress(self) -> ProgressVariable:
        return ProgressVariable("door opening", "m", bounds=(0.0, self.initial_opening))


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Task)
    _tasks: list[type[Task]] = [SlideCloseTask]
