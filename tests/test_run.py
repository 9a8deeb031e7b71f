"""End to end through run.py: a short episode, determinism, and an outside plugin."""

import csv
import json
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
