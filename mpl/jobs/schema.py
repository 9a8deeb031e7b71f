"""The config schema: every key's type and range, stated once, checked before anything runs.

``conf/config.yaml`` composes onto :class:`MplConfig` (registered as ``mpl_schema``). The
dataclasses give each key its type, so a value of the wrong type (or a choice outside an Enum)
fails at composition, naming its key; their ``__post_init__`` checks the ranges, which
:func:`validate` runs by building the dataclasses from the composed config. The values and
their documentation live in ``conf/config.yaml`` only: the dataclasses hold no defaults.
:func:`validate` is called by the :class:`CheckConfig` callback before Hydra creates the output
folder, and again at the start of every job (a sweep's points differ from its base config).
Each problem is one ``ConfigError`` that names the key and what is allowed. Plugin parameters
are checked by the plugins themselves, which :func:`check_everything` instantiates; the task is
built by :func:`validate` too, since choices depend on it (``sweep_plot``: its uncertainty axes).
"""

from __future__ import annotations

import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, fields, is_dataclass
from enum import StrEnum
from pathlib import Path
from typing import Any, Optional, TypeVar

from hydra.core.config_store import ConfigStore
from hydra.experimental.callback import Callback
from omegaconf import MISSING, DictConfig, OmegaConf

from mpl.core.checks import ConfigError, indices, integer, number
from mpl.method.dataset import Dataset
from mpl.method.ensemble import check_planning
from mpl.method.interfaces import Task
from mpl.records.tracking import sqlite_path

T = TypeVar("T")


class Split(StrEnum):
    """``eval.split``: the environment splits, each with its own root seed (``seeds.<split>``)."""

    train = "train"
    val = "val"
    test = "test"


SPLITS = tuple(Split)


class ActionMode(StrEnum):
    """``gym.action``: how the Gymnasium environments' actions set joint targets (:mod:`mpl.gym.env`)."""

    delta = "delta"
    absolute = "absolute"


@dataclass
class JobConfig:
    """``job=NAME`` (``conf/job/NAME.yaml``): ``_target_(cfg, output_dir)`` is what ``run.py`` runs;
    ``check(cfg)``, if named, checks the job's own settings before anything is written (raising ValueError)."""

    _target_: str = MISSING
    name: str = MISSING
    check: Optional[str] = MISSING


@dataclass
class Seeds:
    train: int = MISSING
    val: int = MISSING
    test: int = MISSING

    def __post_init__(self) -> None:
        roots = [integer(f"seeds.{split}", getattr(self, split), 0) for split in SPLITS]
        if len(set(roots)) != len(roots):
            raise ConfigError(f"seeds.train, seeds.val and seeds.test must differ, got {roots}")


@dataclass
class EnsembleConfig:
    size: int = MISSING
    max_hypotheses: int = MISSING
    unstick_noise: float = MISSING  # set by the switching option

    def __post_init__(self) -> None:
        check_planning(self.size, self.max_hypotheses)
        number("ensemble.unstick_noise", self.unstick_noise, 0)


@dataclass
class Eval:
    split: Split = MISSING
    n_envs: int = MISSING
    max_steps: int = MISSING
    workers: Optional[int] = MISSING

    def __post_init__(self) -> None:
        integer("eval.n_envs", self.n_envs, 1)
        integer("eval.max_steps", self.max_steps, 1)
        integer("eval.workers", self.workers, 1, optional=True)


@dataclass
class Collect:
    probe_every: int = MISSING

    def __post_init__(self) -> None:
        integer("collect.probe_every", self.probe_every, 0)


@dataclass
class Record:
    episodes: Any = MISSING
    dir: Optional[str] = MISSING

    def __post_init__(self) -> None:
        indices("record.episodes", self.episodes, allow_auto=True)


@dataclass
class Tracking:
    enabled: bool = MISSING
    uri: str = MISSING
    experiment: str = MISSING


@dataclass
class Cache:
    dir: str = MISSING
    episodes: bool = MISSING
    plans: bool = MISSING


@dataclass
class Faults:
    exception: list[int] = MISSING
    nan: list[int] = MISSING
    ik: list[int] = MISSING
    crash: list[int] = MISSING
    job: bool = MISSING

    def __post_init__(self) -> None:
        for kind in ("exception", "nan", "ik", "crash"):
            indices(f"faults.{kind}", getattr(self, kind))


@dataclass
class Train:
    dataset: str = MISSING
    episodes: Optional[int] = MISSING
    val_fraction: float = MISSING
    epochs: int = MISSING
    batch_size: int = MISSING
    lr: float = MISSING
    weight_decay: float = MISSING
    patience: int = MISSING
    members: int = MISSING
    probes: bool = MISSING
    register: bool = MISSING

    def __post_init__(self) -> None:
        integer("train.episodes", self.episodes, 2, optional=True)  # the split needs a train and a validation episode
        number("train.val_fraction", self.val_fraction, 0, 1, "()")
        for key in ("epochs", "batch_size", "patience", "members"):
            integer(f"train.{key}", getattr(self, key), 1)
        number("train.lr", self.lr, 0, ends="(]")
        number("train.weight_decay", self.weight_decay, 0)


@dataclass
class Models:
    f1: str = MISSING
    f2: str = MISSING
    f3: str = MISSING


@dataclass
class Paper:
    root: str = MISSING
    collect_envs: int = MISSING
    overrides: list[str] = MISSING
    episodes: Optional[list[int]] = MISSING
    members: list[int] = MISSING
    probes: list[bool] = MISSING
    step_overrides: Optional[dict[str, list[str]]] = MISSING
    cores: Optional[int] = MISSING
    methods: list[str] = MISSING
    against: list[str] = MISSING
    ceilings: list[str] = MISSING
    method: str = MISSING
    baseline: str = MISSING
    image_method: str = MISSING
    image_goals: list[list[float]] = MISSING
    camera: list[str] = MISSING
    compare_at: float = MISSING
    objects: Optional[list[str]] = MISSING
    simulators: list[str] = MISSING
    objects_at: float = MISSING
    mixes: Any = MISSING  # null or {name: {mode: weight}}; not typed Optional[dict]: OmegaConf cannot merge a dict into that node's null
    modes_at: list[float] = MISSING

    def __post_init__(self) -> None:
        integer("paper.collect_envs", self.collect_envs, 1)
        number("paper.objects_at", self.objects_at, 0)
        if not self.modes_at:
            raise ConfigError("paper.modes_at must hold at least one task.uncertainty, got []")
        for u in self.modes_at:
            number("paper.modes_at", u, 0)
        if not self.simulators:
            raise ConfigError("paper.simulators must name at least one simulator= option, got []")
        integer("paper.cores", self.cores, 1, optional=True)
        number("paper.compare_at", self.compare_at, 0)
        if not self.methods:
            raise ConfigError("paper.methods must name at least one method= option, got []")
        for goal in self.image_goals:
            if len(goal) != 2:
                raise ConfigError(f"paper.image_goals must be [uncertainty, success] pairs, got {list(goal)}")
        counts = list(self.members)
        if not counts or counts != sorted(set(counts)) or counts[0] < 1:
            raise ConfigError(f"paper.members must be an increasing list of train.members values (1 or more); got {counts}")
        if list(self.probes) not in ([False], [True], [False, True]):
            raise ConfigError(f"paper.probes must be [false], [true] or [false, true] (train.probes values); got {list(self.probes)}")
        if self.episodes is not None:
            sizes = list(self.episodes)
            if not sizes or sizes != sorted(set(sizes)) or not all(2 <= n <= self.collect_envs for n in sizes):
                raise ConfigError(f"paper.episodes must be an increasing list of training-set sizes from 2 to "
                                  f"paper.collect_envs ({self.collect_envs}) episodes, or null; got {sizes}")


@dataclass
class Gym:
    action: ActionMode = MISSING
    max_delta: float = MISSING
    robot: Any = MISSING  # a _target_ whose lower and upper are the arm's joint limits
    gripper: float = MISSING  # the hand's widest opening (m) that an action's last component maps onto; 0: none

    def __post_init__(self) -> None:
        number("gym.max_delta", self.max_delta, 0, ends="(]")
        number("gym.gripper", self.gripper, 0)


class Algorithm(StrEnum):
    """``rl.algorithm``: the stable-baselines3 algorithms of the RL baselines (:mod:`mpl.gym.baseline`)."""

    sac = "sac"
    ppo = "ppo"


@dataclass
class RL:
    algorithm: Algorithm = MISSING
    timesteps: int = MISSING
    train_uncertainty: float = MISSING
    train_envs: int = MISSING
    hyperparameters: Any = MISSING  # passed to the algorithm, which checks them
    progress_bar: bool = MISSING

    def __post_init__(self) -> None:
        integer("rl.timesteps", self.timesteps, 1)
        number("rl.train_uncertainty", self.train_uncertainty, 0)
        integer("rl.train_envs", self.train_envs, 1)


@dataclass
class BC:
    episodes: int = MISSING
    train_uncertainty: float = MISSING
    hidden: list[int] = MISSING
    epochs: int = MISSING
    patience: int = MISSING
    batch_size: int = MISSING
    lr: float = MISSING
    val_fraction: float = MISSING

    def __post_init__(self) -> None:
        integer("bc.episodes", self.episodes, 2)
        number("bc.train_uncertainty", self.train_uncertainty, 0)
        for units in self.hidden:
            integer("bc.hidden", units, 1)
        integer("bc.epochs", self.epochs, 1)
        integer("bc.patience", self.patience, 1)
        integer("bc.batch_size", self.batch_size, 2)
        number("bc.lr", self.lr, 0, ends="()")
        number("bc.val_fraction", self.val_fraction, 0, 1, "()")


@dataclass
class MplConfig:
    job: JobConfig = MISSING
    label: Optional[str] = MISSING
    name: str = MISSING
    seed: int = MISSING
    seeds: Seeds = MISSING
    ensemble: EnsembleConfig = MISSING
    eval: Eval = MISSING
    collect: Collect = MISSING
    record: Record = MISSING
    tracking: Tracking = MISSING
    cache: Cache = MISSING
    faults: Faults = MISSING
    models: Models = MISSING
    train: Train = MISSING
    paper: Optional[Paper] = MISSING
    gym: Gym = MISSING
    rl: Optional[RL] = MISSING
    bc: Optional[BC] = MISSING
    sweep_plot: str = MISSING  # checked against the configured task's axes by validate()
    model: Any = MISSING
    # The plugin groups: free-form here, checked by the plugins when instantiated.
    task: Any = MISSING
    simulator: Any = MISSING
    planner: Any = MISSING
    switching: Any = MISSING
    selector: Any = MISSING
    features: Any = MISSING
    executor: Any = MISSING  # checked by the executor class, which check_everything instantiates
    sensors: Any = MISSING  # null (none) or a sensor, checked by its class and the simulator (build_simulator)

    def __post_init__(self) -> None:
        integer("seed", self.seed, 0)
        _recorded_within(self.record.episodes, self.eval.n_envs)


def _recorded_within(episodes: Any, n_envs: int) -> None:
    """``record.episodes`` names episodes the job runs: indices below ``eval.n_envs``."""
    if isinstance(episodes, str) or episodes is None:
        return
    if outside := [i for i in episodes if i >= n_envs]:
        raise ConfigError(f"record.episodes: episode(s) {outside} outside the {n_envs} episodes of eval.n_envs={n_envs}; "
                          f"allowed: indices 0 to {n_envs - 1}, or 'auto'")


ConfigStore.instance().store(name="mpl_schema", node=MplConfig)


def build(node: DictConfig, schema: type = MplConfig) -> Any:
    """The ``schema`` dataclass built from ``node``'s resolved values, so that its ``__post_init__``
    (and its children's, built first) checks them. Unlike ``OmegaConf.to_object`` this passes
    values a job does not need and has not filled (``???``, e.g. ``train.dataset`` outside
    ``job=train``) and the plugins' free-form nodes through unchecked, and ignores keys outside
    the schema (``hydra``)."""
    values = {}
    for f in fields(schema):
        value = MISSING if OmegaConf.is_missing(node, f.name) else node[f.name]
        if isinstance(value, DictConfig) and is_dataclass(child := OmegaConf.get_type(value)):
            value = build(value, child)
        values[f.name] = value
    return schema(**values)


def _writable(key: str, folder: str | Path) -> None:
    """The folder exists and is writable, or can be created: probed by making (and removing) a
    temporary folder in its nearest existing ancestor, since permission bits lie (root, procfs)."""
    path = Path(folder).absolute()
    probe = path
    while not probe.exists():
        probe = probe.parent
    try:
        tempfile.TemporaryDirectory(dir=probe).cleanup()
    except OSError as err:
        raise ConfigError(f"{key}: cannot write to {path} ({probe}: {err.strerror}); choose another with {key}=...") from None


def sweep_plots(task: Task) -> tuple[str, ...]:
    """``sweep_plot``'s choices: bars per configuration, or lines against one of the task's uncertainty axes."""
    return ("methods", *task.uncertainty_axes)


def check_sweep_plot(plot: str, task: Task, key: str = "sweep_plot") -> str:
    if plot not in sweep_plots(task):
        raise ConfigError(f"{key}: {plot!r} is not a sweep figure; expected one of [{', '.join(sweep_plots(task))}]")
    return plot


def validate(cfg: DictConfig) -> None:
    """Check ranges (the schema's ``__post_init__``), the choices that depend on the configured
    task, files and folders (see the module docstring)."""
    from mpl.jobs.components import build_task

    build(cfg)
    task = build_task(cfg)
    check_sweep_plot(cfg.sweep_plot, task)
    if cfg.cache.episodes or cfg.cache.plans:
        _writable("cache.dir", cfg.cache.dir)
    database = sqlite_path(str(cfg.tracking.uri))
    if cfg.tracking.enabled and database:
        _writable("tracking.uri", database.parent)
    if cfg.record.dir:
        _writable("record.dir", cfg.record.dir)
    if cfg.job.name == "train":
        training_data(cfg, task)
    if cfg.job.name == "data_efficiency" and cfg.paper.episodes is None:
        raise ConfigError("paper.episodes: the data-efficiency pipeline needs its training-set sizes, e.g. [50, 100, 250]")


def training_data(cfg: DictConfig, task: Task) -> Dataset:
    """``train.dataset`` (collected with ``task``'s layout and the configured planner's contact
    modes, ``features.modes``), cut to its first ``train.episodes`` episodes where that is set
    (:meth:`Dataset.first_episodes`)."""
    dataset = Dataset.load(cfg.train.dataset, task.observation_layout, int(cfg.features.modes))
    n = cfg.train.episodes
    if n is None:
        return dataset
    if n > dataset.n_episodes:
        raise ConfigError(f"train.episodes: {n}, but {cfg.train.dataset} holds {dataset.n_episodes} episodes; "
                          f"expected 2 to {dataset.n_episodes}, or null for all")
    return dataset.first_episodes(n)


def check_everything(cfg: DictConfig) -> None:
    """:func:`validate`, then instantiate every plugin and the executor (so their own checks run too)."""
    validate(cfg)
    if cfg.job.name in ("evaluate", "collect"):
        from hydra.utils import instantiate

        from mpl.jobs.components import build_components

        build_components(cfg)
        instantiate(cfg.executor)
    if cfg.job.check:
        from hydra.utils import get_method

        get_method(cfg.job.check)(cfg)


def report_bad_input(check: Callable[[DictConfig], T], config: DictConfig) -> T:
    """``check(config)``; on bad input print one line and exit 2 (before anything is written,
    where the check can be made then)."""
    from hydra.errors import InstantiationException

    try:
        return check(config)
    except (ValueError, InstantiationException) as err:  # ConfigError, DatasetError, ModelError, plugin errors
        if isinstance(err, InstantiationException) and isinstance(err.__cause__, ValueError):
            err = err.__cause__  # a plugin's own message, which names its key
        message = str(err).strip().replace("\n", " ")
        print(f"mpl: bad configuration: {message}", file=sys.stderr)
        raise SystemExit(2) from None


class CheckConfig(Callback):
    """``hydra.callbacks.check_config``: validate before Hydra creates any output folder."""

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        def check(c: DictConfig) -> None:
            _writable("hydra.run.dir", c.hydra.run.dir)
            check_everything(c)

        report_bad_input(check, config)

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        def check(c: DictConfig) -> None:
            _writable("hydra.sweep.dir", c.hydra.sweep.dir)
            validate(c)

        report_bad_input(check, config)
