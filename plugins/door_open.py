"""The door-opening task: the cabinet's left door, ajar or closed, is opened: swept open from
behind (the hook, ``planner=door_hook``) or pulled by its handle (``planner=door_grasp``).

The cabinet, its frames and its door are the door-closing task's (:mod:`plugins.cabinet`): door
angle 0 closed, the hinge's upper limit (pi/2 for the generated cabinet) wide open. Between the
door's inner face and the body's front there is a wedge, open at the door's free edge and at the
top, that the hand enters to press on the inner face.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

from mpl.core.checks import ConfigError, number
from mpl.method.interfaces import Task
from plugins.articulated import acted_limits
from plugins.cabinet import CabinetDoorTask, OpeningTask


class DoorOpenTask(OpeningTask, CabinetDoorTask):
    """Open a cabinet's left door, by sweeping it open from behind where it stands ajar, or by its handle.

    **Description.** A Franka Panda on a fixed base faces the door-closing task's cabinet
    (:class:`plugins.cabinet.CabinetDoorTask`), its left door (hinged on the robot's left) ajar at
    ``initial_door_angle`` radians, the same in every environment (0: closed). The robot must
    open it: with the hook (``planner=door_hook``) the hand enters the gap behind the door's free
    edge and presses on the door's inner face, in the opening direction, its fingers closed; with a
    grasp (``planner=door_grasp``, the door given a handle: ``geometry.handle``) it closes its
    fingers on the handle and pulls the door round its hinge.

    **Randomisations (per environment seed).** As the door-closing task's: the cabinet's position
    error U(+-uncertainty) m on each of x, y and z, the hinge's friction and damping drawn from
    ``friction`` and ``damping``, and (off by default) the yaw and width errors. The robot believes
    the nominal pose and geometry and never sees the true ones or the hinge's dynamics.

    **Success.** The door angle rises to ``success_threshold`` radians or above, within the
    episode's step limit. The goal is the hinge's upper limit (read from the URDF: pi/2 for the
    generated cabinet) with a tolerance of that limit less ``success_threshold``, so the distance
    to goal is the angle still to open (limit - angle; an untouched door's: limit - initial angle).

    **What the method sees** (:class:`mpl.method.interfaces.Task`): observations of 15 numbers (the
    end-effector pose 7, the arm's joints 7, the door angle 1), the door angle as the progress
    variable, and the door-closing task's three uncertainty axes.
    """

    @functools.cached_property
    def open_angle(self) -> float:
        """The door wide open: the generated hinge's upper limit, or the user's object's range."""
        return self._opening_span(acted_limits(self.articulated_object(self.geometry))[1])

    def _angles(self, initial: float, threshold: float) -> tuple[float, float]:
        """The door starts ajar, below ``success_threshold``, which lies below the hinge's limit."""
        if not 0 < self.open_angle <= np.pi:
            raise ConfigError(f"task.object.joint: the hinge's upper limit, the open door, must lie in (0, pi] rad, "
                              f"got {self.open_angle}")
        initial = number("task.initial_door_angle", initial, 0, self.open_angle, "[)")
        return initial, number("task.success_threshold", threshold, initial, self.open_angle, "()")

    @property
    def open_end(self) -> float:
        return self.open_angle


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Task)
    _tasks: list[type[Task]] = [DoorOpenTask]
