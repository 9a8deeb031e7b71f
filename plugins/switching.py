"""Switching rules: how long a chosen plan keeps control (``progress`` in Algorithm 1)."""

from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING

from mpl.core.checks import integer, number
from mpl.method.interfaces import Goal, Observation, PlanPolicy, SwitchingRule


class FixedInterval:
    """``switching=fixed``: re-select every ``interval`` timesteps, whatever happens."""

    def __init__(self, interval: int = 10) -> None:
        self.interval = integer("switching.interval", interval, 1)
        self._steps = 0

    def reset(self, obs: Observation, policy: PlanPolicy, goal: Goal) -> None:
        self._steps = 0

    def progress(self, obs: Observation, policy: PlanPolicy, goal: Goal) -> bool:
        self._steps += 1
        return self._steps < self.interval


class ProgressRule:
    """``switching=progress``: re-select when the last ``window`` timesteps made no progress.

    Progress toward the goal along the chosen plan is either of
    - the distance to goal fell by at least ``min_object_progress`` (rad of door angle), or
    - the robot advanced at least ``min_phase_progress`` along the plan (``policy.phase``, the
      fraction of the plan's trajectory), which counts the approach before first contact,
      when the door cannot move yet.
    A plan that has run to its end with the door still open, or whose robot is blocked, makes
    neither and is dropped after ``window`` steps.
    """

    def __init__(
        self,
        window: int = 10,
        min_object_progress: float = 0.01,
        min_phase_progress: float = 0.02,
    ) -> None:
        self.window = integer("switching.window", window, 1)
        self.min_object_progress = number("switching.min_object_progress", min_object_progress, 0)
        self.min_phase_progress = number("switching.min_phase_progress", min_phase_progress, 0)
        self._history: deque[tuple[float, float]] = deque(maxlen=window + 1)

    def reset(self, obs: Observation, policy: PlanPolicy, goal: Goal) -> None:
        self._history.clear()
        self._history.append((goal.distance(obs), policy.phase))

    def progress(self, obs: Observation, policy: PlanPolicy, goal: Goal) -> bool:
        self._history.append((goal.distance(obs), policy.phase))
        if len(self._history) <= self.window:
            return True
        (distance_then, phase_then), (distance_now, phase_now) = self._history[0], self._history[-1]
        return distance_then - distance_now >= self.min_object_progress or phase_now - phase_then >= self.min_phase_progress


if TYPE_CHECKING:  # the type checker holds them to the Protocol (mpl.method.interfaces.SwitchingRule)
    _switchingrules: list[type[SwitchingRule]] = [FixedInterval, ProgressRule]
