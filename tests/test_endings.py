"""How an episode ended (mpl.method.execution.ending): each kind of failure told apart, and the
kind recorded per episode by a real run."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from conftest import run_py

from mpl.jobs.claims import endings_table
from mpl.method.execution import ENDINGS, Episode, ending
from mpl.method.interfaces import UncertaintyAxis

STEPS = 60


def _episode(distances, grasps=None, openings=None, success=False) -> tuple[Episode, np.ndarray]:
    """An episode of ``len(distances)`` observations; actions of the arm's 7 targets and, with
    ``openings``, the hand's opening after them."""
    n = len(distances)
    actions = np.zeros((n - 1, 7)) if openings is None else np.column_stack([np.zeros((n - 1, 7)), openings])
    grasps = np.zeros(n, dtype=bool) if grasps is None else np.asarray(grasps, dtype=bool)
    episode = Episode(success, n - 1, float(distances[-1]), [], np.zeros((n, 15)), actions=actions, grasps=grasps)
    return episode, np.asarray(distances, dtype=float)


def _closing(n: int, at: int) -> np.ndarray:
    return np.where(np.arange(n - 1) < at, 0.04, 0.0)


@pytest.mark.parametrize("case,expected", [
    (lambda: _episode(np.linspace(1, 0, STEPS), success=True), "success"),
    (lambda: _episode(np.linspace(1, 0.5, STEPS), grasps=np.arange(STEPS) < 30, openings=_closing(STEPS, 10)), "slip"),
    (lambda: _episode(np.ones(STEPS), openings=_closing(STEPS, 10)), "missed grasp"),
    (lambda: _episode(np.linspace(1, 1.2, STEPS)), "away from the goal"),
    (lambda: _episode(np.r_[np.linspace(1, 0.4, 30), np.full(STEPS - 30, 0.4)]), "stalled"),
    (lambda: _episode(np.linspace(1, 0.2, STEPS)), "timeout"),
    # held to the end but short of the goal: not a slip; a hand that closed from the start is no missed grasp
    (lambda: _episode(np.linspace(1, 0.4, STEPS), grasps=np.arange(STEPS) > 10, openings=_closing(STEPS, 10)), "timeout"),
    (lambda: _episode(np.ones(STEPS), openings=np.zeros(STEPS - 1)), "stalled"),
])
def test_each_ending_is_told_apart(case, expected):
    episode, distances = case()
    assert ending(episode, distances, arm=7) == expected


def test_a_run_records_how_each_episode_ended(tmp_path):
    proc, out, _ = run_py(tmp_path, "skill=drawer_open", "eval.n_envs=3", "task.uncertainty=0.1", "tracking.enabled=false")
    assert proc.returncode == 0, proc.stderr[-2000:]
    with (out / "episodes.csv").open(newline="") as f:
        endings = [row["ending"] for row in csv.DictReader(f)]
    assert len(endings) == 3 and set(endings) <= {"success", *ENDINGS}


def test_the_report_counts_each_methods_endings(tmp_path):
    rows = []
    for method, endings in (("A", ["success", "slip", "slip", "missed grasp"]), ("B", ["stalled", "success", "success", "error"])):
        path = tmp_path / f"{method}.csv"
        path.write_text("index,ending\n" + "".join(f"{i},{e}\n" for i, e in enumerate(endings)))
        rows.append({"method": method, "uncertainty": 0.1, "episodes": str(path)})
    lines = endings_table(rows, 0.1, UncertaintyAxis("error", "u", "cm", 100))
    assert lines[0] == "How the failed episodes ended at ±10 cm (of each method's 4):"
    assert lines[2] == "| method | failed | slip | missed grasp | away from the goal | stalled | timeout | error |"
    assert lines[4:6] == ["| A | 3 | 2 | 1 | 0 | 0 | 0 | 0 |", "| B | 2 | 0 | 0 | 0 | 1 | 0 | 1 |"]
