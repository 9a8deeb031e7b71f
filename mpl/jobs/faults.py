"""Deliberate failures (``faults`` in the config), so tests can exercise every failure path.

``faults.exception``, ``faults.nan``, ``faults.ik`` and ``faults.crash`` list episode indices:
the episode raises an exception, its simulator starts returning NaN observations, its planner
finds no IK solution, or its worker process dies (on the first attempt only, so the rerun in a
fresh worker succeeds). ``faults.job`` makes the job itself fail once its MLflow run is open.
All are off by default.
"""

from __future__ import annotations

import os
from dataclasses import replace
from typing import Any, cast

import numpy as np
from omegaconf import DictConfig

from mpl.jobs.components import Components
from mpl.method.interfaces import Observation, PlanningError, Simulator

#: Exit status of a worker killed by ``faults.crash``.
CRASH_STATUS = 86
#: Timestep from which ``faults.nan`` corrupts observations.
NAN_FROM_STEP = 5


class InjectedFault(RuntimeError):
    """An exception raised on purpose by ``faults.exception``."""


class _Delegate:
    def __init__(self, inner: Any) -> None:
        self._inner = inner

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


class NaNSimulator(_Delegate):
    """Observations turn NaN after ``NAN_FROM_STEP`` timesteps, as a diverged simulation would."""

    def __init__(self, inner: Any) -> None:
        super().__init__(inner)
        self._steps = 0

    def execute(self, action: np.ndarray) -> None:
        self._steps += 1
        self._inner.execute(action)

    def observe(self) -> Observation:
        obs = self._inner.observe()
        if self._steps < NAN_FROM_STEP:
            return obs
        return replace(obs, ee_pose=np.full_like(obs.ee_pose, np.nan), render=None)


class NoIKPlanner(_Delegate):
    """Every ``plan`` fails as if inverse kinematics had no solution."""

    def plan(self, hypothesis: Any, goal: Any, rng: np.random.Generator) -> Any:
        raise PlanningError("IK found no solution (injected fault)")


def fail_job(cfg: DictConfig) -> None:
    if cfg.faults.get("job"):
        raise InjectedFault("job failure injected (faults.job)")


def inject(cfg: DictConfig, components: Components, index: int, attempt: int, in_worker: bool) -> Components:
    """The components episode ``index`` runs with, after applying the configured faults."""
    faults = cfg.get("faults")
    if not faults:
        return components
    if index in faults.crash and attempt == 0:
        if in_worker:
            os._exit(CRASH_STATUS)
        raise InjectedFault(f"worker crash injected for episode {index} (no worker process to kill)")
    if index in faults.exception:
        raise InjectedFault(f"exception injected for episode {index}")
    if index in faults.nan:
        components = replace(components, simulator=cast(Simulator, NaNSimulator(components.simulator)))  # a proxy of one
    if index in faults.ik:
        components = replace(components, planner=NoIKPlanner(components.planner))
    return components
