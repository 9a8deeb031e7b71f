"""End to end through run.py: a short episode, determinism, and an outside plugin."""

import csv
import json
import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT, run_py

TIMING_COLUMNS = {"planning_time", "wall_time", "recording"}  # timings, and paths that name the output dir


def episodes(out):
    with (out / "episodes.csv").open() as f:
        return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in csv.DictReader(f)]


def test_short_episode_through_run_py(tmp_path):
    proc, out, _ = run_py(tmp_path, "eval.n_envs=2", "ensemble.size=2", "eval.workers=1")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    for key in ("n_episodes", "success_rate", "success_std", "mean_steps", "std_steps",
                "mean_distance_to_goal", "std_distance_to_goal"):
        assert key in summary
    assert summary["n_episodes"] == 2
    assert "multi/progress/random" in summary["breakdown"]
    assert 0 <= summary["mean_distance_to_goal"] <= 1.6
    assert "success" in proc.stdout and "multi/progress/random" in proc.stdout
    assert len(episodes(out)) == 2
    assert not list(out.glob("*.log")), "no empty log files in the output folder"


def test_help_says_how_to_start_and_lists_the_experiments():

    proc = subprocess.run([sys.executable, str(ROOT / "run.py"), "--help"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "+experiment=paper" in proc.stdout and "python -m mpl.records.ui" in proc.stdout
    experiments = sorted(p.stem for p in (ROOT / "conf" / "experiment").glob("*.yaml"))
    assert f"experiment: {', '.join(experiments)}" in proc.stdout
    assert "powered by Hydra" not in proc.stdout


@pytest.mark.slow
def test_same_command_twice_gives_identical_episodes(tmp_path):
    args = ("eval.n_envs=3", "ensemble.size=3", "eval.workers=2", "task.uncertainty=0.1")
    first, out1, _ = run_py(tmp_path / "a", *args)  # separate caches: both really run
    second, out2, _ = run_py(tmp_path / "b", *args)
    assert first.returncode == 0 and second.returncode == 0, first.stderr + second.stderr
    assert episodes(out1) == episodes(out2)


def test_outside_plugin_is_picked_up_from_the_search_path(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT / "tests" / "plugin_example")}
    proc, out, _ = run_py(
        tmp_path, "hydra.searchpath=[pkg://mpl_example_plugin.conf]", "selector=first_plan",
        "eval.n_envs=1", "ensemble.size=3", "eval.workers=1", env=env,
    )
    assert proc.returncode == 0, proc.stderr
    rows = episodes(out)
    assert set(rows[0]["choices"].split()) == {"0"}
    assert "multi/progress/first_plan" in json.loads((out / "summary.json").read_text())["breakdown"]


def test_a_skill_from_an_outside_package_runs_an_ablation(tmp_path):
    """Task, planner and skill preset from another package's config folder: no change to mpl/ or the worlds."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "tests" / "plugin_example")}
    proc, sweep, _ = run_py(
        tmp_path, "hydra.searchpath=[pkg://mpl_example_plugin.conf]", "skill=short_drawer_close", "+experiment=ablation",
        "eval.n_envs=2", "eval.max_steps=60", "tracking.enabled=false", multirun=True, env=env,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = json.loads((sweep / "sweep_summary.json").read_text())["rows"]
    assert len(rows) == 4 and all(r["n_episodes"] == 2 for r in rows)
    job = (sweep / "0" / ".hydra" / "config.yaml").read_text()
    assert "plugins.drawer.DrawerCloseTask" in job and "initial_opening: 0.2" in job and "push_past: 0.012" in job
    assert all(r["mean_distance_to_goal"] <= 0.2 + 1e-6 for r in rows)


@pytest.mark.parametrize("override,needle", [
    ("selector=nope", "Available options in 'selector'"),
    ("job=nope", "Available options in 'job'"),
    ("eval.workers=0", "eval.workers must be"),
])
def test_bad_input_fails_with_a_clear_error(tmp_path, override, needle):
    proc, out, _ = run_py(tmp_path, override, "eval.n_envs=1")
    assert proc.returncode != 0
    assert needle in proc.stderr
    assert not (out / "summary.json").exists()
