"""The door-opening skill (skill=door_open): the task's goal, success and start, the hook planner
(planner=door_hook: the push planner on the door's inner face, with an entry segment), and a
true-pose plan that opens the door in every simulator without the door passing its hinge's limit."""

import json

import numpy as np
import pytest
from hydra.errors import InstantiationException

from mpl.core.checks import ConfigError
from mpl.jobs.components import build_components
from mpl.method.interfaces import Observation
from plugins.door_open import DoorOpenTask
from plugins.push.planner import Contact
from tests.conftest import SIMULATORS, compose_config, run_py

OPEN = np.pi / 2  # the generated cabinet's hinge limit


@pytest.fixture(scope="module", params=SIMULATORS)
def door(request):
    """The door-opening skill with no position error, in each simulator."""
    return build_components(compose_config("skill=door_open", "task.uncertainty=0", f"simulator={request.param}"))


@pytest.fixture(scope="module")
def hook():
    """The door-opening skill with no position error (the planner's tests need one simulator)."""
    return build_components(compose_config("skill=door_open", "task.uncertainty=0"))


@pytest.fixture(scope="module")
def planned(hook):
    """A plan for the true (here: nominal) cabinet and the world it was made in."""
    sim, planner = hook.simulator, hook.planner
    sim.reset(7)
    path = planner.plan_contact(sim.estimate(), hook.task.goal, Contact(distance=0.31, height=0.36))
    assert path is not None
    return sim.estimate(), path


def test_the_skill_preset_sets_the_door_opening_task_and_the_hook_planner():
    cfg = compose_config("skill=door_open")
    assert cfg.task._target_ == "plugins.door_open.DoorOpenTask" and cfg.planner._target_ == "plugins.push.PushPlanner"
    assert cfg.planner.face == "inner" and list(cfg.planner.entry_offset) == [0.0, 0.0, 0.15]
    assert cfg.planner.push_waypoints == 24 and cfg.task.door_mass == 2.0  # door_push's and cabinet_door's, inherited
    assert compose_config().planner.face == "outer" and compose_config().planner.entry_offset is None


def test_the_door_starts_ajar_and_counts_as_open_from_1_3_rad(hook):
    task = hook.task
    assert 0.3 <= task.initial_door_angle <= 0.7 and task.initial_object_joints == pytest.approx([task.initial_door_angle])
    assert task.open_angle == pytest.approx(OPEN) and task.initial_distance == pytest.approx(OPEN - task.initial_door_angle)
    assert task.progress.name == "door angle" and task.progress.bounds == pytest.approx((0.0, OPEN))
    assert task.observation_layout.dim == 15 and list(task.uncertainty_axes)[0] == "uncertainty"

    def obs(angle: float) -> Observation:
        return Observation(np.zeros(7), np.zeros(7), np.array([angle]))

    goal = task.goal
    assert goal.reached(obs(1.3)) and goal.reached(obs(OPEN)) and not goal.reached(obs(1.29)) and not goal.reached(obs(0.7))
    assert goal.distance(obs(task.initial_door_angle)) == pytest.approx(task.initial_distance)


def test_door_opening_randomisation_is_seeded_and_bounded():
    task = build_components(compose_config("skill=door_open")).task
    a, b, c = task.sample_environment(1), task.sample_environment(1), task.sample_environment(2)
    assert np.array_equal(a.cabinet.pose.position, b.cabinet.pose.position) and a.damping == b.damping
    assert not np.array_equal(a.cabinet.pose.position, c.cabinet.pose.position)
    errors = np.array([task.sample_environment(s).cabinet.pose.position - task.estimate.pose.position for s in range(200)])
    assert np.all(np.abs(errors) <= task.uncertainty) and np.all(np.abs(errors).max(axis=0) > 0.8 * task.uncertainty)
    assert f'upper="{OPEN!r}"' in a.object.text() and f'friction="{a.friction!r}"' in a.object.text()


def test_bad_door_opening_settings_get_one_clear_error(hook):
    common = (hook.task.geometry, [0.55, -0.225, 0], np.pi, 0.1, (0.02, 0.1), (0.2, 1.0))
    with pytest.raises(ConfigError, match=r"task.success_threshold must be a finite number in \(0.7, 1.57"):
        DoorOpenTask(*common, success_threshold=0.5, initial_door_angle=0.7)
    with pytest.raises(ConfigError, match=r"task.initial_door_angle must be a finite number in \[0, 1.57"):
        DoorOpenTask(*common, success_threshold=1.3, initial_door_angle=OPEN)
    with pytest.raises(InstantiationException, match=r"planner.face must be one of \['outer', 'inner'\], got 'side'"):
        build_components(compose_config("skill=door_open", "planner.face=side"))
    with pytest.raises(InstantiationException, match="planner.entry_offset must be a list of 3 finite numbers"):
        build_components(compose_config("skill=door_open", "planner.entry_offset=[0,0.2]"))


def test_the_door_loads_ajar_and_stays_ajar_untouched(door):
    sim = door.simulator
    sim.reset(3)
    assert sim.observe().object_joints[0] == pytest.approx(door.task.initial_door_angle, abs=1e-5)
    for _ in range(20):
        sim.execute(sim.home)
    assert sim.observe().object_joints[0] == pytest.approx(door.task.initial_door_angle, abs=1e-3)


def _paddle_points(planner, joints: np.ndarray) -> np.ndarray:
    """The middle of the hand's pushing face at each joint configuration (see Paddle)."""
    poses = [planner.robot.frame_pose(q, planner.robot.hand_frame) for q in joints]
    return np.array([p.translation + planner.paddle.offset * p.rotation[:, 1] - planner.paddle.center * np.array([0, 0, 1.0])
                     for p in poses])


def test_the_hook_enters_from_above_and_sweeps_on_the_inner_face(hook, planned):
    planner = hook.planner
    world, path = planned
    n_push, start = planner.n_push, planner.n_approach
    assert path.object_joints[0, 0] == pytest.approx(0.7) and path.object_joints[-1, 0] == pytest.approx(OPEN)
    # The entry: a straight line down from 0.15 m above the pre-contact pose.
    entry = np.array([planner.robot.frame_pose(q, planner.robot.hand_frame).translation
                      for q in path.joints[start:start + planner.n_entry + 1]])
    assert entry[0] - entry[-1] == pytest.approx([0.0, 0.0, 0.15], abs=1e-3)
    # Every push waypoint presses the inner face: the pushing face's middle on the contact point, the hand in
    # the gap in front of the face (along its normal), the door's middle behind it.
    collision = planner.collision
    leaf = collision.object.leaf
    hands = [planner.robot.frame_pose(q, planner.robot.hand_frame).translation for q in path.joints[-n_push:]]
    for angle, point, hand in zip(path.object_joints[-n_push:, 0], _paddle_points(planner, path.joints[-n_push:]), hands):
        inner, normal, _ = collision.surface_point(world.objects, angle, 0.31, 0.36, face=-1)
        assert point == pytest.approx(inner, abs=2e-3)
        assert (hand - inner) @ normal == pytest.approx(planner.paddle.offset, abs=2e-3)
        door_middle = collision.world_placements(world.objects, angle)[leaf.index].translation
        assert (door_middle - inner) @ normal == pytest.approx(-leaf.half[leaf.normal])


def test_the_hook_plan_is_collision_free_in_the_nominal_world_but_for_the_hand_on_the_door(hook, planned):
    planner = hook.planner
    _, path = planned
    fine = [(a + s * (b - a), x + s * (y - x)) for a, b, x, y in
            zip(path.joints[:-1], path.joints[1:], path.object_joints[:-1, 0], path.object_joints[1:, 0]) for s in (0, 0.5)]
    assert not any(planner.collision.collides(q, angle) for q, angle in fine)
    # Where no link may touch the door, the sweep collides: the hand is on the door all along it.
    strict = build_components(compose_config("skill=door_open", "task.uncertainty=0", "planner.contact_links=[]")).planner
    strict.collision.set_cabinet(planned[0].objects)
    sweep = zip(path.joints[-planner.n_push:], path.object_joints[-planner.n_push:, 0])
    assert all(("panda_hand_0", "cabinet/door_0") in strict.collision.colliding_pairs(q, angle) for q, angle in sweep)
    # Before the insert the hand is clear of the door.
    before = zip(path.joints[:planner.n_approach + planner.n_entry], path.object_joints[:, 0])
    assert not any(strict.collision.collides(q, angle) for q, angle in before)


def test_plan_orientations_stay_in_the_reference_hemisphere(hook, planned):
    quats = planned[1].ee_poses[:, 3:]
    assert np.all(quats @ hook.task.reference_orientation > 0.5) and np.abs(np.diff(quats, axis=0)).max() < 0.2


def test_a_plan_for_the_true_pose_opens_the_door_and_the_hinge_stops_at_its_limit(door):
    """Closed loop, in each simulator: the plan's sweep is extended 0.1 rad past the hinge's limit
    (push_past), and is followed to its end: the door opens past 1.3 rad and stops at pi/2."""
    sim, task = door.simulator, door.task
    planner = build_components(compose_config("skill=door_open", "task.uncertainty=0", "planner.push_past=0.03")).planner
    sim.reset(11)
    truth = sim.estimate()
    truth = type(truth)(truth.joints, truth.object_joints, sim.env.cabinet)
    path = planner.plan(truth, task.goal, np.random.default_rng(0))
    assert path.object_joints[-1, 0] > OPEN + 0.08
    policy = planner.make_policy(path)
    policy.enter(sim.observe())
    angles = []
    for _ in range(110):
        sim.execute(policy.act(sim.observe()))
        angles.append(sim.observe().object_joints[0])
    assert task.goal.reached(sim.observe()) and max(angles) <= OPEN + 0.02


def test_the_door_opening_ablation_runs_through_run_py(tmp_path):
    proc, sweep, _ = run_py(tmp_path, "skill=door_open", "+experiment=ablation", "eval.n_envs=2", "eval.max_steps=40",
                            "tracking.enabled=false", multirun=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = json.loads((sweep / "sweep_summary.json").read_text())["rows"]
    assert len(rows) == 4 and all(r["n_episodes"] == 2 for r in rows)
    assert "plugins.door_open.DoorOpenTask" in (sweep / "0" / ".hydra" / "config.yaml").read_text()
    assert all(0 < r["mean_distance_to_goal"] <= OPEN for r in rows) and all(r["success_rate"] == 0 for r in rows)  # 40 steps: too few
