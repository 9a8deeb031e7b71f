"""Every simulator plugin: randomisation, observation, door physics, determinism (parametrised)."""

import numpy as np
import pytest

from plugins.cabinet import CabinetPose
from plugins.push.planner import Contact


def test_environment_randomisation_is_seeded_and_bounded(components):
    task = components.task
    a, b, c = task.sample_environment(1), task.sample_environment(1), task.sample_environment(2)
    assert np.array_equal(a.cabinet.pose.position, b.cabinet.pose.position)
    assert a.friction == b.friction and a.damping == b.damping
    assert not np.array_equal(a.cabinet.pose.position, c.cabinet.pose.position)
    errors = np.array([task.sample_environment(s).cabinet.pose.position - task.estimate.pose.position for s in range(200)])
    assert np.all(np.abs(errors) <= task.uncertainty)
    assert np.all(errors.max(axis=0) > 0.8 * task.uncertainty) and np.all(errors.min(axis=0) < -0.8 * task.uncertainty)
    friction = [task.sample_environment(s).friction for s in range(50)]
    assert task.friction[0] <= min(friction) < max(friction) <= task.friction[1]


def test_estimate_is_nominal_not_truth(world_components):
    components = world_components
    sim = components.simulator
    sim.reset(5)
    estimate = sim.estimate()
    assert np.array_equal(estimate.objects.pose.position, components.task.estimate.pose.position)
    assert not np.allclose(sim.env.cabinet.pose.position, estimate.objects.pose.position)


def test_observation_is_the_papers_15_numbers_and_matches_pinocchio(world_components):
    components = world_components
    sim = components.simulator
    sim.reset(0)
    obs = sim.observe()
    assert obs.vector().shape == (15,)
    assert np.isclose(np.linalg.norm(obs.ee_pose[3:]), 1.0) and obs.ee_pose[3] >= 0
    assert np.isclose(obs.object_joints[0], np.pi / 2, atol=1e-4)
    fk = components.planner.robot.frame_pose(obs.joints)
    assert np.allclose(fk.translation, obs.ee_pose[:3], atol=1e-4)


def test_door_stays_open_when_nothing_touches_it(world_components):
    components = world_components
    sim = components.simulator
    sim.reset(3)
    for _ in range(40):
        sim.execute(sim.home)
    obs = sim.observe()
    assert obs.object_joints[0] > np.pi / 2 - 0.01
    assert np.allclose(obs.joints, sim.home, atol=0.02)


def test_door_closes_under_a_scripted_push(world_components):
    """Open loop: replay a push computed for the true cabinet pose, no feedback."""
    components = world_components
    sim, planner, task = components.simulator, components.planner, components.task
    sim.reset(11)
    truth = sim.estimate()
    truth = type(truth)(truth.joints, truth.object_joints, sim.env.cabinet)
    path = planner.plan_contact(truth, task.goal, Contact(distance=0.2, height=0.2))
    assert path is not None
    reference, *_ = planner.parameterise(path)
    quats = []
    for q in reference:
        sim.execute(q)
        quats.append(sim.observe().ee_pose[3:])
    for _ in range(10):
        sim.execute(reference[-1])
    assert sim.observe().object_joints[0] < task.success_threshold
    # The hand points down all along (a near half turn, w close to 0): its observed quaternions
    # stay in the task's reference hemisphere and move continuously (no sign flips).
    quats = np.array(quats)
    assert np.all(quats @ task.reference_orientation > 0.5)
    assert np.abs(np.diff(quats, axis=0)).max() < 0.1


def test_bad_action_is_rejected(world_components):
    components = world_components
    sim = components.simulator
    sim.reset(0)
    with pytest.raises(ValueError, match="finite joint targets"):
        sim.execute(np.full(7, np.nan))


def test_cabinet_pose_translation():
    pose = CabinetPose(np.array([1.0, 2.0, 3.0]), np.pi)
    assert np.allclose(pose.to_world([1.0, 0.0, 0.0]), [0.0, 2.0, 3.0])
    assert np.allclose(pose.translated([0.1, 0, 0]).position, [1.1, 2.0, 3.0])


def test_same_actions_give_the_same_trajectory(world_components):
    sim = world_components.simulator
    actions = [sim.home + 0.02 * k * np.ones(7) for k in range(10)]
    runs = []
    for _ in range(2):
        sim.reset(9)
        for action in actions:
            sim.execute(action)
        runs.append(sim.observe().vector())
    assert np.array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0][7:14], sim.home)  # the arm did move


def test_an_episode_does_not_depend_on_the_episodes_before_it(world_components):
    """Workers run different subsets of the environments: a world that ran seed 2 first runs
    seed 9 exactly as a world that just started (PyBullet keeps one connection for both)."""
    sim = world_components.simulator
    drive = dict(zip(("stiffness", "damping", "force_limit"), sim.drive))
    fresh = type(sim)(sim.task, list(sim.home), timestep=sim.timestep, control_dt=sim.control_dt, **drive)
    runs = []
    for world, seeds in ((sim, (2, 9)), (fresh, (9,))):
        for seed in seeds:
            world.reset(seed)
            for k in range(8):
                world.execute(world.home + 0.03 * k)
        runs.append(world.observe().vector())
    assert np.array_equal(runs[0], runs[1])


def test_shapes_and_body_poses_describe_the_same_bodies(world_components):
    sim = world_components.simulator
    sim.reset(2)
    shapes, poses = sim.shapes(), sim.body_poses()
    assert {s.body for s in shapes} == set(poses)
    assert {"cabinet/body", "cabinet/door", "robot/panda_hand"} <= set(poses)
    for pose in poses.values():
        assert pose.shape == (7,) and np.isclose(np.linalg.norm(pose[3:]), 1.0)
    door = poses["cabinet/door"]
    assert np.allclose(door[:3], sim.env.cabinet.pose.to_world(world_components.task.geometry.hinge_origin), atol=1e-5)


def test_yaw_and_width_errors_are_off_by_default_and_drawn_when_on(world_components):
    from plugins.cabinet import CabinetDoorTask

    task = world_components.task
    assert task.yaw_uncertainty == 0 and task.width_uncertainty == 0
    assert {task.sample_environment(s).cabinet.pose.yaw for s in range(20)} == {task.estimate.pose.yaw}
    on = CabinetDoorTask(task.geometry, task.estimate.pose.position, task.estimate.pose.yaw, task.uncertainty,
                         task.friction, task.damping, task.success_threshold, yaw_uncertainty=0.1,
                         width_uncertainty=0.03)
    envs = [on.sample_environment(s) for s in range(200)]
    yaws = np.array([e.cabinet.pose.yaw for e in envs]) - task.estimate.pose.yaw
    widths = np.array([e.cabinet.geometry.width for e in envs]) - task.geometry.width
    assert np.abs(yaws).max() <= 0.1 and yaws.std() > 0.03
    assert np.abs(widths).max() <= 0.03 and widths.std() > 0.01
    # Turning them on leaves the translational draws (and so the paper's numbers) unchanged.
    assert np.array_equal(envs[5].cabinet.pose.position, task.sample_environment(5).cabinet.pose.position)
    # The simulator builds the drawn geometry: the door's box is as wide as the drawn width.
    sim = world_components.simulator
    sim.task, saved = on, sim.task
    try:
        sim.reset(7)
        door = [s for s in sim.shapes() if s.body == "cabinet/door"]
        assert np.isclose(2 * door[0].half_size[1], sim.env.cabinet.geometry.width, atol=1e-6)
    finally:
        sim.task = saved
