"""The drawer-closing skill (skill=drawer_close): task randomisation and success, its URDF in
every simulator, the push planner on a prismatic joint, and a true-pose plan that closes it."""

import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from hydra.errors import InstantiationException

from mpl.core.checks import ConfigError
from mpl.jobs.components import build_components
from mpl.method.interfaces import Observation
from plugins.drawer import DrawerCloseTask
from plugins.push.planner import Contact
from tests.conftest import CONF, ROOT, SIMULATORS, compose_config


@pytest.fixture(scope="module", params=SIMULATORS)
def drawer(request):
    """The drawer skill with no position error, in each simulator."""
    return build_components(compose_config("skill=drawer_close", "task.uncertainty=0", f"simulator={request.param}"))


@pytest.fixture(scope="module")
def task() -> DrawerCloseTask:
    return build_components(compose_config("skill=drawer_close")).task


def test_the_skill_preset_sets_the_drawer_task_and_planner(drawer):
    cfg = compose_config("skill=drawer_close")
    assert cfg.task._target_ == "plugins.drawer.DrawerCloseTask"
    assert cfg.planner.approach_offset == 0.08  # door_push's, inherited
    # The contact fractions give the front's metres exactly (the numbers they were chosen on).
    assert (drawer.planner.contact_distance, drawer.planner.contact_height) == ((0.05, 0.25), (0.07, 0.11))
    assert compose_config().task._target_ == compose_config("skill=door_close").task._target_ == "plugins.cabinet.CabinetDoorTask"


def test_drawer_randomisation_is_seeded_and_bounded(task):
    a, b, c = task.sample_environment(1), task.sample_environment(1), task.sample_environment(2)
    assert np.array_equal(a.cabinet.pose.position, b.cabinet.pose.position) and a.friction == b.friction
    assert not np.array_equal(a.cabinet.pose.position, c.cabinet.pose.position)
    envs = [task.sample_environment(s) for s in range(200)]
    errors = np.array([e.cabinet.pose.position - task.estimate.pose.position for e in envs])
    assert np.all(np.abs(errors) <= task.uncertainty) and np.all(np.abs(errors).max(axis=0) > 0.8 * task.uncertainty)
    for key in ("friction", "damping"):
        values = [getattr(e, key) for e in envs]
        assert getattr(task, key)[0] <= min(values) < max(values) <= getattr(task, key)[1]
    assert f'damping="{a.damping!r}" friction="{a.friction!r}"' in a.object.text() and 'type="prismatic"' in a.object.text()


def test_drawer_success_is_one_centimetre_or_less_open(task):
    assert task.observation_layout.dim == 15 and list(task.uncertainty_axes) == ["uncertainty"]
    assert task.progress.name == "drawer opening" and task.progress.unit == "m"
    assert task.initial_distance == pytest.approx(0.28) and 0.25 <= task.initial_object_joints[0] <= 0.30

    def obs(opening: float) -> Observation:
        return Observation(np.zeros(7), np.zeros(7), np.array([opening]))

    assert task.goal.reached(obs(0.01)) and task.goal.reached(obs(0.0)) and not task.goal.reached(obs(0.011))


def test_bad_drawer_settings_get_one_clear_error(task):
    with pytest.raises(ConfigError, match="task.initial_opening"):
        DrawerCloseTask(task.geometry, [0.8, 0, 0], np.pi, 0.1, (1, 2), (1, 2), 0.01, initial_opening=0.5)
    with pytest.raises(ConfigError, match="drawer_depth"):
        DrawerCloseTask({"drawer_depth": 0.6}, [0.8, 0, 0], np.pi, 0.1, (1, 2), (1, 2), 0.01)
    with pytest.raises(InstantiationException, match=r"planner.contact_height must be fractions .* within \[0, 1\], got \[0.5, 1.2\]"):
        build_components(compose_config("skill=drawer_close", "planner.contact_height=[0.5,1.2]"))


def test_the_drawer_loads_open_and_stays_open_untouched(drawer):
    sim = drawer.simulator
    sim.reset(3)
    assert sim.observe().object_joints[0] == pytest.approx(0.28, abs=1e-5)
    assert {"cabinet/body", "cabinet/drawer"} <= set(sim.body_poses())
    for _ in range(20):
        sim.execute(sim.home)
    assert sim.observe().object_joints[0] == pytest.approx(0.28, abs=1e-3)


def test_the_planner_pushes_along_the_slide_a_little_past_closed(drawer):
    planner, task = drawer.planner, drawer.task
    assert planner.collision.object.prismatic
    drawer.simulator.reset(4)
    path = planner.plan_contact(drawer.simulator.estimate(), task.goal, Contact(distance=0.17, height=0.08))
    assert path is not None
    assert path.object_joints[0, 0] == pytest.approx(0.28) and path.object_joints[-1, 0] == pytest.approx(-planner.push_past)
    # The hand moves along the cabinet's x axis (world -x: the cabinet faces the robot) by the opening and push_past.
    travel = path.ee_poses[-1, :3] - path.ee_poses[-planner.n_push - 1, :3]
    assert travel == pytest.approx([0.28 + planner.push_past, 0.0, 0.0], abs=2e-3)


def closes(drawer, seed: int, contact: Contact | None = None) -> bool:
    """Whether the tracking policy of a plan for the true cabinet of environment ``seed`` closes
    the drawer within 120 steps: the plan for ``contact``, or a sampled one."""
    sim, planner, task = drawer.simulator, drawer.planner, drawer.task
    sim.reset(seed)
    truth = sim.estimate()
    truth = type(truth)(truth.joints, truth.object_joints, sim.env.cabinet)
    path = planner.plan(truth, task.goal, np.random.default_rng(0)) if contact is None else planner.plan_contact(truth, task.goal, contact)
    assert path is not None
    policy = planner.make_policy(path)
    policy.enter(sim.observe())
    for _ in range(120):
        sim.execute(policy.act(sim.observe()))
        if task.goal.reached(sim.observe()):
            return True
    return False


def test_a_plan_for_the_true_pose_closes_the_drawer(drawer):
    """Closed loop: the tracking policy of a plan for the true cabinet, in each simulator."""
    assert closes(drawer, 11)


def test_every_corner_of_the_contact_ranges_closes_the_stiffest_drawer(drawer):
    """Issue 12: under the slide's load the hand sags and drifts to the robot's right, and from
    contacts near the front's corners (low on the left, high on the right) it slid off the front
    and stalled; the contact ranges keep clear of them, even at the highest friction drawn."""
    seed = max(range(30), key=lambda s: drawer.task.sample_environment(s).friction)
    assert drawer.task.sample_environment(seed).friction > 4.5
    planner = drawer.planner
    for distance in planner.contact_distance:
        for height in planner.contact_height:
            assert closes(drawer, seed, Contact(distance, height)), (distance, height)


def test_simulator_modules_name_no_part_of_a_cabinet():
    """Worlds load the task's URDF and know no object: no door, drawer or cabinet in their code."""
    targets = {yaml.safe_load(f.read_text())["_target_"] for f in (CONF / "simulator").glob("*.yaml")}
    files = [ROOT / "plugins" / "world_base.py", *(ROOT / Path(*t.split(".")[:-1]) for t in targets)]
    files = [p / "world.py" if p.is_dir() else p for p in files]
    assert len(files) == 1 + len(SIMULATORS)
    for path in files:
        assert not re.findall(r"door|drawer|cabinet", path.read_text(), re.I), path
