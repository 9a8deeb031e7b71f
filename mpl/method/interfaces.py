"""The method's vocabulary: observations, paths, and the interfaces of every swappable part.

Nothing here knows which simulator, robot or planner runs. Plugins implement these Protocols
and are wired in by Hydra (``conf/<group>/<option>.yaml`` with a ``_target_``).

Names follow Algorithm 1 of the paper: ``observe``, ``execute``, ``sample_world``, ``plan``,
``make_policy``, ``best`` and ``progress``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

#: Length of an end-effector pose: position (3) and unit quaternion (w, x, y, z).
POSE_DIM = 7


@dataclass(frozen=True)
class Observation:
    """What the robot observes each timestep; the task states how long each part is
    (:class:`ObservationLayout`).

    ``ee_pose`` is the end-effector position and quaternion (w, x, y, z; of its two signs, the
    one the task's orientation rule picks, so that it moves continuously),
    ``joints`` the arm's joint positions, ``object_joints`` the articulated object's joint values.
    ``fingers`` are the gripper's finger positions (empty for a robot without one) and ``grasp``
    whether the gripper holds the object's moving part (both fingers touch it): what a grasping
    task and its plan policy read, outside the :meth:`vector`. ``struck``: whether a part of the
    robot that no plan puts on the object (its arm before the hand) touches it: a collision, which
    an episode's ending reports.
    :attr:`depth` is a camera's depth image where a sensor is configured (``sensors=...``; None
    otherwise), rendered by ``render`` when first read: most observations are never looked at
    (``best`` reads one per selection), and rendering costs more than the physics of a timestep.
    The :meth:`vector` (what features, datasets and caches hold) is the state part only.
    """

    ee_pose: np.ndarray
    joints: np.ndarray
    object_joints: np.ndarray
    fingers: np.ndarray = field(default_factory=lambda: np.zeros(0))
    grasp: bool = False
    struck: bool = False
    render: Callable[[], np.ndarray] | None = field(default=None, repr=False, compare=False)

    @cached_property
    def depth(self) -> np.ndarray | None:
        """float32 metres along the camera's optical axis, shape (height, width); None without a camera."""
        return None if self.render is None else self.render()

    def vector(self) -> np.ndarray:
        return np.concatenate([self.ee_pose, self.joints, self.object_joints])

    @property
    def dim(self) -> int:
        return len(self.ee_pose) + len(self.joints) + len(self.object_joints)


@dataclass(frozen=True)
class ObservationLayout:
    """How many numbers each part of a task's observations holds, in :meth:`Observation.vector`'s
    order, and so how wide the method's arrays of observations and plan contexts are."""

    ee_pose: int
    joints: int
    object_joints: int

    @property
    def sizes(self) -> dict[str, int]:
        return {"ee_pose": self.ee_pose, "joints": self.joints, "object_joints": self.object_joints}

    @property
    def slices(self) -> dict[str, slice]:
        """Where each part lies in an observation vector."""
        out, start = {}, 0
        for name, size in self.sizes.items():
            out[name] = slice(start, start + size)
            start += size
        return out

    @property
    def dim(self) -> int:
        return sum(self.sizes.values())

    @property
    def context_dim(self) -> int:
        """The size of a plan's context (:func:`mpl.method.execution.plan_context`): two end-effector
        poses, before the mode one-hot of a planner of several modes (:attr:`FeatureSet.modes` more)."""
        return 2 * self.ee_pose

    def split(self, vector: np.ndarray) -> Observation:
        """The observation whose :meth:`Observation.vector` is ``vector``."""
        if len(vector) != self.dim:
            raise ValueError(f"an observation of this task holds {self.dim} numbers {self.sizes}, got {len(vector)}")
        ee_pose, joints, object_joints = (np.asarray(vector[s]) for s in self.slices.values())
        return Observation(ee_pose, joints, object_joints)


@dataclass(frozen=True)
class ProgressVariable:
    """The quantity whose approach to the goal is a task's progress: one of the object's joints.

    ``name`` and ``unit`` (e.g. ``"drawer opening"``, ``"m"``) label figures and recordings;
    ``index`` is the joint within ``object_joints``; ``bounds`` is the range it moves in (the
    figures' scale).
    """

    name: str
    unit: str
    bounds: tuple[float, float]
    index: int = 0

    @property
    def key(self) -> str:
        """The name as an identifier: recordings' ``scalars/<key>``, the job's ``<key>.png``."""
        return self.name.replace(" ", "_")

    @property
    def label(self) -> str:
        return f"{self.name} ({self.unit})"

    def values(self, observations: np.ndarray, layout: ObservationLayout) -> np.ndarray:
        """Its value in each row of ``observations`` ((..., layout.dim) observation vectors)."""
        return observations[..., layout.slices["object_joints"]][..., self.index]


@dataclass(frozen=True)
class UncertaintyAxis:
    """One of a task's randomisations, set by a config key ``task.<key>``: how figures label it
    (``label``, with its unit) and how run and row names abbreviate it (``short``); reports print
    a value ``v`` of it as ``±(v * scale) unit`` (:meth:`format`: 0.1 m as "±10 cm" for
    ``unit="cm", scale=100``)."""

    label: str
    short: str
    unit: str = ""
    scale: float = 1.0

    def format(self, value: float) -> str:
        return f"±{value * self.scale:g} {self.unit}".rstrip()


@dataclass(frozen=True)
class Shape:
    """Collision geometry of one simulated body, for recordings: a triangle mesh or a box.

    ``local_pose`` (position, quaternion w-x-y-z) places it in the body's frame.
    """

    body: str
    local_pose: np.ndarray
    vertices: np.ndarray | None = None
    triangles: np.ndarray | None = None
    half_size: np.ndarray | None = None


@dataclass(frozen=True)
class WorldState:
    """A full world state: the robot's own (known) state plus the objects' (estimated) state.

    ``objects`` is planner-specific (e.g. an object's pose and geometry); the method only passes
    it from ``sample_world`` to ``plan``.
    """

    joints: np.ndarray
    object_joints: np.ndarray
    objects: Any


@dataclass(frozen=True)
class Goal:
    """Target values of the articulated object's joints and the tolerance that counts as reached."""

    object_joints: np.ndarray
    tolerance: float

    def distance(self, obs: Observation) -> float:
        """Distance to goal: the largest of the object joints' distances to their targets."""
        return float(np.abs(obs.object_joints - self.object_joints).max())

    def reached(self, obs: Observation) -> bool:
        return self.distance(obs) <= self.tolerance


@dataclass(frozen=True)
class Path:
    """A geometric path: waypoints of robot joints, object joints and end-effector pose.

    The first waypoint is the state the plan starts from; the last satisfies the goal in the
    world the path was planned for. ``gripper`` is the gripper's opening at each waypoint, for a
    plan that grasps (None: the gripper is no part of the plan, and its actions hold only the
    arm's targets). ``mode`` is the contact mode that made it, one-hot over its planner's
    :attr:`Planner.modes` (empty for a planner of one mode): plan contexts end with it, so that a
    learned ``best`` sees the mode. ``info`` holds planner metadata: ``info["hypothesis"]`` is
    that world (the :class:`WorldState` given to ``plan``), and a planner may add more (e.g. the contact).
    """

    joints: np.ndarray  # (N, n_joints)
    object_joints: np.ndarray  # (N, n_object_joints)
    ee_poses: np.ndarray  # (N, 7)
    info: dict[str, Any] = field(default_factory=dict)
    gripper: np.ndarray | None = None  # (N,)
    mode: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (len(Planner.modes),)

    def __post_init__(self) -> None:
        n = len(self.joints)
        if n < 2 or len(self.object_joints) != n or len(self.ee_poses) != n:
            raise ValueError("a path needs at least 2 waypoints with joints, object joints and poses each")
        if np.ndim(self.mode) != 1:
            raise ValueError(f"a path's mode is a one-hot vector, got shape {np.shape(self.mode)}")
        if self.gripper is not None and np.shape(self.gripper) != (n,):
            raise ValueError(f"a path's gripper openings are one per waypoint ({n}), got shape {np.shape(self.gripper)}")

    def __len__(self) -> int:
        return len(self.joints)


@runtime_checkable
class PlanPolicy(Protocol):
    """A plan: a time-parameterised path and a tracking controller, an action for any state."""

    path: Path

    def locate(self, obs: Observation) -> int:
        """Index of the path waypoint that best matches ``obs`` (where the plan would be entered)."""

    def enter(self, obs: Observation) -> None:
        """Start (or restart) tracking from ``obs``, e.g. after the plan was (re)selected."""

    def act(self, obs: Observation) -> np.ndarray:
        """The action for one timestep: the arm's joint targets, and the gripper's opening after
        them where the plan has one (:attr:`Path.gripper`)."""

    @property
    def phase(self) -> float:
        """How far along the path the robot was last located, in [0, 1]."""


class Task(Protocol):
    """What is to be done and the randomisation of the worlds it is done in, and all that the
    method knows of it.

    ``observation_layout`` sizes the observations (and so the datasets' arrays); ``progress`` is
    the object joint whose approach to ``goal`` recordings and figures draw; ``initial_distance``
    is the distance to goal of an untouched object (a failed episode's); ``uncertainty_axes``
    names the task's config keys (``task.<key>``, in order, the first the main one) that set its
    randomisation: logged with every job, and the axes sweep figures can draw against
    (``sweep_plot``). ``assets`` are the files the task reads beside its config (an object's
    description and the files that one names, e.g. meshes): cached results are keyed by their
    content, so editing one in place is not served the old result.
    """

    # Read-only (properties): a task may compute them from its config.
    @property
    def goal(self) -> Goal: ...

    @property
    def observation_layout(self) -> ObservationLayout: ...

    @property
    def progress(self) -> ProgressVariable: ...

    @property
    def initial_distance(self) -> float: ...

    @property
    def uncertainty_axes(self) -> dict[str, UncertaintyAxis]: ...

    @property
    def assets(self) -> tuple[str, ...]: ...


class Camera(Protocol):
    """A fixed camera whose images observations carry (:attr:`Observation.depth`): ``width`` x
    ``height`` pixels, vertical field of view ``fov_y`` (degrees), at ``position`` in the world,
    turned by ``rotation`` (camera to world, 3 x 3; the camera's x to the image's right, y up,
    looking along -z, as in OpenGL); its depth images lie within [``near``, ``far``] metres."""

    width: int
    height: int
    fov_y: float
    near: float
    far: float
    position: np.ndarray
    rotation: np.ndarray


class Simulator(Protocol):
    """A physics world with one robot and one articulated object.

    ``reset(seed)`` builds the environment drawn from ``seed`` (true object pose, dynamics);
    ``estimate()`` is what the robot believes about that world before acting. ``camera`` is the
    configured sensor whose images ``observe()`` adds (None: observations hold no image). The
    true world is not part of this interface: a simulator may offer it apart, through
    :class:`Privileged`, to ceilings only. Its class says whether it can render a camera
    (``renders``) and, where it cannot, why (``no_render_reason``, ``""`` when it can): read off the
    class before one is built, to refuse a sensor to a simulator that cannot render it.
    """

    renders: ClassVar[bool]
    no_render_reason: ClassVar[str]

    @property
    def control_dt(self) -> float: ...

    @property
    def camera(self) -> Camera | None: ...

    def reset(self, seed: int) -> None: ...

    def estimate(self) -> WorldState: ...

    def observe(self) -> Observation: ...

    def execute(self, action: np.ndarray) -> None: ...

    def close(self) -> None: ...

    def shapes(self) -> list[Shape]:
        """The collision geometry of every body of the current environment (for recordings)."""

    def body_poses(self) -> dict[str, np.ndarray]:
        """World pose (position, quaternion w-x-y-z) of every body named in ``shapes()``."""


@runtime_checkable
class Privileged(Protocol):
    """A simulator's privileged channel: the true world, which the robot never sees.

    Only the selectors that read the truth do (``selector=oracle``, ``selector=hindsight``): a
    selector class that declares ``privileged = True`` is handed :meth:`truth` (that bound method
    alone, not the simulator), or the scratch copies of :class:`Rewindable`, whichever its
    constructor names, by ``mpl.jobs.components.build_components``; no other selector is.
    """

    def truth(self) -> WorldState:
        """The current environment as it truly is, in the form of :meth:`Simulator.estimate`: the
        robot's and the object joints' state now and the objects as they really are (what a
        hypothesis' ``objects`` guess, so that :meth:`Planner.distance` can compare the two)."""


class Planner(Protocol):
    """Builds plan policies: Algorithm 1, lines 3-5.

    ``modes`` names the contact modes its plans may take (grasp the handle, hook the inner
    face, ...), in the order of :attr:`Path.mode`'s one-hot; empty for a planner of one mode.
    """

    @property
    def modes(self) -> tuple[str, ...]: ...

    def sample_world(self, estimate: WorldState, rng: np.random.Generator) -> WorldState:
        """Draw one world hypothesis from the uncertainty distribution around ``estimate``."""

    def plan(self, hypothesis: WorldState, goal: Goal, rng: np.random.Generator) -> Path:
        """A geometric path from the hypothesis' state to the goal (raises PlanningError)."""

    def make_policy(self, path: Path) -> PlanPolicy: ...

    def perturb(self, path: Path, noise: float, rng: np.random.Generator) -> Path:
        """The same plan with its end-effector waypoints shifted by a random offset in +-noise."""

    def distance(self, hypothesis: WorldState, truth: WorldState) -> float:
        """How far ``hypothesis`` (a ``sample_world`` draw) lies from ``truth``
        (:meth:`Privileged.truth`), >= 0, 0 where they agree; only ``selector=oracle`` asks."""


class PlanningError(RuntimeError):
    """No feasible path was found for a hypothesis.

    ``causes`` counts the planner's failed attempts (its contact samples, say) by cause, in its
    own words ("no IK solution", "a collision on the approach"); ``tips`` say what to try, in
    config keys. An ensemble that gives up on a plan names the causes of every hypothesis it
    tried, added up, and their tips (:func:`mpl.method.ensemble.create_ensemble`).
    """

    def __init__(self, message: str, causes: Mapping[str, int] | None = None, tips: Sequence[str] = ()) -> None:
        super().__init__(message)
        self.causes = dict(causes or {})
        self.tips = tuple(tips)

    @classmethod
    def explained(cls, what: str, causes: Mapping[str, int], tips: Sequence[str] = ()) -> PlanningError:
        """``what`` failed, then the count of each cause (most frequent first) and the tips."""
        counts = ", ".join(f"{cause} ({n})" for cause, n in sorted(causes.items(), key=lambda item: -item[1]))
        return cls(f"{what}: {counts}" + (f"; try: {'; '.join(tips)}" if tips else ""), causes, tips)

    def __reduce__(self) -> tuple:
        return type(self), (str(self), self.causes, self.tips)  # causes and tips survive a worker's pickle


class SimulationError(RuntimeError):
    """The simulator produced something unusable (for example a non-finite observation)."""


class SwitchingRule(Protocol):
    """Decides how long the chosen plan keeps control: ``progress`` in Algorithm 1, line 9."""

    def reset(self, obs: Observation, policy: PlanPolicy, goal: Goal) -> None:
        """A plan was just chosen at ``obs``."""

    def progress(self, obs: Observation, policy: PlanPolicy, goal: Goal) -> bool:
        """Keep executing the chosen plan? Called once per timestep before acting."""


class FeatureSet(Protocol):
    """Turns the observation history and one plan into the input of a learned ``best``.

    ``history`` is how many observations it reads (the current one and those before it).
    Inputs may carry leading batch dimensions. ``images`` says whether ``best`` also reads the
    depth image at the selection (:attr:`Observation.depth`); :meth:`image` is then its image input.
    ``modes`` is the length of the mode one-hot that plan contexts end with (:attr:`Path.mode`;
    0 for a planner of one mode).
    """

    dim: int
    history: int
    images: bool
    modes: int

    def image(self, depth: np.ndarray) -> np.ndarray:
        """The model's image input for depth images ((..., height, width) metres); only called
        on a set whose ``images`` is true."""

    def __call__(self, window: np.ndarray, context: np.ndarray) -> np.ndarray:
        """``window``: (..., history, obs_dim) observations, oldest first, padded at an episode's
        start by repeating its first observation (see ``mpl.method.features.observation_window``);
        ``context``: (..., context_dim + modes) the plan's next and final end-effector waypoints
        and its mode (``mpl.method.execution.plan_context``). Returns (..., dim)."""


class Selector(Protocol):
    """Scores the plans of an ensemble: ``best(o, plan)`` in Algorithm 1, line 8.

    ``history`` is how many observations ``best`` reads (the loop keeps that many);
    ``predicts_progress`` says whether its scores are predicted progress (the distance to goal a
    plan will cover), which recordings then plot against the progress realised; ``fingerprint`` is a
    digest of whatever decides its scores beyond its config (a learned model's weights, ``""``
    when the config decides everything), which the episode cache keys on; ``image_shape`` is the
    (height, width) of the depth images ``best`` reads (None: it reads none), which the configured
    camera must give. A ceiling's class declares ``privileged = True`` (every other ``False``): only
    such a selector is built with the simulator's :meth:`Privileged.truth` and the planner's
    :meth:`Planner.distance` (``truth=``, ``distance=``), or with ``rollouts=``
    (:class:`mpl.method.execution.Rollouts`), whichever its constructor names.
    """

    privileged: ClassVar[bool]
    history: int
    predicts_progress: bool
    fingerprint: str
    image_shape: tuple[int, ...] | None

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        """One score per plan; the plan with the highest score is executed."""


# -- The hindsight ceiling's part of the privileged channel (``selector=hindsight``) -----------------
# A ceiling that tries every plan before it picks one: the true world is copied into a second
# world of the same environment (a scratch copy), each plan is rolled forward there, and the real
# episode follows the one that did best. See :class:`mpl.method.execution.Rollouts`.


@dataclass(frozen=True)
class WorldSnapshot:
    """A world's true state at one instant, as :meth:`Rewindable.snapshot` took it: ``steps``
    timesteps after its environment's ``reset``; ``state`` is the engine's own (what ``restore`` reads)."""

    steps: int
    state: Any = field(repr=False)


@runtime_checkable
class Rewindable(Simulator, Protocol):
    """A simulator whose true state can be copied into a second instance of itself (the same
    class and settings), which then steps exactly (bitwise) as the first would have from there.
    Only the hindsight ceiling uses it, through :class:`mpl.method.execution.Rollouts`."""

    def snapshot(self) -> WorldSnapshot:
        """The true current state of this world; taking it changes nothing of the world."""

    def restore(self, snapshot: WorldSnapshot) -> None:
        """Put this world into the state ``snapshot`` (taken of a world of the same class and
        settings, possibly another instance): its environment, physics and last action."""


@dataclass(frozen=True)
class Outcome:
    """How one plan's rollout ended: the goal reached after ``steps`` timesteps, or not reached
    (the plan lost control, or the steps allowed ran out), ``distance`` from the goal at its end."""

    reached: bool
    steps: int
    distance: float


@runtime_checkable
class PlanOutcomes(Protocol):
    """A selector that knows, once an episode's first selection is made, whether at least one plan
    of its ensemble, run alone from the start (under the switching rule), reaches the goal:
    ``any_plan_succeeds`` (None before that). Its episodes' records carry it."""

    any_plan_succeeds: bool | None
