"""Multi-modal ensembles: plans of several contact modes in one ensemble (plugins.modes), the mode
as a feature of the learned ``best``, and ``+experiment=modes``."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest
from conftest import compose_config, run_py
from hydra.utils import instantiate

from mpl.core.rng import stream
from mpl.jobs.components import build_components, build_task
from mpl.method.dataset import Dataset, DatasetError
from mpl.method.ensemble import create_ensemble
from mpl.method.execution import plan_context
from plugins.features import F1, F2
from tests.test_pipelines import TINY

GRASP, HOOK = (1.0, 0.0), (0.0, 1.0)


@pytest.fixture(scope="module")
def door():
    """The door-opening skill of two modes (SAPIEN), its first environment and its estimate."""
    components = build_components(compose_config("skill=door_open_modes", "task.uncertainty=0"))
    components.simulator.reset(0)
    return components, components.simulator.estimate()


def test_an_ensemble_holds_plans_of_every_mode_each_made_by_its_own_planner(door):
    components, estimate = door
    planner, sim = components.planner, components.simulator
    assert planner.modes == ("grasp", "hook")
    ensemble = list(create_ensemble(planner, estimate, components.task.goal, 6, (0,)))
    modes = [tuple(p.path.mode) for p in ensemble]
    assert set(modes) == {GRASP, HOOK}  # drawn at 0.5 each, from each plan's stream
    obs = sim.observe()
    for policy, mode in zip(ensemble, modes):
        grasp = mode == GRASP
        assert (policy.path.gripper is not None) == grasp  # a grasp opens and closes the hand; a hook pushes
        assert len(policy.act(obs)) == (8 if grasp else 7)
        # the hook's plans start with the door ajar (planner.modes.hook.start); the grasp's where it is, closed
        assert policy.path.object_joints[0, 0] == (0.0 if grasp else 0.7)
        context = plan_context(obs, policy)
        assert len(context) == 16 and tuple(context[-2:]) == mode
    again = [tuple(p.path.mode) for p in create_ensemble(planner, estimate, components.task.goal, 6, (0,))]
    assert again == modes  # the same seed draws the same modes


def test_a_mode_of_weight_zero_is_never_drawn_but_keeps_its_place_in_the_one_hot(door):
    components, estimate = door
    cfg = compose_config("skill=door_open_modes", "planner.weights={grasp: 0, hook: 1}")
    planner = instantiate(cfg.planner, task=components.task, control_dt=components.simulator.control_dt, _convert_="all")
    paths = [planner.plan(planner.sample_world(estimate, stream(i)), components.task.goal, stream(i)) for i in range(4)]
    assert [tuple(p.mode) for p in paths] == [HOOK] * 4
    assert cfg.features.modes == 2 and compose_config().features.modes == 0  # ${mpl_modes:}: the planner's


def test_an_episode_may_hand_control_from_a_plan_of_one_mode_to_one_of_another(tmp_path):
    """A grasp's actions hold the hand's opening, a hook's do not: an episode that runs both
    records them side by side (the shorter padded), where it raised before."""
    proc, out, _ = run_py(tmp_path, "skill=door_open_modes", "eval.n_envs=2", "eval.workers=1", "tracking.enabled=false")
    assert proc.returncode == 0, proc.stderr[-3000:]
    with (out / "episodes.csv").open(newline="") as f:
        episodes = list(csv.DictReader(f))
    assert all(e["error"] == "" for e in episodes)
    assert any({"grasp", "hook"} <= set(e["modes"].split()) for e in episodes)


@pytest.mark.parametrize("weights,message", [
    ("~planner.weights.hook", "planner.weights must give a weight to each of planner.modes (grasp, hook), got {'grasp': 0.5}"),
    ("planner.weights={grasp: 0, hook: 0}", "planner.weights: at least one mode needs a weight above 0"),
    ("planner.weights={grasp: -1, hook: 1}", "planner.weights.grasp must be"),
])
def test_bad_weights_are_one_error_naming_the_key(tmp_path, weights, message):
    proc, _, _ = run_py(tmp_path, "skill=door_open_modes", weights, "eval.n_envs=1")
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_the_feature_sets_carry_the_mode_and_are_otherwise_unchanged():
    rng = np.random.default_rng(0)
    window, context = rng.normal(size=(3, 6, 15)), rng.normal(size=(3, 14))
    mode = np.tile([0.0, 1.0], (3, 1))
    with_mode = np.concatenate([context, mode], axis=-1)
    for plain, modal, at in ((F1(), F1(modes=2), 29), (F2(), F2(modes=2), 29)):
        assert modal.dim == plain.dim + 2
        out = modal(window, with_mode)
        assert out.shape == (3, modal.dim)
        assert np.array_equal(out[:, at : at + 2], mode)  # right after F1's two poses
        assert np.array_equal(np.delete(out, [at, at + 1], axis=-1), plain(window, context))


@pytest.mark.slow
def test_the_modes_pipeline_tables_each_mix_with_random_and_learned_selection(tmp_path):
    root = tmp_path / "paper"
    mixes = "paper.mixes={front: {front: 1, handle: 0}, mix: {front: 0.5, handle: 0.5}}"
    proc, _, _ = run_py(tmp_path, "+experiment=modes", "skill=drawer_close_modes", f"paper.root={root}", *TINY,
                        "paper.modes_at=[0.05]", mixes)
    assert proc.returncode == 0, proc.stderr[-3000:]
    folder = root / "drawer_close_handle"
    report = (folder / "modes_report.md").read_text()
    for mix in ("front `{front: 1.0, handle: 0.0}`", "mix `{front: 0.5, handle: 0.5}`"):
        for selection in ("RandProgress", "LearnedF2"):
            assert re.search(rf"^\| {re.escape(mix)} \| {selection} \| [0-9.]+ ± [0-9.]+ \|$", report, re.M)
    claims = re.findall(r"^- (RandProgress|LearnedF2) at ±5 cm: the mix beats the best single mode \(front\): .*"
                        r"\*\*(holds|does not hold|a tie)\*\*\.$", report, re.M)
    assert [c[0] for c in claims] == ["RandProgress", "LearnedF2"]
    assert (folder / "modes.png").stat().st_size > 1000
    assert re.search(r"^\| mix \| LearnedF2 \| [0-9]+ \([0-9]+\) \|$", report, re.M)  # episodes that changed mode
    steps = {f.name.rsplit("-", 1)[0]: f for f in folder.iterdir() if f.is_dir()}
    assert set(steps) == {f"{step}_{mix}" for step in ("random", "collect", "train", "learned") for mix in ("front", "mix")}
    # each episode records the mode of every plan it chose
    with next(steps["random_mix"].glob("*/episodes.csv")).open(newline="") as f:
        for episode in csv.DictReader(f):
            assert len(episode["modes"].split()) == int(episode["n_switches"]) + 1
            assert set(episode["modes"].split()) <= {"front", "handle"}
    # the collection's contexts end with the plans' modes, which a dataset of one mode's layout is not
    data = steps["collect_mix"] / "dataset.npz"
    layout = build_task(compose_config("skill=drawer_close_modes")).observation_layout
    contexts = Dataset.load(data, layout, modes=2).arrays["context"]
    assert contexts.shape[1] == 16 and set(map(tuple, contexts[:, 14:])) <= {(1.0, 0.0), (0.0, 1.0)}
    with pytest.raises(DatasetError, match="collected with the observation layout"):
        Dataset.load(data, layout)


@pytest.mark.parametrize("overrides,message", [
    ([], "the modes pipeline needs a planner of two or more contact modes (planner.weights), got planner=door_push"),
    (["skill=drawer_close_modes", "paper.mixes={front: {front: 1}}"],
     "paper.mixes.front must give a weight to each of the planner's modes (front, handle), got {'front': 1}"),
])
def test_the_modes_pipeline_refuses_a_planner_of_one_mode_or_a_bad_mix(tmp_path, overrides, message):
    root = tmp_path / "paper"
    proc, _, _ = run_py(tmp_path, "+experiment=modes", f"paper.root={root}", *overrides)
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr and not root.exists()
