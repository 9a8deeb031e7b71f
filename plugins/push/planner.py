"""Planner plugins ``planner=door_push``, ``planner=drawer_push`` and ``planner=door_hook``:
perpendicular pushes that drive an articulated object's acted joint, a door's hinge (revolute) or
a drawer's slide (prismatic), to its goal: closing it on the leaf's outer face (the push), or
opening a door from behind, on its inner face (the hook, ``face: inner``); and, with
``planner.grasp`` (``planner=drawer_grasp``, ``planner=door_grasp``: :class:`Grasp`), grasps that
close the fingers on the leaf's handle and pull it, in the same segments (the contact on the
handle's bar, the fingers closing between the insert and the pull).

``plan`` samples a contact point on the pushed face (``face``: the leaf's outer face, the one a
closing push touches, or its inner face; distance from the hinge's or the slide origin's edge,
height from the bottom edge) and a hand orientation, then builds these segments of waypoints:

1. approach: joint-space interpolation from the start state to the first pose of the next
   segment: the pre-entry pose where there is an entry, else the pre-contact pose standing
   ``approach_offset`` off the face along its normal;
2. entry (only with ``entry_offset``): a straight end-effector line from the pre-entry pose,
   ``entry_offset`` from the pre-contact pose (metres along the face's normal, along the leaf away
   from its hinge, and up), to the pre-contact pose: the hook enters the gap behind a door's free
   edge this way, where a joint-space approach would strike the door;
3. insert: a straight end-effector line onto the contact point;
4. push: the acted joint goes from its current value to the goal and the contact point
   ``push_past`` metres beyond it (an angle of ``push_past / distance`` for a hinge,
   ``push_past`` for a slide), with the hand's flat side kept on the contact point and
   perpendicular to the leaf's face. A push whose waypoints strike the object only once the
   acted joint is within the goal's tolerance (a front flush with its neighbours) ends there.

The hand points down and pushes with the end face of its housing (see :class:`Paddle`); the
fingers stay closed. IK is
Pinocchio damped least squares, warm-started along the path, within joint limits; a waypoint
whose joints jump more than ``max_joint_jump`` rad from the last, or a collision with the
hypothesised cabinet (the ``contact_links`` may touch the leaf) at a waypoint or on the straight
joint-space motion between two (the acted joint moving linearly with it; checked wherever a point
of the robot has moved ``collision_resolution`` metres, see
:meth:`plugins.push.collision.CabinetCollisionModel.first_colliding_motion`), rejects the contact
sample and another is drawn, up to ``max_attempts``. (The tracking policy follows toppra's cubic
spline through the same waypoints, :mod:`plugins.push.policy`, which keeps close to, not on, these
straight motions.) Where no sample of the contact ranges plans the object's estimate, the
ranges widen to the whole face (``widen``, checked once). A hypothesis none of whose samples gives a path
raises a :class:`PlanningError` that counts them by cause (:class:`Failure`: no IK solution, one
that stops at a joint's range, a joint jump, a collision, and on which segment) and names the keys
to try (the object's pose, the contact ranges, ...).
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from mpl.core.checks import ConfigError, choice, integer, interval, number, vector
from mpl.core.geometry import hemisphere, quat_from_matrix
from mpl.method.interfaces import Goal, Path, Planner, PlanningError, WorldState
from plugins.cabinet import Cabinet, CabinetTask
from plugins.object_model import bounding_box
from plugins.panda import FINGER_TRAVEL, PandaModel
from plugins.push.collision import CabinetCollisionModel
from plugins.push.policy import (
    PANDA_ACCELERATION_LIMIT,
    TimeParameterisation,
    TrackingGains,
    TrackingPolicy,
)

_UP = np.array([0.0, 0.0, 1.0])
#: ``planner.face``: the leaf's face that the hand touches, as :class:`plugins.object_model.Leaf` numbers it.
FACES = {"outer": 1, "inner": -1}


@dataclass(frozen=True)
class Contact:
    """A sampled contact point on the pushed face (metres from the hinge's edge and the bottom);
    for a grasp, ``turn``: the hand turned half a turn about its axis (its fingers swapped)."""

    distance: float
    height: float
    turn: bool = False


@dataclass(frozen=True)
class Failure:
    """Why a contact sample gave no path: ``what`` went wrong, where (``segment``: "on the push")."""

    what: str
    segment: str

    def __str__(self) -> str:
        return f"{self.what} {self.segment}"


#: Joints 2-7 of the postures a grasp's IK also starts from (:meth:`PushPlanner._grasp_seeds`):
#: the forearm level and the hand forward, its wrist turned four ways.
GRASP_POSTURES = tuple((0.0, 0.0, -2.0, 0.0, 2.6, wrist) for wrist in (0.785, 2.356, -0.785, -2.356))
#: How near (rad) a joint that the IK left at the end of its range stands to it.
_AT_LIMIT = 1e-6


@dataclass(frozen=True)
class Paddle:
    """The face of the hand that pushes: the end of the gripper housing on the hand's +y side.

    ``offset`` is that face's distance from the hand frame along +y, ``center`` the height of
    its middle along the hand's z, ``size`` its extent across the hand (its x) and along its z.
    It reaches further out than the wrist (links 6 and 7, about 0.045-0.06 m from the wrist axis),
    so the hand, not the wrist, touches the door.
    """

    offset: float = 0.100
    center: float = 0.02
    size: tuple[float, float] = (0.064, 0.092)

    def __post_init__(self) -> None:
        number("planner.paddle.offset", self.offset, 0)
        number("planner.paddle.center", self.center)
        object.__setattr__(self, "size", tuple(vector("planner.paddle.size", self.size, 2)))


@dataclass(frozen=True)
class Grasp:
    """``planner.grasp``: the plan closes the fingers on the object's handle and pulls it, where
    without it pushes. The hand comes down onto a level bar, pointing down (or in along the face's
    normal onto an upright one, pointing at the face), its fingers either side of the bar, closes
    them and pulls. ``span``: where along the bar the fingers close (fractions of its length,
    clear of the posts at its ends); ``clearance``: how far each finger stands off the bar on the
    approach (m; the hand opens to the bar's thickness and twice this, at most its 0.08 m);
    ``close_waypoints``: the waypoints over which the fingers close, the arm still; ``side``: a
    level bar from the side too, pointing at the face, the fingers closing up and down (where
    there is no room above it: a bar close under a cabinet's top); ``depth``: how far into the
    fingers a bar taken from the side sits, the fingertips' centre this far past its centre line
    (m; a pull along the fingers holds a bar at their tips by a sliver of pad)."""

    span: tuple[float, float] = (0.3, 0.7)
    clearance: float = 0.014
    close_waypoints: int = 4
    side: bool = False
    depth: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "span", _fraction("planner.grasp.span", self.span))
        number("planner.grasp.clearance", self.clearance, 0, ends="(]")
        integer("planner.grasp.close_waypoints", self.close_waypoints, 1)
        if not isinstance(self.side, bool):
            raise ConfigError(f"planner.grasp.side must be true or false, got {self.side!r}")
        number("planner.grasp.depth", self.depth, 0)

    def opening(self, thickness: float) -> float:
        """The hand's opening on the approach to a bar ``thickness`` across."""
        return min(thickness + 2 * self.clearance, 2 * FINGER_TRAVEL)


def _fraction(key: str, value: Sequence[float]) -> tuple[float, float]:
    """A contact range: fractions of the pushed face's extent, 0 <= lo <= hi <= 1."""
    lo, hi = interval(key, value)
    if lo < 0 or hi > 1:
        raise ConfigError(f"{key} must be fractions of the pushed face's extent within [0, 1], got {list(value)}")
    return lo, hi


def _thickness(bar: np.ndarray) -> float:
    """A handle's bar's thickness: the lesser of its box's extents across the face (:meth:`PushPlanner._bar`)."""
    return float(min(bar[1] - bar[0], bar[3] - bar[2]))


class PushPlanner:
    """See the module docstring."""

    modes: tuple[str, ...] = ()  # one contact mode (plugins.modes.ModalPlanner mixes several)

    def __init__(
        self,
        task: CabinetTask,
        control_dt: float,
        contact_distance: Sequence[float] = (0.08, 0.26),
        contact_height: Sequence[float] = (0.10, 0.30),
        approach_offset: float = 0.08,
        push_past: float = 0.01,
        approach_waypoints: int = 8,
        insert_waypoints: int = 4,
        push_waypoints: int = 24,
        max_joint_jump: float = 0.3,
        max_attempts: int = 20,
        contact_links: Sequence[str] = ("panda_hand", "panda_leftfinger", "panda_rightfinger"),
        velocity_scale: float = 0.5,
        acceleration_scale: float = 0.5,
        paddle: dict | None = None,
        controller: dict | None = None,
        face: str = "outer",
        entry_offset: Sequence[float] | None = None,
        entry_waypoints: int = 6,
        widen: Sequence[float] | None = (0.05, 0.95),
        collision_resolution: float = 0.01,
        grasp: dict | None = None,
    ) -> None:
        self.task = task
        self.grasp = None if grasp is None else Grasp(**grasp)
        self.face = choice("planner.face", face, FACES)
        self.entry_offset = None if entry_offset is None else np.array(vector("planner.entry_offset", entry_offset, 3))
        self.n_entry = integer("planner.entry_waypoints", entry_waypoints, 1)
        self.contact_fractions = (_fraction("planner.contact_distance", contact_distance),
                                  _fraction("planner.contact_height", contact_height))
        self.widen = None if widen is None else _fraction("planner.widen", widen)
        self.n_approach = integer("planner.approach_waypoints", approach_waypoints, 1)
        self.n_insert = integer("planner.insert_waypoints", insert_waypoints, 1)
        self.n_push = integer("planner.push_waypoints", push_waypoints, 1)
        self.max_attempts = integer("planner.max_attempts", max_attempts, 1)
        velocity_scale = number("planner.velocity_scale", velocity_scale, 0, 1, "(]")
        acceleration_scale = number("planner.acceleration_scale", acceleration_scale, 0, 1, "(]")
        self.approach_offset = number("planner.approach_offset", approach_offset, 0)
        self.push_past = number("planner.push_past", push_past, 0)
        self.max_joint_jump = number("planner.max_joint_jump", max_joint_jump, 0, ends="(]")
        self.collision_resolution = number("planner.collision_resolution", collision_resolution, 0, ends="(]")
        self.paddle = Paddle(**(paddle or {}))
        self.gains = TrackingGains(**(controller or {}))
        self.control_dt = float(control_dt)
        self.robot = PandaModel(collision=True)
        neutral = pin.neutral(self.robot.model)  # the hand in the frame of its tool centre point (fixed)
        self._hand_in_tcp = self.robot.frame_pose(neutral).actInv(self.robot.frame_pose(neutral, self.robot.hand_frame))
        self.collision = CabinetCollisionModel(self.robot, task, contact_links)
        # The contact ranges in metres on the estimate's pushed face (a hypothesis of another width keeps them).
        size = self.collision.object.leaf.size
        self.contact_distance, self.contact_height = (
            (lo * extent, hi * extent) for (lo, hi), extent in zip(self.contact_fractions, size))
        self._face = size
        self._checked = self.widen is None  # the ranges are checked on the estimate at the first plan
        self._clear: dict[tuple, bool] = {}  # _clear_samples' answers
        self._bars: dict[bytes, tuple[np.ndarray, bool] | None] = {}  # _bar's

        # toppra overshoots its limits by about 0.2%: keep a margin.
        self.velocity_limit = 0.98 * velocity_scale * self.robot.velocity_limit
        self.acceleration_limit = 0.98 * acceleration_scale * PANDA_ACCELERATION_LIMIT
        self.parameterise = TimeParameterisation(self.velocity_limit, self.acceleration_limit, self.control_dt)

    # -- Algorithm 1, line 4 ------------------------------------------------------------
    def sample_world(self, estimate: WorldState, rng: np.random.Generator) -> WorldState:
        return replace(estimate, objects=self.task.hypothesis(estimate.objects, rng))

    # -- Algorithm 1, line 5 ------------------------------------------------------------
    def plan(self, hypothesis: WorldState, goal: Goal, rng: np.random.Generator) -> Path:
        if not self._checked:
            self._widen_unless_planned(hypothesis, goal)
        causes: Counter[Failure] = Counter()
        for _ in range(self.max_attempts):
            contact = self._draw(hypothesis.objects, rng)
            path = self._plan_contact(hypothesis, goal, contact)
            if isinstance(path, Path):
                return path
            causes[path] += 1
        raise PlanningError.explained(f"no feasible push found in {self.max_attempts} contact samples",
                                      {str(cause): n for cause, n in causes.items()}, self._tips(causes))

    def _widen_unless_planned(self, state: WorldState, goal: Goal) -> None:
        """``planner.widen``: where no contact sample of the ranges (``max_attempts`` of a fixed
        seed) plans the task's estimate from ``state`` (an object whose handle the forearm strikes
        there, say), sample the face's ``widen`` fractions on both axes instead. Made once, at the
        first plan (from the episode's start: the same in every worker)."""
        self._checked = True
        estimate, rng = replace(state, objects=self.task.estimate), np.random.default_rng(0)
        if not any(isinstance(self._plan_contact(estimate, goal, self._draw(estimate.objects, rng)), Path)
                   for _ in range(self.max_attempts)):
            assert self.widen is not None
            lo, hi = self.widen
            self.contact_distance, self.contact_height = ((lo * extent, hi * extent) for extent in self._face)

    def _draw(self, cabinet: Cabinet, rng: np.random.Generator) -> Contact:
        """A contact sample where the paddle may push (:meth:`_relief`): drawn again, up to 100
        times, where it may not, so that a handle narrows where contacts go rather than using up
        ``max_attempts`` (the last draw is returned for the planner to reject)."""
        if self.grasp is not None:
            return self._grasp_sample(cabinet, rng)
        for _ in range(100):
            contact = self._sample(rng)
            if self._relief(cabinet, contact) is not None:
                break
        return contact

    def _bar(self, cabinet: Cabinet) -> tuple[np.ndarray, bool] | None:
        """The handle's bar: the box of what stands out of the outer face furthest
        (:attr:`plugins.object_model.ObjectModel.reliefs`: distance and height ranges, how far out),
        and whether it stands upright; None where nothing does. Of the boxes within 5 mm of the
        furthest out, the longest (a handle's posts stand as far out as its bar, round ones)."""
        reliefs = self.collision.model_of(cabinet).reliefs
        key = reliefs.tobytes()  # kept per reliefs: asked at every waypoint
        if key not in self._bars:
            self._bars[key] = None
            if len(reliefs):
                outer = reliefs[reliefs[:, 4] >= reliefs[:, 4].max() - 0.005]
                bar = outer[np.argmax(np.maximum(outer[:, 1] - outer[:, 0], outer[:, 3] - outer[:, 2]))]
                self._bars[key] = bar, bool(bar[3] - bar[2] > bar[1] - bar[0])
        return self._bars[key]

    def _from_side(self, bar: tuple[np.ndarray, bool]) -> bool:
        """Whether a grasp takes ``bar`` (:meth:`_bar`'s) from the side: an upright one, or any with ``grasp.side``."""
        return bar[1] or (self.grasp is not None and self.grasp.side)

    def _grasp_sample(self, cabinet: Cabinet, rng: np.random.Generator) -> Contact:
        """Where the fingers close: across the bar, within ``grasp.span`` along it (and, on an
        upright bar, the hand either way about its axis)."""
        assert self.grasp is not None, "only a grasp samples the handle"
        found = self._bar(cabinet)
        if found is None:
            return Contact(0.0, 0.0)  # :meth:`_relief` rejects it: no handle
        (d0, d1, h0, h1, _), upright = (float(x) for x in found[0]), found[1]  # floats: a plan pickles no numpy scalar
        along = float(rng.uniform(*self.grasp.span))
        if upright:  # pointing at the face, the hand reaches either way round
            return Contact((d0 + d1) / 2, h0 + along * (h1 - h0), bool(rng.integers(2)))
        if self.grasp.side:
            return Contact(d0 + along * (d1 - d0), (h0 + h1) / 2, bool(rng.integers(2)))
        return Contact(d0 + along * (d1 - d0), (h0 + h1) / 2)

    def _sample(self, rng: np.random.Generator) -> Contact:
        return Contact(distance=float(rng.uniform(*self.contact_distance)), height=float(rng.uniform(*self.contact_height)))

    def plan_contact(self, hypothesis: WorldState, goal: Goal, contact: Contact) -> Path | None:
        """The path for one contact sample, or None where it is infeasible."""
        path = self._plan_contact(hypothesis, goal, contact)
        return path if isinstance(path, Path) else None

    def _plan_contact(self, hypothesis: WorldState, goal: Goal, contact: Contact) -> Path | Failure:
        """The path for one contact sample, or why it is infeasible."""
        cabinet: Cabinet = hypothesis.objects
        self.collision.set_cabinet(cabinet)
        start_angle = float(hypothesis.object_joints[0])
        relief = self._relief(cabinet, contact)
        if relief is None:
            return Failure("no handle to grasp" if self.grasp is not None else "a handle's edge under the hand", "at the contact")
        first, *targets = self._line_targets(cabinet, start_angle, contact, relief)
        closes = [] if self.grasp is None else [targets[-1]] * self.grasp.close_waypoints  # the arm still
        entry = 0 if self.entry_offset is None else self.n_entry  # the lines' first waypoints that are the entry's
        segments = ["on the approach"] * (self.n_approach + 1) + [f"on the {'entry' if j + 1 < entry else 'insert'}"
                                                                  for j in range(len(targets))]
        segments += ["on the close"] * len(closes)
        # A grasp's pre-grasp pose is often far from the start's (the hand turned): its IK gets 100 iterations, not 300,
        # from the start and from each posture (failing calls were 3/4 of a grasp plan's iterations).
        solved = self.robot.ik(first, hypothesis.joints, self.robot.hand_frame, max_iters=300 if self.grasp is None else 100)
        for seed in self._grasp_seeds(first) if not solved.success else ():
            solved = self.robot.ik(first, seed, self.robot.hand_frame, max_iters=100)
            if solved.success:
                break
        if not solved.success:
            return self._ik_failure(solved.q, f"at the {'pre-entry' if entry else 'pre-contact'} pose")
        joints = [hypothesis.joints + (solved.q - hypothesis.joints) * t
                  for t in np.linspace(0, 1, self.n_approach + 1)]
        angles = [start_angle] * (len(joints) + len(targets) + len(closes))
        past = self.push_past if self.collision.object.prismatic else self.push_past / contact.distance
        goal_angle = float(goal.object_joints[0])
        sign = np.sign(goal_angle - start_angle)
        # A push drives the joint to the goal; a pull, to where the goal's tolerance begins (a door open enough, not
        # swung to its stop, which may lie beyond the arm's reach): each push_past beyond.
        end_angle = (goal_angle if self.grasp is None else goal_angle - sign * goal.tolerance) + sign * past
        push_angles = np.linspace(start_angle, end_angle, self.n_push + 1)[1:]
        # The push's targets are made as the IK reaches them: a sample rejected early makes no more.
        pushes = (self._hand_target(cabinet, a, contact, relief) for a in push_angles)
        angles += list(push_angles)
        segments += ["on the push"] * self.n_push
        for target in itertools.chain(targets, closes, pushes):
            solved = self.robot.ik(target, joints[-1], self.robot.hand_frame)
            if not solved.success:
                return self._ik_failure(solved.q, segments[len(joints)])
            if np.max(np.abs(solved.q - joints[-1])) > self.max_joint_jump:
                return Failure("a joint jump over planner.max_joint_jump", segments[len(joints)])
            joints.append(solved.q)
        # A front flush with its neighbours: the push stops at the goal, before the waypoint that meets them.
        end, hit = self.collision.first_collision(
            joints, angles, self.collision_resolution,
            cut=lambda i: segments[i] == "on the push" and abs(angles[i - 1] - goal_angle) <= goal.tolerance)
        joints, angles = joints[:end], angles[:end]
        if hit is not None:
            return Failure("a collision", segments[hit])
        joints_arr = np.array(joints)
        return Path(
            joints=joints_arr,
            object_joints=np.array(angles)[:, None],
            ee_poses=self._ee_poses(joints_arr),
            info={"contact": contact, "hypothesis": hypothesis, "ghost": self._ghost(cabinet, start_angle)},
            gripper=None if self.grasp is None else self._openings(len(joints), segments, cabinet),
        )

    def _openings(self, n: int, segments: list[str], cabinet: Cabinet) -> np.ndarray:
        """The gripper's opening at each of a grasp's ``n`` waypoints: open up to the close, closing
        over it, closed on the pull."""
        assert self.grasp is not None, "only a grasp's path has openings"
        found = self._bar(cabinet)
        assert found is not None, "a grasp's path has a handle"
        opening = self.grasp.opening(_thickness(found[0]))
        closing = segments.index("on the close")
        close = np.linspace(opening, 0.0, self.grasp.close_waypoints + 1)[1:]
        return np.concatenate([np.full(closing, opening), close, np.zeros(len(segments))])[:n]

    def _grasp_seeds(self, target: pin.SE3) -> list[np.ndarray]:
        """Where else a grasp's IK starts for its pre-grasp pose, when from the start state it
        finds none (the hand turned to point at a face is far from a pushing hand's pose): the arm
        turned towards ``target``, in the postures of :data:`GRASP_POSTURES`. None for a push."""
        if self.grasp is None:
            return []
        turn = float(np.arctan2(target.translation[1], target.translation[0]))
        return [np.array([turn, *posture]) for posture in GRASP_POSTURES]

    def _ik_failure(self, q: np.ndarray, segment: str) -> Failure:
        """Why the IK found no solution: a joint it left at the end of its range, if any."""
        ends = np.flatnonzero((q <= self.robot.lower + _AT_LIMIT) | (q >= self.robot.upper - _AT_LIMIT))
        if ends.size:
            return Failure(f"no IK solution within {self.robot.model.names[1 + int(ends[0])]}'s range", segment)
        return Failure("no IK solution", segment)

    def _tips(self, causes: Counter[Failure]) -> list[str]:
        """What to try for these failures, in config keys with their values now."""
        reach = any(cause.what.startswith("no IK") for cause in causes)
        jump = any(cause.what.startswith("a joint jump") for cause in causes)
        approach = any(cause.what == "a collision" and cause.segment == "on the approach" for cause in causes)
        estimate = self.task.estimate.pose
        position = ", ".join(f"{x:g}" for x in estimate.position)
        tips = [f"move the object (task.nominal_position=[{position}], task.nominal_yaw={estimate.yaw:g})"] if reach or approach else []
        distance, height = self.contact_fractions
        tips += [f"another part of the face (planner.contact_distance={list(distance)}, planner.contact_height={list(height)}, "
                 "fractions of its width and height)"]
        if jump:
            tips.append(f"a larger planner.max_joint_jump (now {self.max_joint_jump:g}) or more waypoints "
                        f"(planner.insert_waypoints={self.n_insert}, planner.push_waypoints={self.n_push})")
        if approach:
            tips.append(f"a longer stand-off (planner.approach_offset={self.approach_offset:g}) or an entry line (planner.entry_offset)")
        return [*tips, f"more contact samples (planner.max_attempts, now {self.max_attempts})"]

    def distance(self, hypothesis: WorldState, truth: WorldState) -> float:
        """The furthest (m) that a corner of the pushed face stands from where ``hypothesis`` put
        it, in ``truth``, the acted joint at the hypothesis' value in both: a position error's
        length, and yaw and width errors in the metres they move the face by."""
        angle = float(hypothesis.object_joints[0])
        believed, true = (self._face_corners(world.objects, angle) for world in (hypothesis, truth))
        return float(np.max(np.linalg.norm(believed - true, axis=1)))

    def _face_corners(self, cabinet: Cabinet, angle: float) -> np.ndarray:
        """The four corners of the pushed face of ``cabinet`` in the world, (4, 3)."""
        leaf = self.collision.model_of(cabinet).leaf
        width, height = leaf.size
        placement = self.collision.world_placements(cabinet, angle)[leaf.index]
        return np.array([placement.act(leaf.point(d, h, self.face)) for d in (0.0, width) for h in (0.0, height)])

    def _line_targets(self, cabinet: Cabinet, angle: float, contact: Contact, relief: float) -> list[pin.SE3]:
        """The hand's straight lines before the push, the acted joint at ``angle``: the entry (if
        any) from the pre-entry pose, then the insert from the pre-contact pose onto the face."""
        found = self._bar(cabinet) if self.grasp is not None else None
        if found is not None and not self._from_side(found):  # down onto a level bar from approach_offset above it
            grasp = self._hand_target(cabinet, angle, contact, relief)
            return [pin.SE3(grasp.rotation, grasp.translation + self.approach_offset * (1 - t) * _UP)
                    for t in np.linspace(0, 1, self.n_insert + 1)]
        insert = [self._hand_target(cabinet, angle, contact, relief + self.approach_offset * (1 - t))
                  for t in np.linspace(0, 1, self.n_insert + 1)]
        if self.entry_offset is None:
            return insert
        _, normal, along = self.collision.surface_point(cabinet, angle, contact.distance, contact.height, self.face)
        offset = np.column_stack([normal, along, _UP]) @ self.entry_offset
        pre = insert[0]
        return [pin.SE3(pre.rotation, pre.translation + (1 - t) * offset)
                for t in np.linspace(0, 1, self.n_entry + 1)[:-1]] + insert

    def _hand_target(self, cabinet: Cabinet, angle: float, contact: Contact, standoff: float) -> pin.SE3:
        """The hand frame's pose: pushing, its paddle ``standoff`` off the face at the contact point;
        grasping, its fingertips' centre ``standoff`` out of the face there, its fingers closing
        across the bar: pointing down onto a level bar, the fingers along the face's normal, or
        pointing at the face for an upright one, the fingers along the leaf."""
        point, normal, along = self.collision.surface_point(cabinet, angle, contact.distance, contact.height, self.face)
        if self.grasp is not None:
            found = self._bar(cabinet)
            if found is not None and self._from_side(found):
                z, y = -normal, along if found[1] else _UP
            else:
                z, y = -_UP, normal
            y = -y if contact.turn else y
            return pin.SE3(np.column_stack([np.cross(y, z), y, z]), point + standoff * normal) * self._hand_in_tcp
        # y = -normal, z = -up, x = y cross z = normal cross up: the door normal is horizontal.
        nx, ny, nz = normal.tolist()  # floats: an array of numpy scalars takes longer to build
        rot = np.array([[ny, -nx, 0.0], [-nx, -ny, 0.0], [0.0, -nz, -1.0]])
        position = point + (self.paddle.offset + standoff) * normal + self.paddle.center * _UP
        return pin.SE3(rot, position)

    def _relief(self, cabinet: Cabinet, contact: Contact) -> float | None:
        """How far what stands out of the outer face under the paddle (a handle:
        :attr:`plugins.object_model.ObjectModel.reliefs`) keeps the paddle off the face, or None
        to reject the sample. The paddle keeps clear of handles where the contact ranges hold
        samples clear of them all (a handle's round bar turns a push aside); where none are (a
        drawer front that is mostly handle), it pushes squarely on the tallest part under it, the
        contact point within the middle half of that part's box: nearer its edge, the paddle
        meets a post's or a bar's rounded side (the box only bounds it) and slips past."""
        if self.grasp is not None:  # the fingertips' centre on the bar's middle
            found = self._bar(cabinet)
            if found is None:
                return None
            return float(found[0][4] - _thickness(found[0]) / 2 - (self.grasp.depth if self._from_side(found) else 0.0))
        reliefs = self.collision.model_of(cabinet).reliefs
        if self.face != 1 or not len(reliefs):
            return 0.0
        under = reliefs[self._under(reliefs, contact.distance, contact.height)]
        if not len(under):
            return 0.0
        if self._clear_samples(reliefs, self.contact_distance, self.contact_height):
            return None
        d0, d1, h0, h1, out = under[np.argmax(under[:, 4])]
        central = abs(contact.distance - (d0 + d1) / 2) <= (d1 - d0) / 4 and abs(contact.height - (h0 + h1) / 2) <= (h1 - h0) / 4
        return float(out) if central else None

    def _under(self, reliefs: np.ndarray, distance, height) -> np.ndarray:
        """Which ``reliefs`` the paddle, centred at the contact point(s), overlaps."""
        width, half = (size / 2 for size in self.paddle.size)
        return ((reliefs[:, 0] < distance + width) & (reliefs[:, 1] > distance - width)
                & (reliefs[:, 2] < height + half) & (reliefs[:, 3] > height - half))

    def _clear_samples(self, reliefs: np.ndarray, distance: tuple[float, float], height: tuple[float, float]) -> bool:
        """Whether a 21 x 21 grid over the contact ranges holds a point whose paddle overlaps no
        relief (kept per reliefs and ranges: asked at every sample)."""
        key = (reliefs.tobytes(), distance, height)
        if key not in self._clear:
            grid = itertools.product(np.linspace(*distance, 21), np.linspace(*height, 21))
            self._clear[key] = any(not self._under(reliefs, d, h).any() for d, h in grid)
        return self._clear[key]

    def _ghost(self, cabinet: Cabinet, angle: float) -> list[dict]:
        """The hypothesised object's boxes (for recordings; a shape other than a box as its
        bounding box), its acted joint at ``angle``."""
        shapes = self.collision.model_of(cabinet).geom.geometryObjects
        boxes = [(m, *bounding_box(g.geometry)) for g, m in zip(shapes, self.collision.world_placements(cabinet, angle))]
        return [{"center": m.act(center), "half_size": half, "quaternion": quat_from_matrix(m.rotation)} for m, center, half in boxes]

    def _ee_poses(self, joints: np.ndarray) -> np.ndarray:
        """The end-effector pose of each row of ``joints``, (N, 7), quaternions in the task's hemisphere."""
        poses = [self.robot.frame_pose(q) for q in joints]
        quats = np.array([quat_from_matrix(pose.rotation) for pose in poses])
        positions = np.array([pose.translation for pose in poses])
        return np.hstack([positions, hemisphere(quats, self.task.reference_orientation)])

    # -- Algorithm 1, line 6 ------------------------------------------------------------
    def make_policy(self, path: Path) -> TrackingPolicy:
        return TrackingPolicy(path, self.parameterise, self.gains, self.robot.lower, self.robot.upper)

    def perturb(self, path: Path, noise: float, rng: np.random.Generator) -> Path:
        """Re-plan the same contact for the hypothesis shifted by U(+-noise) per axis.

        Shifting the cabinet shifts every end-effector waypoint by the same offset, which is the
        paper's "noise in end-effector space". Falls back to ``path`` when no shift is feasible.
        """
        hypothesis: WorldState = path.info["hypothesis"]
        for _ in range(self.max_attempts):
            offset = rng.uniform(-noise, noise, size=3)
            shifted = replace(hypothesis, objects=hypothesis.objects.translated(offset))
            new = self.plan_contact(shifted, self.task.goal, path.info["contact"])
            if new is not None:
                return new
        return path


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Planner)
    _planners: list[type[Planner]] = [PushPlanner]
