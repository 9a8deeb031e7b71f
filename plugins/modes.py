"""Multi-modal plan ensembles (``planner=door_modes``, ``planner=drawer_modes``): one planner whose
plans each take one of several contact modes, drawn by configured weights.

Each mode is a planner of its own (a push, a hook, a grasp: ``planner.modes.<name>.planner``);
a plan draws its mode from its own random stream with the weights of ``planner.weights``, then
that mode's planner plans it, and the path carries the mode as a one-hot
(:attr:`mpl.method.interfaces.Path.mode`), which ends the plan's context: a learned ``best``
scores plans of every mode with the mode as a feature, and the switching rule may hand control
from a plan of one mode to one of another mid-episode. A mode of weight 0 is never drawn but
keeps its place in the one-hot, so that every mix of the same modes has the same features.

A mode that only applies from a later state of the object (a hook behind a door's free edge,
once the door is ajar) names where its plans start: ``planner.modes.<name>.start``, the acted
joint's value the plan is made from wherever the object is nearer its start than that. Its plan
policy, like every plan policy, acts from any state: entered before the object got there, its
plan makes no progress, the switching rule hands control back, and a learned ``best`` learns that.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from mpl.core.checks import ConfigError, number
from mpl.method.interfaces import Goal, Path, Planner, PlanPolicy, Task, WorldState


@dataclass(frozen=True)
class Mode:
    """One contact mode: its name, its planner, and the acted joint's value its plans start from
    at least (``start``; None: where the object is)."""

    name: str
    planner: Planner
    start: float | None = None


class ModalPlanner:
    """See the module docstring. ``modes``: by name, ``{planner: <a planner's config>, start: null
    or a joint value}``; ``weights``: by the same names, each mode's share of the plans (>= 0, not
    all 0). The planners are built with the ``task`` and ``control_dt`` this one is given."""

    def __init__(self, task: Task, control_dt: float, modes: Mapping[str, Any], weights: Mapping[str, Any]) -> None:
        modes, weights = _plain(modes), _plain(weights)
        if not isinstance(modes, dict) or not modes:
            raise ConfigError(f"planner.modes must map each contact mode's name to {{planner: ..., start: ...}}, got {modes!r}")
        if not isinstance(weights, dict) or set(weights) != set(modes):
            raise ConfigError(f"planner.weights must give a weight to each of planner.modes ({', '.join(modes)}), got {weights!r}")
        shares = np.array([number(f"planner.weights.{name}", weights[name], 0) for name in modes])
        if shares.sum() <= 0:
            raise ConfigError(f"planner.weights: at least one mode needs a weight above 0, got {weights}")
        self._shares = shares / shares.sum()
        self._modes = [self._mode(name, spec, task, control_dt) for name, spec in modes.items()]
        self._index = task.progress.index

    @staticmethod
    def _mode(name: str, spec: Any, task: Task, control_dt: float) -> Mode:
        if not isinstance(spec, dict) or "planner" not in spec or set(spec) - {"planner", "start"}:
            raise ConfigError(f"planner.modes.{name} must be {{planner: <a planner's config>, start: null or a value}}, got {spec!r}")
        start = spec.get("start")
        start = None if start is None else number(f"planner.modes.{name}.start", start)
        try:
            planner = instantiate(spec["planner"], task=task, control_dt=control_dt, _convert_="all")
        except Exception as err:  # hydra wraps what the planner raised
            cause = _root_cause(err)
            if not isinstance(cause, ConfigError):
                raise
            # the mode's planner names its keys planner.*: they are planner.modes.<name>.planner.* here
            raise ConfigError(re.sub(r"(?<![\w.])planner\.", f"planner.modes.{name}.planner.", str(cause))) from None
        return Mode(name, planner, start)

    @property
    def modes(self) -> tuple[str, ...]:
        return tuple(mode.name for mode in self._modes)

    # -- Algorithm 1, lines 4-6 ---------------------------------------------------------
    def sample_world(self, estimate: WorldState, rng: np.random.Generator) -> WorldState:
        return self._modes[0].planner.sample_world(estimate, rng)  # every mode's planner draws from the task's distribution

    def plan(self, hypothesis: WorldState, goal: Goal, rng: np.random.Generator) -> Path:
        k = int(rng.choice(len(self._modes), p=self._shares))
        mode = self._modes[k]
        return self._tagged(mode.planner.plan(self._started(hypothesis, goal, mode), goal, rng), k)

    def make_policy(self, path: Path) -> PlanPolicy:
        return self._of(path).planner.make_policy(path)

    def perturb(self, path: Path, noise: float, rng: np.random.Generator) -> Path:
        return self._tagged(self._of(path).planner.perturb(path, noise, rng), int(np.argmax(path.mode)))

    def distance(self, hypothesis: WorldState, truth: WorldState) -> float:
        return self._modes[0].planner.distance(hypothesis, truth)

    # -- helpers --------------------------------------------------------------------------
    def _started(self, hypothesis: WorldState, goal: Goal, mode: Mode) -> WorldState:
        """``hypothesis`` with the acted joint at the mode's start where it is further from the goal than that."""
        joints = np.array(hypothesis.object_joints, dtype=float)
        i, target = self._index, float(goal.object_joints[self._index])
        if mode.start is None or abs(target - mode.start) >= abs(target - joints[i]):
            return hypothesis
        joints[i] = mode.start
        return replace(hypothesis, object_joints=joints)

    def _tagged(self, path: Path, k: int) -> Path:
        return replace(path, mode=np.eye(len(self._modes))[k])

    def _of(self, path: Path) -> Mode:
        if np.shape(path.mode) != (len(self._modes),):
            raise ValueError(f"a path of this planner carries a one-hot of its {len(self._modes)} modes, got {path.mode}")
        return self._modes[int(np.argmax(path.mode))]


def _root_cause(err: BaseException) -> BaseException:
    while err.__cause__ is not None:
        err = err.__cause__
    return err


def _plain(value: Any) -> Any:
    return OmegaConf.to_container(value, resolve=True) if isinstance(value, DictConfig) else value


if TYPE_CHECKING:  # the type checker holds it to the Protocol (mpl.method.interfaces.Planner)
    _planners: list[type[Planner]] = [ModalPlanner]
