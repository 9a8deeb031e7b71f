"""Switching rules and the execution loop (Algorithm 1, lines 8-20)."""

from dataclasses import dataclass

import numpy as np
import pytest

from mpl.core.rng import stream
from mpl.method.ensemble import create_ensemble
from mpl.method.execution import run_episode
from mpl.method.interfaces import Goal, Observation
from plugins.selectors import RandomSelector
from plugins.switching import FixedInterval, ProgressRule

GOAL = Goal(np.zeros(1), 0.05)


@dataclass
class Phase:
    """Only what a switching rule reads from a plan: how far along it the robot is."""

    phase: float = 0.0


def obs(door: float) -> Observation:
    return Observation(np.r_[0, 0, 0, 1, 0, 0, 0.0], np.zeros(7), np.array([door]))


def steps_until_switch(rule, doors, phases, policy=None):
    policy = policy or Phase()
    rule.reset(obs(doors[0]), policy, GOAL)
    for t, (door, phase) in enumerate(zip(doors[1:], phases[1:]), start=1):
        policy.phase = phase
        if not rule.progress(obs(door), policy, GOAL):
            return t
    return None


def test_fixed_switches_exactly_every_interval():
    rule = FixedInterval(interval=7)
    n = 30
    assert steps_until_switch(rule, [1.0] * n, np.linspace(0, 1, n)) == 7
    assert steps_until_switch(rule, np.linspace(1.5, 0.1, n), [0.0] * n) == 7


def test_progress_switches_after_k_stalled_steps():
    rule = ProgressRule(window=5, min_object_progress=0.01, min_phase_progress=0.02)
    n = 40
    # The robot moves along its plan for 10 steps, then nothing moves any more.
    phases = np.r_[np.linspace(0, 0.5, 11), np.full(n - 11, 0.5)]
    assert steps_until_switch(rule, [1.5] * n, phases) == 15


def test_progress_keeps_the_plan_while_the_door_closes():
    rule = ProgressRule(window=5)
    n = 60
    assert steps_until_switch(rule, np.linspace(1.5, 0.0, n), [0.3] * n) is None


def test_progress_keeps_the_plan_while_the_robot_advances():
    rule = ProgressRule(window=5)
    n = 60
    assert steps_until_switch(rule, [1.5] * n, np.linspace(0, 1, n)) is None


def test_slow_progress_below_threshold_switches():
    rule = ProgressRule(window=10, min_object_progress=0.05, min_phase_progress=0.5)
    n = 40
    assert steps_until_switch(rule, np.linspace(1.5, 1.45, n), np.linspace(0, 0.1, n)) == 10


@pytest.mark.parametrize("bad", [{"window": 0}, {"window": 2.5}, {"min_phase_progress": -1}])
def test_progress_rule_rejects_bad_settings(bad):
    with pytest.raises(ValueError, match="switching"):
        ProgressRule(**bad)


def test_fixed_rule_rejects_bad_interval():
    with pytest.raises(ValueError, match="switching.interval"):
        FixedInterval(interval=0)


def _episode(components, index, rule, size=3, max_steps=200, unstick_noise=0.0):
    sim = components.simulator
    sim.reset(index)
    ensemble = create_ensemble(components.planner, sim.estimate(), components.task.goal, size, (0, index))
    return run_episode(sim, ensemble, RandomSelector(), rule, components.task.goal, max_steps,
                       stream(0, index, "select"), planner=components.planner, unstick_noise=unstick_noise)


def test_fixed_rule_in_an_episode_reselects_every_n_steps(components):
    episode = _episode(components, 7, FixedInterval(interval=6))
    starts = episode.switch_steps
    assert starts == list(range(0, episode.steps, 6))
    assert all(s.end - s.start == 6 for s in episode.segments[:-1])


def test_episode_stops_at_max_steps(components):
    episode = _episode(components, 7, ProgressRule(), max_steps=15)
    assert episode.steps == 15 and not episode.success
    assert len(episode.observations) == 16


def test_episode_stops_at_success(exact_components):
    components = exact_components
    episode = _episode(components, 7, ProgressRule())
    doors = episode.observations[:, -1]
    assert episode.success and episode.steps < 200
    assert doors[-1] <= components.task.success_threshold < doors[:-1].min()
    assert episode.distance_to_goal == pytest.approx(doors[-1])
    # Each segment's label is the distance to goal it covered.
    covered = sum(s.progress for s in episode.segments)
    assert covered == pytest.approx(doors[0] - doors[-1])


def test_single_plan_is_perturbed_on_reselection_with_unstick_noise(components):
    """A rule that always switches: with noise the single plan is replaced, without it kept."""
    rule = ProgressRule(window=3, min_object_progress=10.0, min_phase_progress=10.0)
    noisy = _episode(components, 4, rule, size=1, max_steps=30, unstick_noise=0.1)
    plain = _episode(components, 4, rule, size=1, max_steps=30)
    for episode in (noisy, plain):
        assert episode.switch_steps == list(range(0, episode.steps, 3))
    assert set(noisy.choices) == {0}
    assert np.allclose(noisy.observations[:4], plain.observations[:4])
    steps = min(noisy.steps, plain.steps) + 1
    assert not np.allclose(noisy.observations[:steps], plain.observations[:steps], atol=1e-3)


def test_each_switching_option_sets_the_single_plan_noise():
    """The paper: a single plan gets +-10 cm of unstick noise under the progress rule, none under fixed."""
    from tests.conftest import compose_config

    assert compose_config("switching=progress").ensemble.unstick_noise == 0.10
    assert compose_config("switching=fixed").ensemble.unstick_noise == 0.0
    assert compose_config("switching=fixed", "ensemble.unstick_noise=0.05").ensemble.unstick_noise == 0.05
    assert "unstick_noise" not in compose_config("switching=progress").switching


def test_plans_are_made_when_first_used_and_are_those_made_all_at_once(components, monkeypatch):
    """Random selection never looks at the plans it does not choose: they are not made. The plans
    that are made are the ones a list of the whole ensemble holds, and so is the episode."""
    planner = type(components.planner)
    made = []
    make_policy = planner.make_policy
    monkeypatch.setattr(planner, "make_policy", lambda self, path: made.append(path) or make_policy(self, path))
    lazy = _episode(components, 7, ProgressRule(), size=10)
    assert 0 < len(made) == len(set(lazy.choices)) < 10
    sim = components.simulator
    sim.reset(7)
    every = list(create_ensemble(components.planner, sim.estimate(), components.task.goal, 10, (0, 7)))
    eager = run_episode(sim, every, RandomSelector(), ProgressRule(), components.task.goal, 200,
                        stream(0, 7, "select"), planner=components.planner)
    assert eager.choices == lazy.choices
    np.testing.assert_array_equal(eager.observations, lazy.observations)


def test_an_ensemble_counts_the_plans_it_has_made_and_the_time(components):
    sim = components.simulator
    sim.reset(3)
    ensemble = create_ensemble(components.planner, sim.estimate(), components.task.goal, 4, (0, 3))
    assert len(ensemble) == 4 and ensemble.planning_time == 0.0
    first = ensemble[-1]
    assert ensemble[3] is first and ensemble.planning_time > 0
    assert ensemble[2:] == [ensemble[2], first]
    with pytest.raises(IndexError):
        ensemble[4]
