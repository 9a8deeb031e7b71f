"""Instantiate the configured plugins (Hydra ``_target_``) into one bundle."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from hydra.utils import instantiate
from omegaconf import DictConfig

from mpl.jobs.store import PlanCache, plan_key_base
from mpl.method.interfaces import Planner, Selector, Simulator, SwitchingRule, Task


@dataclass
class Components:
    task: Task
    simulator: Simulator
    planner: Planner
    selector: Selector
    switching: SwitchingRule
    plan_cache: PlanCache | None = None


def plugin_packages(cfg: DictConfig) -> set[str]:
    """The top-level packages of the configured plugins, whose classes cached plans may hold."""
    return {str(cfg[group]._target_).split(".")[0] for group in ("task", "simulator", "planner")}


def build_task(cfg: DictConfig) -> Task:
    """The configured task alone (what the method needs to know of it: :class:`mpl.method.interfaces.Task`)."""
    return instantiate(cfg.task, _convert_="all")


def axis_values(cfg: DictConfig, task: Task) -> dict[str, float]:
    """The configured value of each of the task's uncertainty axes (``task.<axis>``)."""
    return {axis: float(cfg.task[axis]) for axis in task.uncertainty_axes}


def build_components(cfg: DictConfig) -> Components:
    """The task is built first and handed to the simulator and planner, which share it."""
    task = build_task(cfg)
    simulator = instantiate(cfg.simulator, task=task, _convert_="all")
    planner = instantiate(cfg.planner, task=task, control_dt=simulator.control_dt, _convert_="all")
    return Components(
        task=task,
        simulator=simulator,
        planner=planner,
        selector=instantiate(cfg.selector, _convert_="all"),
        switching=instantiate(cfg.switching, _convert_="all"),
        plan_cache=PlanCache(Path(cfg.cache.dir), plan_key_base(cfg), plugin_packages(cfg)) if cfg.cache.plans else None,
    )
