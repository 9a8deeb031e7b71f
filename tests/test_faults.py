"""Failures inside episodes are recorded and do not stop the run; interrupted work resumes."""

import csv
import json
import os
import signal
import subprocess
import time
from concurrent.futures import wait

import numpy as np
import pytest
from mlflow import MlflowClient
from omegaconf import OmegaConf

from mpl.jobs import executors
from mpl.method.dataset import Dataset
from tests.conftest import run_command, run_py, stored_episodes


def rows(out):
    with (out / "episodes.csv").open() as f:
        return {int(r["index"]): r for r in csv.DictReader(f)}


@pytest.mark.slow
def test_episode_failures_are_recorded_and_a_dead_worker_is_replaced(tmp_path):
    proc, out, _ = run_py(tmp_path, "eval.n_envs=6", "ensemble.size=3", "eval.workers=2", "tracking.enabled=false",
                          "faults.exception=[1]", "faults.nan=[2]", "faults.ik=[3]", "faults.crash=[0,4]")
    assert proc.returncode == 0, proc.stderr
    table = rows(out)
    assert table[1]["error"].startswith("InjectedFault")
    assert table[2]["error"].startswith("SimulationError") and "non-finite" in table[2]["error"]
    assert table[3]["error"].startswith("PlanningError")
    for index in (1, 2, 3):
        assert table[index]["success"] == "False"
    # The crashed workers' episodes ran again in fresh workers, and finished like undisturbed ones.
    clean, clean_out, _ = run_py(tmp_path / "clean", "eval.n_envs=6", "ensemble.size=3", "eval.workers=2",
                                 "tracking.enabled=false")
    assert clean.returncode == 0, clean.stderr
    for index in (0, 4, 5):
        assert table[index]["error"] == ""
        assert {k: v for k, v in table[index].items() if k not in ("planning_time", "wall_time", "recording")} == \
               {k: v for k, v in rows(clean_out)[index].items() if k not in ("planning_time", "wall_time", "recording")}
    assert json.loads((out / "summary.json").read_text())["n_errors"] == 3


def _index_and_attempt(components, cfg, index, attempt, in_worker):
    return index, attempt


def _no_plugins(cfg):
    return None


def test_a_worker_that_dies_between_waits_loses_the_tasks_handed_out_after_it(monkeypatch):
    """A worker can die after one wait returned and before the next tasks are handed out: they
    are lost with the pool's others and run again, not an error that ends the job."""
    monkeypatch.setattr(executors, "_POOL", None)
    job = executors.Job(OmegaConf.create({}), None, 1, _index_and_attempt, _no_plugins, on_death=lambda i: None,
                        inline=False)
    backend = executors._PoolBackend(job)
    try:
        wait([backend.pool.submit(os._exit, 3)])  # the pool is broken now
        results = dict(executors._with_restarts(backend, [0, 1], 2, job.on_death))
        assert results == {0: (0, 1), 1: (1, 1)}
    finally:
        executors._POOL[1].shutdown(wait=True)


def collect_args(n=10):
    return ("+experiment=collect", f"eval.n_envs={n}", "ensemble.size=3", "eval.workers=1", "name=resume")


@pytest.mark.slow
def test_killed_collection_resumes_to_the_same_dataset(tmp_path):
    cmd, out, db = run_command(tmp_path / "killed", *collect_args())
    cache = tmp_path / "killed" / "cache"
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while stored_episodes(cache) < 4 and time.time() < deadline and proc.poll() is None:
        time.sleep(0.2)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done_before = stored_episodes(cache)
    assert 4 <= done_before < 10 and not (out / "dataset.npz").exists()
    # The same command again: finished episodes are reused, the rest are run.
    resumed = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    fresh, fresh_out, _ = run_py(tmp_path / "fresh", *collect_args())
    assert fresh.returncode == 0, fresh.stderr
    a, b = Dataset.load(out / "dataset.npz"), Dataset.load(fresh_out / "dataset.npz")
    assert a.digest() == b.digest() and len(a) == len(b)
    for name in a.arrays:
        assert np.array_equal(a.arrays[name], b.arrays[name])
    client = MlflowClient(f"sqlite:///{db}")
    runs = client.search_runs([client.get_experiment_by_name("resume").experiment_id])
    assert [r.info.status for r in runs] == ["FINISHED"]  # the killed run was reopened, not duplicated
    assert runs[0].data.tags["mpl.resumed"] == "1"
