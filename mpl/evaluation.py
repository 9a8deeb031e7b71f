"""Run episodes of Algorithm 1 over a split's environments, in parallel worker processes."""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from pathlib import Path
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from mpl.components import Components, build_components
from mpl.ensemble import create_ensemble
from mpl.execution import Episode, run_episode
from mpl.recording import EpisodeRecorder
from mpl.rng import environment_seed, stream

SPLITS = ("train", "val", "test")


@dataclass
class EpisodeRecord:
    """One row of the per-episode table."""

    index: int
    env_seed: int
    success: bool
    steps: int
    distance_to_goal: float
    n_switches: int
    choices: str
    switch_steps: str
    planning_time: float
    wall_time: float
    recording: str = ""


def split_root(cfg: DictConfig, split: str) -> int:
    if split not in SPLITS:
        raise ValueError(f"eval.split must be one of {list(SPLITS)}, got {split!r}")
    roots = [int(cfg.seeds[s]) for s in SPLITS]
    if len(set(roots)) != len(roots):
        raise ValueError(f"seeds.train, seeds.val and seeds.test must differ, got {roots}")
    return int(cfg.seeds[split])


def run_one(components: Components, cfg: DictConfig, index: int) -> tuple[EpisodeRecord, Episode]:
    """Episode ``index`` of the configured split: fresh world, fresh ensemble, one run."""
    start = time.perf_counter()
    env_seed = environment_seed(split_root(cfg, cfg.eval.split), index)
    sim = components.simulator
    sim.reset(env_seed)
    ensemble = create_ensemble(
        components.planner,
        sim.estimate(),
        components.task.goal,
        size=int(cfg.ensemble.size),
        seed=(int(cfg.seed), env_seed, "ensemble"),
        max_hypotheses=int(cfg.ensemble.max_hypotheses),
    )
    planning_time = time.perf_counter() - start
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
        history_length=getattr(components.selector, "history", 1),
        observer=recorder,
    )
    recording = ""
    if recorder:
        recording = str(recorder.write(
            Path(cfg.record.dir) / f"episode_{index:04d}.rrd", episode, ensemble, components.task.goal,
            sim.control_dt, title=f"{cfg.name} {cfg.eval.split} episode {index}",
            predicts_progress=getattr(components.selector, "predicts_progress", False),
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
        planning_time=planning_time,
        wall_time=time.perf_counter() - start,
        recording=recording,
    )
    return record, episode


def recorded_episodes(cfg: DictConfig) -> list[int]:
    """``record.episodes`` once a job has resolved it; ``auto`` left unresolved records nothing."""
    episodes = cfg.record.episodes
    return [] if isinstance(episodes, str) or episodes is None else list(episodes)


def resolve_workers(workers: int | None, n_tasks: int) -> int:
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"eval.workers must be null (all cores) or an integer >= 1, got {workers!r}")
    return max(1, min(workers, n_tasks))


_WORKER: tuple[Components, DictConfig] | BaseException | None = None


def _init_worker(cfg_dict: dict) -> None:
    """Build the worker's plugins. A failure is kept and re-raised by the first task: an
    exception escaping a Pool initializer would make the pool respawn workers forever."""
    global _WORKER
    try:
        cfg = OmegaConf.create(cfg_dict)
        _WORKER = (build_components(cfg), cfg)
    except Exception as err:  # noqa: BLE001 - handed to the parent through the first task
        _WORKER = err


def _run_in_worker(index: int) -> tuple[EpisodeRecord, Episode]:
    if isinstance(_WORKER, BaseException):
        raise _WORKER
    assert _WORKER is not None
    return run_one(_WORKER[0], _WORKER[1], index)


def iter_episodes(
    cfg: DictConfig,
    indices: Sequence[int],
    workers: int | None = None,
    desc: str = "episodes",
    components: Components | None = None,
) -> Iterator[tuple[EpisodeRecord, Episode]]:
    """Episodes in index order. Each depends only on its index, so results do not depend on
    ``workers``; worker processes are spawned fresh and build their own plugins.

    ``components`` (built from ``cfg`` if not given) run the episodes when there is one worker;
    building them first also checks every plugin's settings before any work starts.
    """
    n = resolve_workers(workers if workers is not None else cfg.eval.workers, len(indices))
    components = components or build_components(cfg)
    bar = tqdm(total=len(indices), desc=desc, unit="ep", dynamic_ncols=True, leave=False)
    try:
        if n == 1:
            for index in indices:
                yield run_one(components, cfg, index)
                bar.update()
            return
        cfg_dict = OmegaConf.to_container(cfg, resolve=True)
        with mp.get_context("spawn").Pool(n, initializer=_init_worker, initargs=(cfg_dict,)) as pool:
            for item in pool.imap(_run_in_worker, indices):
                yield item
                bar.update()
    finally:
        bar.close()
