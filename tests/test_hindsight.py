"""selector=hindsight: the ceiling that rolls every plan forward in a scratch copy of the true world."""

import numpy as np
import pytest
from hydra.utils import instantiate

from mpl.core.checks import ConfigError
from mpl.core.rng import environment_seed, stream
from mpl.jobs.components import build_components
from mpl.jobs.evaluation import run_one
from mpl.method.ensemble import create_ensemble
from mpl.method.execution import run_episode
from mpl.records.summary import summarize
from plugins.selectors import HindsightSelector, RandomSelector
from tests.conftest import CONF, SIMULATORS, compose_config

VAL = 2000
SKILLS = sorted(f.stem for f in (CONF / "skill").glob("*.yaml"))


def _setup(simulator: str, *overrides: str):
    cfg = compose_config(f"simulator={simulator}", "method=hindsight", "task.uncertainty=0.1", *overrides)
    components = build_components(cfg)
    return cfg, components, components.selector.rollouts


def _ensemble(components, seed: int, size: int):
    sim = components.simulator
    sim.reset(seed)
    return create_ensemble(components.planner, sim.estimate(), components.task.goal, size=size, seed=(0, seed), cache=None)


def _episode(components, ensemble, selector, seed: int, max_steps: int):
    return run_episode(components.simulator, ensemble, selector, components.switching, components.task.goal,
                       max_steps=max_steps, rng=stream(0, seed, "select"))


def _same(a, b) -> bool:
    return (np.array_equal(a.observations, b.observations) and np.array_equal(a.actions, b.actions)
            and a.choices == b.choices and a.switch_steps == b.switch_steps)


class DryRun:
    """Random selection that first rolls every plan forward in the scratch world (and ignores how they end)."""

    history = 2
    predicts_progress = False
    fingerprint = ""

    def __init__(self, rollouts) -> None:
        self.rollouts, self.random = rollouts, RandomSelector()

    def best(self, history, ensemble, rng):
        start = self.rollouts.snapshot()
        for policy in ensemble:
            self.rollouts(start, policy, running=False, steps=self.rollouts.max_steps)
            self.rollouts(start, policy, running=True, steps=5)
        return self.random.best(history, ensemble, rng)


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_restored_world_steps_bitwise_as_the_one_it_was_taken_of(simulator):
    cfg, components, _ = _setup(simulator)
    sim, seed = components.simulator, environment_seed(VAL, 1)
    ensemble = _ensemble(components, seed, 3)
    actions = _episode(components, ensemble, RandomSelector(), seed, 40).actions  # pushes the door: contact
    sim.reset(seed)
    for action in actions[:15]:
        sim.execute(action)
    snapshot = sim.snapshot()
    assert snapshot.steps == 15
    scratch = instantiate(cfg.simulator, task=components.task, _convert_="all")
    scratch.restore(snapshot)
    assert np.array_equal(scratch.observe().vector(), sim.observe().vector())
    for action in actions[15:]:
        sim.execute(action)
        scratch.execute(action)
        assert np.array_equal(scratch.observe().vector(), sim.observe().vector())
    assert sim.observe().object_joints[0] != pytest.approx(sim.initial_joint, abs=0.05)  # the door did move


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_rollouts_in_the_scratch_world_leave_the_real_episode_untouched(simulator):
    _, components, rollouts = _setup(simulator)
    seed = environment_seed(VAL, 2)
    ensemble = _ensemble(components, seed, 3)
    plain = _episode(components, ensemble, RandomSelector(), seed, 60)
    ensemble = _ensemble(components, seed, 3)
    dry = _episode(components, ensemble, DryRun(rollouts), seed, 60)
    assert _same(plain, dry) and len(dry.segments) >= 1


def test_the_ceiling_follows_the_plan_whose_rollout_is_best_and_does_what_it_did():
    _, components, rollouts = _setup("sapien")
    selector, goal = components.selector, components.task.goal
    for index in (0, 3):
        seed = environment_seed(VAL, index)
        ensemble = _ensemble(components, seed, 5)
        start = rollouts.snapshot()
        outcomes = [rollouts(start, policy, running=False, steps=rollouts.max_steps) for policy in ensemble]
        reached = [o for o in outcomes if o.reached]
        best = min(range(5), key=lambda i: (not outcomes[i].reached, outcomes[i].steps if outcomes[i].reached
                                            else outcomes[i].distance))
        episode = _episode(components, ensemble, selector, seed, rollouts.max_steps)
        assert episode.segments[0].plan == best
        assert selector.any_plan_succeeds == bool(reached)
        first = episode.segments[0]
        assert first.end - first.start == outcomes[best].steps  # the real plan ran exactly as its rollout
        if reached:
            assert episode.success and episode.steps == outcomes[best].steps and len(episode.segments) == 1
        assert episode.distance_to_goal <= min(o.distance for o in outcomes) or episode.success
        assert goal.reached(components.simulator.observe()) == episode.success


@pytest.mark.parametrize("skill", SKILLS)
def test_the_ceiling_runs_every_skill(skill):
    _, components, rollouts = _setup("mujoco", f"skill={skill}", "eval.max_steps=20")
    seed = environment_seed(VAL, 0)
    ensemble = _ensemble(components, seed, 3)
    start = rollouts.snapshot()
    ends = [rollouts(start, policy, running=False, steps=20) for policy in ensemble]
    episode = _episode(components, ensemble, components.selector, seed, 20)
    first = episode.segments[0]
    assert first.end - first.start == ends[first.plan].steps  # the real plan ran as its rollout
    assert not any(e.reached for e in ends) or episode.success
    assert components.selector.any_plan_succeeds == any(e.reached for e in ends)


def test_an_episode_record_carries_whether_any_plan_alone_succeeds():
    cfg = compose_config("method=hindsight", "task.uncertainty=0.1", "eval.split=val", "ensemble.size=4")
    components = build_components(cfg)
    records = [run_one(components, cfg, index)[0] for index in range(2)]
    assert all(r.any_plan_succeeds is not None for r in records)
    assert summarize(records)["any_plan_succeeds"] == np.mean([r.any_plan_succeeds for r in records])
    assert all(r.success for r in records if r.any_plan_succeeds)
    assert "any_plan_succeeds" not in summarize([r.__class__(**{**vars(r), "any_plan_succeeds": None}) for r in records])


class WorldWithTruthOnly:
    """A simulator plugin with the oracle's part of the privileged channel (truth()) but no snapshot()/restore()."""

    control_dt = 0.05
    camera = None

    def __init__(self, task, **settings) -> None:
        self.task = task

    def truth(self):
        raise AssertionError("not called")


def test_a_simulator_that_cannot_be_copied_is_refused_the_ceiling():
    with pytest.raises(ConfigError, match=r"selector=hindsight rolls plans forward in a copy of the world, which "
                                          r"simulator=tests.test_hindsight.WorldWithTruthOnly cannot make"):
        build_components(compose_config("method=hindsight", "simulator._target_=tests.test_hindsight.WorldWithTruthOnly"))


def test_the_preset_labels_the_ceiling_and_the_oracle_for_what_it_is():
    assert compose_config("method=hindsight").label == "Hindsight (ceiling)"
    assert compose_config("method=oracle").label == "Nearest hypothesis"
    assert HindsightSelector.privileged and HindsightSelector.fingerprint == ""
