"""The door-push planner: IK, joint limits, collisions, toppra limits, and the tracking policy."""

import dataclasses
import pickle

import numpy as np
import pinocchio as pin
import pytest

from mpl.core.checks import ConfigError
from mpl.core.rng import stream
from mpl.jobs.components import build_components, build_task
from mpl.method.ensemble import create_ensemble
from mpl.method.interfaces import PlanningError
from plugins.articulated import Layout, write_urdf
from plugins.panda import solve_damped
from plugins.push import PushPlanner
from plugins.push.collision import CabinetCollisionModel, bounding_box, box_corners
from plugins.push.planner import Contact, Failure
from tests.conftest import compose_config


@pytest.fixture(scope="module")
def planned(components):
    sim, planner = components.simulator, components.planner
    sim.reset(21)
    rng = stream(0, "planner-test")
    hypothesis = planner.sample_world(sim.estimate(), rng)
    path = planner.plan(hypothesis, components.task.goal, rng)
    return hypothesis, path


def test_sample_world_draws_within_the_uncertainty(components):
    sim, planner, task = components.simulator, components.planner, components.task
    sim.reset(0)
    estimate = sim.estimate()
    rng = stream(1)
    offsets = np.array([planner.sample_world(estimate, rng).objects.pose.position - estimate.objects.pose.position for _ in range(100)])
    assert np.all(np.abs(offsets) <= task.uncertainty) and offsets.std(axis=0).min() > task.uncertainty / 3


def test_path_starts_at_the_current_state_and_ends_closed(components, planned):
    hypothesis, path = planned
    assert np.allclose(path.joints[0], hypothesis.joints)
    assert path.object_joints[0, 0] == pytest.approx(np.pi / 2)
    assert path.object_joints[-1, 0] < 0  # pushes a little past the closed plane
    assert path.ee_poses.shape == (len(path), 7)


def test_plan_orientations_are_continuous_and_in_the_reference_hemisphere(components, planned):
    _, path = planned
    quats = path.ee_poses[:, 3:]
    assert np.allclose(np.linalg.norm(quats, axis=1), 1)
    assert np.all(quats @ components.task.reference_orientation > 0.5)
    assert np.abs(np.diff(quats, axis=0)).max() < 0.2


def test_ik_reaches_every_push_waypoint(components, planned):
    planner = components.planner
    hypothesis, path = planned
    contact = path.info["contact"]
    n_push = planner.n_push
    for q, angle in zip(path.joints[-n_push:], path.object_joints[-n_push:, 0]):
        target = planner._hand_target(hypothesis.objects, angle, contact, 0.0)
        reached = planner.robot.frame_pose(q, planner.robot.hand_frame)
        error = pin.log6(reached.actInv(target)).vector
        assert np.linalg.norm(error) < 1e-3


def test_ik_result_reports_its_error(components):
    robot = components.planner.robot
    q0 = np.array(components.simulator.home)
    target = robot.frame_pose(q0, robot.hand_frame)
    target.translation = target.translation + np.array([0.05, 0.05, -0.05])
    result = robot.ik(target, q0, robot.hand_frame)
    assert result.success and result.error < 1e-4
    far = pin.SE3(target.rotation, np.array([3.0, 0.0, 0.5]))
    assert not robot.ik(far, q0, robot.hand_frame).success


def test_plan_respects_joint_limits_and_jumps(components, planned):
    planner = components.planner
    _, path = planned
    assert np.all(path.joints >= planner.robot.lower - 1e-9)
    assert np.all(path.joints <= planner.robot.upper + 1e-9)
    assert np.abs(np.diff(path.joints, axis=0)).max() <= planner.max_joint_jump


def test_plan_is_collision_free_in_the_planners_model(components, planned):
    planner = components.planner
    hypothesis, path = planned
    planner.collision.set_cabinet(hypothesis.objects)
    for q, angle in zip(path.joints, path.object_joints[:, 0]):
        assert planner.collision.colliding_pairs(q, angle) == []


def test_collision_model_detects_the_arm_in_a_closer_cabinet(components, planned):
    """The same path against a cabinet 8 cm closer drives the arm into it: that is detected."""
    planner = components.planner
    hypothesis, path = planned
    pushed_into = hypothesis.objects.translated([-0.08, 0.0, 0.0])
    planner.collision.set_cabinet(pushed_into)
    hits = [p for q, a in zip(path.joints, path.object_joints[:, 0]) for p in planner.collision.colliding_pairs(q, a)]
    assert any("cabinet" in b for _, b in hits)


def test_toppra_trajectory_respects_velocity_limits(components, planned):
    planner = components.planner
    _, path = planned
    policy = planner.make_policy(path)
    reference, *_ = policy.reference
    velocity = np.abs(np.diff(reference, axis=0)) / planner.control_dt
    assert np.all(velocity <= planner.velocity_limit / 0.98 * 1.005)
    assert np.allclose(reference[0], path.joints[0], atol=1e-6)
    assert np.allclose(reference[-1], path.joints[-1], atol=1e-6)


def test_policy_time_parameterises_when_entered_not_when_pickled(components, planned):
    sim, planner = components.simulator, components.planner
    _, path = planned
    policy = planner.make_policy(path)
    assert policy._reference is None  # scoring a plan must not pay for toppra
    loaded = pickle.loads(pickle.dumps(policy))
    assert policy._reference is None and loaded._reference is None  # nor saving it to the plan cache
    sim.reset(21)
    obs = sim.observe()
    policy.enter(obs)
    loaded.enter(obs)
    assert np.array_equal(policy.act(obs), loaded.act(obs))
    assert all(np.array_equal(a, b) for a, b in zip(policy.reference, loaded.reference))
    entered = pickle.loads(pickle.dumps(policy))  # an entered plan keeps its reference
    assert entered._reference is not None and np.array_equal(entered.reference[0], policy.reference[0])


def test_infeasible_hypothesis_raises(components):
    sim, planner = components.simulator, components.planner
    sim.reset(0)
    estimate = sim.estimate()
    far = type(estimate)(estimate.joints, estimate.object_joints, estimate.objects.translated([2.0, 0, 0]))
    with pytest.raises(PlanningError, match="no feasible push"):
        planner.plan(far, components.task.goal, stream(0))


def test_policy_acts_from_any_state_towards_its_path(components, planned):
    sim, planner = components.simulator, components.planner
    _, path = planned
    policy = planner.make_policy(path)
    sim.reset(21)
    obs = sim.observe()
    mid = len(path) // 2
    off_path = type(obs)(obs.ee_pose, path.joints[mid] + 0.05, path.object_joints[mid])
    assert abs(policy.locate(off_path) - mid) <= 1
    policy.enter(off_path)
    action = policy.act(off_path)
    assert np.all(np.isfinite(action)) and action.shape == (7,)
    # The action pulls the joints back towards the path, by at most max_step.
    assert np.linalg.norm(action - path.joints[mid]) < np.linalg.norm(off_path.joints - path.joints[mid]) + 0.05
    assert np.abs(action - off_path.joints).max() <= planner.gains.max_step + 1e-12
    assert 0.3 < policy.phase < 0.8


def test_perturb_shifts_the_end_effector_path(components, planned):
    planner = components.planner
    _, path = planned
    shifted = planner.perturb(path, 0.05, stream(3))
    delta = shifted.ee_poses[-1, :3] - path.ee_poses[-1, :3]
    assert 0 < np.abs(delta).max() <= 0.05 + 1e-3
    assert shifted.info["contact"] == path.info["contact"]


def test_contact_sample_is_on_the_door(components, planned):
    planner = components.planner
    # Fractions of the generated door's face: exactly the metres they were chosen as.
    assert (planner.contact_distance, planner.contact_height) == ((0.08, 0.26), (0.1, 0.3))
    _, path = planned
    contact: Contact = path.info["contact"]
    assert planner.contact_distance[0] <= contact.distance <= planner.contact_distance[1]
    assert planner.contact_height[0] <= contact.height <= planner.contact_height[1]


def test_hypotheses_carry_yaw_and_width_errors_when_on(components):
    from plugins.cabinet import CabinetDoorTask

    task, planner, sim = components.task, components.planner, components.simulator
    on = CabinetDoorTask(task.geometry, task.estimate.pose.position, task.estimate.pose.yaw, task.uncertainty,
                         task.friction, task.damping, task.success_threshold, yaw_uncertainty=0.1,
                         width_uncertainty=0.03)
    saved = planner.task
    planner.task = planner.collision.task = on
    try:
        sim.reset(0)
        rng = stream(4)
        hypothesis = planner.sample_world(sim.estimate(), rng)
        cabinet = hypothesis.objects
        assert cabinet.pose.yaw != task.estimate.pose.yaw and cabinet.geometry.width != task.geometry.width
        path = planner.plan(hypothesis, task.goal, rng)
        planner.collision.set_cabinet(cabinet)
        assert np.isclose(planner.collision.object.leaf.size[0], cabinet.geometry.width)
        assert all(planner.collision.colliding_pairs(q, a) == [] for q, a in zip(path.joints, path.object_joints[:, 0]))
        contact = path.info["contact"]
        final = planner._hand_target(cabinet, path.object_joints[-1, 0], contact, 0.0)
        reached = planner.robot.frame_pose(path.joints[-1], planner.robot.hand_frame)
        assert np.linalg.norm(reached.translation - final.translation) < 1e-3
    finally:
        planner.task = planner.collision.task = saved
        planner.collision.set_cabinet(task.estimate)


def test_damped_solve_is_numpys_solve():
    rng = np.random.default_rng(0)
    for _ in range(50):
        jac = rng.normal(size=(6, 7))
        system, rhs = jac @ jac.T + 1e-4 * np.eye(6), rng.normal(size=6)
        assert np.array_equal(solve_damped(system, rhs), np.linalg.solve(system, rhs))


def test_world_placements_follow_the_placed_cabinet(components, planned):
    collision = components.planner.collision
    cabinet = planned[0].objects
    offset = np.array([0.05, -0.02, 0.01])
    collision.set_cabinet(cabinet)
    before = [m.translation.copy() for m in collision.world_placements(cabinet, 0.7)]
    moved = cabinet.translated(offset)
    collision.set_cabinet(moved)
    after = [m.translation for m in collision.world_placements(moved, 0.7)]
    assert all(np.allclose(b + offset, a) for b, a in zip(before, after))
    twin = moved.translated(np.zeros(3))  # equal to the placed cabinet but not it: placed afresh, the same
    assert all(np.allclose(m.translation, a) for m, a in zip(collision.world_placements(twin, 0.7), after))


def _moved(estimate, offset):
    return type(estimate)(estimate.joints, estimate.object_joints, estimate.objects.translated(offset))


def test_an_object_out_of_reach_says_why_no_plan_was_found_and_what_to_try():
    """The ensemble's error counts the planner's failed contact samples by cause and names the keys to change."""
    far = build_components(compose_config("task.nominal_position=[1.5,-0.4,0.0]"))
    sim, planner = far.simulator, far.planner
    sim.reset(0)
    with pytest.raises(PlanningError) as err:
        list(create_ensemble(planner, sim.estimate(), far.task.goal, size=1, seed=(0,), max_hypotheses=2))
    message, causes = str(err.value), err.value.causes
    assert message.startswith("no feasible plan for 2 world hypotheses")
    assert sum(causes.values()) == 2 * planner.max_attempts and all(c.startswith("no IK solution") for c in causes)
    for cause, n in causes.items():
        assert f"{cause} ({n})" in message
    for key in ("task.nominal_position=[1.5, -0.4, 0]", "planner.contact_distance=[0.2285714285714286, 0.7428571428571429]",
                "planner.contact_height",
                "planner.max_attempts, now 20", "ensemble.max_hypotheses, now 2"):
        assert key in message


def test_a_planning_error_counts_joint_jumps_and_collisions(components, monkeypatch):
    sim, planner, goal = components.simulator, components.planner, components.task.goal
    sim.reset(0)
    monkeypatch.setattr(planner, "max_joint_jump", 1e-3)
    with pytest.raises(PlanningError) as err:
        planner.plan(sim.estimate(), goal, stream(0))
    assert set(err.value.causes) == {"a joint jump over planner.max_joint_jump on the insert"}
    assert "a larger planner.max_joint_jump (now 0.001)" in str(err.value)
    assert pickle.loads(pickle.dumps(err.value)).causes == err.value.causes  # what a worker sends back
    monkeypatch.undo()
    with pytest.raises(PlanningError) as err:
        planner.plan(_moved(sim.estimate(), [-0.4, 0.4, 0]), goal, stream(0))  # so near that the arm sweeps the cabinet
    assert err.value.causes["a collision on the approach"] > 0
    assert "planner.approach_offset=0.08" in str(err.value) and "task.nominal_position" in str(err.value)


def _with_cube(components, cabinet, center, size):
    """The planner's collision model of the default cabinet with a cube of edge ``size`` fixed to
    its body, centred at ``center`` (world) when the cabinet stands where ``cabinet`` does."""
    root = pin.SE3(cabinet.pose.rotation(), np.asarray(cabinet.pose.position, dtype=float))
    x, y, z = root.actInv(center)
    cube = (f'<link name="obstacle"><collision><origin xyz="{x} {y} {z}"/><geometry><box size="{size} {size} {size}"/>'
            '</geometry></collision></link><joint name="obstacle_mount" type="fixed"><parent link="body"/>'
            '<child link="obstacle"/></joint></robot>')
    urdf = write_urdf(components.task.articulated_object(cabinet.geometry).text().replace("</robot>", cube))
    task = build_task(compose_config(f"task.object.urdf={urdf}"))
    # The generated cabinet's layout: the cube, fixed to the body, is no part of the object's front.
    task._user = dataclasses.replace(task._user, layout=Layout())
    model = CabinetCollisionModel(components.planner.robot, task, ["panda_hand", "panda_leftfinger", "panda_rightfinger"])
    model.set_cabinet(cabinet)
    return model


def test_a_collision_between_waypoints_rejects_the_contact(components, planned, monkeypatch):
    """A 5 mm cube where the fingertips pass halfway through the approach's last motion, clear of
    every waypoint: the straight joint-space motion between two of them passes through it."""
    planner = components.planner
    hypothesis, path = planned
    k = planner.n_approach  # the approach's last waypoint
    halfway = (path.joints[k - 1] + path.joints[k]) / 2
    model = _with_cube(components, hypothesis.objects, planner.robot.frame_pose(halfway).translation, 0.005)
    angles = path.object_joints[:, 0]
    assert all(model.colliding_pairs(q, a) == [] for q, a in zip(path.joints, angles))
    assert model.colliding_pairs(halfway, angles[k]) != []
    assert model.first_colliding_motion(path.joints, angles, planner.collision_resolution) == k
    monkeypatch.setattr(planner, "collision", model)
    assert planner._plan_contact(hypothesis, components.task.goal, path.info["contact"]) == Failure("a collision", "on the approach")


def test_a_path_cut_before_a_colliding_waypoint_keeps_its_checked_prefix(components, planned):
    """A 5 mm cube at the fingertips of the last waypoint: uncut, the path collides at the first
    waypoint that meets it; cut there (a push that may stop before it), it keeps the waypoints
    before it and is clear; cut
    at a waypoint with the cube where a motion passes, that motion's collision still counts."""
    planner = components.planner
    hypothesis, path = planned
    n, k = len(path), planner.n_approach
    angles = path.object_joints[:, 0]
    resolution = planner.collision_resolution
    last = _with_cube(components, hypothesis.objects, planner.robot.frame_pose(path.joints[-1]).translation, 0.005)
    j = next(i for i, (q, a) in enumerate(zip(path.joints, angles)) if last.colliding_pairs(q, a))
    assert j > k
    assert last.first_collision(path.joints, angles, resolution) == (n, j)
    assert last.first_collision(path.joints, angles, resolution, cut=lambda i: i == j) == (j, None)
    assert last.first_collision(path.joints, angles, resolution, cut=lambda i: i != j) == (n, j)
    halfway = (path.joints[k - 1] + path.joints[k]) / 2
    between = _with_cube(components, hypothesis.objects, planner.robot.frame_pose(halfway).translation, 0.005)
    assert between.first_collision(path.joints, angles, resolution, cut=lambda i: i == k) == (k, None)
    assert between.first_collision(path.joints, angles, resolution, cut=lambda i: i == n - 1) == (n, k)


def _shape_corners(robot, q):
    """The corners of every robot collision shape's box in the world at ``q``, from Pinocchio's own placements."""
    data = robot.geom.createData()
    pin.updateGeometryPlacements(robot.model, robot.model.createData(), robot.geom, data, q)
    return np.hstack([box_corners(data.oMg[i], *bounding_box(g.geometry)) for i, g in enumerate(robot.geom.geometryObjects)])


def test_motions_are_checked_wherever_the_robot_has_moved_the_resolution(components, planned, monkeypatch):
    """Between consecutive checked configurations of the default plan no corner of a robot
    shape's box moves further than planner.collision_resolution, the door's angle going along
    linearly; the plan passes."""
    planner = components.planner
    collision = planner.collision
    hypothesis, path = planned
    collision.set_cabinet(hypothesis.objects)
    angles = path.object_joints[:, 0]
    checked = []
    monkeypatch.setattr(collision, "collides", lambda q, a: checked.append((q, a)) or False)
    assert collision.first_colliding_motion(path.joints, angles, planner.collision_resolution) is None
    pieces = collision.pieces(path.joints, planner.collision_resolution)
    assert len(checked) == (pieces - 1).sum() > len(path)
    inner = iter(checked)
    for i, n in enumerate(pieces, 1):
        configurations = [(path.joints[i - 1], angles[i - 1]), *(next(inner) for _ in range(n - 1)), (path.joints[i], angles[i])]
        assert np.allclose(np.diff([a for _, a in configurations]), (angles[i] - angles[i - 1]) / n)
        corners = [_shape_corners(planner.robot, q) for q, _ in configurations]
        assert max(np.linalg.norm(b - a, axis=0).max() for a, b in zip(corners, corners[1:])) <= planner.collision_resolution


def test_joint_placements_are_pinocchios_forward_kinematics(components):
    robot = components.planner.robot
    qs = np.random.default_rng(5).uniform(robot.lower, robot.upper, size=(20, 7))
    placements = robot.joint_placements(qs)
    for q, batch in zip(qs, placements):
        pin.forwardKinematics(robot.model, robot.data, q)
        assert np.allclose([m.homogeneous for m in robot.data.oMi], batch, atol=1e-12)


def test_the_sweeps_bounds_leave_out_only_pairs_the_configurations_would(monkeypatch):
    """LIBERO's wooden cabinet (27 static boxes): the pairs left out of a path's checks are the
    same with the bounds of the robot's sweep tried first as with every pair tried at every
    configuration, and the bounds alone leave most of the robot's pairs with static boxes out."""
    c = build_components(compose_config("object=libero_wooden_cabinet", "simulator=mujoco", "task.uncertainty=0"))
    c.simulator.reset(0)
    rng = stream(0, "sweep-bounds")
    hypothesis = c.planner.sample_world(c.simulator.estimate(), rng)
    path = c.planner.plan(hypothesis, c.task.goal, rng)
    collision = c.planner.collision
    collision.set_cabinet(hypothesis.objects)
    angle = float(path.object_joints[0, 0])
    _, placements = collision._pieces(path.joints, c.planner.collision_resolution)
    bounds = CabinetCollisionModel._near_the_sweep
    kept: list[tuple[int, int]] = []

    def counted(self, centers, first, second, static):
        tried = bounds(self, centers, first, second, static)
        kept.append((len(tried), int(np.sum(second >= len(self._shapes[0])))))
        return tried

    monkeypatch.setattr(CabinetCollisionModel, "_near_the_sweep", counted)
    bounded = collision._pairs_apart(placements, angle)
    monkeypatch.setattr(CabinetCollisionModel, "_near_the_sweep", lambda self, centers, first, *_: np.arange(len(first)))
    assert collision._pairs_apart(placements, angle) == bounded
    (tried, with_static), = kept
    total = len(collision._candidates(angle)[0])
    assert with_static > 300 and total - tried > with_static / 2, (total, tried, with_static)


def test_a_configurations_placements_and_corners_do_not_depend_on_its_batch(components):
    """Each row's joint placements and link corners are bitwise the same computed alone or among
    others: a motion's pieces (and so the configurations checked) do not depend on the path around it."""
    collision = components.planner.collision
    qs = np.random.default_rng(6).uniform(collision.robot.lower, collision.robot.upper, size=(9, 7))
    placements, corners = collision.robot.joint_placements(qs), collision.link_corners(qs)
    for i, q in enumerate(qs):
        assert np.array_equal(collision.robot.joint_placements(q)[0], placements[i])
        assert np.array_equal(collision.link_corners(qs[i:i + 3])[0], corners[i])


def test_pairs_left_out_of_a_paths_checks_never_collide(components, planned):
    """The pairs whose boxes stand apart (left out of a path's checks) are never among those coal
    finds colliding, at 400 random configurations (many in self-collision, some in the cabinet);
    on the default plan most pairs are left out, and the plan's verdict is the full check's."""
    planner = components.planner
    collision = planner.collision
    hypothesis, path = planned
    collision.set_cabinet(hypothesis.objects)
    angles = path.object_joints[:, 0]
    names = [g.name for g in collision.geom.geometryObjects]
    index = {(names[p.first], names[p.second]): n for n, p in enumerate(collision.geom.collisionPairs)}
    rng = np.random.default_rng(7)
    qs = np.vstack([rng.uniform(collision.robot.lower, collision.robot.upper, size=(300, 7)),
                    path.joints[rng.integers(len(path.joints), size=100)] + rng.normal(0, 0.3, size=(100, 7))])
    seen = 0
    for q in qs:
        colliding = {index[pair] for pair in collision.colliding_pairs(q, angles[0])}
        apart = set(collision._pairs_apart(collision.robot.joint_placements(q), float(angles[0])))
        assert not colliding & apart
        seen += len(colliding - apart)
    assert seen > 50  # the test met collisions of the pairs it could have left out
    _, placements = collision._pieces(path.joints, planner.collision_resolution)
    assert len(collision._pairs_apart(placements, float(angles[0]))) > len(index) / 2
    assert collision.first_collision(path.joints, angles, planner.collision_resolution) == (len(path), None)
    assert all(collision.data.activeCollisionPairs)  # every pair is checked again after the path


def test_a_collision_resolution_must_be_positive(components):
    with pytest.raises(ConfigError, match=r"planner.collision_resolution must be a finite number > 0, got 0"):
        PushPlanner(components.task, 0.05, collision_resolution=0)
