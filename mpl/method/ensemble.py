"""Algorithm 1, lines 2-7: build the plan ensemble."""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from typing import Protocol, overload

import numpy as np

from mpl.core.checks import integer
from mpl.core.rng import stream
from mpl.method.interfaces import Goal, Planner, PlanningError, PlanPolicy, WorldState

#: The most plans an ensemble may hold (``ensemble.size``): planning is linear in it, and beyond
#: this a job would plan for many minutes per episode before it showed any progress.
MAX_SIZE = 1000


class PlanStore(Protocol):
    """Where plans made before are kept, by a key of the estimate and the plan's random stream
    (the run machinery's :class:`mpl.jobs.store.PlanCache`)."""

    def key(self, estimate: WorldState, stream_keys: tuple) -> str: ...

    def get(self, key: str) -> PlanPolicy | None: ...

    def put(self, key: str, policy: PlanPolicy) -> None: ...


def check_planning(size: int, max_hypotheses: int) -> None:
    """The rules of what builds an ensemble (``ensemble.size`` and ``ensemble.max_hypotheses``)."""
    integer("ensemble.size", size, 1, MAX_SIZE)
    integer("ensemble.max_hypotheses", max_hypotheses, 1)


class Ensemble(Sequence[PlanPolicy]):
    """The plans of an ensemble, each made when it is first used.

    Plan ``i`` comes from its own random stream, so when it is made changes nothing about it. A
    selector that scores every plan (a learned ``best``) has them all made at its first selection;
    one that does not look at them (random selection) only those it chooses: about 2 of 10 in the
    paper's collection, where making all ten took 40% of the time. So a plan that cannot be made
    (:class:`PlanningError`) fails the episode where it is first used, and one never used fails
    nothing. ``planning_time`` adds up the seconds spent making (or loading) plans.
    """

    def __init__(self, size: int, make: Callable[[int], PlanPolicy]) -> None:
        self._plans: list[PlanPolicy | None] = [None] * size
        self._make = make
        self.planning_time = 0.0

    def __len__(self) -> int:
        return len(self._plans)

    @overload
    def __getitem__(self, index: int) -> PlanPolicy: ...

    @overload
    def __getitem__(self, index: slice) -> list[PlanPolicy]: ...

    def __getitem__(self, index: int | slice) -> PlanPolicy | list[PlanPolicy]:
        if isinstance(index, slice):
            return [self[i] for i in range(len(self))[index]]
        index = range(len(self))[index]  # IndexError beyond the ends, as a list's
        plan = self._plans[index]
        if plan is None:
            start = time.perf_counter()
            plan = self._plans[index] = self._make(index)
            self.planning_time += time.perf_counter() - start
        return plan


def create_ensemble(
    planner: Planner,
    estimate: WorldState,
    goal: Goal,
    size: int,
    seed: tuple[int | str, ...],
    max_hypotheses: int = 20,
    cache: PlanStore | None = None,
) -> Ensemble:
    """``size`` plans, each for its own world hypothesis drawn around ``estimate``, each made
    when first used (:class:`Ensemble`; ``list()`` makes them all).

    Plan ``i`` uses its own random stream, so an ensemble of one is the first plan of an
    ensemble of ten. A hypothesis for which the planner finds no path is replaced by a fresh
    draw, up to ``max_hypotheses`` per plan; beyond that, the :class:`PlanningError` adds up the
    causes the planner's errors counted and lists their tips. With a ``cache``, a plan made before from the same
    estimate, stream and settings is loaded instead of planned again. ``size`` and
    ``max_hypotheses`` must be what the config's ``ensemble`` allows (ConfigError otherwise).
    """
    check_planning(size, max_hypotheses)

    def make(i: int) -> PlanPolicy:
        key = cache.key(estimate, (*seed, i)) if cache else ""
        policy = cache.get(key) if cache else None
        if policy is None:
            policy = _plan_one(planner, estimate, goal, stream(*seed, i), max_hypotheses)
            if cache:
                cache.put(key, policy)
        return policy

    return Ensemble(size, make)


def save_plans(cache: PlanStore, estimate: WorldState, seed: tuple[int | str, ...], ensemble: Sequence[PlanPolicy],
               indices: Iterable[int]) -> None:
    """Save plans ``indices`` of an ``ensemble`` that :func:`create_ensemble` made or loaded from
    ``estimate`` and ``seed`` once more: a plan that has run carries what running it computed (the
    push's trajectory), and a later job that loads it then need not compute that again. A plan is
    saved first as it was made, since most plans of an ensemble never run."""
    for i in indices:
        cache.put(cache.key(estimate, (*seed, i)), ensemble[i])


def _plan_one(
    planner: Planner, estimate: WorldState, goal: Goal, rng: np.random.Generator, max_hypotheses: int
) -> PlanPolicy:
    causes: Counter[str] = Counter()
    tips: dict[str, None] = {}  # the planner's tips in the order they came, each once
    for _ in range(max_hypotheses):
        hypothesis = planner.sample_world(estimate, rng)
        try:
            return planner.make_policy(planner.plan(hypothesis, goal, rng))
        except PlanningError as error:
            causes.update(error.causes or {str(error): 1})
            tips.update(dict.fromkeys(error.tips))
    raise PlanningError.explained(f"no feasible plan for {max_hypotheses} world hypotheses (ensemble.max_hypotheses) "
                                  "after the planner's failures", causes,
                                  [*tips, f"more hypotheses (ensemble.max_hypotheses, now {max_hypotheses})"])
