"""On-disk caches that make interrupted work resumable and shared work free.

- :class:`EpisodeStore`: every finished episode of a job, keyed by everything that determines
  it (:func:`episode_key`) and its index. Running the same command again after an interruption
  reuses the finished episodes, so the final numbers are those of an uninterrupted run.
- :class:`PlanCache`: every plan policy, keyed by everything that determines it
  (:func:`plan_key_base`, the estimate it was planned from, its random stream). Sweep points
  that share environments (single vs multi, fixed vs progress, the four methods) plan each
  hypothesis once.

Keys come from :func:`mpl.jobs.keys.result_key`: config, the content of the files read, the code.
An entry is written once (:class:`_PickleDir`): a different value under a key that holds one
raises :class:`KeyConflict` naming both values' provenance, never overwrites it. Entries are
written to a temporary name and linked into place, so a crash never leaves a torn one.
They are read back by :class:`_TrustedUnpickler`, which builds only numpy arrays and classes of
the project's own packages (and of the configured plugins' packages), so an entry from elsewhere
cannot run code (no functions, no builtins). An entry that cannot be read, or does not hold what
its key promises, is a miss: it is deleted, recomputed and rewritten, and counted
(``unreadable``) so that the job can say so in one line. A cache never changes a result.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import io
import os
import pickle
import time
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from mpl.jobs.keys import canonical_json, digest_json, result_key, value_digest
from mpl.method.interfaces import PlanPolicy

#: Config sections that decide what an episode does (not how it is run, logged or recorded).
EPISODE_KEYS = ("task", "simulator", "sensors", "planner", "switching", "selector", "features", "ensemble", "seeds",
                "seed", "faults", "collect")
EPISODE_EVAL_KEYS = ("split", "max_steps")


def episode_key(cfg: DictConfig, selector: str, assets: Iterable[str | Path]) -> str:
    """What decides an episode: the episode-relevant config, the files the task reads (``assets``,
    :attr:`mpl.method.interfaces.Task.assets`), the selector's ``fingerprint`` (a model's weights,
    which a ``models:/NAME/latest`` config does not pin) and the code (:func:`result_key`)."""
    return result_key(cfg, EPISODE_KEYS, assets, {"eval": {k: cfg.eval[k] for k in EPISODE_EVAL_KEYS},
                                                  "selector_fingerprint": selector})


def job_key(cfg: DictConfig, selector: str, assets: Iterable[str | Path], sections: Iterable[str] = (),
            extra: Any = None) -> str:
    """What a job computes: its episodes' key, the job and its scale, its own config ``sections``
    (and the files they name) and ``extra``."""
    return result_key(cfg, sections, (), {"episodes": episode_key(cfg, selector, assets), "job": cfg.job.name,
                                          "name": cfg.name, "n_envs": cfg.eval.n_envs, "label": cfg.get("label"),
                                          "extra": extra})


def plan_key_base(cfg: DictConfig, assets: Iterable[str | Path]) -> str:
    """What, beside the estimate and the random stream, decides a plan."""
    return result_key(cfg, ("planner", "task", "simulator", "faults"), assets,
                      {"max_hypotheses": cfg.ensemble.max_hypotheses})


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


class KeyConflict(RuntimeError):
    """A result computed under a key whose entry holds another: the key misses something that
    decides the result (a bug), so the entry is kept and the job stops."""


def _describe(meta: Mapping[str, Any]) -> str:
    provenance = meta.get("provenance", {})
    return f"value {meta.get('identity')} (" + ", ".join(f"{k} {v}" for k, v in provenance.items()) + ")"


#: Gives the provenance of the values a store writes (:func:`mpl.jobs.keys.provenance`).
Provenance = Callable[[], Mapping[str, Any]]


def _hash(data: bytes | memoryview) -> bytes:
    return hashlib.blake2b(data, digest_size=16).digest()


class _PickleDir:
    """Entries written once: an entry is the pickle of its metadata (``identity``, a digest of
    the value's content, and ``provenance``: code, config digest, command, pid, time) followed by
    the pickle of the value. Writing under a key that holds a value of another identity raises
    :class:`KeyConflict`; one of the same identity is left as it is, or, with ``refresh``,
    replaced by the new value (equal in what it decides, e.g. a plan with what running it
    computed). A refreshing store remembers a hash of each value's pickle it read or wrote in this
    process: writing the very same bytes under that key again is skipped (a plan loaded and run
    again computes nothing new, and re-saving it cost more than the rest of its episode's bookkeeping)."""

    def __init__(self, root: Path, valid: Callable[[str, Any], bool], packages: Iterable[str] = (),
                 identity: Callable[[Any], str] = value_digest, provenance: Provenance = dict,
                 refresh: bool = False) -> None:
        self.root = Path(root)
        self.valid = valid
        self.packages = (*TRUSTED_PACKAGES, *packages)
        self.identity = identity
        self._provenance = provenance
        self.refresh = refresh
        self.unreadable = 0
        self._held: dict[str, bytes] = {}  # key -> hash of the value's pickle this process read or wrote

    @functools.cached_property
    def provenance(self) -> Mapping[str, Any]:
        """Where this store's values come from (taken when the first is written: a run that writes
        none pays nothing for it)."""
        return self._provenance()

    def _path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.pkl"

    def get(self, key: str) -> Any | None:
        """The entry for ``key``, or None: absent, unreadable, or not what ``key`` promises."""
        path = self._path(key)
        try:
            with io.BytesIO(path.read_bytes()) as f:
                _TrustedUnpickler(f, self.packages).load()  # the metadata
                start = f.tell()
                value = _TrustedUnpickler(f, self.packages).load()
                if self.refresh:
                    self._held[key] = _hash(f.getbuffer()[start:])
            if self.valid(key, value):
                return value
        except FileNotFoundError:
            return None
        except Exception:  # noqa: BLE001 - any unreadable entry (bad bytes, other code, untrusted) is a miss
            pass
        path.unlink(missing_ok=True)
        self.unreadable += 1
        return None

    def _meta(self, path: Path) -> dict | None:
        """An entry's metadata (not its value), or None if there is no readable one."""
        try:
            with path.open("rb") as f:
                meta = _TrustedUnpickler(f, ()).load()
            return meta if isinstance(meta, dict) and "identity" in meta else None
        except Exception:  # noqa: BLE001 - absent or unreadable: there is no value to keep
            return None

    def holds(self, key: str) -> bool:
        """Whether an entry for ``key`` is there (:meth:`get` may still find it unreadable)."""
        return self._path(key).is_file()

    def _keeps(self, key: str, stored: dict | None, meta: dict) -> bool:
        """Whether the ``stored`` entry stays as it is; KeyConflict if it holds another value."""
        if stored is None:
            return False
        if stored["identity"] != meta["identity"]:
            raise KeyConflict(f"cache key {key} ({self._path(key)}) already holds another result: the stored "
                              f"{_describe(stored)}, this run's {_describe(meta)}. The key misses something that "
                              f"decides the result; the entry is kept (delete it to recompute)")
        return not self.refresh

    def put(self, key: str, value: Any) -> None:
        """Write ``value`` under ``key`` once (see the class docstring), atomically: a reader sees
        a whole entry or none, and of two processes writing one key the second compares."""
        data = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        held = _hash(data) if self.refresh else b""
        if self.refresh and self._held.get(key) == held:
            return
        path = self._path(key)
        provenance = {**self.provenance, "pid": os.getpid(), "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
        meta = {"identity": self.identity(value), "provenance": provenance}
        stored = self._meta(path)
        if self._keeps(key, stored, meta):
            return
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp")
        try:
            with tmp.open("wb") as f:
                pickle.dump(meta, f, protocol=pickle.HIGHEST_PROTOCOL)
                f.write(data)
            if stored is None:
                try:
                    os.link(tmp, path)  # fails if the key was written meanwhile
                except FileExistsError:
                    if self._keeps(key, self._meta(path), meta):
                        return
                    os.replace(tmp, path)  # an equal value refreshed
            else:
                os.replace(tmp, path)  # an equal value refreshed, or an unreadable entry replaced
            if self.refresh:
                self._held[key] = held
        finally:
            tmp.unlink(missing_ok=True)


class EpisodeStore(_PickleDir):
    """Finished episodes of one job configuration (see the module docstring).

    ``valid(index, value)`` tells whether an entry holds episode ``index``'s result; ``identity``
    digests what of a result is decided by its key (not its timings).
    """

    def __init__(self, root: Path, key: str, valid: Callable[[int, Any], bool],
                 identity: Callable[[Any], str] = value_digest, provenance: Provenance = dict) -> None:
        super().__init__(Path(root) / "episodes", lambda k, v: valid(int(k.rsplit("-", 1)[1]), v),
                         identity=identity, provenance=provenance)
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


def plan_identity(value: Any) -> str:
    """What a plan's key decides: its path (what running it computes, its reference trajectory,
    follows from the path)."""
    return value_digest(value.path if is_plan_policy(value) else value)


class PlanCache(_PickleDir):
    """Plan policies by the key of everything that determines them (see the module docstring).
    A plan saved again after it ran (:func:`mpl.method.ensemble.save_plans`) replaces its entry
    only if its path is the one stored."""

    def __init__(self, root: Path, base: str, packages: Iterable[str] = (), provenance: Provenance = dict) -> None:
        super().__init__(Path(root) / "plans", lambda _, v: is_plan_policy(v), packages, plan_identity, provenance,
                         refresh=True)
        self.base = base
        self._estimate: tuple[Any, str] | None = None  # the last estimate keyed, and its JSON

    def key(self, estimate: Any, stream_keys: tuple) -> str:
        """``digest({"base": base, "estimate": estimate, "stream": list(stream_keys)})``, its JSON
        text put together from its parts' (keys in sorted order, as ``json.dumps`` sorts them):
        an ensemble asks for the keys of one estimate once per plan, so its JSON is made once."""
        if self._estimate is None or self._estimate[0] is not estimate:
            self._estimate = (estimate, canonical_json(estimate))
        return digest_json(f'{{"base": {canonical_json(self.base)}, "estimate": {self._estimate[1]}, '
                           f'"stream": {canonical_json(list(stream_keys))}}}')
