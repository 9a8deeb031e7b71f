"""Bad input: one clear error naming the key and what is allowed, a non-zero exit, nothing written."""

import pytest

from tests.conftest import run_py

# (override(s), text the error must contain)
BAD_INPUTS = [
    (["selector=nope"], "Available options in 'selector'"),
    (["simulator=nope"], "Available options in 'simulator'"),
    (["task.uncertainty=-0.1"], "task.uncertainty must be a number >= 0"),
    (["ensemble.size=0"], "ensemble.size must be an integer >= 1"),
    (["ensemble.size=abc"], "full_key: ensemble.size"),
    (["eval.n_envs=1.5"], "full_key: eval.n_envs"),
    (["eval.max_steps=0"], "eval.max_steps must be an integer >= 1"),
    (["eval.split=holdout"], "eval.split must be one of ['train', 'val', 'test']"),
    (["eval.workers=0"], "eval.workers must be an integer >= 1 or null"),
    (["executor=slurm"], "Could not find 'executor/slurm'"),
    (["job=nope"], "job must be one of"),
    (["seeds.val=1000"], "seeds.train, seeds.val and seeds.test must differ"),
    (["switching.window=0"], "switching.window must be an integer >= 1"),
    (["record.episodes=[-1]"], "record.episodes must be 'auto' or a list of episode indices >= 0"),
    (["sweep_plot=pie"], "sweep_plot must be one of ['methods', 'uncertainty', 'yaw_uncertainty', 'width_uncertainty']"),
    (["planner.velocity_scale=2"], "planner.velocity_scale and acceleration_scale must be in (0, 1]"),
    (["task.success_threshold=-1"], "task.success_threshold must be in (0, initial_door_angle"),
    (["method=learned_f1", "models.f1=/no/such/model.pt"], "selector.model: no model file at /no/such/model.pt"),
    (["+experiment=train", "train.dataset=/no/such/dataset.npz"], "dataset file not found: /no/such/dataset.npz"),
    (["hydra.run.dir=/proc/mpl-out"], "hydra.run.dir: cannot write to /proc/mpl-out"),
    (["cache.dir=/proc/mpl-cache"], "cache.dir: cannot write to /proc/mpl-cache"),
    (["executor=ray", "executor.num_cpus=-1"], "executor.num_cpus must be a number >= 0"),
    (["executor.max_restarts=-1"], "executor.max_restarts must be an integer >= 0"),
]


@pytest.mark.parametrize("overrides,message", BAD_INPUTS, ids=[" ".join(o) for o, _ in BAD_INPUTS])
def test_bad_input_is_rejected_before_anything_is_written(tmp_path, overrides, message):
    proc, out, db = run_py(tmp_path, "eval.n_envs=1", *overrides)
    assert proc.returncode != 0
    assert message in proc.stderr, proc.stderr
    assert not out.exists() and not db.exists() and not (tmp_path / "cache").exists()
    assert "Traceback" not in proc.stderr


def test_there_are_at_least_fifteen_bad_inputs():
    assert len(BAD_INPUTS) >= 15


def test_bad_sweep_point_fails_without_leaving_its_folder(tmp_path):
    proc, sweep, _ = run_py(tmp_path, "eval.n_envs=1", "tracking.enabled=false", "ensemble.size=0", multirun=True)
    assert proc.returncode != 0 and "ensemble.size must be an integer >= 1" in proc.stderr
    assert not (sweep / "0").exists()
