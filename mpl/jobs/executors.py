"""Where episodes run: local worker processes (or this process) or Ray actors (``executor=local|ray``).

An executor is the config group ``executor`` instantiated (``_target_``): its constructor takes
only its settings and checks them, so :func:`mpl.jobs.schema.check_everything` can build one before any
work starts; :meth:`map` runs a :class:`Job`'s episodes and yields ``(index, result)`` in any
order; :func:`mpl.jobs.evaluation.iter_episodes` puts them back in index order. Each episode depends
only on its index, so results do not depend on the executor or the number of workers.

A worker that dies takes the episodes it was running with it: they run again in a fresh worker,
up to ``max_restarts`` times each, then they are recorded as failed (:func:`_with_restarts`, the
one loop both executors use). Workers end with the process that started them, however it ended:
local workers watch their parent; a local Ray instance that a job started is reaped with it
(:mod:`mpl.jobs.reaper`).

Workers outlive a job: Hydra runs a sweep's jobs one after another in one process, and they all
use the same local worker processes, or the same Ray instance and actors, which rebuild their
plugins when the configuration changes.
"""

from __future__ import annotations

import atexit
import logging
import multiprocessing as mp
import os
import subprocess
import threading
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any, Protocol, cast

from omegaconf import DictConfig, OmegaConf

from mpl.core.checks import integer, number
from mpl.jobs.keys import digest

log = logging.getLogger(__name__)

Result = Any  # (EpisodeRecord, Episode | FailedEpisode), built by mpl.jobs.evaluation.run_safely
Work = Callable[[Any, DictConfig, int, int, bool], Result]
#: Exit status of a local worker whose parent died.
PARENT_DIED = 87


@dataclass(frozen=True)
class Job:
    """A job's episodes, as any executor runs them."""

    cfg: DictConfig
    components: Any  # the plugins, built in this process
    workers: int
    work: Work  # runs episode ``index``: (components, cfg, index, attempt, in_worker) -> Result
    build: Callable[[DictConfig], Any]  # builds the plugins in a worker
    on_death: Callable[[int], Result]  # the result of an episode that lost its worker too often
    inline: bool = True  # one worker may be this process (not where a fault kills workers)

    def plain_cfg(self) -> dict:
        return cast(dict, OmegaConf.to_container(self.cfg, resolve=True))

    @property
    def runs_here(self) -> bool:
        """Whether a local executor runs it in this process: one worker, where the job allows it."""
        return self.workers == 1 and self.inline


class _Backend(Protocol):
    """Workers that run one task each at a time, and report which tasks they lost by dying."""

    slots: int  # tasks to keep in flight

    def submit(self, index: int, attempt: int) -> Any: ...

    def wait(self, running: list[Any]) -> tuple[dict[Any, Result], list[Any]]:
        """Block until a task ends: the finished tasks' results, and the tasks whose worker died."""

    def drop(self) -> None:
        """Abandon the tasks in flight."""

    def release_idle(self) -> None:
        """No task waits to be handed out: let idle workers go if they hold resources that another
        job's replacement worker may be waiting for."""


def _with_restarts(backend: _Backend, indices: Sequence[int], max_restarts: int,
                   on_death: Callable[[int], Result]) -> Iterator[tuple[int, Result]]:
    """Episodes ``indices`` on ``backend``; one whose worker died runs again (``attempt`` + 1) up to
    ``max_restarts`` times, then ``on_death`` gives its result."""
    queue = deque((i, 0) for i in indices)
    running: dict[Any, tuple[int, int]] = {}
    try:
        while queue or running:
            while queue and len(running) < backend.slots:
                index, attempt = queue.popleft()
                running[backend.submit(index, attempt)] = (index, attempt)
            finished, lost = backend.wait(list(running))
            for handle, result in finished.items():
                yield running.pop(handle)[0], result
            for handle in lost:
                index, attempt = running.pop(handle)
                if attempt < max_restarts:
                    log.warning("episode %d lost its worker (attempt %d); running it again", index, attempt + 1)
                    queue.appendleft((index, attempt + 1))
                else:
                    log.error("episode %d lost its worker %d times; recorded as failed", index, attempt + 1)
                    yield index, on_death(index)
            if not queue:
                backend.release_idle()
    except BaseException:
        if running:  # Ctrl-C, an error downstream
            backend.drop()
        raise


def _inline(job: Job, indices: Sequence[int]) -> Iterator[tuple[int, Result]]:
    """Episodes one after another in this process: easiest to debug."""
    for index in indices:
        yield index, job.work(job.components, job.cfg, index, 0, False)


#: In a worker process: the digest of the configuration last seen, its plugins and config.
#: One at a time: a sweep's jobs come one after another.
_BUILT: tuple[str, Any, DictConfig] | None = None


def _prepare(key: str, cfg_dict: dict, build: Callable) -> tuple[Any, DictConfig]:
    """The plugins for this configuration and the configuration, built once per worker."""
    global _BUILT
    if _BUILT is None or _BUILT[0] != key:
        cfg = OmegaConf.create(cfg_dict)
        _BUILT = (key, build(cfg), cfg)
    return _BUILT[1], _BUILT[2]


def _warm(key: str, cfg_dict: dict, build: Callable) -> None:
    """A started worker's first task (:meth:`LocalExecutor.prestart`): build the plugins, return nothing."""
    _prepare(key, cfg_dict, build)


def _run_in_worker(key: str, cfg_dict: dict, build: Callable, work: Work, index: int, attempt: int) -> Result:
    """Build the plugins for this configuration once per worker, then run the episode."""
    components, cfg = _prepare(key, cfg_dict, build)
    return work(components, cfg, index, attempt, True)


def _exit_with_parent() -> None:
    """Worker initializer: end this worker as soon as the process that started it has died, however
    it died (a worker blocked on the task queue would otherwise wait for good). ``parent_process()``
    watches the parent's end of the pipe the worker was spawned through, which closes with it."""
    parent = mp.parent_process()
    if parent is not None:
        threading.Thread(target=_exit_when_gone, args=(parent,), name="mpl-exit-with-parent", daemon=True).start()


def _exit_when_gone(parent: Any) -> None:
    parent.join()
    os._exit(PARENT_DIED)


#: The worker processes, kept between the jobs of a sweep that Hydra runs in one process,
#: so each job does not pay again for starting workers and importing the simulators.
_POOL: tuple[int, ProcessPoolExecutor] | None = None


def _pool(workers: int, fresh: bool = False) -> ProcessPoolExecutor:
    global _POOL
    if _POOL is not None and (fresh or _POOL[0] != workers):
        _POOL[1].shutdown(wait=True, cancel_futures=True)
        _POOL = None
    if _POOL is None:
        pool = ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"), initializer=_exit_with_parent)
        _POOL = (workers, pool)
    return _POOL[1]


class _PoolBackend:
    """Tasks on the local worker pool; a worker that dies breaks the pool and every task in flight."""

    def __init__(self, job: Job) -> None:
        self.job, self.cfg_dict = job, job.plain_cfg()
        self.key, self.slots = digest(self.cfg_dict), 2 * job.workers
        self.pool = _pool(job.workers)

    def submit(self, index: int, attempt: int) -> Future:
        """The task's future; where a worker died since the last :meth:`wait`, one that already failed
        as the pool's others will, so that :meth:`wait` reports it lost with them."""
        try:
            return self.pool.submit(_run_in_worker, self.key, self.cfg_dict, self.job.build, self.job.work,
                                    index, attempt)
        except BrokenProcessPool as broken:
            future: Future = Future()
            future.set_exception(broken)
            return future

    def wait(self, running: list[Future]) -> tuple[dict[Future, Result], list[Future]]:
        done, _ = wait(running, return_when=FIRST_COMPLETED)
        finished, broken = {}, False
        for future in done:
            try:
                finished[future] = future.result()
            except BrokenProcessPool:
                broken = True
        if not broken:
            return finished, []
        self.pool = _pool(self.job.workers, fresh=True)
        return finished, [f for f in running if f not in finished]

    def drop(self) -> None:
        _pool(self.job.workers, fresh=True)

    def release_idle(self) -> None:
        pass  # the pool's workers are this machine's, kept for the next job


class LocalExecutor:
    """Local worker processes (spawned, kept for the next job; each builds its own plugins); with one
    worker, this process, where the job allows it (:attr:`Job.inline`)."""

    def __init__(self, max_restarts: int = 2) -> None:
        self.max_restarts = integer("executor.max_restarts", max_restarts, 0)

    def prestart(self, job: Job) -> None:
        """Start ``job``'s workers now and have each build its plugins: a job's own set-up (its MLflow
        run) then overlaps the workers' start (seconds: the simulators' imports), which its first
        episodes would otherwise wait for. Nothing for a job run in this process."""
        if not job.runs_here:
            cfg_dict = job.plain_cfg()
            pool = _pool(job.workers)
            for _ in range(job.workers):  # one task each, as they take them from the queue
                pool.submit(_warm, digest(cfg_dict), cfg_dict, job.build)

    def map(self, job: Job, indices: Sequence[int]) -> Iterator[tuple[int, Result]]:
        if job.runs_here:
            return _inline(job, indices)
        return _with_restarts(_PoolBackend(job), indices, self.max_restarts, job.on_death)

    def close(self) -> None:
        pass


class EpisodeActor:
    """A Ray actor that runs episodes of any job, building each job's plugins once, as a local
    worker does (:func:`_run_in_worker`)."""

    def run(self, key: str, cfg_dict: dict, build: Callable, work: Work, index: int, attempt: int) -> Result:
        return _run_in_worker(key, cfg_dict, build, work, index, attempt)

    def warm(self, key: str, cfg_dict: dict, build: Callable) -> None:
        _warm(key, cfg_dict, build)


@dataclass
class _RaySession:
    """The Ray instance this process connected to, and its idle episode actors, kept between the
    jobs of a sweep that Hydra runs in one process (as :data:`_POOL` keeps local workers): starting
    Ray and an actor (a Python process that imports the simulators) took seconds per job."""

    options: tuple  # (address, temp_dir) it was started with
    started: bool  # this process called ray.init (else it runs inside a Ray job of the Hydra Ray launcher)
    idle: list[Any] = field(default_factory=list)  # idle actors, each of num_cpus CPUs
    num_cpus: float | None = None
    reaper: subprocess.Popen | None = None

    def release(self) -> None:
        """Kill the idle actors, whose CPUs other actors (another job's, or of another size) may wait for."""
        import ray

        while self.idle:
            ray.kill(self.idle.pop())

    def close(self) -> None:
        import ray

        if self.started:
            ray.shutdown()
        if self.reaper:
            self.reaper.communicate()  # closes its stdin: the reaper ends whatever the shutdown left


_SESSION: _RaySession | None = None


def _end_session() -> None:
    global _SESSION
    if _SESSION is not None:
        session, _SESSION = _SESSION, None
        session.close()


atexit.register(_end_session)


def _session() -> _RaySession:
    """The session that :meth:`RayExecutor._connect` opened."""
    if _SESSION is None:
        raise RuntimeError("no Ray session: a RayExecutor connects before it runs episodes")
    return _SESSION


class _ActorBackend:
    """Tasks on Ray actors, one task at a time each; an actor that dies loses only its own task.
    Actors come from (and go back to) the session's idle ones, so a job's first episodes, and a
    replacement for a dead actor, take an idle actor before a new one is started."""

    def __init__(self, ray: Any, num_cpus: float, job: Job) -> None:
        self.ray, self.job, self.slots = ray, job, job.workers
        self.actor_cls = ray.remote(num_cpus=num_cpus)(EpisodeActor)
        cfg_dict = job.plain_cfg()
        self.key, self.cfg_ref = digest(cfg_dict), ray.put(cfg_dict)
        session = _session()
        if session.num_cpus != num_cpus:  # an earlier job's actors of another size would keep their CPUs
            session.release()
            session.num_cpus = num_cpus
        self.idle = session.idle
        while len(self.idle) > self.slots:  # an earlier job's, beyond what this one uses: free their CPUs
            ray.kill(self.idle.pop())
        self.busy: dict[Any, Any] = {}

    def submit(self, index: int, attempt: int) -> Any:
        actor = self.idle.pop() if self.idle else self.actor_cls.remote()
        ref = actor.run.remote(self.key, self.cfg_ref, self.job.build, self.job.work, index, attempt)
        self.busy[ref] = actor
        return ref

    def wait(self, running: list[Any]) -> tuple[dict[Any, Result], list[Any]]:
        [ref], _ = self.ray.wait(running, num_returns=1)
        actor = self.busy.pop(ref)
        try:
            result = self.ray.get(ref)
        except self.ray.exceptions.RayActorError:
            self.ray.kill(actor)
            return {}, [ref]
        except self.ray.exceptions.RayTaskError as err:
            self.idle.append(actor)
            raise err.as_instanceof_cause() from None
        self.idle.append(actor)
        return {ref: result}, []

    def drop(self) -> None:
        for actor in self.busy.values():
            self.ray.kill(actor)

    def release_idle(self) -> None:
        """Inside a Ray job the sweep's other jobs run beside this one on the same cluster, and a
        replacement actor of theirs may wait for the CPUs these hold; elsewhere they wait for the next job."""
        session = _session()
        if not session.started:
            session.release()


class RayExecutor:
    """Episodes as tasks on Ray actors (``num_cpus`` each), on a local Ray instance or a cluster.

    Inside a Ray job (the Hydra Ray launcher) it uses that job's cluster; otherwise it connects to
    ``address`` (``null`` starts a local instance in ``temp_dir``, reaped by :mod:`mpl.jobs.reaper`
    if this process dies). That instance and its idle actors serve every later job of this process
    (:class:`_RaySession`) and end with it; inside a Ray job, the actors end with the job.
    """

    def __init__(self, address: str | None = None, num_cpus: float = 1.0, temp_dir: str | None = None,
                 max_restarts: int = 2) -> None:
        self.num_cpus = number("executor.num_cpus", num_cpus, 0)  # CPUs per episode actor
        self.max_restarts = integer("executor.max_restarts", max_restarts, 0)
        self.address, self.temp_dir = address, temp_dir

    def _connect(self) -> Any:
        global _SESSION
        import ray

        options = (self.address, self.temp_dir)
        if _SESSION is not None and _SESSION.options != options:
            _end_session()
        if _SESSION is None:
            _SESSION = self._start(ray, options)
        return ray

    def _start(self, ray: Any, options: tuple) -> _RaySession:
        if ray.is_initialized():
            return _RaySession(options, started=False)
        kwargs: dict[str, Any] = {"address": self.address or "local", "include_dashboard": False, "log_to_driver": False}
        if self.temp_dir:
            kwargs["_temp_dir"] = self.temp_dir
        context = ray.init(**kwargs)
        session = _RaySession(options, started=True)
        if not self.address:
            from mpl.jobs import reaper

            session.reaper = reaper.start(context.address_info["session_dir"])
        return session

    def prestart(self, job: Job) -> None:
        """Connect, and start ``job``'s actors now, each building its plugins (as
        :meth:`LocalExecutor.prestart`): they start while the job sets up its run."""
        backend = _ActorBackend(self._connect(), self.num_cpus, job)
        while len(backend.idle) < backend.slots:
            actor = backend.actor_cls.remote()
            actor.warm.remote(backend.key, backend.cfg_ref, job.build)
            backend.idle.append(actor)

    def map(self, job: Job, indices: Sequence[int]) -> Iterator[tuple[int, Result]]:
        ray = self._connect()
        return _with_restarts(_ActorBackend(ray, self.num_cpus, job), indices, self.max_restarts, job.on_death)

    def close(self) -> None:
        if _SESSION is not None and not _SESSION.started:
            _SESSION.release()
