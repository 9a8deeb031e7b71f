"""Where episodes run: in this process, in local worker processes, or as Ray actors.

Worker processes outlive a job: Hydra runs a sweep's jobs one after another in one process,
and they all use the same workers, which rebuild their plugins when the configuration changes.

Every executor yields ``(index, result)`` in any order; :func:`mpl.evaluation.iter_episodes`
puts them back in index order. Each episode depends only on its index, so results do not
depend on the executor or the number of workers. A worker that dies is replaced and its
episodes run again (up to ``max_restarts`` times each), then recorded as failed.
"""

from __future__ import annotations

import multiprocessing as mp
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from omegaconf import DictConfig, OmegaConf

from mpl.store import digest

Result = Any  # (EpisodeRecord, Episode | None), built by mpl.evaluation.run_safely
Work = Callable[[Any, DictConfig, int, int, bool], Result]


class InlineExecutor:
    """Episodes one after another in this process (``eval.workers=1``): easiest to debug."""

    def __init__(self, components: Any, cfg: DictConfig, work: Work) -> None:
        self.components, self.cfg, self.work = components, cfg, work

    def map(self, indices: Sequence[int]) -> Iterator[tuple[int, Result]]:
        for index in indices:
            yield index, self.work(self.components, self.cfg, index, 0, False)

    def close(self) -> None:
        pass


#: In a worker process: the digest of the configuration last seen, its plugins and config.
#: One at a time: a sweep's jobs come one after another.
_BUILT: tuple[str, Any, DictConfig] | None = None


def _run_in_worker(key: str, cfg_dict: dict, build: Callable, work: Work, index: int, attempt: int) -> Result:
    """Build the plugins for this configuration once per worker, then run the episode."""
    global _BUILT
    if _BUILT is None or _BUILT[0] != key:
        cfg = OmegaConf.create(cfg_dict)
        _BUILT = (key, build(cfg), cfg)
    _, components, cfg = _BUILT
    return work(components, cfg, index, attempt, True)


#: The worker processes, kept between the jobs of a sweep that Hydra runs in one process,
#: so each job does not pay again for starting workers and importing the simulators.
_POOL: tuple[int, ProcessPoolExecutor] | None = None


def _pool(workers: int, fresh: bool = False) -> ProcessPoolExecutor:
    global _POOL
    if _POOL is not None and (fresh or _POOL[0] != workers):
        _POOL[1].shutdown(wait=True, cancel_futures=True)
        _POOL = None
    if _POOL is None:
        _POOL = (workers, ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn")))
    return _POOL[1]


class ProcessExecutor:
    """Local worker processes (spawned fresh, kept for the next job; each builds its own plugins)."""

    def __init__(self, cfg_dict: dict, workers: int, work: Work, build: Callable, on_death: Callable,
                 max_restarts: int = 2) -> None:
        self.cfg_dict, self.workers, self.work, self.build = cfg_dict, workers, work, build
        self.on_death, self.max_restarts = on_death, max_restarts
        self.key = digest(cfg_dict)

    def map(self, indices: Sequence[int]) -> Iterator[tuple[int, Result]]:
        queue = deque((i, 0) for i in indices)
        pool = _pool(self.workers)
        running: dict[Future, tuple[int, int]] = {}
        try:
            while queue or running:
                while queue and len(running) < 2 * self.workers:
                    index, attempt = queue.popleft()
                    future = pool.submit(_run_in_worker, self.key, self.cfg_dict, self.build, self.work, index, attempt)
                    running[future] = (index, attempt)
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                broken = False
                for future in done:
                    index, attempt = running.pop(future)
                    try:
                        yield index, future.result()
                    except BrokenProcessPool:
                        broken = True
                        if attempt < self.max_restarts:
                            queue.appendleft((index, attempt + 1))
                        else:
                            yield index, self.on_death(index)
                if broken:  # a worker died: every task in flight is lost with the pool
                    for index, attempt in running.values():
                        queue.appendleft((index, attempt + 1) if attempt < self.max_restarts else (index, attempt))
                    running.clear()
                    pool = _pool(self.workers, fresh=True)
        except BaseException:
            if running:  # drop work still in flight (Ctrl-C, an error downstream)
                _pool(self.workers, fresh=True)
            raise

    def close(self) -> None:
        pass


class EpisodeActor:
    """A Ray actor that builds the plugins once and runs episodes on request."""

    def __init__(self, cfg_dict: dict, build: Callable, work: Work) -> None:
        self.cfg = OmegaConf.create(cfg_dict)
        self.components = build(self.cfg)
        self.work = work

    def run(self, index: int, attempt: int) -> Result:
        return self.work(self.components, self.cfg, index, attempt, True)


class RayExecutor:
    """Episodes as tasks on Ray actors, on a local Ray instance or an existing cluster.

    Inside a Ray job (the Hydra Ray launcher) it uses that job's cluster; otherwise it connects
    to ``address`` (``null`` starts a local instance, which it shuts down at the end).
    """

    def __init__(self, cfg_dict: dict, workers: int, work: Work, build: Callable, on_death: Callable,
                 address: str | None, num_cpus: float, temp_dir: str | None, max_restarts: int = 2) -> None:
        import ray

        self.ray = ray
        self._started = False
        if not ray.is_initialized():
            options: dict[str, Any] = {"address": address, "include_dashboard": False, "log_to_driver": False}
            if temp_dir:
                options["_temp_dir"] = temp_dir
            ray.init(**options)
            self._started = True
        self.actor_cls = ray.remote(num_cpus=num_cpus)(EpisodeActor)
        self.cfg_dict, self.workers, self.work, self.build = cfg_dict, workers, work, build
        self.on_death, self.max_restarts = on_death, max_restarts

    def _actor(self):
        return self.actor_cls.remote(self.cfg_dict, self.build, self.work)

    def map(self, indices: Sequence[int]) -> Iterator[tuple[int, Result]]:
        ray = self.ray
        queue = deque((i, 0) for i in indices)
        idle = [self._actor() for _ in range(min(self.workers, len(indices)))]
        running: dict[Any, tuple[int, int, Any]] = {}
        while queue or running:
            while queue and idle:
                index, attempt = queue.popleft()
                actor = idle.pop()
                running[actor.run.remote(index, attempt)] = (index, attempt, actor)
            [ref], _ = ray.wait(list(running), num_returns=1)
            index, attempt, actor = running.pop(ref)
            try:
                result = ray.get(ref)
            except ray.exceptions.RayActorError:
                ray.kill(actor)
                idle.append(self._actor())
                if attempt < self.max_restarts:
                    queue.appendleft((index, attempt + 1))
                else:
                    yield index, self.on_death(index)
                continue
            except ray.exceptions.RayTaskError as err:
                raise err.as_instanceof_cause() from None
            idle.append(actor)
            yield index, result

    def close(self) -> None:
        if self._started and self.ray.is_initialized():
            self.ray.shutdown()
