"""The RL baselines (+experiment=rl_baseline) at a tiny budget: training on the train split with its
curves in MLflow and a progress bar, evaluation on the test environments in the summary format of
every job, the trained policy reused at another error, and bad settings refused before anything is written."""

import csv
import json

import pytest
from mlflow import MlflowClient

from mpl.core.rng import environment_seed
from tests.conftest import run_py

TINY = ["+experiment=rl_baseline", "rl.algorithm=ppo", "rl.timesteps=128", "+rl.hyperparameters.ppo.n_steps=64",
        "+rl.hyperparameters.ppo.batch_size=32", "eval.n_envs=2", "eval.max_steps=40", "simulator=mujoco"]


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rl")
    proc, out, db = run_py(tmp, *TINY)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return tmp, proc, out, db


def test_trains_logs_curves_and_evaluates_on_the_test_split(trained):
    _, proc, out, db = trained
    assert "128/128" in proc.stdout + proc.stderr  # the progress bar
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "rl/ppo" and summary["split"] == "test" and summary["uncertainty"] == 0.10
    assert summary["n_episodes"] == 2 and summary["train_timesteps"] == 128 and summary["train_episodes"] >= 2
    assert set(summary["breakdown"]) == {"rl/ppo"} and 0 <= summary["success_rate"] <= 1
    rows = list(csv.DictReader((out / "episodes.csv").open()))
    assert [int(r["env_seed"]) for r in rows] == [environment_seed(3000, i) for i in range(2)]
    assert all(int(r["steps"]) <= 40 for r in rows)
    client = MlflowClient(f"sqlite:///{db}")
    run = client.search_runs([client.get_experiment_by_name("rl_baseline").experiment_id])[0]
    assert run.info.status == "FINISHED" and run.data.params["rl.algorithm"] == "ppo"
    curve = client.get_metric_history(run.info.run_id, "time/total_timesteps")
    assert [m.step for m in curve] == [64, 128]
    assert client.get_metric_history(run.info.run_id, "rollout/ep_rew_mean")
    assert run.data.metrics["success_rate"] == summary["success_rate"]
    assert (out / "training" / "progress.csv").read_text().count("\n") == 3  # a header and two rollouts


def test_the_trained_policy_is_reused_at_another_error(trained):
    tmp, _, out, _ = trained
    first = json.loads((out / "summary.json").read_text())
    proc, again, _ = run_py(tmp / "again", *TINY, f"cache.dir={tmp / 'cache'}", "task.uncertainty=0")
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((again / "summary.json").read_text())
    assert "loaded from the cache" in proc.stdout and summary["uncertainty"] == 0.0
    assert summary["policy"] == first["policy"] and summary["train_wall_time"] == first["train_wall_time"]


@pytest.mark.parametrize("override, message", [
    ("+rl.hyperparameters.ppo.bogus=1", "rl.hyperparameters.ppo: .*bogus"),
    ("rl.timesteps=0", "rl.timesteps must be an integer >= 1"),
    ("gym.max_delta=-1", "gym.max_delta must be a finite number > 0"),
])
def test_bad_settings_exit_2_and_write_nothing(tmp_path, override, message):
    import re

    proc, out, db = run_py(tmp_path, *TINY, override)
    assert proc.returncode == 2 and re.search(message, proc.stderr), proc.stderr[-2000:]
    assert not out.exists() and not db.exists()
