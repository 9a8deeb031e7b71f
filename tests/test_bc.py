"""Behaviour cloning (+experiment=bc_baseline) at a tiny size: the recorded actions replay their
episode, the demonstrations are the collection's successful episodes as the environment's actions,
and the job trains, evaluates on the test split, logs and summarises like the other baselines."""

import csv
import json

import numpy as np
import pytest
from mlflow import MlflowClient

from mpl.core.rng import environment_seed
from mpl.gym.bc import demonstrations
from mpl.gym.env import JointActions
from mpl.jobs.collection import collect
from mpl.jobs.components import build_components
from mpl.jobs.evaluation import run_one
from mpl.jobs.schema import ActionMode
from tests.conftest import compose_config, run_py

TINY = ["+experiment=bc_baseline", "bc.episodes=6", "bc.epochs=5", "eval.n_envs=2", "eval.max_steps=60", "simulator=mujoco"]


def test_an_episodes_actions_replay_it():
    cfg = compose_config("simulator=mujoco", "eval.n_envs=1", "cache.episodes=false", "cache.plans=false")
    components = build_components(cfg)
    _, episode = run_one(components, cfg, 0)
    assert episode.actions.shape == (episode.steps, 7)
    sim = components.simulator
    sim.reset(environment_seed(cfg.seeds.test, 0))
    replayed = [sim.observe().vector()]
    for action in episode.actions:
        sim.execute(action)
        replayed.append(sim.observe().vector())
    assert np.array_equal(np.array(replayed), episode.observations)


@pytest.mark.parametrize("mode", list(ActionMode))
def test_actions_invert_targets_within_reach_and_clip_beyond(mode):
    lower, upper = -np.ones(7), np.ones(7)
    mapping = JointActions(mode, lower, upper, max_delta=0.1)
    joints = np.linspace(-0.5, 0.5, 7)
    action = np.linspace(-0.9, 0.9, 7)
    assert np.allclose(mapping.actions(mapping.targets(action, joints), joints), action)
    far = joints + 5.0
    assert np.all(np.abs(mapping.actions(far, joints)) <= 1.0)


def test_demonstrations_are_the_collections_successful_steps():
    cfg = compose_config(*TINY[:2], "simulator=mujoco", "eval.workers=1")
    obs, actions, episodes = demonstrations(cfg)
    collected = compose_config("+experiment=collect", "simulator=mujoco", "eval.n_envs=6", "eval.workers=1")
    _, records = collect(collected)
    successful = [r for r in records if r.success]
    assert sorted(set(episodes)) == [r.index for r in successful]
    assert len(obs) == len(actions) == sum(r.steps for r in successful)
    assert np.all(np.abs(actions) <= 1.0) and obs.shape[1] == 15


@pytest.mark.slow
def test_the_job_trains_evaluates_and_logs(tmp_path):
    proc, out, db = run_py(tmp_path, *TINY)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "train BC" in proc.stderr + proc.stdout  # the progress bar
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "BC" and summary["split"] == "test" and summary["n_episodes"] == 2
    assert summary["train_episodes"] >= 2 and summary["train_timesteps"] > 0
    rows = list(csv.DictReader((out / "episodes.csv").open()))
    assert [int(r["env_seed"]) for r in rows] == [environment_seed(3000, i) for i in range(2)]
    client = MlflowClient(f"sqlite:///{db}")
    run = client.search_runs([client.get_experiment_by_name("bc_baseline").experiment_id])[0]
    assert run.info.status == "FINISHED" and run.data.params["bc.episodes"] == "6"
    assert len(client.get_metric_history(run.info.run_id, "bc_val_loss")) >= 1


def test_bad_bc_settings_are_one_error_before_anything_is_written(tmp_path):
    proc, out, _ = run_py(tmp_path, *TINY, "bc.val_fraction=1.5")
    assert proc.returncode == 2 and not out.exists()
    assert "bc.val_fraction" in proc.stderr
