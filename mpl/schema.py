"""The config schema: types (structured configs) and ranges, checked before anything runs.

Types: ``conf/config.yaml`` composes onto :class:`MplConfig` (registered as ``mpl_schema``), so a
value of the wrong type fails at composition, naming its key. Ranges, files and folders:
:func:`validate`, called by the :class:`CheckConfig` callback before Hydra creates the output
folder, and again at the start of every job (a sweep's points differ from its base config).
Each problem is one ``ConfigError`` that names the key and what is allowed. Plugin parameters
are checked by the plugins themselves, which every check instantiates.
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from hydra.core.config_store import ConfigStore
from hydra.experimental.callback import Callback
from omegaconf import MISSING, DictConfig, ListConfig

from mpl.tracking import sqlite_path

SPLITS = ("train", "val", "test")
EXECUTORS = ("local", "ray")
#: The task's error half-widths (``task.<name>``): logged with every job, and the axes that sweep
#: figures can draw lines against (``sweep_plot``).
AXIS_PLOTS = ("uncertainty", "yaw_uncertainty", "width_uncertainty")
PLOTS = ("methods", *AXIS_PLOTS)
JOBS = ("evaluate", "collect", "train", "paper", "transfer")


class ConfigError(ValueError):
    """A config value outside what is allowed."""


@dataclass
class Seeds:
    train: int = 1000
    val: int = 2000
    test: int = 3000


@dataclass
class Ensemble:
    size: int = 10
    max_hypotheses: int = 20


@dataclass
class RaySettings:
    address: Optional[str] = None
    num_cpus: float = 1.0
    temp_dir: Optional[str] = None


@dataclass
class Eval:
    split: str = "test"
    n_envs: int = 4
    max_steps: int = 200
    workers: Optional[int] = None
    executor: str = "local"
    ray: RaySettings = field(default_factory=RaySettings)


@dataclass
class Record:
    episodes: Any = "auto"
    dir: Optional[str] = None


@dataclass
class Tracking:
    enabled: bool = True
    uri: str = MISSING
    experiment: str = MISSING


@dataclass
class Cache:
    dir: str = MISSING
    episodes: bool = True
    plans: bool = True


@dataclass
class Faults:
    exception: list[int] = field(default_factory=list)
    nan: list[int] = field(default_factory=list)
    ik: list[int] = field(default_factory=list)
    crash: list[int] = field(default_factory=list)
    job: bool = False


@dataclass
class Train:
    dataset: str = MISSING
    val_fraction: float = 0.2
    epochs: int = 300
    batch_size: int = 256
    lr: float = 1e-3
    weight_decay: float = 1e-4
    patience: int = 30
    register: bool = True


@dataclass
class Models:
    f1: str = MISSING
    f2: str = MISSING


@dataclass
class Paper:
    root: str = MISSING
    collect_envs: int = 1000
    overrides: list[str] = field(default_factory=list)


@dataclass
class MplConfig:
    job: str = "evaluate"
    label: Optional[str] = None
    name: str = "default"
    seed: int = 0
    seeds: Seeds = field(default_factory=Seeds)
    ensemble: Ensemble = field(default_factory=Ensemble)
    eval: Eval = field(default_factory=Eval)
    record: Record = field(default_factory=Record)
    tracking: Tracking = field(default_factory=Tracking)
    cache: Cache = field(default_factory=Cache)
    faults: Faults = field(default_factory=Faults)
    models: Models = field(default_factory=Models)
    train: Train = field(default_factory=Train)
    paper: Optional[Paper] = None
    sweep_plot: str = "methods"
    model: Any = MISSING
    # The plugin groups: free-form here, checked by the plugins when instantiated.
    task: Any = MISSING
    simulator: Any = MISSING
    planner: Any = MISSING
    switching: Any = MISSING
    selector: Any = MISSING
    features: Any = MISSING


ConfigStore.instance().store(name="mpl_schema", node=MplConfig)


def _int(cfg: DictConfig, key: str, low: int, allow_none: bool = False) -> None:
    value = _get(cfg, key)
    if value is None and allow_none:
        return
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        extra = " or null" if allow_none else ""
        raise ConfigError(f"{key} must be an integer >= {low}{extra}, got {value!r}")


def _choice(cfg: DictConfig, key: str, allowed: tuple[str, ...]) -> None:
    if _get(cfg, key) not in allowed:
        raise ConfigError(f"{key} must be one of {list(allowed)}, got {_get(cfg, key)!r}")


def _get(cfg: DictConfig, key: str) -> Any:
    node: Any = cfg
    for part in key.split("."):
        node = node[part]
    return node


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


def _indices(cfg: DictConfig, key: str, allow_auto: bool) -> None:
    value = _get(cfg, key)
    if allow_auto and value == "auto":
        return
    if not isinstance(value, (list, ListConfig)) or any(isinstance(i, bool) or not isinstance(i, int) or i < 0 for i in value):
        allowed = "'auto' or " if allow_auto else ""
        raise ConfigError(f"{key} must be {allowed}a list of episode indices >= 0, got {value!r}")


def validate(cfg: DictConfig) -> None:
    """Check ranges, choices, files and folders (see the module docstring)."""
    _choice(cfg, "job", JOBS)
    _int(cfg, "seed", 0)
    for split in SPLITS:
        _int(cfg, f"seeds.{split}", 0)
    if len({cfg.seeds[s] for s in SPLITS}) != len(SPLITS):
        raise ConfigError(f"seeds.train, seeds.val and seeds.test must differ, got {[cfg.seeds[s] for s in SPLITS]}")
    _int(cfg, "ensemble.size", 1)
    _int(cfg, "ensemble.max_hypotheses", 1)
    _choice(cfg, "eval.split", SPLITS)
    _int(cfg, "eval.n_envs", 1)
    _int(cfg, "eval.max_steps", 1)
    _int(cfg, "eval.workers", 1, allow_none=True)
    _choice(cfg, "eval.executor", EXECUTORS)
    if not cfg.eval.ray.num_cpus >= 0:
        raise ConfigError(f"eval.ray.num_cpus must be >= 0, got {cfg.eval.ray.num_cpus!r}")
    _indices(cfg, "record.episodes", allow_auto=True)
    for kind in ("exception", "nan", "ik", "crash"):
        _indices(cfg, f"faults.{kind}", allow_auto=False)
    _choice(cfg, "sweep_plot", PLOTS)
    uncertainty = cfg.task.get("uncertainty")
    if uncertainty is not None and (isinstance(uncertainty, bool) or not isinstance(uncertainty, (int, float)) or uncertainty < 0):
        raise ConfigError(f"task.uncertainty must be a number >= 0 (metres), got {uncertainty!r}")
    if cfg.cache.episodes or cfg.cache.plans:
        _writable("cache.dir", cfg.cache.dir)
    database = sqlite_path(str(cfg.tracking.uri))
    if cfg.tracking.enabled and database:
        _writable("tracking.uri", database.parent)
    if cfg.record.dir:
        _writable("record.dir", cfg.record.dir)
    if cfg.job == "train":
        _check_train(cfg)


def _check_train(cfg: DictConfig) -> None:
    from mpl.dataset import Dataset

    if not 0 < cfg.train.val_fraction < 1:
        raise ConfigError(f"train.val_fraction must be in (0, 1), got {cfg.train.val_fraction!r}")
    for key in ("epochs", "batch_size", "patience"):
        _int(cfg, f"train.{key}", 1)
    if not cfg.train.lr > 0 or cfg.train.weight_decay < 0:
        raise ConfigError(f"train.lr must be > 0 and train.weight_decay >= 0, got {cfg.train.lr}, {cfg.train.weight_decay}")
    Dataset.load(cfg.train.dataset)


def check_everything(cfg: DictConfig) -> None:
    """:func:`validate`, then instantiate every plugin (so their own checks run too)."""
    validate(cfg)
    if cfg.job in ("evaluate", "collect"):
        from mpl.components import build_components

        build_components(cfg)


def _report(check, config: DictConfig) -> None:
    """Run ``check``; on bad input print one line and exit 2, before anything is written."""
    from hydra.errors import InstantiationException

    try:
        check(config)
    except (ValueError, InstantiationException) as err:  # ConfigError, DatasetError, ModelError, plugin errors
        message = str(err).strip().replace("\n", " ")
        print(f"mpl: bad configuration: {message}", file=sys.stderr)
        raise SystemExit(2) from None


class CheckConfig(Callback):
    """``hydra.callbacks.check_config``: validate before Hydra creates any output folder."""

    def on_run_start(self, config: DictConfig, **kwargs: Any) -> None:
        _report(lambda c: (_writable("hydra.run.dir", c.hydra.run.dir), check_everything(c)), config)

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        _report(lambda c: (_writable("hydra.sweep.dir", c.hydra.sweep.dir), validate(c)), config)
