"""The Panda Hand in every simulator: an action's last number opens and closes it, observations
carry its fingers and whether they grasp the object's moving part, snapshots keep it."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from conftest import SIMULATORS, compose_config
from hydra.utils import instantiate

from mpl.jobs.components import build_components
from plugins.articulated import ArticulatedObject, moved_links

#: The door stands at 1.2 rad (door closing starts it at pi/2, its free edge 25 cm from the
#: robot's base): the hand fits around its free edge there.
DOOR = ("task.uncertainty=0", "task.initial_door_angle=1.2")
GRIP_DEPTH = 0.02  # how far in from the door's free edge the fingers close


def _edge_grasp(components, depth: float, q0: np.ndarray) -> np.ndarray:
    """The arm's joints with the fingers either side of the door, ``depth`` in from its free edge
    at mid-height, the hand pointing at the hinge (``depth`` < 0: out in front of the edge)."""
    sim, planner = components.simulator, components.planner
    state = sim.estimate()
    cabinet, g = state.objects, state.objects.geometry
    point, normal, along = planner.collision.surface_point(cabinet, float(state.object_joints[0]), g.door_width - depth,
                                                           g.door_height / 2, face=1)
    z, y = -along, -normal
    solved = planner.robot.ik(pin.SE3(np.column_stack([np.cross(y, z), y, z]), point - normal * g.door_thickness / 2),
                              q0, max_iters=500)
    assert solved.success
    return solved.q


@pytest.fixture(scope="module", params=SIMULATORS)
def at_the_edge(request):
    """Each simulator's world whose robot starts 8 cm out from the door's free edge, its fingers
    either side of the door, and the joints of the line in to the grip."""
    probe = build_components(compose_config(f"simulator={request.param}", *DOOR))
    probe.simulator.reset(0)
    start = _edge_grasp(probe, -0.08, probe.simulator.estimate().joints)
    cfg = compose_config(f"simulator={request.param}", *DOOR, f"simulator.home=[{','.join(map(str, start))}]")
    components = build_components(cfg)
    components.simulator.reset(0)
    line = [start]
    for depth in np.linspace(-0.08, GRIP_DEPTH, 21)[1:]:
        line.append(_edge_grasp(components, depth, line[-1]))
    return cfg, components, line


def _run(sim, joints: np.ndarray, opening: float | None, steps: int):
    for _ in range(steps):
        sim.execute(joints if opening is None else np.r_[joints, opening])
    return sim.observe()


def test_the_gripper_opens_to_the_commanded_width_and_holds_it(at_the_edge):
    _, components, line = at_the_edge
    sim = components.simulator
    sim.reset(0)
    assert np.allclose(sim.observe().fingers, 0.0, atol=1e-4)  # it starts closed
    for opening in (0.08, 0.03):
        obs = _run(sim, line[0], opening, 20)
        assert np.allclose(obs.fingers, opening / 2, atol=5e-4) and not obs.grasp  # nothing between them
    assert np.allclose(_run(sim, line[0], None, 10).fingers, 0.015, atol=5e-4)  # an arm-only action keeps it


def test_closing_on_the_door_grasps_it_and_opening_releases_it(at_the_edge):
    cfg, components, line = at_the_edge
    sim, thickness = components.simulator, components.simulator.estimate().objects.geometry.door_thickness
    sim.reset(0)
    for joints in line:
        sim.execute(np.r_[joints, 0.08])
    around = _run(sim, line[-1], 0.08, 5)
    assert not around.grasp and np.allclose(around.fingers, 0.04, atol=1e-3)  # around the door, touching neither face
    held = _run(sim, line[-1], 0.0, 20)
    assert held.grasp
    # Each finger stops at the door's face (MuJoCo's soft contacts let them a few mm into it).
    assert thickness - 0.006 < held.fingers.sum() <= thickness + 1e-3
    assert held.object_joints[0] == pytest.approx(1.2, abs=0.01)  # held, not pushed
    assert not _run(sim, line[-1], 0.08, 10).grasp


def test_a_snapshot_keeps_the_gripper(at_the_edge):
    cfg, components, line = at_the_edge
    sim = components.simulator
    sim.reset(0)
    _run(sim, line[0], 0.06, 10)
    snapshot = sim.snapshot()
    _run(sim, line[0], 0.0, 10)
    scratch = instantiate(cfg.simulator, task=components.task, _convert_="all")
    for world in (scratch, sim):  # a fresh world, and the one it was taken of, since closed
        world.restore(snapshot)
        assert np.allclose(_run(world, line[0], None, 10).fingers, 0.03, atol=5e-4)  # open, as it was
        assert abs(_run(world, line[0], 0.0, 20).fingers).max() < 0.006  # and it closes again (MuJoCo's limits give a little)


@pytest.mark.parametrize("action,message", [
    (lambda home: np.r_[home, 0.09], r"the gripper's opening \(an action's last number\) must be in \[0, 0.08\] m, got 0.09"),
    (lambda home: np.r_[home, -0.01], r"must be in \[0, 0.08\] m, got -0.01"),
    (lambda home: np.r_[home, np.nan], "action must be 7 finite joint targets, or those and the gripper's opening"),
    (lambda home: np.r_[home, 0.0, 0.0], "action must be 7 finite joint targets, or those and the gripper's opening"),
])
def test_a_bad_gripper_command_is_refused(components, action, message):
    sim = components.simulator
    sim.reset(0)
    with pytest.raises(ValueError, match=message):
        sim.execute(action(sim.home))


def test_moved_links_are_the_acted_joints_child_and_what_it_carries(tmp_path):
    def joint(name, kind, parent, child):
        return f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/></joint>'
    links = "".join(f'<link name="{n}"/>' for n in ("base", "frame", "door", "handle", "knob"))
    joints = (joint("hinge", "revolute", "base", "door"), joint("grip", "fixed", "door", "handle"),
              joint("cap", "fixed", "handle", "knob"), joint("post", "fixed", "base", "frame"))
    urdf = tmp_path / "door.urdf"
    urdf.write_text(f'<robot name="door">{links}{"".join(joints)}</robot>')
    assert moved_links(ArticulatedObject(urdf, "hinge", "door")) == {"door", "handle", "knob"}
    assert moved_links(ArticulatedObject(urdf, "grip", "door")) == {"handle", "knob"}
