"""Instantiate the configured plugins (Hydra ``_target_``) into one bundle."""

from __future__ import annotations

import functools
import inspect
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.utils import get_class, instantiate
from omegaconf import DictConfig

from mpl.core.checks import ConfigError
from mpl.core.options import option_configs
from mpl.jobs.keys import provenance
from mpl.jobs.store import PlanCache, plan_key_base
from mpl.method.execution import Rollouts
from mpl.method.interfaces import Planner, Privileged, Rewindable, Selector, Simulator, SwitchingRule, Task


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


def _options(group: str) -> dict[str, str]:
    """The options of a config group on Hydra's search path and their ``_target_``s, by option name."""
    return {name: str(target) for name, config in option_configs(group).items() if (target := config.get("_target_"))}


def _option(group: str, target: str) -> str:
    """The name of the ``group`` option whose ``_target_`` is ``target`` (``target`` itself if none)."""
    return next((name for name, t in _options(group).items() if t == target), target)


def _declared(group: str, target: str, name: str) -> Any:
    """The class attribute ``name`` of the ``group`` plugin class ``target``, which the group's
    Protocol declares (:class:`mpl.method.interfaces.Simulator`'s ``renders``, :class:`Selector`'s
    ``privileged``): read off the class, before anything is built."""
    try:
        return getattr(get_class(target), name)
    except AttributeError:
        raise ConfigError(f"{group}={_option(group, target)}: {target} does not declare {name!r}, which every {group} "
                          f"declares (mpl.method.interfaces)") from None


def _renders(target: str) -> bool:
    """Whether a simulator class renders sensors: its class attribute ``renders``."""
    try:
        return bool(_declared("simulator", target, "renders"))
    except Exception:  # noqa: BLE001 - an option whose plugin cannot be imported here renders nothing here
        return False


def renderers() -> list[str]:
    """The ``simulator`` options whose world renders sensors."""
    return [name for name, t in _options("simulator").items() if _renders(t)]


def build_simulator(cfg: DictConfig, task: Task) -> Simulator:
    """The configured simulator for ``task``; with a sensor configured (``sensors``), the sensor
    built and handed to it as ``camera``. A simulator that cannot render (no class attribute
    ``renders = True``) is refused one, with an error naming those that can."""
    if cfg.get("sensors") is None:
        return instantiate(cfg.simulator, task=task, _convert_="all")
    target = str(cfg.simulator._target_)
    if not _declared("simulator", target, "renders"):
        reason = _declared("simulator", target, "no_render_reason")
        can = renderers()
        raise ConfigError(f"simulator={_option('simulator', target)} cannot render{f' ({reason})' if reason else ''}: "
                          f"sensors={_option('sensors', str(cfg.sensors._target_))} needs simulator={' or '.join(can)}")
    return instantiate(cfg.simulator, task=task, camera=instantiate(cfg.sensors, _convert_="all"), _convert_="all")


def check_images(selector: Selector, simulator: Simulator) -> None:
    """A selector that reads depth images (``selector.image_shape``) needs a camera of that size."""
    shape = selector.image_shape
    camera = simulator.camera
    if shape is None or (camera is not None and (camera.height, camera.width) == tuple(shape)):
        return
    if camera is None:
        can = renderers()
        raise ConfigError(f"the selector's model reads {shape[0]} x {shape[1]} depth images and no camera is configured: "
                          f"add sensors=depth (simulator={' or '.join(can)})")
    raise ConfigError(f"the selector's model reads {shape[0]} x {shape[1]} depth images, the camera gives "
                      f"{camera.height} x {camera.width}: set sensors.height={shape[0]} sensors.width={shape[1]}")


def privileged(target: str) -> bool:
    """Whether a selector class reads the true world: its class attribute ``privileged``."""
    return bool(_declared("selector", target, "privileged"))


def build_selector(cfg: DictConfig, simulator: Simulator, planner: Planner, task: Task | None = None) -> Selector:
    """The configured selector. One that declares ``privileged`` (a ceiling, ``selector=hindsight``,
    or ``selector=oracle``) is handed, of the privileged channel, what its constructor names:
    the simulator's ``truth`` (that bound method alone) and the planner's ``distance``, or
    ``rollouts`` (:func:`rollouts`); no other selector is handed anything of the simulator."""
    target = str(cfg.selector._target_)
    if not privileged(target):
        return instantiate(cfg.selector, _convert_="all")
    if not isinstance(simulator, Privileged):
        raise ConfigError(f"selector={_option('selector', target)} reads the true world through the simulator's truth(), which "
                          f"simulator={_option('simulator', str(cfg.simulator._target_))} does not offer")
    channel = {"truth": lambda: simulator.truth, "distance": lambda: planner.distance,
               "rollouts": lambda: rollouts(cfg, simulator, task or build_task(cfg))}
    wanted = inspect.signature(get_class(target)).parameters.values()
    names = set(channel) if any(p.kind is p.VAR_KEYWORD for p in wanted) else {p.name for p in wanted} & set(channel)
    return instantiate(cfg.selector, **{name: channel[name]() for name in sorted(names)}, _convert_="all")


def rollouts(cfg: DictConfig, simulator: Simulator, task: Task) -> Rollouts:
    """The hindsight ceiling's part of the privileged channel: plans rolled forward in a scratch
    copy of ``simulator`` (a second instance of the configured one, without sensors, built when
    first used) under the configured switching rule, within the episode's ``eval.max_steps``."""
    if not isinstance(simulator, Rewindable):
        raise ConfigError(f"selector={_option('selector', str(cfg.selector._target_))} rolls plans forward in a copy of the "
                          f"world, which simulator={_option('simulator', str(cfg.simulator._target_))} cannot make "
                          "(no snapshot() and restore())")
    return Rollouts(simulator, lambda: instantiate(cfg.simulator, task=task, _convert_="all"),
                    instantiate(cfg.switching, _convert_="all"), task.goal, int(cfg.eval.max_steps))


def build_components(cfg: DictConfig) -> Components:
    """The task is built first and handed to the simulator and planner, which share it."""
    task = build_task(cfg)
    simulator = build_simulator(cfg, task)
    planner = instantiate(cfg.planner, task=task, control_dt=simulator.control_dt, _convert_="all")
    selector = build_selector(cfg, simulator, planner, task)
    check_images(selector, simulator)
    return Components(
        task=task,
        simulator=simulator,
        planner=planner,
        selector=selector,
        switching=instantiate(cfg.switching, _convert_="all"),
        plan_cache=PlanCache(Path(cfg.cache.dir), plan_key_base(cfg, task.assets), plugin_packages(cfg),
                             functools.partial(provenance, cfg))
        if cfg.cache.plans else None,
    )
