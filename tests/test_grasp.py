"""Grasping skills: a handle on the generated cabinets, the push planner's grasp (down onto the
handle's bar, close, pull along the joint), and the skills drawer_open and door_open_grasp."""

from __future__ import annotations

import io
import pickle

import numpy as np
import pytest
from conftest import SIMULATORS, compose_config
from hydra.errors import InstantiationException
from hydra.utils import instantiate

from mpl.core.rng import stream
from mpl.jobs.components import build_components
from mpl.jobs.store import TRUSTED_PACKAGES, _TrustedUnpickler
from mpl.method.interfaces import Observation, Path, PlanningError
from plugins.cabinet import Handle
from plugins.drawer import DrawerOpenTask

SKILLS = ("drawer_open", "door_open_grasp")


@pytest.fixture(scope="module", params=SKILLS)
def skill(request):
    """Each grasping skill's plugins (SAPIEN), the cabinet where the robot believes it, and a plan for it."""
    components = build_components(compose_config(f"skill={request.param}", "task.uncertainty=0"))
    sim, planner = components.simulator, components.planner
    sim.reset(0)
    path = planner.plan(planner.sample_world(sim.estimate(), stream(0)), components.task.goal, stream(1))
    return request.param, components, path


def test_the_presets_choose_a_grasping_planner_and_a_handled_cabinet(skill):
    name, components, _ = skill
    assert components.planner.grasp is not None
    assert isinstance(components.task.geometry.handle, Handle)
    assert components.task.initial_object_joints[0] == 0.0  # closed


def test_a_grasp_comes_down_open_closes_with_the_arm_still_then_pulls(skill):
    _, components, path = skill
    planner, task = components.planner, components.task
    opening = planner.grasp.opening(0.012)  # the generated bar's thickness
    assert opening == pytest.approx(0.04)
    assert path.gripper[0] == pytest.approx(opening) and path.gripper[-1] == 0.0 and np.all(np.diff(path.gripper) <= 0)
    closing = np.flatnonzero((path.gripper < opening) & (path.gripper > 0))
    first, last = closing[0] - 1, closing[-1] + 1  # the grasp pose, and the last waypoint of the close
    assert np.allclose(path.joints[first : last + 1], path.joints[first], atol=1e-6)
    assert np.all(path.object_joints[: last + 1] == 0.0)
    goal = task.goal
    assert goal.object_joints[0] - goal.tolerance < path.object_joints[-1, 0] < goal.object_joints[0]  # open enough, not at the stop
    # The fingertips' centre on the bar's centre line, the hand pointing down: above it on the way in.
    (d0, d1, h0, h1, out), upright = planner._bar(task.estimate)
    assert not upright
    centre = planner._hand_target(task.estimate, 0.0, planner._grasp_sample(task.estimate, stream(0)),
                                  planner._relief(task.estimate, None)) * planner._hand_in_tcp.inverse()
    tcp = path.ee_poses[first, :3]
    assert tcp[2] == pytest.approx(centre.translation[2], abs=2e-3)
    assert path.ee_poses[1 + planner.n_approach - 1, 2] > tcp[2] + 0.05  # the pre-grasp pose stands above it
    assert centre.rotation[:, 2] @ np.array([0.0, 0.0, -1.0]) == pytest.approx(1.0)


def test_grasp_orientations_stay_in_the_reference_hemisphere(skill):
    _, components, path = skill
    assert np.all(path.ee_poses[:, 3:] @ components.task.reference_orientation > 0.2)


def _true_pose_grasp(steps: int, *overrides: str) -> tuple[bool, list[bool], set[tuple[int, ...]]]:
    """Environment 0's true-pose plan under ``overrides``, run for at most ``steps`` timesteps:
    whether it reached the goal, whether the fingers held the handle at each timestep, and the
    shapes of its actions."""
    components = build_components(compose_config(*overrides, "task.uncertainty=0"))
    sim, planner, task = components.simulator, components.planner, components.task
    sim.reset(0)
    policy = planner.make_policy(planner.plan(planner.sample_world(sim.estimate(), stream(0)), task.goal, stream(1)))
    obs = sim.observe()
    policy.enter(obs)
    held, shapes = [], set()
    for _ in range(steps):
        action = policy.act(obs)
        shapes.add(action.shape)
        sim.execute(action)
        obs = sim.observe()
        held.append(obs.grasp)
        if task.goal.reached(obs):
            break
    return task.goal.reached(obs), held, shapes


@pytest.mark.parametrize("simulator", SIMULATORS)
@pytest.mark.parametrize("name", SKILLS)
def test_a_true_pose_grasp_holds_the_handle_and_opens_the_object(name, simulator):
    reached, held, shapes = _true_pose_grasp(150, f"skill={name}", f"simulator={simulator}")
    assert reached and shapes == {(8,)}
    assert sum(held) >= 10  # the fingers held the handle on the pull


def test_a_level_bar_under_a_top_is_taken_from_the_side_and_held_on_the_pull():
    """Meta-World's drawer (object=metaworld_drawer_open, planner.grasp.side): the hand points at
    the front, its fingers close up and down on the bar, ``grasp.depth`` into them; in SAPIEN the
    true-pose plan opens the drawer, by the pull. The fingers may shut past the round bar (it
    slips deeper as they squeeze): caged between them and the palm, it is pulled all the same."""
    components = build_components(compose_config("object=metaworld_drawer_open", "task.uncertainty=0"))
    sim, planner, task = components.simulator, components.planner, components.task
    sim.reset(0)
    path = planner.plan(planner.sample_world(sim.estimate(), stream(0)), task.goal, stream(1))
    grasp = int(np.flatnonzero(path.gripper < path.gripper[0])[0]) - 1  # the waypoint where the close begins
    (d0, d1, h0, h1, out), upright = planner._bar(task.estimate)
    assert not upright and planner.grasp.side and planner.grasp.depth == 0.015
    assert planner._relief(task.estimate, None) == pytest.approx(out - (h1 - h0) / 2 - 0.015)
    hand = planner._hand_target(task.estimate, 0.0, path.info["contact"], planner._relief(task.estimate, None))
    assert abs(hand.rotation[2, 1]) == pytest.approx(1.0)  # the fingers close along the vertical
    assert abs(hand.rotation[2, 2]) < 1e-9  # pointing level, at the front
    assert np.allclose(path.ee_poses[grasp, :3], (hand * planner._hand_in_tcp.inverse()).translation, atol=2e-3)
    policy = planner.make_policy(path)
    shut = int(np.flatnonzero(policy.reference[2][:, 0] == 0.0)[0])
    obs = sim.observe()
    policy.enter(obs)
    before = []  # the drawer's opening while the hand has not yet shut
    for _ in range(200):
        sim.execute(policy.act(obs))
        obs = sim.observe()
        if policy._k < shut:
            before.append(float(obs.object_joints[0]))
        if task.goal.reached(obs):
            break
    assert task.goal.reached(obs) and max(before) < 0.005  # the pull opened it, not the approach


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_the_microwave_opens_by_its_upright_handle_within_the_episode(simulator):
    """Kitchen's microwave (object=kitchen_microwave_open): its 4 cm round bar, 0.475 m from the
    hinge, is taken from the side, held on the long pull and the door opened to 1.3 rad with time
    to spare. In MuJoCo it is held with an elliptic friction cone and the noslip solver: with its
    defaults the bar creeps out of the fingers (every episode's ending)."""
    grip = ["simulator.cone=elliptic", "simulator.noslip_iterations=10"] if simulator == "mujoco" else []
    reached, held, _ = _true_pose_grasp(180, "object=kitchen_microwave_open", f"simulator={simulator}", *grip)
    assert reached and sum(held) >= 50


def test_without_a_handle_a_grasp_is_a_planning_error():
    components = build_components(compose_config("skill=drawer_open", "task.uncertainty=0", "task.geometry.handle=null"))
    sim, planner = components.simulator, components.planner
    sim.reset(0)
    with pytest.raises(PlanningError, match="no handle to grasp at the contact"):
        planner.plan(sim.estimate(), components.task.goal, stream(1))


def test_the_drawer_opening_task_counts_open_from_its_threshold():
    task = instantiate(compose_config("skill=drawer_open").task)
    assert isinstance(task, DrawerOpenTask)
    assert task.goal.object_joints[0] == pytest.approx(0.34) and task.goal.tolerance == pytest.approx(0.34 - 0.272)
    assert task.initial_distance == pytest.approx(0.34) and task.progress.bounds == (0.0, pytest.approx(0.34))


@pytest.mark.parametrize("override,message", [
    ("task.success_threshold=0.34", "task.success_threshold must be a finite number in (0.0, 0.34), got 0.34"),
    ("task.initial_opening=-0.1", "task.initial_opening must be a finite number in [0, 0.34), got -0.1"),
    ("task.geometry.handle.standout=0.01", "task.geometry.handle.standout (0.01) must exceed its thickness (0.012)"),
    ("task.geometry.handle.length=0", "task.geometry.handle.length must be a finite number > 0, got 0"),
    ("planner.grasp.clearance=0", "planner.grasp.clearance must be a finite number > 0, got 0"),
])
def test_bad_grasp_settings_get_one_clear_error(override, message):
    with pytest.raises(InstantiationException) as error:
        build_components(compose_config("skill=drawer_open", override))
    assert message in str(error.value)


def test_a_path_holds_one_opening_per_waypoint():
    joints, objects, poses = np.zeros((3, 7)), np.zeros((3, 1)), np.zeros((3, 7))
    with pytest.raises(ValueError, match=r"one per waypoint \(3\), got shape \(2,\)"):
        Path(joints, objects, poses, gripper=np.zeros(2))


def test_the_references_openings_follow_the_paths_waypoints(skill):
    """Linear between the waypoints in the path's parameter: a cubic spline through them rang, the
    hand closing part-way on the approach and opening again."""
    _, components, path = skill
    openings = components.planner.make_policy(path).reference[2][:, 0]
    assert openings[0] == path.gripper[0] and openings[-1] == 0.0 and np.all(np.diff(openings) <= 0)
    assert np.all((openings == path.gripper[0]) | (openings == 0.0) | (np.diff(openings, prepend=openings[0]) < 0))


def test_the_pull_waits_until_the_hand_has_closed(skill):
    _, components, path = skill
    policy = components.planner.make_policy(path)
    ref_q, ref_obj, openings = policy.reference
    last, shut = len(ref_q) - 1, int(np.flatnonzero(openings[:, 0] == 0.0)[0])

    def step(fingers: float, grasp: bool) -> None:  # a robot on the reference, its fingers as given
        k = min(policy._k + 1, last)
        policy.act(Observation(np.zeros(7), ref_q[k], ref_obj[k], np.full(2, fingers / 2), grasp))

    policy.enter(Observation(np.zeros(7), ref_q[0], ref_obj[0], np.full(2, 0.02), False))
    for _ in range(len(ref_q)):
        step(0.02, False)  # still closing: neither holding nor shut
    assert policy._k == shut
    step(0.012, True)  # closed on the bar
    assert policy._k > shut
    policy.enter(Observation(np.zeros(7), ref_q[shut], ref_obj[shut], np.zeros(2), False))
    step(0.0, False)  # shut on nothing: it goes on (and the episode counts a missed grasp)
    assert policy._k > shut


def _commands(policy, offset: float) -> list[float]:
    """The hand's commands of ``policy`` for a robot that follows its reference ``offset`` rad off on joint 1."""
    ref_q, ref_obj, _ = policy.reference
    last = len(ref_q) - 1

    def observed(k: int) -> Observation:
        return Observation(np.zeros(7), ref_q[min(k, last)] + offset * np.eye(7)[0], ref_obj[min(k, last)])

    policy.enter(observed(0))
    return [float(policy.act(observed(policy._k + 1))[-1]) for _ in range(len(ref_q) + 20)]


def test_the_hand_closes_only_once_the_arm_has_arrived_where_the_plan_closes_it(skill):
    _, components, path = skill
    opening = float(path.gripper[0])
    assert min(_commands(components.planner.make_policy(path), 0.0)) == 0.0  # on the reference: it closes
    assert min(_commands(components.planner.make_policy(path), 0.05)) == opening  # 0.05 rad off: it waits, open


def test_a_grasp_plan_loads_from_the_plan_cache(skill):
    """The cache's unpickler takes classes of trusted packages and numpy arrays only: a plan that
    held a numpy scalar (the grasp's contact) was unreadable, so every run planned again."""
    _, components, path = skill
    policy = components.planner.make_policy(path)
    loaded = _TrustedUnpickler(io.BytesIO(pickle.dumps(policy)), TRUSTED_PACKAGES).load()
    assert np.array_equal(loaded.path.gripper, path.gripper) and loaded.path.info["contact"] == path.info["contact"]
