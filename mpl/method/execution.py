"""Algorithm 1, lines 8-20: observe, choose the best plan, execute it while it makes progress."""

from __future__ import annotations

import copy
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from mpl.method.interfaces import (
    Goal,
    Observation,
    Outcome,
    Planner,
    PlanPolicy,
    Rewindable,
    Selector,
    SimulationError,
    Simulator,
    SwitchingRule,
    WorldSnapshot,
)


def plan_context(obs: Observation, policy: PlanPolicy) -> np.ndarray:
    """The plan as the paper's features see it from ``obs``: its next and its final
    end-effector waypoints (two poses), the next being the one after where ``obs`` locates, then
    its contact mode (:attr:`Path.mode`, empty for a planner of one mode)."""
    poses = policy.path.ee_poses
    return np.concatenate([poses[min(policy.locate(obs) + 1, len(poses) - 1)], poses[-1], policy.path.mode])


@dataclass(frozen=True)
class Probe:
    """A state that a running plan passed through, as a learned ``best`` would see it if the plan
    were chosen there: the label is the progress the plan went on to make until it lost control.
    (Chosen there, the plan would restart its tracking and the switching rule: an approximation.)"""

    step: int  # timestep of the state
    context: np.ndarray  # plan_context() of the running plan at that state
    progress: float  # distance to goal covered from that state to the segment's end
    image: np.ndarray | None = None  # the depth image there (None: no camera)


@dataclass
class Segment:
    """One stretch of execution under one chosen plan."""

    plan: int
    start: int  # timestep at which the plan was chosen
    end: int  # timestep at which it lost control (exclusive)
    progress: float  # distance to goal covered meanwhile: the label a learned ``best`` regresses
    score: float  # what the selector predicted for it
    context: np.ndarray  # plan_context() of the chosen plan when it was chosen
    image: np.ndarray | None = None  # the observation's depth image when it was chosen (None: no camera)
    probes: list[Probe] = field(default_factory=list)  # every ``probe_every``-th state after the choice

    def samples(self) -> list[Probe]:
        """What a learned ``best`` can be trained on: the choice itself (a probe at offset 0), then the probes."""
        return [Probe(self.start, self.context, self.progress, self.image), *self.probes]


@dataclass
class Episode:
    """What happened in one episode; ``observations`` has one row per timestep (an observation
    vector each), ``actions`` one per step (the arm's joint targets executed after the observation
    of the same row, and the hand's opening where a plan sets it: :func:`stacked`)."""

    success: bool
    steps: int
    distance_to_goal: float
    segments: list[Segment]
    observations: np.ndarray
    info: dict = field(default_factory=dict)
    actions: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    grasps: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))  # Observation.grasp, one per row
    strikes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))  # Observation.struck, one per row

    @property
    def choices(self) -> list[int]:
        return [s.plan for s in self.segments]

    @property
    def switch_steps(self) -> list[int]:
        return [s.start for s in self.segments]


@dataclass(frozen=True)
class FailedEpisode:
    """An episode that raised instead of finishing: the error and where it came from."""

    error: str
    traceback: str


def follow(
    sim: Simulator,
    policy: PlanPolicy,
    rule: SwitchingRule,
    goal: Goal,
    obs: Observation,
    t: int,
    until: int,
    seen: Callable[[int, Observation, np.ndarray, np.ndarray], None] | None = None,
) -> tuple[Observation, int]:
    """Algorithm 1, lines 9-12: execute ``policy`` from ``obs`` (at timestep ``t``) while ``rule``
    sees progress, until the goal is reached or timestep ``until``; returns the last observation
    and its timestep. ``seen(t, obs, obs.vector(), action)`` sees each timestep's action and the
    observation after it. The episode's loop and the hindsight ceiling's rollouts both run plans so."""
    while t < until:
        action = policy.act(obs)
        sim.execute(action)
        t += 1
        obs = sim.observe()
        vector = obs.vector()
        if not np.isfinite(vector).all():
            raise SimulationError(f"the simulator returned a non-finite observation at timestep {t}")
        if seen:
            seen(t, obs, vector, action)
        if goal.reached(obs) or not rule.progress(obs, policy, goal):
            break
    return obs, t


class Rollouts:
    """The hindsight ceiling's privileged channel: plans rolled forward from the true current state
    in a scratch copy of the world, the real episode untouched.

    ``world`` is the episode's simulator, ``scratch`` a second instance of it (same class and
    settings; built when first needed by ``make_scratch``), both :class:`Rewindable`. A rollout
    restores the scratch world to a :meth:`snapshot` of the real one and follows one plan there as
    the episode would (:func:`follow`, a copy of the plan and of the switching ``rule``): entered
    at the state unless it is the plan running there, then until the goal, until the rule sees no
    progress, or until the episode's ``max_steps``, whichever comes first.
    """

    def __init__(self, world: Simulator, make_scratch: Callable[[], Simulator], rule: SwitchingRule, goal: Goal,
                 max_steps: int) -> None:
        if not isinstance(world, Rewindable):
            raise TypeError(f"{type(world).__name__} offers no snapshot() and restore(): no scratch copy of it can be made")
        self.world: Rewindable = world
        self.rule, self.goal, self.max_steps = rule, goal, max_steps
        self._make_scratch = make_scratch
        self._scratch: Rewindable | None = None

    def snapshot(self) -> WorldSnapshot:
        """The real world's true current state."""
        return self.world.snapshot()

    def __call__(self, start: WorldSnapshot, policy: PlanPolicy, running: bool, steps: int) -> Outcome:
        """Roll ``policy`` forward from ``start`` for at most ``steps`` timesteps (and no further
        than the episode's end); ``running``: it is the plan the episode is executing at ``start``,
        which a re-selection of it keeps tracking, not re-entering."""
        scratch = self._scratch or self._made()
        scratch.restore(start)
        obs = scratch.observe()
        policy, rule = copy.deepcopy(policy), copy.deepcopy(self.rule)
        if not running:
            policy.enter(obs)
        rule.reset(obs, policy, self.goal)
        obs, t = follow(scratch, policy, rule, self.goal, obs, start.steps, min(start.steps + steps, self.max_steps))
        return Outcome(self.goal.reached(obs), t - start.steps, self.goal.distance(obs))

    def _made(self) -> Rewindable:
        scratch = self._make_scratch()
        if not isinstance(scratch, Rewindable) or type(scratch) is not type(self.world):
            raise TypeError(f"a scratch copy of a {type(self.world).__name__} must be another, not {type(scratch).__name__}")
        self._scratch = scratch
        return scratch


def run_episode(
    sim: Simulator,
    ensemble: Sequence[PlanPolicy],
    selector: Selector,
    rule: SwitchingRule,
    goal: Goal,
    max_steps: int,
    rng: np.random.Generator,
    planner: Planner | None = None,
    unstick_noise: float = 0.0,
    observer: Callable[[int, Observation], None] | None = None,
    probe_every: int = 0,
) -> Episode:
    """Run one episode of Algorithm 1 in the simulator's current environment.

    With a single plan and ``unstick_noise`` > 0, each re-selection after the first executes a
    copy of the plan re-planned with the end effector shifted by U(+-unstick_noise) per axis
    (``planner.perturb``; the paper's noise that unsticks a single plan). The loop keeps the
    last ``selector.history`` observations for ``best``. ``observer(t, obs)`` sees every
    observation (for recordings); it must not act. With ``probe_every`` = k > 0, each segment
    also keeps a :class:`Probe` of every k-th state after its choice while its plan runs on
    (reading the state only: the episode is the same).
    """
    base_path = ensemble[0].path if len(ensemble) == 1 else None  # the plan that unsticking perturbs
    obs = sim.observe()
    if observer:
        observer(0, obs)
    trace, actions, grasps, strikes = [obs.vector()], [], [obs.grasp], [obs.struck]
    history: deque[Observation] = deque([obs], maxlen=max(1, selector.history))
    segments: list[Segment] = []
    policy: PlanPolicy | None = None
    t = start = 0
    passed: list[tuple[int, np.ndarray, float, np.ndarray | None]] = []  # the running segment's probes

    def seen(step: int, new: Observation, vector: np.ndarray, action: np.ndarray) -> None:
        actions.append(action)
        grasps.append(new.grasp)
        strikes.append(new.struck)
        if observer:
            observer(step, new)
        trace.append(vector)
        history.append(new)
        if probe_every and (step - start) % probe_every == 0 and step < max_steps and policy is not None:
            passed.append((step, plan_context(new, policy), goal.distance(new), new.depth))

    while t < max_steps and not goal.reached(obs):
        if segments and base_path is not None and unstick_noise > 0 and planner is not None:
            ensemble = [planner.make_policy(planner.perturb(base_path, unstick_noise, rng))]
        scores = np.asarray(selector.best(list(history), ensemble, rng), dtype=float)
        choice = int(np.argmax(scores))
        if ensemble[choice] is not policy:  # re-choosing the running plan keeps tracking it
            policy = ensemble[choice]
            policy.enter(obs)
        rule.reset(obs, policy, goal)
        start, start_distance, context, image = t, goal.distance(obs), plan_context(obs, policy), obs.depth
        passed.clear()
        obs, t = follow(sim, policy, rule, goal, obs, t, max_steps, seen)
        end_distance = goal.distance(obs)
        probes = [Probe(step, ctx, distance - end_distance, depth) for step, ctx, distance, depth in passed
                  if step < t]  # a probe is of a state the plan ran on from
        segments.append(Segment(choice, start, t, start_distance - end_distance, float(scores[choice]), context, image,
                                probes))
    return Episode(
        success=goal.reached(obs),
        steps=t,
        distance_to_goal=goal.distance(obs),
        segments=segments,
        observations=np.array(trace),
        actions=stacked(actions),
        grasps=np.array(grasps, dtype=bool),
        strikes=np.array(strikes, dtype=bool),
    )


def stacked(actions: Sequence[np.ndarray]) -> np.ndarray:
    """The episode's actions as rows, one per timestep; where plans of several contact modes acted,
    some with the hand's opening after the arm's targets and some without (the hand held as it
    was), the shorter rows padded with NaN: no command."""
    width = max((len(a) for a in actions), default=0)
    out = np.full((len(actions), width), np.nan)
    for row, action in zip(out, actions):
        row[: len(action)] = action
    return out


#: How a failed episode ended (:func:`ending`); a run also records "success", and "error" for an
#: episode that raised.
ENDINGS = ("slip", "missed grasp", "collision", "away from the goal", "stalled", "timeout")
#: The last stretch of an episode (timesteps) in which an object still moving counts as "timeout".
LAST_STRETCH = 20


def ending(episode: Episode, distances: np.ndarray, arm: int) -> str:
    """How ``episode`` ended (``distances``: the distance to goal at each of its observations;
    ``arm``: how many of an action's numbers are the arm's, the hand's opening after them):
    "success", or, for a failure, the first of :data:`ENDINGS` that holds: the hand, commanded
    by the actions, held the object's moving part and let go of it (a slip; a push's fingers,
    never commanded, hold nothing); it closed but never held it (a missed grasp); the arm before
    the hand touched the object (a collision: ``Observation.struck``); the object ended further
    from the goal than it started (knocked away); it stopped short, hardly moving over the last
    :data:`LAST_STRETCH` timesteps (stalled); or it was still moving towards the goal when the
    time ran out (timeout)."""
    if episode.success:
        return "success"
    grasps, actions = episode.grasps, episode.actions
    hand = actions.ndim == 2 and actions.shape[1] > arm  # the actions command the hand: a plan that grasps
    if hand and grasps.any() and not grasps[-1]:
        return "slip"
    closed = hand and bool(np.any((actions[1:, -1] == 0) & (actions[:-1, -1] > 0)))
    if closed and not grasps.any():
        return "missed grasp"
    if episode.strikes.any():
        return "collision"
    if distances[-1] > distances[0]:
        return "away from the goal"
    moved = distances[max(0, len(distances) - 1 - LAST_STRETCH)] - distances[-1]
    return "timeout" if moved > 0.01 * distances[0] else "stalled"
