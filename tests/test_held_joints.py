"""An object's other joints: held rigid at a value (task.object.hold, default their rest value) or
passive (task.object.passive), alike in every simulator and in the planner's collision model.

The fixture is a door hinged at its bottom edge, which gravity opens, with a latch bar that
catches it at about 0.044 rad unless turned flat (tests/fixtures/latched_door.xml)."""

from pathlib import Path

import numpy as np
import pytest
from hydra.utils import instantiate
from scipy.spatial.transform import Rotation

from mpl.core.checks import ConfigError
from plugins.cabinet import CabinetDoorTask
from plugins.held_joints import rest_value
from tests.conftest import SIMULATORS, compose_config

FIXTURES = Path(__file__).parent / "fixtures"
DOOR = FIXTURES / "latched_door.xml"
#: The door starts ajar, below the angle where the latch catches it; hinge dynamics fixed.
SETTINGS = ("task.object.joint=hinge", "task.uncertainty=0", "task.initial_door_angle=0.03",
            "task.success_threshold=0.005", "task.friction=[0.01,0.01]", "task.damping=[0.1,0.1]",
            "task.nominal_position=[1.0,-0.4,0.0]")
CATCH = 0.044  # rad: the latch at 0 catches the door here


def _world(simulator: str, *overrides: str, path: Path = DOOR):
    from mpl.jobs.components import build_simulator

    cfg = compose_config(f"simulator={simulator}", f"task.object.file={path}", *SETTINGS, *overrides)
    world = build_simulator(cfg, instantiate(cfg.task, _convert_="all"))
    world.reset(4)
    return world


def _latch_angle(world) -> float:
    """The latch's turn about the door's normal, from the two bodies' poses."""
    poses = world.body_poses()
    door, latch = (Rotation.from_quat(poses[f"latched_door/{b}"][3:], scalar_first=True) for b in ("door", "latch"))
    turn = (door.inv() * latch).as_rotvec()
    assert np.abs(turn[1:]).max() < 1e-5  # about the latch's axis (the door's x) only
    return float(turn[0])


def _run(world, steps: int = 20) -> tuple[list[float], list[float]]:
    """The door's and the latch's angles over ``steps`` control periods, the robot holding still."""
    home, doors, latches = world.observe().joints, [], []
    for _ in range(steps):
        world.execute(home)
        doors.append(float(world.observe().object_joints[0]))
        latches.append(_latch_angle(world))
    return doors, latches


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_held_latch_stays_at_its_value_and_decides_whether_the_door_falls_open(simulator):
    """Held at its default (its rest value, 0) the latch catches the door; held flat the door
    falls to its limit; either way the latch stays at its value to 1e-3 throughout."""
    closed_doors, closed_latch = _run(_world(simulator))
    open_doors, open_latch = _run(_world(simulator, "task.object.hold={latch: 1.57}"))
    assert max(closed_doors) < CATCH + 0.005 and closed_doors[-1] > 0.03
    assert open_doors[-1] > 1.3
    assert np.abs(closed_latch).max() < 1e-3
    assert np.abs(np.array(open_latch) - 1.57).max() < 1e-3


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_passive_latch_keeps_its_own_dynamics_and_falls(simulator):
    """Its centre of mass off its hinge, a passive latch turns under gravity from its rest value."""
    world = _world(simulator, "task.object.passive=[latch]")
    assert abs(_latch_angle(world)) < 1e-6
    _, latches = _run(world, 10)
    assert latches[-1] < -0.1


def test_a_passive_joint_starts_at_its_rest_value_in_every_simulator_and_in_the_planner(tmp_path):
    """A latch range that excludes 0 ([0.3, 1.6]): its rest value is 0.3 in the worlds (before any
    step) and in the collision model's placements; held, it is the same value by default."""
    from plugins.push.collision import load_object

    path = tmp_path / "door.xml"
    path.write_text(DOOR.read_text().replace('range="-1.6 1.6"', 'range="0.3 1.6"'))
    for simulator in SIMULATORS:
        for kind in ("task.object.passive=[latch]", "task.object.hold=null"):
            assert _latch_angle(_world(simulator, kind, path=path)) == pytest.approx(0.3, abs=1e-6), (simulator, kind)
    task = CabinetDoorTask({}, (1.0, -0.4, 0.0), np.pi, 0.0, (0.01, 0.01), (0.1, 0.1), 0.005, initial_door_angle=0.03,
                           object={"file": str(path), "joint": "hinge", "passive": ["latch"]})
    model = load_object(task.articulated_object(task.geometry))
    names = [g.name for g in model.geom.geometryObjects]
    placements = model.placements(0.0)
    door, bar = (placements[next(i for i, n in enumerate(names) if n.startswith(f"latched_door/{link}"))]
                 for link in ("door", "latch"))
    turn = Rotation.from_matrix(door.rotation.T @ bar.rotation).as_rotvec()
    assert turn == pytest.approx([0.3, 0.0, 0.0], abs=1e-9)


def test_the_collision_model_places_a_held_link_at_its_value():
    """The planner's bar: turned 1.57 rad about the door's normal, its centre where the file's
    latch at 1.57 puts it, at every door angle (the held joint is a fixed joint of the URDF)."""
    from plugins.push.collision import load_object

    task = CabinetDoorTask({}, (1.0, -0.4, 0.0), np.pi, 0.0, (0.01, 0.01), (0.1, 0.1), 0.005, initial_door_angle=0.03,
                           object={"file": str(DOOR), "joint": "hinge", "hold": {"latch": 1.57}})
    obj = task.articulated_object(task.geometry)
    assert 'name="latch" type="fixed"' in obj.text()
    model = load_object(obj)
    names = [g.name for g in model.geom.geometryObjects]
    door_i, bar_i = (next(i for i, n in enumerate(names) if n.startswith(f"latched_door/{link}")) for link in ("door", "latch"))
    for angle in (0.0, 0.7):
        placements = model.placements(angle)
        door, bar = placements[door_i], placements[bar_i]
        relative = door.inverse() * bar  # the door geom's centre is (0.01, 0, 0.2) in the door frame
        expected_centre = np.array([0.03, 0.0, 0.4]) - [0.01, 0.0, 0.2] + Rotation.from_rotvec([1.57, 0, 0]).apply([0, 0.006, 0.03])
        assert relative.translation == pytest.approx(expected_centre, abs=1e-9)
        assert Rotation.from_matrix(relative.rotation).as_rotvec() == pytest.approx([1.57, 0.0, 0.0], abs=1e-9)


def test_the_rest_value_is_zero_clipped_into_the_limits():
    assert (rest_value(-1.0, 1.0), rest_value(0.3, 1.6), rest_value(-1.6, -0.2), rest_value(-np.inf, np.inf)) == (
        0.0, 0.3, -0.2, 0.0)


@pytest.mark.parametrize("hold, passive, message", [
    ({"lock": 0.1}, [], r"task.object.hold: no movable joint 'lock' in .*; its other movable joints: \['latch'\]"),
    ({}, ["lock"], r"task.object.passive: no movable joint 'lock' .*\['latch'\]"),
    ({"hinge": 0.1}, [], r"task.object.hold: 'hinge' is the acted joint \(task.object.joint\)"),
    ({}, ["hinge"], r"task.object.passive: 'hinge' is the acted joint"),
    ({"latch": 2.0}, [], r"task.object.hold.latch must be a finite number in \[-1.6, 1.6\], got 2.0"),
    ({"latch": float("nan")}, [], r"task.object.hold.latch must be a finite number .*, got nan"),
    ({"latch": "open"}, [], r"task.object.hold.latch must be a finite number .*, got 'open'"),
    ({"latch": 0.1}, ["latch"], r"task.object.hold and task.object.passive both name \['latch'\]"),
    ([0.1], [], r"task.object.hold must map joint names to values"),
    ({}, "latch", r"task.object.passive must be a list of joint names"),
])
def test_bad_hold_or_passive_gets_one_clear_error_naming_the_key(hold, passive, message):
    with pytest.raises(ConfigError, match=message):
        CabinetDoorTask({}, (1.0, -0.4, 0.0), np.pi, 0.0, (0.01, 0.01), (0.1, 0.1), 0.005, initial_door_angle=0.03,
                        object={"file": str(DOOR), "joint": "hinge", "hold": hold, "passive": passive})


def test_the_generated_object_takes_no_hold():
    with pytest.raises(ConfigError, match=r"task.object.hold and task.object.passive name joints of a task.object.file"):
        CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05, object={"hold": {"door_hinge": 0}})


def test_the_held_values_reach_the_result_keys_and_mujocos_native_file():
    """Episodes and plans are keyed by the task's config, hold included; the object MuJoCo reads
    natively carries the held values (the URDF the others read has the joint fixed)."""
    from mpl.jobs.store import episode_key, plan_key_base

    keys = set()
    objects = set()
    for hold in ("null", "{latch: 1.57}", "{latch: 1.0}"):
        cfg = compose_config(f"task.object.file={DOOR}", *SETTINGS, f"task.object.hold={hold}")
        task = instantiate(cfg.task, _convert_="all")
        keys.add((episode_key(cfg, "", task.assets), plan_key_base(cfg, task.assets)))
        obj = task.articulated_object(task.geometry)
        objects.add((obj.urdf, obj.native.held))
    assert len(keys) == len(objects) == 3


def test_mujocos_native_hold_and_the_urdfs_fixed_joint_put_the_held_door_alike():
    """The two-door fixture's right door (its hinge's zero shifted by `ref`, its body turned by an
    euler angle, angles in degrees) held at 0.7 rad: MuJoCo, which reads the file with the joint
    deleted and the body posed, puts it where SAPIEN and PyBullet put the converted URDF's link."""
    from mpl.jobs.components import build_simulator

    poses = {}
    for simulator in SIMULATORS:
        cfg = compose_config(f"simulator={simulator}", f"task.object.file={FIXTURES / 'cabinet_two_doors.xml'}",
                             "task.object.joint=left_hinge", "task.uncertainty=0", "task.object.hold={right_hinge: 0.7}")
        world = build_simulator(cfg, instantiate(cfg.task, _convert_="all"))
        world.reset(4)
        poses[simulator] = world.body_poses()["two_door_cabinet/right_door"]
    door = Rotation.from_quat(poses["mujoco"][3:], scalar_first=True)
    # The task's yaw pi (the carcass's 5-degree turn is its front's, which faces the robot); the door's 10 degrees more.
    body = Rotation.from_euler("z", np.pi)
    assert (body.inv() * door).as_rotvec() == pytest.approx([0, 0, np.radians(10) + 0.7 + np.radians(10)], abs=1e-6)
    for simulator in ("sapien", "pybullet"):
        assert np.abs(poses[simulator][:3] - poses["mujoco"][:3]).max() < 1e-5, simulator
        other = Rotation.from_quat(poses[simulator][3:], scalar_first=True)
        assert (other.inv() * door).magnitude() < 1e-6, simulator


def _object_contacts(world, simulator: str) -> set[frozenset[str]]:
    """The pairs of the object's links (by name) that touch in ``world`` now, read from its engine."""
    if simulator == "sapien":
        links = {link.entity: link.name for link in world._object.links}
        return {frozenset(links[b.entity] for b in c.bodies) for c in world.scene.get_contacts()
                if all(b.entity in links for b in c.bodies) and c.points}
    if simulator == "pybullet":
        import pybullet as p

        def name(link: int) -> str:
            info = p.getBodyInfo(world._object, physicsClientId=world._client) if link < 0 else (
                p.getJointInfo(world._object, link, physicsClientId=world._client)[12],)
            return info[0].decode()
        points = p.getContactPoints(bodyA=world._object, bodyB=world._object, physicsClientId=world._client)
        return {frozenset((name(c[3]), name(c[4]))) for c in points}
    import mujoco

    def body(geom: int) -> str:
        return mujoco.mj_id2name(world.model, mujoco.mjtObj.mjOBJ_BODY, world.model.geom_bodyid[geom])
    return {frozenset(body(g) for g in (c.geom1, c.geom2)) for c in world.data.contact[: world.data.ncon]}


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_links_that_fixed_joints_join_never_touch(simulator):
    """Two shelves fixed to the carcass, their boxes overlapping by 0.1 m: no contact between
    them in any simulator (MuJoCo's rule for welded bodies; without the filters SAPIEN and
    PyBullet made four contact points a step), while the leaf and the shelves stay apart."""
    from mpl.jobs.components import build_simulator

    cfg = compose_config(f"simulator={simulator}", f"task.object.file={FIXTURES / 'shelved_cabinet.urdf'}",
                         "task.object.joint=hinge", "task.uncertainty=0", "task.nominal_position=[1.0,-0.4,0.0]")
    world = build_simulator(cfg, instantiate(cfg.task, _convert_="all"))
    world.reset(4)
    home = world.observe().joints
    touching = set()
    for _ in range(3):
        world.execute(home)
        touching |= {pair for pair in _object_contacts(world, simulator) if any("shelf" in name for name in pair)}
    assert not touching
