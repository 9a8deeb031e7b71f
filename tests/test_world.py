"""The SAPIEN world: randomisation, observation, and door physics."""

import numpy as np
import pytest

from plugins.cabinet import CabinetPose
from plugins.door_push.planner import Contact
from plugins.door_push.policy import time_parameterise


def test_environment_randomisation_is_seeded_and_bounded(components):
    task = components.task
    a, b, c = task.sample_environment(1), task.sample_environment(1), task.sample_environment(2)
    assert np.array_equal(a.cabinet_pose.position, b.cabinet_pose.position)
    assert a.door_friction == b.door_friction and a.door_damping == b.door_damping
    assert not np.array_equal(a.cabinet_pose.position, c.cabinet_pose.position)
    errors = np.array([task.sample_environment(s).cabinet_pose.position - task.estimate.position for s in range(200)])
    assert np.all(np.abs(errors) <= task.uncertainty)
    assert np.all(errors.max(axis=0) > 0.8 * task.uncertainty) and np.all(errors.min(axis=0) < -0.8 * task.uncertainty)
    friction = [task.sample_environment(s).door_friction for s in range(50)]
    assert task.friction[0] <= min(friction) < max(friction) <= task.friction[1]


def test_estimate_is_nominal_not_truth(components):
    sim = components.simulator
    sim.reset(5)
    estimate = sim.estimate()
    assert np.array_equal(estimate.objects.position, components.task.estimate.position)
    assert not np.allclose(sim.env.cabinet_pose.position, estimate.objects.position)


def test_observation_is_the_papers_15_numbers_and_matches_pinocchio(components):
    sim = components.simulator
    sim.reset(0)
    obs = sim.observe()
    assert obs.vector().shape == (15,)
    assert np.isclose(np.linalg.norm(obs.ee_pose[3:]), 1.0) and obs.ee_pose[3] >= 0
    assert np.isclose(obs.object_joints[0], np.pi / 2, atol=1e-4)
    fk = components.planner.robot.frame_pose(obs.joints)
    assert np.allclose(fk.translation, obs.ee_pose[:3], atol=1e-4)


def test_door_stays_open_when_nothing_touches_it(components):
    sim = components.simulator
    sim.reset(3)
    for _ in range(40):
        sim.execute(sim.home)
    obs = sim.observe()
    assert obs.object_joints[0] > np.pi / 2 - 0.01
    assert np.allclose(obs.joints, sim.home, atol=0.02)


def test_door_closes_under_a_scripted_push(components):
    """Open loop: replay a push computed for the true cabinet pose, no feedback."""
    sim, planner, task = components.simulator, components.planner, components.task
    sim.reset(11)
    truth = sim.estimate()
    truth = type(truth)(truth.joints, truth.object_joints, sim.env.cabinet_pose)
    path = planner.plan_contact(truth, task.goal, Contact(distance=0.2, height=0.2))
    assert path is not None
    reference, _ = time_parameterise(
        path, planner.velocity_limit, planner.acceleration_limit, sim.control_dt
    )
    for q in reference:
        sim.execute(q)
    for _ in range(10):
        sim.execute(reference[-1])
    assert sim.observe().object_joints[0] < task.success_threshold


def test_bad_action_is_rejected(components):
    sim = components.simulator
    sim.reset(0)
    with pytest.raises(ValueError, match="finite joint targets"):
        sim.execute(np.full(7, np.nan))


def test_cabinet_pose_translation():
    pose = CabinetPose(np.array([1.0, 2.0, 3.0]), np.pi)
    assert np.allclose(pose.to_world([1.0, 0.0, 0.0]), [0.0, 2.0, 3.0])
    assert np.allclose(pose.translated([0.1, 0, 0]).position, [1.1, 2.0, 3.0])
