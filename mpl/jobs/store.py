"""On-disk caches that make interrupted work resumable and shared work free.

- :class:`EpisodeStore`: every finished episode of a job, keyed by everything that determines
  it (the episode-relevant config and the code version) and its index. Running the same
  command again after an interruption reuses the finished episodes, so the final numbers are
  those of an uninterrupted run.
- :class:`PlanCache`: every plan policy, keyed by everything that determines it (planner and
  task config, the estimate it was planned from, its random stream, the code version). Sweep
  points that share environments (single vs multi, fixed vs progress, the four methods) plan
  each hypothesis once.

Entries are pickles written to a temporary name and renamed, so a crash never leaves a torn one.
They are read back by :class:`_TrustedUnpickler`, which builds only numpy arrays and classes of
the project's own packages (and of the configured plugins' packages), so an entry from elsewhere
cannot run code (no functions, no builtins). An entry that cannot be read, or does not hold what
its key promises, is a miss: it is deleted, recomputed and rewritten, and counted
(``unreadable``) so that the job can say so in one line. A cache never changes a result.
"""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import json
import pickle
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from mpl.core.atomic import atomic_path
from mpl.core.version import code_version
from mpl.method.interfaces import PlanPolicy

#: Config sections that decide what an episode does (not how it is run, logged or recorded).
EPISODE_KEYS = ("task", "simulator", "sensors", "planner", "switching", "selector", "features", "ensemble", "seeds",
                "seed", "faults", "collect")
EPISODE_EVAL_KEYS = ("split", "max_steps")


def canonical(obj: Any) -> Any:
    """JSON-ready form with full float precision: arrays to lists, dataclasses to dicts."""
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: canonical(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [canonical(o) for o in obj]
    if isinstance(obj, dict):
        return {str(k): canonical(v) for k, v in obj.items()}
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def digest(payload: Any) -> str:
    return hashlib.sha256(json.dumps(canonical(payload), sort_keys=True, default=str).encode()).hexdigest()[:20]


def _section(cfg: DictConfig, key: str) -> Any:
    node = OmegaConf.select(cfg, key)
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node


def episode_key(cfg: DictConfig, selector: str) -> str:
    """Hash of the episode-relevant config, the selector's ``fingerprint`` (a model's weights, which
    a ``models:/NAME/latest`` config does not pin) and the code."""
    payload = {k: _section(cfg, k) for k in EPISODE_KEYS}
    payload["eval"] = {k: cfg.eval[k] for k in EPISODE_EVAL_KEYS}
    payload["selector_fingerprint"] = selector
    payload["code"] = code_version()
    return digest(payload)


def job_key(cfg: DictConfig, selector: str, extra: Any = None) -> str:
    """Hash of what a job computes: its episodes' key, the job and its scale, and ``extra``."""
    return digest({"episodes": episode_key(cfg, selector), "job": cfg.job.name, "name": cfg.name, "n_envs": cfg.eval.n_envs,
                   "label": cfg.get("label"), "extra": extra})


def plan_key_base(cfg: DictConfig) -> str:
    """Hash of what, beside the estimate and the random stream, decides a plan."""
    return digest({"planner": _section(cfg, "planner"), "task": _section(cfg, "task"),
                   "simulator": _section(cfg, "simulator"), "max_hypotheses": cfg.ensemble.max_hypotheses,
                   "faults": _section(cfg, "faults"), "code": code_version()})


#: Packages whose classes a cache entry may hold; the configured plugins' packages are added.
TRUSTED_PACKAGES = ("mpl", "plugins", "numpy", "toppra")
#: The only functions an entry may call: numpy's array reconstruction.
_NUMPY_RECONSTRUCTORS = {("numpy._core.multiarray", "_reconstruct"), ("numpy.core.multiarray", "_reconstruct"),
                         ("numpy._core.numeric", "_frombuffer"), ("numpy.core.numeric", "_frombuffer")}


class UntrustedEntry(pickle.UnpicklingError):
    """A cache entry names something outside what an entry may hold."""


class _TrustedUnpickler(pickle.Unpickler):
    """Unpickles classes of trusted packages and numpy arrays, and nothing else."""

    def __init__(self, file: Any, packages: Iterable[str]) -> None:
        super().__init__(file)
        self.packages = tuple(packages)

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) in _NUMPY_RECONSTRUCTORS:
            return super().find_class(module, name)
        if module.split(".")[0] in self.packages:
            found = super().find_class(module, name)
            if isinstance(found, type):
                return found
        raise UntrustedEntry(f"{module}.{name} is not allowed in a cache entry")


class _PickleDir:
    def __init__(self, root: Path, valid: Callable[[str, Any], bool], packages: Iterable[str] = ()) -> None:
        self.root = Path(root)
        self.valid = valid
        self.packages = (*TRUSTED_PACKAGES, *packages)
        self.unreadable = 0

    def _path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.pkl"

    def get(self, key: str) -> Any | None:
        """The entry for ``key``, or None: absent, unreadable, or not what ``key`` promises."""
        path = self._path(key)
        try:
            with path.open("rb") as f:
                value = _TrustedUnpickler(f, self.packages).load()
            if self.valid(key, value):
                return value
        except FileNotFoundError:
            return None
        except Exception:  # noqa: BLE001 - any unreadable entry (bad bytes, other code, untrusted) is a miss
            pass
        path.unlink(missing_ok=True)
        self.unreadable += 1
        return None

    def holds(self, key: str) -> bool:
        """Whether an entry for ``key`` is there (:meth:`get` may still find it unreadable)."""
        return self._path(key).is_file()

    def put(self, key: str, value: Any) -> None:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp, tmp.open("wb") as f:
            pickle.dump(value, f, protocol=pickle.HIGHEST_PROTOCOL)


class EpisodeStore(_PickleDir):
    """Finished episodes of one job configuration (see the module docstring).

    ``valid(index, value)`` tells whether an entry holds episode ``index``'s result.
    """

    def __init__(self, root: Path, key: str, valid: Callable[[int, Any], bool]) -> None:
        super().__init__(Path(root) / "episodes", lambda k, v: valid(int(k.rsplit("-", 1)[1]), v))
        self.key = key

    def get_episode(self, index: int) -> Any | None:
        return self.get(f"{self.key}-{index}")

    def holds_episode(self, index: int) -> bool:
        return self.holds(f"{self.key}-{index}")

    def put_episode(self, index: int, value: Any) -> None:
        self.put(f"{self.key}-{index}", value)


#: What a :class:`PlanPolicy` has: its attributes, methods and properties.
_PLAN_MEMBERS = (*PlanPolicy.__annotations__,
                 *(name for name, v in vars(PlanPolicy).items() if not name.startswith("_") and (callable(v) or isinstance(v, property))))


def is_plan_policy(value: Any) -> bool:
    """``isinstance(value, PlanPolicy)``, with the members looked up statically: Python 3.11's
    check of a runtime protocol reads its properties, and a push plan's ``phase`` time-parameterises
    the plan (toppra) on reading, so every plan loaded from the cache paid for it, run or not."""
    return all(inspect.getattr_static(value, name, None) is not None for name in _PLAN_MEMBERS)


class PlanCache(_PickleDir):
    """Plan policies by the key of everything that determines them (see the module docstring)."""

    def __init__(self, root: Path, base: str, packages: Iterable[str] = ()) -> None:
        super().__init__(Path(root) / "plans", lambda _, v: is_plan_policy(v), packages)
        self.base = base

    def key(self, estimate: Any, stream_keys: tuple) -> str:
        return digest({"base": self.base, "estimate": estimate, "stream": list(stream_keys)})
