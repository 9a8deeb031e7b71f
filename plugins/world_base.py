"""What every simulator of an articulated-object task shares, whatever engine steps it.

The task itself (description, randomisations, success) is the configured task plugin; a world
needs of it only :class:`plugins.articulated.ArticulatedTask`: the environments it draws (the
object's URDF and root pose), the acted joint's initial value and the robot's estimate.
Here: one fresh world per ``reset(seed)``, the robot's estimate (and, apart, the privileged
truth that only ceilings read), and the control period: one
timestep (``control_dt``, 0.05 s by default: 200 timesteps are 10 s) holds
``round(control_dt / timestep)`` physics steps. The control law (``simulator.control``, one of
:data:`CONTROLS`) says what the arm's drives do across them:

- ``drive`` (the default): the engine's own joint drives get the action as their targets once
  per timestep, and the engine steps all its physics steps in one go; gravity on the robot is the
  engine's business (each engine says how). What Python does per timestep does not grow with
  the number of physics steps.
- ``substep``: the joint-drive targets move linearly from the last action to the new one, set
  anew at every physics step (:meth:`ArticulatedObjectWorld._substep`; in PyBullet a Python drive
  law with its gravity torques at every physics step), for comparison: it costs Python work at
  every physics step, and its drives lag the targets (docs/simulators.md).

The gripper: an action of the arm's joint targets and one number more sets the Panda Hand's
opening (m, 0 closed to 0.08 open; each finger half of it), which holds until an action sets it
again (an action of the arm's targets alone leaves it). The fingers' drives are position drives
of the arm's stiffness and damping capped at ``gripper_force`` (N). A wider opening than 0 sets
the hand to that width; 0 closes it at its force: the drives' targets move on past closed at the
hand's speed (:class:`Hand`), so that it squeezes a handle it closes on ever harder, up to
``gripper_force``. Observations carry the finger positions and ``grasp``: both finger links in
contact with the object's moving part (the acted joint's link and the links it carries).

Sensors: an engine that can render sets ``renders = True`` and implements :meth:`_render_depth`;
given a ``camera`` (:class:`plugins.sensors.DepthCamera`, ``sensors=depth``) its observations then
carry the camera's depth image, rendered when first read, which must be before the next
``execute`` or ``reset`` (reading it later is an error, not an image of another state). An
engine that cannot is refused a camera, before anything is built
(:func:`mpl.jobs.components.build_simulator` names the simulators that can), with
``no_render_reason`` saying why.
"""

from __future__ import annotations

import dataclasses
import functools
import re
from abc import ABC, abstractmethod
from typing import ClassVar, NamedTuple

import numpy as np

from mpl.core.checks import ConfigError, choice, number, vector
from mpl.core.geometry import hemisphere
from mpl.method.interfaces import Observation, Shape, WorldSnapshot, WorldState
from plugins import panda
from plugins.articulated import ArticulatedTask, ObjectEnvironment
from plugins.sensors import DepthCamera

#: The control laws (``simulator.control``): see the module docstring.
CONTROLS = ("drive", "substep")
#: How fast each finger closes (m/s): the Panda Hand's speed (Franka's datasheet).
FINGER_SPEED = 0.05
#: How near (m) a robot link's contact with the object counts as touching it.
TOUCH_DISTANCE = 1e-3


class Touch(NamedTuple):
    """What of the robot touches the object now (within :data:`TOUCH_DISTANCE`), read off one
    query of the engine's contacts."""

    fingers: bool  # both finger links (plugins.panda.FINGER_LINKS) on the part the acted joint moves
    arm: bool  # a link of plugins.panda.ARM_LINKS on any part of the object: Observation.struck


def without_visuals(text: str) -> str:
    """A URDF's text without its ``<visual>`` elements (the worlds simulate collision geometry only)."""
    return re.sub(r"<visual\b.*?</visual>", "", text, flags=re.S)


@functools.cache
def panda_urdf_text() -> str:
    """The published Panda URDF without visuals, its meshes at absolute paths (no package lookup)."""
    return without_visuals(panda.urdf_path().read_text().replace("package://", str(panda.package_dir()) + "/"))


@dataclasses.dataclass(frozen=True)
class Hand:
    """The gripper's command: the ``opening`` last set (m), each finger drive's ``finger`` target
    (m from closed), and whether it is closing at its force limit (``squeezing``)."""

    opening: float = 2 * panda.FINGER_POSITION
    finger: float = panda.FINGER_POSITION
    squeezing: bool = False

    def commanded(self, opening: float, dt: float, floor: float) -> Hand:
        """The command a timestep (``dt``) later, ``opening`` set. A wider opening sets each finger's
        target to half of it. Closing it (0) from open, the targets move on past closed at the
        hand's speed (:data:`FINGER_SPEED`) down to ``floor``, as far as the drives' stiffness needs
        to press at their force limit: the fingers close at that speed, then squeeze what they
        close on ever harder, up to the limit (a target set past it at once would fling them
        through a thin handle)."""
        if opening > 0:
            return Hand(opening, opening / 2, False)
        if self.opening > 0 or self.squeezing:
            return Hand(0.0, max(min(self.finger, panda.FINGER_TRAVEL) - FINGER_SPEED * dt, floor), True)
        return self  # closed from the start: the drives hold the fingers at closed, as the pushing skills have them


class ArticulatedObjectWorld(ABC):
    """A simulator plugin for an :class:`ArticulatedTask`; engines implement the abstract methods."""

    #: Whether this engine renders a ``camera`` (then it implements :meth:`_render_depth`).
    renders: ClassVar[bool] = False
    #: Why an engine that does not render cannot (in the error that refuses it a camera).
    no_render_reason: ClassVar[str] = ""

    def __init__(
        self,
        task: ArticulatedTask,
        home: list[float],
        timestep: float = 1 / 240,
        control_dt: float = 0.05,
        stiffness: float = 1000.0,
        damping: float = 100.0,
        force_limit: float = 100.0,
        control: str = "drive",
        gripper_force: float = 70.0,
        camera: DepthCamera | None = None,
    ) -> None:
        if camera is not None and not self.renders:
            raise ConfigError(f"{type(self).__name__} cannot render ({self.no_render_reason}): it takes no camera")
        self.camera = camera
        self.task = task
        self._reference = np.asarray(task.reference_orientation, dtype=float)
        self.home = np.array(vector("simulator.home", home, len(panda.ARM_JOINTS)))
        self.timestep = number("simulator.timestep", timestep, 0, ends="(]")
        self.substeps = max(1, round(number("simulator.control_dt", control_dt, self.timestep) / self.timestep))
        self.control_dt = self.substeps * self.timestep
        self._fractions = np.arange(1, self.substeps + 1) / self.substeps
        self.control = choice("simulator.control", control, CONTROLS)
        self.drive = tuple(number(f"simulator.{name}", value, 0, ends="(]") for name, value in
                           (("stiffness", stiffness), ("damping", damping), ("force_limit", force_limit)))
        self.gripper_force = number("simulator.gripper_force", gripper_force, 0, ends="(]")
        self.env: ObjectEnvironment | None = None
        self._target = self.home.copy()
        self._hand = Hand()
        self._recorded: dict | None = None
        self._state_id = 0  # counts the states the world has been in (executes and resets)
        self._seed: int | None = None
        self._actions: list[np.ndarray] = []  # executed since the reset: what a replay repeats

    def _ee_pose(self, position: np.ndarray, quat_wxyz: np.ndarray) -> np.ndarray:
        """The observed end-effector pose, its quaternion in the task's reference hemisphere."""
        pose = np.empty(7)
        pose[:3], pose[3:] = position, hemisphere(quat_wxyz, self._reference)
        return pose

    def reset(self, seed: int) -> None:
        """A fresh world for environment ``seed``: the robot at home, the object at its initial joint value."""
        self.close()
        self.env = self.task.sample_environment(seed)
        self._build(self.env)
        self._target, self._hand = self.home.copy(), Hand()
        self._recorded = None
        self._state_id += 1
        self._seed, self._actions = seed, []

    @property
    def initial_joint(self) -> float:
        """The acted joint's value at the start of an episode, as the object's file numbers it
        (the task's opening mapped by the object's :class:`~plugins.articulated.Layout`)."""
        assert self.env is not None, "reset(seed) first"
        return self.env.object.layout.value(float(self.task.initial_object_joints[0]))

    def _opening(self, values: np.ndarray) -> np.ndarray:
        """The task's opening (0 closed, positive open) of the acted joint at ``values`` as the
        object's file numbers them (a new array)."""
        assert self.env is not None, "reset(seed) first"
        return self.env.object.layout.opening(values)

    def _bodies(self) -> dict:
        """Every body with collision geometry, by recording name (the engine's own handle as
        value): found on the first recorded step of an environment, then kept for its others."""
        if self._recorded is None:
            self._recorded = self._find_bodies()
        return self._recorded

    def estimate(self) -> WorldState:
        """The robot's belief: its own state exactly, the object at the task's estimate (no image rendered)."""
        obs = self._observe()
        return WorldState(obs.joints, obs.object_joints, self.task.estimate)

    def truth(self) -> WorldState:
        """The privileged channel (:class:`mpl.method.interfaces.Privileged`, for ceilings only):
        the estimate's state with the object as this environment truly holds it."""
        if self.env is None:
            raise RuntimeError("the world holds no environment yet: reset(seed) first")
        obs = self._observe()
        return WorldState(obs.joints, obs.object_joints, self.env.objects)

    def execute(self, action: np.ndarray) -> None:
        """One timestep: drive the arm towards the joint targets ``action`` (under ``control``),
        and where it holds one number more, the gripper to that opening."""
        full = np.array(action, dtype=float)  # a copy: the world keeps it
        arm = len(self.home)
        if full.shape not in ((arm,), (arm + 1,)) or not np.isfinite(full).all():
            raise ValueError(f"action must be {arm} finite joint targets, or those and the gripper's opening, got {full}")
        if len(full) > arm and not 0.0 <= full[arm] <= 2 * panda.FINGER_TRAVEL:
            raise ValueError(f"the gripper's opening (an action's last number) must be in [0, {2 * panda.FINGER_TRAVEL}] m, "
                             f"got {full[arm]}")
        hand = self._hand_after(full)
        if hand.finger != self._hand.finger:
            self._grip(hand.finger)
        self._hand = hand
        action = full[:arm]
        if self.control == "drive":
            self._drive(action.tolist(), ((action - self._target) / self.control_dt).tolist())
        else:
            targets = self._target + self._fractions[:, None] * (action - self._target)  # np.outer's values
            for row in targets.tolist():
                self._substep(row)
        self._target = action
        self._state_id += 1
        self._actions.append(full)

    def _hand_after(self, action: np.ndarray) -> Hand:
        """The hand once ``action`` is executed: commanded to its opening where it holds one after
        the arm's targets; else, while it squeezes, still closing at the same opening; else as it was."""
        arm = len(self.home)
        if len(action) <= arm and not self._hand.squeezing:
            return self._hand
        opening = float(action[arm]) if len(action) > arm else self._hand.opening
        return self._hand.commanded(opening, self.control_dt, -self.gripper_force / self.drive[0])

    def _contact(self, fingers: np.ndarray) -> tuple[bool, bool]:
        """An observation's ``grasp`` and ``struck`` with the fingers at ``fingers``: they hold the
        object's moving part where both touch it apart (closed fingers hold nothing between
        them), and an arm link touching the object strikes it (:meth:`_touch`)."""
        apart = float(fingers.sum()) > panda.FINGERS_SHUT
        touch = self._touch(apart)
        return apart and touch.fingers, touch.arm

    # -- the hindsight ceiling's scratch copies (mpl.method.interfaces.Rewindable) -----------------
    def snapshot(self) -> WorldSnapshot:
        """The true current state, as the environment's seed and the actions executed since its
        reset: a fresh build of an environment that executes the same actions steps bitwise the
        same in each engine here (an engine that restores its state exactly does it faster:
        :meth:`_engine_state`)."""
        if self.env is None:
            raise RuntimeError("the world holds no environment yet: reset(seed) first")
        return WorldSnapshot(len(self._actions), (self._seed, tuple(self._actions), self._engine_state()))

    def restore(self, snapshot: WorldSnapshot) -> None:
        """Into the state ``snapshot`` (of a world of this class and settings): rebuilt and replayed,
        or where the engine saved its state, that state set (:meth:`_set_engine_state`)."""
        seed, actions, engine = snapshot.state
        if engine is None or seed != self._seed or self.env is None:
            self.reset(seed)
        if engine is None:
            for action in actions:
                self.execute(action)
            return
        self._set_engine_state(engine)
        self._target, self._actions = actions[-1][: len(self.home)] if actions else self.home.copy(), list(actions)
        self._hand = Hand()  # as the actions left it (the engine's state holds its drives' targets)
        for action in actions:
            self._hand = self._hand_after(action)
        self._state_id += 1

    def _engine_state(self) -> object | None:
        """The engine's full state, which :meth:`_set_engine_state` restores bitwise in another
        world of the same environment; None (the default): the engine cannot, a restore replays."""
        return None

    def _set_engine_state(self, state: object) -> None:
        raise NotImplementedError

    @abstractmethod
    def _build(self, env: ObjectEnvironment) -> None:
        """Build the world of ``env``: the Panda at ``home`` and the object, its acted joint at
        the task's ``initial_object_joints``."""

    @abstractmethod
    def _drive(self, targets: list[float], velocities: list[float]) -> None:
        """Control law ``drive``: set the arm's drive targets once, damped towards ``velocities``
        (the straight line from the last action to ``targets`` in one timestep), and advance the
        physics by ``substeps`` physics steps."""

    @abstractmethod
    def _grip(self, finger: float) -> None:
        """Set each finger drive's target to ``finger`` (m from closed)."""

    @abstractmethod
    def _touch(self, fingers: bool) -> Touch:
        """What of the robot touches the object now, from one query of the engine's contacts: the
        finger links on the parts the acted joint moves (:func:`plugins.articulated.moved_links`;
        where ``fingers``, else False unasked: shut fingers hold nothing), the arm links on any."""

    @abstractmethod
    def _substep(self, targets: list[float]) -> None:
        """Control law ``substep``: set the arm's drive targets and advance the physics by one ``timestep``."""

    def observe(self) -> Observation:
        """Algorithm 1's observe: the robot's and the object's state, and the camera's depth image if any."""
        obs = self._observe()
        return obs if self.camera is None else dataclasses.replace(obs, render=functools.partial(self._render, self._state_id))

    def _render(self, state_id: int) -> np.ndarray:
        """The depth image of the state ``state_id`` (see the module docstring), while the world is still in it."""
        if state_id != self._state_id:
            raise RuntimeError("an observation's depth image is rendered when first read, which must be before the "
                               "world's next execute() or reset(): read it then")
        assert self.camera is not None, "only a world with a camera renders"
        return self.camera.clip(self._render_depth())

    @abstractmethod
    def _observe(self) -> Observation:
        """The state part of an observation: end-effector pose, arm joints, object joints."""

    def _render_depth(self) -> np.ndarray:
        """The camera's depth image now: (height, width) metres along its optical axis (see
        :mod:`plugins.sensors`); engines with ``renders = True`` implement it."""
        raise NotImplementedError(f"{type(self).__name__} does not render")

    @abstractmethod
    def _find_bodies(self) -> dict:
        """See :meth:`_bodies`."""

    @abstractmethod
    def shapes(self) -> list[Shape]: ...

    @abstractmethod
    def body_poses(self) -> dict[str, np.ndarray]: ...

    @abstractmethod
    def close(self) -> None: ...
