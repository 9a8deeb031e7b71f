"""Run episodes of Algorithm 1 over a split's environments, in parallel and resumably."""

from __future__ import annotations

import dataclasses
import functools
import os
import sys
import time
import traceback
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig
from tqdm import tqdm

from mpl.core.rng import environment_seed, stream
from mpl.jobs.components import Components, build_components
from mpl.jobs.executors import Job
from mpl.jobs.faults import inject
from mpl.jobs.keys import provenance, value_digest
from mpl.jobs.schema import Split
from mpl.jobs.store import EpisodeStore, KeyConflict, episode_key
from mpl.method.ensemble import create_ensemble, save_plans
from mpl.method.execution import Episode, FailedEpisode, ending, run_episode
from mpl.method.interfaces import PlanOutcomes, PlanPolicy, Task
from mpl.records.recording import EpisodeRecorder
from mpl.records.summary import EpisodeRecord


def split_root(cfg: DictConfig, split: Split | str) -> int:
    """The root seed of ``split`` (the schema's :class:`Split` and ``Seeds`` check both)."""
    return int(cfg.seeds[Split(split)])


def recorded_episodes(cfg: DictConfig) -> list[int]:
    """``record.episodes`` once a job has resolved it; ``auto`` left unresolved records nothing."""
    episodes = cfg.record.episodes
    return [] if isinstance(episodes, str) or episodes is None else list(episodes)


def run_one(components: Components, cfg: DictConfig, index: int) -> tuple[EpisodeRecord, Episode]:
    """Episode ``index`` of the configured split: fresh world, the ensemble, one run."""
    start = time.perf_counter()
    env_seed = environment_seed(split_root(cfg, cfg.eval.split), index)
    sim = components.simulator
    sim.reset(env_seed)
    unreadable = _unreadable_plans(components)
    estimate, seed = sim.estimate(), (int(cfg.seed), env_seed, "ensemble")
    ensemble = create_ensemble(
        components.planner,
        estimate,
        components.task.goal,
        size=int(cfg.ensemble.size),
        seed=seed,
        max_hypotheses=int(cfg.ensemble.max_hypotheses),
        cache=components.plan_cache,
    )
    recorder = EpisodeRecorder(sim) if index in recorded_episodes(cfg) else None
    episode = run_episode(
        sim,
        ensemble,
        components.selector,
        components.switching,
        components.task.goal,
        max_steps=int(cfg.eval.max_steps),
        rng=stream(int(cfg.seed), env_seed, "select"),
        planner=components.planner,
        unstick_noise=float(cfg.ensemble.unstick_noise),
        observer=recorder,
        probe_every=int(cfg.collect.probe_every),
    )
    if components.plan_cache:  # the plans that ran, with what running them computed
        save_plans(components.plan_cache, estimate, seed, ensemble, sorted(set(episode.choices)))
    recording = ""
    if recorder:
        recording = str(recorder.write(
            Path(cfg.record.dir) / f"episode_{index:04d}.rrd", episode, ensemble, components.task,
            sim.control_dt, title=f"{cfg.name} {cfg.eval.split} episode {index}",
            predicts_progress=components.selector.predicts_progress,
        ))
    record = EpisodeRecord(
        index=index,
        env_seed=env_seed,
        success=episode.success,
        steps=episode.steps,
        distance_to_goal=episode.distance_to_goal,
        n_switches=len(episode.segments) - 1,
        choices=" ".join(map(str, episode.choices)),
        switch_steps=" ".join(map(str, episode.switch_steps)),
        planning_time=ensemble.planning_time,  # plans are made when first used, mostly in the episode
        wall_time=time.perf_counter() - start,
        recording=recording,
        any_plan_succeeds=components.selector.any_plan_succeeds if isinstance(components.selector, PlanOutcomes) else None,
        ending=episode_ending(episode, components.task),
        modes=" ".join(chosen_modes(episode, ensemble, components.planner.modes)),
    )
    episode.info["unreadable_plans"] = _unreadable_plans(components) - unreadable
    return record, episode


def chosen_modes(episode: Episode, ensemble: Sequence[PlanPolicy], modes: tuple[str, ...]) -> list[str]:
    """The contact mode of each plan ``episode`` chose (none for a planner of one mode)."""
    return [modes[int(np.argmax(ensemble[c].path.mode))] for c in episode.choices] if modes else []


def episode_ending(episode: Episode, task: Task) -> str:
    """How ``episode`` of ``task`` ended (:func:`mpl.method.execution.ending`)."""
    layout = task.observation_layout
    distances = np.array([task.goal.distance(layout.split(row)) for row in episode.observations])
    return ending(episode, distances, layout.joints)


def _unreadable_plans(components: Components) -> int:
    return components.plan_cache.unreadable if components.plan_cache else 0


def _holds_episode(cfg: DictConfig, index: int, value: object) -> bool:
    """A cached result is episode ``index``'s of this split: a record for that index and seed,
    and an Episode or a FailedEpisode."""
    if not (isinstance(value, tuple) and len(value) == 2 and isinstance(value[0], EpisodeRecord)):
        return False
    record, episode = value
    seed = environment_seed(split_root(cfg, cfg.eval.split), index)
    return record.index == index and record.env_seed == seed and isinstance(episode, (Episode, FailedEpisode))


def episode_identity(value: tuple[EpisodeRecord, Episode | FailedEpisode]) -> str:
    """What of a stored episode its key decides: all but its timings (planning and wall time) and
    the unreadable cache entries it met; so a recorded episode, run again, must reproduce it."""
    record, episode = value
    record = dataclasses.replace(record, planning_time=0.0, wall_time=0.0, recording="")
    if isinstance(episode, Episode):
        episode = dataclasses.replace(episode, info={k: v for k, v in episode.info.items() if k != "unreadable_plans"})
    return value_digest((record, episode))


def failed_record(cfg: DictConfig, task: Task, index: int, error: str) -> EpisodeRecord:
    """A failed episode: no success, the step limit used up, the object counted as untouched
    (``task.initial_distance`` from the goal)."""
    env_seed = environment_seed(split_root(cfg, cfg.eval.split), index)
    return EpisodeRecord(index, env_seed, False, int(cfg.eval.max_steps), float(task.initial_distance), 0, "", "", 0.0,
                         0.0, "", error, ending="error")


def run_safely(components: Components, cfg: DictConfig, index: int, attempt: int, in_worker: bool):
    """:func:`run_one` with the configured faults; an exception becomes a failed episode."""
    try:
        return run_one(inject(cfg, components, index, attempt, in_worker), cfg, index)
    except KeyConflict:
        raise  # a cache bug, not a bad episode: the job stops
    except Exception as err:  # noqa: BLE001 - one bad episode must not stop a sweep
        message = f"{type(err).__name__}: {err}"
        return failed_record(cfg, components.task, index, message), FailedEpisode(message, traceback.format_exc(limit=3))


def resolve_workers(workers: int | None, n_tasks: int) -> int:
    """``eval.workers`` (null: one per core; the schema checks it), at most one per task."""
    return max(1, min(workers if workers is not None else os.cpu_count() or 1, n_tasks))


def _job(cfg: DictConfig, n: int, components: Components) -> Job:
    died = "WorkerDied: the worker process died"
    on_death = lambda index: (failed_record(cfg, components.task, index, died), FailedEpisode(died, ""))  # noqa: E731
    return Job(cfg, components, n, run_safely, build_components, on_death, inline=not cfg.faults.crash)


def _episode_store(cfg: DictConfig, components: Components) -> EpisodeStore | None:
    """The job's finished episodes (``cache.episodes``), or None."""
    if not cfg.cache.episodes:
        return None
    valid = lambda index, value: _holds_episode(cfg, index, value)  # noqa: E731
    return EpisodeStore(Path(cfg.cache.dir), episode_key(cfg, components.selector.fingerprint, components.task.assets),
                        valid, episode_identity, functools.partial(provenance, cfg))


def prestart(cfg: DictConfig, components: Components) -> None:
    """Start the configured executor's workers now, building their plugins while the job sets up
    (its MLflow run): by its first episode they are ready. Not where the episode cache holds every
    episode to run (a finished job run again): no worker would run any, and starting them costs seconds."""
    store, recorded = _episode_store(cfg, components), set(recorded_episodes(cfg))
    if store and not any(i in recorded or not store.holds_episode(i) for i in range(int(cfg.eval.n_envs))):
        return
    n = resolve_workers(cfg.eval.workers, int(cfg.eval.n_envs))
    instantiate(cfg.executor).prestart(_job(cfg, n, components))


def iter_episodes(
    cfg: DictConfig,
    indices: Sequence[int],
    workers: int | None = None,
    desc: str = "episodes",
    components: Components | None = None,
) -> Iterator[tuple[EpisodeRecord, Episode | FailedEpisode]]:
    """Episodes in index order; a failed one comes with a :class:`FailedEpisode`.

    Episodes finished by an earlier run of the same configuration (``cache.episodes``) are
    reused, and every new one is stored as soon as it finishes, so an interrupted run resumes.
    A stored episode is this run's result, never its files: its recording is made only when this
    run's ``record.episodes`` names it (and then the episode is run, not read from the cache, and
    must reproduce the stored one: :class:`~mpl.jobs.store.KeyConflict` otherwise).
    Unreadable cache entries are recomputed and counted in one line at the end.
    ``components`` (built from ``cfg`` if not given) run the episodes when there is one worker;
    building them first also checks every plugin's settings before any work starts.
    """
    n = resolve_workers(workers if workers is not None else cfg.eval.workers, len(indices))
    components = components or build_components(cfg)
    store = _episode_store(cfg, components)
    recorded = set(recorded_episodes(cfg))
    results: dict[int, tuple] = {}
    if store:
        for index in indices:
            if index not in recorded and (hit := store.get_episode(index)) is not None:
                results[index] = hit
    todo = [i for i in indices if i not in results]
    bar = tqdm(total=len(indices), initial=len(results), desc=desc, unit="ep", dynamic_ncols=True, leave=False)
    executor = instantiate(cfg.executor) if todo else None
    pending = executor.map(_job(cfg, n, components), todo) if executor else iter(())
    unreadable_plans = 0
    try:
        for index in indices:
            while index not in results:
                done, result = next(pending)
                results[done] = result
                bar.update()
                if isinstance(result[1], Episode):
                    unreadable_plans += result[1].info.get("unreadable_plans", 0)
                if store and not result[0].error.startswith("WorkerDied"):
                    store.put_episode(done, (dataclasses.replace(result[0], recording=""), result[1]))
            yield results.pop(index)
    finally:
        bar.close()
        if executor:
            executor.close()
        _report_unreadable(cfg, store.unreadable if store else 0, unreadable_plans)


def _report_unreadable(cfg: DictConfig, episodes: int, plans: int) -> None:
    if episodes or plans:
        print(f"warning: {episodes + plans} unreadable cache entries under {cfg.cache.dir} were recomputed and "
              f"rewritten ({episodes} episodes, {plans} plans)", file=sys.stderr)
