"""How an episode ended (mpl.method.execution.ending): each kind of failure told apart, and the
kind recorded per episode by a real run."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from conftest import SIMULATORS, compose_config, run_py

from mpl.core.rng import stream
from mpl.jobs.claims import endings_table
from mpl.jobs.components import build_components
from mpl.method.execution import ENDINGS, Episode, ending
from mpl.method.interfaces import UncertaintyAxis

STEPS = 60


def _episode(distances, grasps=None, openings=None, success=False, strikes=None) -> tuple[Episode, np.ndarray]:
    """An episode of ``len(distances)`` observations; actions of the arm's 7 targets and, with
    ``openings``, the hand's opening after them."""
    n = len(distances)
    actions = np.zeros((n - 1, 7)) if openings is None else np.column_stack([np.zeros((n - 1, 7)), openings])
    grasps = np.zeros(n, dtype=bool) if grasps is None else np.asarray(grasps, dtype=bool)
    strikes = np.zeros(n, dtype=bool) if strikes is None else np.asarray(strikes, dtype=bool)
    episode = Episode(success, n - 1, float(distances[-1]), [], np.zeros((n, 15)), actions=actions, grasps=grasps,
                      strikes=strikes)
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
    (lambda: _episode(np.linspace(1, 0.2, STEPS), strikes=np.arange(STEPS) == 20), "collision"),
    (lambda: _episode(np.linspace(1, 1.2, STEPS), strikes=np.arange(STEPS) > 40), "collision"),
    # a slip comes first: the arm may strike the object once the handle has left the fingers
    (lambda: _episode(np.linspace(1, 0.5, STEPS), grasps=np.arange(STEPS) < 30, openings=_closing(STEPS, 10),
                      strikes=np.arange(STEPS) > 30), "slip"),
    (lambda: _episode(np.linspace(1, 0, STEPS), success=True, strikes=np.ones(STEPS)), "success"),
    # a push (no hand in the actions) whose fingers touched the face apart for a while: no slip
    (lambda: _episode(np.r_[np.linspace(1, 0.4, 30), np.full(STEPS - 30, 0.4)], grasps=(np.arange(STEPS) > 5)
                      & (np.arange(STEPS) < 12)), "stalled"),
])
def test_each_ending_is_told_apart(case, expected):
    episode, distances = case()
    assert ending(episode, distances, arm=7) == expected


#: A configuration whose straight line from the home pose strikes the default door with panda_link6
#: (the planner's collision model: its first colliding pair), the hand clear of everything.
STRIKING = [1.199, -0.98, -1.003, -1.332, 0.294, 0.651, 0.785]


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_an_arm_link_on_the_object_is_a_strike_the_hand_on_it_is_not(simulator):
    components = build_components(compose_config(f"simulator={simulator}", "task.uncertainty=0"))
    sim = components.simulator
    sim.reset(0)
    obs = sim.observe()
    home = obs.joints.copy()
    assert not obs.struck
    struck = []
    for t in np.linspace(0, 1, 61)[1:]:
        sim.execute(home + t * (np.array(STRIKING) - home))
        struck.append(sim.observe().struck)
    assert not any(struck[:20]) and sum(struck) >= 5  # clear at first, then link 6 on the door
    sim.reset(0)  # a pushing plan's hand on the door is no strike
    policy = components.planner.make_policy(components.planner.plan(sim.estimate(), components.task.goal, stream(0)))
    obs = sim.observe()
    policy.enter(obs)
    for _ in range(80):
        sim.execute(policy.act(obs))
        obs = sim.observe()
        assert not obs.struck
        if components.task.goal.reached(obs):
            break
    assert components.task.goal.reached(obs)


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
    assert lines[2] == "| method | failed | slip | missed grasp | collision | away from the goal | stalled | timeout | error |"
    assert lines[4:6] == ["| A | 3 | 2 | 1 | 0 | 0 | 0 | 0 | 0 |", "| B | 2 | 0 | 0 | 0 | 0 | 1 | 0 | 1 |"]
