"""``make_policy``: time-parameterise a path with toppra and track it with a PID-style controller."""

from __future__ import annotations

import copy
import logging
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint

from mpl.core.checks import integer, number
from mpl.method.interfaces import Observation, Path, PlanningError, PlanPolicy
from plugins.panda import FINGERS_SHUT

logging.getLogger("toppra").setLevel(logging.ERROR)

#: Franka Panda joint acceleration limits (rad/s^2), from Franka's datasheet.
PANDA_ACCELERATION_LIMIT = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
#: How near (rad, every joint) the arm must be to the reference before the hand closes.
ARRIVAL = 0.02
#: How fast the Panda Hand opens or closes (m/s of its opening: each finger at 0.05 m/s, Franka's datasheet).
GRIPPER_SPEED = 0.1


@dataclass(frozen=True)
class TrackingGains:
    """Gains of the waypoint-tracking controller; see :class:`TrackingPolicy`."""

    kp: float = 0.5
    ki: float = 1.0
    integral_limit: float = 0.05
    max_step: float = 0.1
    lead: int = 4
    window: int = 10
    object_weight: float = 2.0

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "integral_limit", "object_weight"):
            number(f"planner.controller.{name}", getattr(self, name), 0)
        number("planner.controller.max_step", self.max_step, 0, ends="(]")
        integer("planner.controller.lead", self.lead, 1)
        integer("planner.controller.window", self.window, 1)


def _clip(values: np.ndarray, low: np.ndarray | float, high: np.ndarray | float) -> np.ndarray:
    """``np.clip``'s values (for finite bounds, low <= high), at a third of its cost on small arrays:
    the controller clips three times a timestep."""
    return np.minimum(np.maximum(values, low), high)


class TimeParameterisation:
    """Samples the time-optimal trajectory along a path every ``dt`` seconds (toppra).

    The object joints ride along as extra coordinates with a loose velocity limit, so the
    reference says which door angle the plan expects at each instant; a path's gripper openings
    (:attr:`Path.gripper`) ride along too, at the hand's own speed (:data:`GRIPPER_SPEED`), so that
    closing on a handle takes the time the hand needs. The constraints depend only on the
    limits, so they are built once here (with and without the gripper), not for every path.
    """

    def __init__(self, velocity_limit: np.ndarray, acceleration_limit: np.ndarray, dt: float, n_objects: int = 1,
                 object_velocity_limit: float = 100.0) -> None:
        self.dt, self.n_objects = float(dt), int(n_objects)
        vmax = np.concatenate([velocity_limit, np.full(n_objects, object_velocity_limit)])
        amax = np.concatenate([acceleration_limit, np.full(n_objects, 1e3 * object_velocity_limit)])
        self.constraints = self._constraints(vmax, amax)
        self.gripper_constraints = self._constraints(np.append(vmax, GRIPPER_SPEED), np.append(amax, 1e3 * GRIPPER_SPEED))

    @staticmethod
    def _constraints(vmax: np.ndarray, amax: np.ndarray) -> list:
        return [toppra.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
                toppra.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]

    def __call__(self, path: Path) -> tuple[np.ndarray, ...]:
        """The reference: joints and object joints one sample per ``dt`` and, for a path with
        gripper openings, the openings."""
        if path.object_joints.shape[1] != self.n_objects:
            raise ValueError(f"the path has {path.object_joints.shape[1]} object joints, expected {self.n_objects}")
        parts = [path.joints, path.object_joints] + ([] if path.gripper is None else [path.gripper[:, None]])
        coords = np.hstack(parts)
        steps = np.linalg.norm(np.diff(coords, axis=0), axis=1)
        ss = np.concatenate([[0.0], np.cumsum(np.maximum(steps, 1e-6))])
        instance = toppra.algorithm.TOPPRA(
            self.constraints if path.gripper is None else self.gripper_constraints,
            toppra.SplineInterpolator(ss, coords),
            # An even grid of twice the waypoints (at least 100): toppra's own gridpoint search
            # costs more than the parameterisation itself and changes nothing that matters here.
            gridpoints=np.linspace(0.0, ss[-1], max(100, 2 * len(path)) + 1),
            parametrizer="ParametrizeConstAccel",
        )
        trajectory = instance.compute_trajectory()
        if trajectory is None:
            raise PlanningError("toppra could not time-parameterise the path")
        duration = float(trajectory.duration)
        times = np.append(np.arange(0.0, duration, self.dt), duration)
        samples = trajectory(times)
        # Arrays of their own, not views of one: a plan loaded from the cache pickles as it was saved.
        ends = np.cumsum([part.shape[1] for part in parts])
        out = [samples[:, end - part.shape[1] : end].copy() for part, end in zip(parts, ends)]
        if path.gripper is not None:
            # The openings linear between the path's waypoints, at each sample's path position s(t) (toppra's own
            # _eval_params): the cubic spline through them rings (a side grasp's dipped by a third of the opening on the
            # insert, long before the close, so that the hand closed, opened again, and met the bar half shut).
            out[2] = np.interp(trajectory._eval_params(times)[0], ss, path.gripper)[:, None]
        return tuple(out)


class TrackingPolicy:
    """A plan: a sampled reference trajectory and a controller that gives an action for any state.

    The reference is computed when the plan is first entered: an ensemble's plans are all
    scored, on their waypoints, but most are never executed, and toppra is the dearest step of
    making a plan. So a plan is pickled (the plan cache) as it is: saved before it was entered, it
    computes its reference when entered after loading, the same one (computing it for every plan
    saved doubled the time to build an ensemble with the plan cache on).

    Localisation. The robot is located on the reference by the nearest sample under
    ``|q - q_ref| + object_weight * |door - door_ref|``: over the whole reference when the plan
    is entered, then within ``window`` samples ahead (and 2 behind) of the current one.

    Control. The reference index advances one sample per timestep but never more than ``lead``
    samples ahead of where the robot was located, so a blocked robot is not dragged along a
    plan it cannot follow. A grasp's reference obeys the hand (:meth:`_held`): it does not close
    until the arm is within :data:`ARRIVAL` of the reference (a hand closing short of the handle
    grasps nothing), and does not pull before the hand has closed.
    The action (joint targets for the simulator's drives, which supply the stiffness and damping)
    is ``q_ref + kp * e + ki * integral(e)`` with ``e = q_ref - q``,
    the integral clamped to ``integral_limit``, and the step from ``q`` clamped to ``max_step``
    rad, so that entering a plan far from the current state moves at a bounded rate.
    """

    def __init__(
        self,
        path: Path,
        parameterise: TimeParameterisation,
        gains: TrackingGains,
        lower: np.ndarray,
        upper: np.ndarray,
    ) -> None:
        self.path = path
        self._parameterise = parameterise
        self._reference: tuple[np.ndarray, ...] | None = None
        self._dt = parameterise.dt
        self._gains = gains
        self._lower, self._upper = lower, upper
        self._k = 0
        self._k_loc = 0
        self._integral = np.zeros(path.joints.shape[1])

    def _distance(self, obs: Observation, joints: np.ndarray, objects: np.ndarray) -> np.ndarray:
        offset = joints - obs.joints  # its norm per row as np.linalg.norm computes it, without its dispatch
        return np.sqrt(np.add.reduce(offset * offset, axis=1)) + self._gains.object_weight * np.abs(
            objects - obs.object_joints
        ).sum(axis=1)

    def __getstate__(self) -> dict:
        """What a pickle (the plan cache) keeps: the plan and its reference, not where a run left
        its tracking (entering a plan sets that anew), so that a plan loaded and run again pickles
        to the bytes it was loaded from (:class:`mpl.jobs.store.PlanCache` then skips re-saving it)."""
        return {**self.__dict__, "_k": 0, "_k_loc": 0, "_integral": np.zeros_like(self._integral)}

    def __deepcopy__(self, memo: dict) -> TrackingPolicy:
        """A copy that keeps its tracking (a hindsight rollout goes on with the running plan)."""
        twin = object.__new__(type(self))
        memo[id(self)] = twin
        twin.__dict__.update(copy.deepcopy(self.__dict__, memo))
        return twin

    @property
    def reference(self) -> tuple[np.ndarray, ...]:
        """The reference trajectory: joints and object joints, one sample per timestep (and the
        gripper's openings, (samples, 1), for a plan that grasps)."""
        if self._reference is None:
            self._reference = self._parameterise(self.path)
        return self._reference

    def locate(self, obs: Observation) -> int:
        return int(np.argmin(self._distance(obs, self.path.joints, self.path.object_joints)))

    def enter(self, obs: Observation) -> None:
        self._k = self._k_loc = int(np.argmin(self._distance(obs, *self.reference[:2])))
        self._integral[:] = 0.0

    def act(self, obs: Observation) -> np.ndarray:
        g = self._gains
        ref_q, ref_obj, *gripper = self.reference
        last = len(ref_q) - 1
        lo, hi = max(0, self._k - 2), min(last, self._k + g.window)
        self._k_loc = lo + int(np.argmin(self._distance(obs, ref_q[lo : hi + 1], ref_obj[lo : hi + 1])))
        k = min(max(self._k + 1, self._k_loc), self._k_loc + g.lead, last)
        if gripper:
            k = self._held(k, gripper[0][:, 0], ref_q, obs)
        self._k = k
        ref = ref_q[self._k]
        error = ref - obs.joints
        self._integral = _clip(self._integral + error * self._dt, -g.integral_limit, g.integral_limit)
        target = ref + g.kp * error + g.ki * self._integral
        target = _clip(obs.joints + _clip(target - obs.joints, -g.max_step, g.max_step), self._lower, self._upper)
        if not gripper:
            return target
        return np.append(target, gripper[0][self._k, 0])  # the path's openings, linear between its waypoints

    def _held(self, k: int, openings: np.ndarray, ref_q: np.ndarray, obs: Observation) -> int:
        """The reference sample ``k`` the hand's rules let a grasp reach from the current one: it
        does not close until the arm has arrived where it closes (within :data:`ARRIVAL`), nor move
        on from a sample where it is shut until it has closed (holds the object, or its fingers have
        met: :data:`plugins.panda.FINGERS_SHUT`), so that the pull starts with the bar in its fingers."""
        now = openings[self._k]
        if openings[k] < now and np.abs(ref_q[self._k] - obs.joints).max() > ARRIVAL:
            return self._k
        if k > self._k and now == 0.0 and not (obs.grasp or float(obs.fingers.sum()) <= FINGERS_SHUT):
            return self._k
        return k

    @property
    def phase(self) -> float:
        return self._k_loc / max(1, len(self.reference[0]) - 1)


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.PlanPolicy)
    _planpolicys: list[type[PlanPolicy]] = [TrackingPolicy]
