"""Evaluation over environments: workers, seeds and splits."""

import subprocess
import sys
from dataclasses import asdict

import pytest

from mpl.core.rng import environment_seed
from mpl.jobs.evaluation import iter_episodes, split_root
from tests.conftest import ROOT, compose_config


def strip_timing(record):
    row = asdict(record)
    row.pop("planning_time")
    row.pop("wall_time")
    return row


def test_results_do_not_depend_on_the_number_of_workers():
    cfg = compose_config("ensemble.size=3", "eval.n_envs=4")
    one = [strip_timing(r) for r, _ in iter_episodes(cfg, range(4), workers=1)]
    two = [strip_timing(r) for r, _ in iter_episodes(cfg, range(4), workers=2)]
    assert one == two
    assert len({r["env_seed"] for r in one}) == 4


def test_splits_are_disjoint_and_named():
    cfg = compose_config()
    seeds = {split: {environment_seed(split_root(cfg, split), i) for i in range(1000)} for split in ("train", "val", "test")}
    assert not (seeds["train"] & seeds["val"]) and not (seeds["train"] & seeds["test"]) and not (seeds["val"] & seeds["test"])
    with pytest.raises(ValueError, match="not a valid Split"):
        split_root(cfg, "holdout")


def test_a_spawned_worker_imports_no_plotting_library():
    """A worker spawned by ``python run.py`` first runs ``run.py`` as ``__mp_main__``, importing the
    job's modules; pyplot (0.3-0.6 s of CPU) waits for the first figure, which workers never draw."""
    code = ("import runpy, sys; runpy.run_path('run.py', run_name='__mp_main__'); "
            "print(sorted(m for m in sys.modules if m.startswith('matplotlib')))")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120, check=True)
    assert done.stdout.strip() == "[]"


def _built_here() -> tuple[int, str | None]:
    """In a worker: its process id and the key of the configuration whose plugins it holds."""
    import os
    import time

    from mpl.jobs import executors

    time.sleep(0.5)  # so that two of these run in two workers at once
    return os.getpid(), None if executors._BUILT is None else executors._BUILT[0]


def test_prestarted_workers_hold_the_job_plugins_before_its_first_episode(components):
    from mpl.jobs import executors
    from mpl.jobs.evaluation import _job, prestart
    from mpl.jobs.keys import digest

    cfg = compose_config("ensemble.size=2", "eval.n_envs=4", "eval.workers=2")
    prestart(cfg, components)
    pool = executors._pool(2)
    found = [f.result(timeout=120) for f in [pool.submit(_built_here) for _ in range(2)]]
    assert len({pid for pid, _ in found}) == 2
    assert {key for _, key in found} == {digest(_job(cfg, 2, components).plain_cfg())}


@pytest.mark.parametrize("recorded", [[], [1]])
def test_prestart_starts_no_worker_where_the_cache_holds_every_episode_to_run(components, tmp_path, monkeypatch, recorded):
    """A finished job run again needs no worker; one more episode, or one to record (recordings are
    never read from the cache), does."""
    from mpl.jobs import executors
    from mpl.jobs.evaluation import prestart

    cfg = compose_config("ensemble.size=2", "eval.n_envs=2", "eval.workers=2", f"cache.dir={tmp_path}", "record.episodes=[]")
    list(iter_episodes(cfg, range(2), workers=1, components=components))  # into the cache, in this process
    monkeypatch.setattr(executors, "_POOL", None)  # this test's pools only (the earlier one is restored after it)
    cfg.record.episodes = recorded
    prestart(cfg, components)
    assert (executors._POOL is not None) == bool(recorded)
    cfg.eval.n_envs, cfg.record.episodes = 3, []
    prestart(cfg, components)
    assert executors._POOL is not None
    executors._POOL[1].shutdown(cancel_futures=True)
