"""The object zoo: third-party objects copied unchanged into plugins/zoo/ (checked against
plugins/zoo/MANIFEST.sha256), each an ``object=NAME`` option (conf/object/) that picks its skill
preset and places its front facing the robot within reach; each file loads (its URDF conversion,
then a reset and a few timesteps in every simulator, where MuJoCo reads the file itself and SAPIEN
and PyBullet the conversion)."""

import hashlib
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from mpl.core.options import group_options
from plugins import mjcf
from plugins.articulated import rot_z
from plugins.cabinet import CabinetDoorTask
from plugins.object_file import object_assets, user_object
from tests.conftest import CONF, SIMULATORS, compose_config
from tests.zoo import OPTIONS, ROOT, ZOO, latch_stop, measure, option_config, table

OPTION = {p.stem: p for p in OPTIONS}
NAMES = sorted(OPTION)
MANIFEST = ZOO / "MANIFEST.sha256"
#: mpl's own files under plugins/zoo/: the <mujoco> wrappers of the packages' <mujocoinclude> pieces.
OURS = {p for p in ZOO.rglob("*") if p.is_file() and "wrappers" in p.relative_to(ZOO).parts} | {MANIFEST}


def _manifest() -> dict[Path, str]:
    lines = [line.split(maxsplit=1) for line in MANIFEST.read_text().splitlines() if line.strip()]
    return {ZOO / name.strip(): digest for digest, name in lines}


def test_the_zoos_files_are_the_packages_files_unchanged():
    """Every copied file is in the manifest with the SHA-256 it was copied with, and nothing else
    lies under plugins/zoo/ but mpl's wrappers (an edited, added or lost file fails here)."""
    manifest = _manifest()
    copied = {p for p in ZOO.rglob("*") if p.is_file()} - OURS
    assert copied == set(manifest)
    changed = [str(p) for p, digest in manifest.items() if hashlib.sha256(p.read_bytes()).hexdigest() != digest]
    assert not changed
    for package in ("robosuite", "metaworld", "gymnasium_robotics", "libero"):
        assert (ZOO / package / "LICENSE").is_file()


def test_every_option_is_in_the_zoo_and_every_zoo_file_is_read():
    """Each option's file and everything MuJoCo reads for it lie in the zoo (a manifest entry or a
    wrapper), and every copied file but the licences is read by some option: nothing is missing, nothing idle."""
    read = set()
    for option in OPTIONS:
        spec = option_config(option)["task"]["object"]
        assets = {Path(a) for a in object_assets(spec)}
        assert assets <= set(_manifest()) | OURS, option.stem
        read |= assets
    licences = {p for p in _manifest() if p.name in ("LICENSE", "LICENSE.md", "AUTHORS")}
    assert set(_manifest()) - licences <= read


@pytest.fixture(scope="module")
def tasks() -> dict[str, CabinetDoorTask]:
    """Each option's object, placement and (where it sets one) initial value, in the door task
    without position error: what a world needs to load it. The door task, whatever the option's
    skill: its acted joint may be a hinge or a slide, and it takes any positive start; an option
    that sets none starts 0.06 past its closed limit."""
    out = {}
    for option in OPTIONS:
        task = option_config(option)["task"]
        out[option.stem] = CabinetDoorTask({}, task["nominal_position"], task.get("nominal_yaw", np.pi), 0.0, (0.02, 0.1), (0.2, 1.0), 0.05,
                                           initial_door_angle=task.get("initial_door_angle", 0.06), object=task["object"])
    return out


@pytest.mark.parametrize("name", NAMES)
def test_each_zoo_file_converts_with_every_movable_joint_and_collision_shape(name, tasks):
    spec = option_config(OPTION[name])["task"]["object"]
    found = user_object(spec)
    root, joint, native = found.root, found.joint, found.native
    model = mjcf.compile_mjcf(native.path)
    urdf_movable = {j.get("name") for j in root.findall("joint") if j.get("type") in ("revolute", "prismatic")}
    # Every movable joint of the file is one of the URDF's, movable or (held: task.object.hold) fixed.
    assert set(mjcf.movable_joints(model)) <= {j.get("name") for j in root.findall("joint")} and joint in urdf_movable
    collision = sum(bool(model.geom_contype[g] or model.geom_conaffinity[g]) for g in range(model.ngeom))
    assert len(root.findall("link/collision")) == collision
    assert tasks[name].sample_environment(0).object.joint == joint


@pytest.mark.parametrize("name", NAMES)
def test_each_option_puts_its_front_facing_the_robot_within_reach(name):
    """The front the task reads off the file (plugins.object_model) is the one measured here in
    MuJoCo's model, turned by the option's yaw (pi: facing -x, the robot's side), within the arm's
    reach, above the floor (whether the arm pushes it closed is the true-pose plans' measure:
    docs/objects/zoo.md)."""
    m = measure(OPTION[name])
    turn = float(option_config(OPTION[name])["task"].get("nominal_yaw", np.pi)) - np.pi
    assert m.world_front == pytest.approx(rot_z(turn) @ [-1.0, 0.0, 0.0], abs=2e-3)
    assert m.world_front[0] < -0.85  # within 30 degrees of facing -x
    assert 0.4 <= m.reach <= 0.8  # from the shoulder
    assert 0.3 <= m.world_centre[2] <= 0.6
    task = option_config(OPTION[name])["task"]
    _, yaw = user_object(task["object"]).layout.root(np.zeros(3), np.pi)
    assert (task["nominal_position"][2] >= 0.0) and yaw == pytest.approx(np.pi - user_object(task["object"]).layout.yaw)


def test_robosuites_locked_door_is_locked_by_its_latch_unless_the_latch_is_turned():
    """As shipped, closing the door from its open limit, the latch (at its rest, 0) meets the frame
    at 0.18 rad; turned 1.23 rad either way (a held latch, task.object.hold) it clears the frame."""
    assert latch_stop(0.0) == pytest.approx(0.182, abs=2e-3)
    assert latch_stop(1.23) is None and latch_stop(-1.23) is None
    assert latch_stop(1.2) is not None


def test_the_zoo_page_shows_the_measured_table():
    assert table() in (ROOT / "docs" / "objects" / "zoo.md").read_text()


def _choices(*overrides: str):
    with initialize_config_dir(str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=list(overrides), return_hydra_config=True)
    return cfg, cfg.hydra.runtime.choices


def test_an_object_option_picks_its_skill_and_a_skill_given_too_wins():
    assert set(group_options("object")) == set(NAMES)
    cfg, choices = _choices("object=robosuite_door")
    assert (choices.skill, choices.task, choices.planner) == ("door_close", "cabinet_door", "door_push")
    assert cfg.task._target_ == "plugins.cabinet.CabinetDoorTask" and cfg.planner._target_ == "plugins.push.PushPlanner"
    assert cfg.task.object.file.endswith("robosuite/models/assets/objects/door.xml") and cfg.task.initial_door_angle == 0.4
    cfg, choices = _choices("object=metaworld_drawer")
    assert (choices.skill, choices.task, choices.planner) == ("drawer_close", "drawer_close", "drawer_push")
    assert cfg.task._target_ == "plugins.drawer.DrawerCloseTask"
    for overrides in (("object=metaworld_drawer", "skill=door_close"), ("skill=door_close", "object=metaworld_drawer")):
        cfg, choices = _choices(*overrides)  # the command line's skill, in either order; the object's task.object
        assert (choices.skill, choices.task, choices.planner) == ("door_close", "cabinet_door", "door_push")
        assert cfg.task.object.joint == "goal_slidey" and cfg.task.nominal_position[0] == pytest.approx(0.782)
    cfg, choices = _choices("object=robosuite_door", "planner=drawer_push")
    assert (choices.skill, choices.planner) == ("door_close", "drawer_push")


def _expected_poses(task: CabinetDoorTask, urdf_frames: bool) -> tuple[dict[str, np.ndarray], set[str]]:
    """Where MuJoCo's compiled model of the file puts each body (its acted joint at the start, the
    others at 0), at the task's pose: 4 x 4 each, by ``<model name>/<body name>``; for a world
    that reads the URDF conversion, its link frames (:func:`plugins.mjcf.link_offset`). And the
    static bodies (no joint between them and the root)."""
    import mujoco

    env = task.sample_environment(0)
    model = mjcf.compile_mjcf(env.object.native.path)
    data = mujoco.MjData(model)
    data.qpos[model.jnt_qposadr[model.joint(env.object.joint).id]] = env.object.layout.value(task.initial_object_joints[0])
    for name, value in env.object.native.held:  # task.object.hold
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = value
    mujoco.mj_kinematics(model, data)
    place = np.eye(4)
    place[:3, :3], place[:3, 3] = rot_z(env.object_pose.yaw), env.object_pose.position
    out, moving = {}, set()
    for b in range(1, model.nbody):
        if model.body_jntnum[b] or model.body_parentid[b] in moving:
            moving.add(b)
        body = np.eye(4)
        body[:3, :3], body[:3, 3] = data.xmat[b].reshape(3, 3), data.xpos[b]
        out[f"{env.object.name}/{mjcf.body_name(model, b)}"] = place @ body @ (mjcf.link_offset(model, b) if urdf_frames else np.eye(4))
    static = {f"{env.object.name}/{mjcf.body_name(model, b)}" for b in range(1, model.nbody) if b not in moving}
    return out, static


def _matrix(pose: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    out = np.eye(4)
    w, x, y, z = pose[3:]
    out[:3, :3], out[:3, 3] = Rotation.from_quat([x, y, z, w]).as_matrix(), pose[:3]
    return out


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_each_zoo_object_resets_and_steps_in_every_simulator(simulator, tasks):
    """After a reset every body of the object stands where MuJoCo's compiled model of the file puts
    it at the option's pose (MuJoCo reads the file; SAPIEN and PyBullet its URDF conversion); five
    timesteps holding the home pose keep every body finite and the static ones where they were."""
    from mpl.jobs.components import build_simulator

    cfg = compose_config(f"simulator={simulator}")
    for name, task in tasks.items():
        world = build_simulator(cfg, task)
        world.reset(0)
        expected, static = _expected_poses(task, urdf_frames=simulator != "mujoco")
        before = {k: v for k, v in world.body_poses().items() if k in expected}
        assert len(before) >= 2, (simulator, name, sorted(world.body_poses()))
        for body, pose in before.items():
            assert np.abs(_matrix(pose) - expected[body]).max() < 1e-5, (simulator, name, body)
        for _ in range(5):
            world.execute(world.home)
        after = world.body_poses()
        assert all(np.isfinite(p).all() for p in after.values()), (simulator, name)
        still = [b for b in before if b in static]
        assert still and all(np.allclose(after[b], before[b], atol=1e-6) for b in still), (simulator, name)


#: The options that push their object closed (the per-object table's: docs/objects/zoo.md).
PUSHED = [n for n in NAMES if option_config(OPTION[n])["defaults"][0]["override /skill"].endswith("_close")]


@pytest.mark.parametrize("name", PUSHED)
def test_each_pushed_option_plans_its_contact_samples_at_true_pose(name):
    """Where an option stands, the contact samples plan at the true pose: of 40 single-sample
    plans (``planner.max_attempts=1``) on validation environments, at least a quarter succeed.
    A plan draws samples until one plans: where few did (Kitchen's doors facing -x, its slide
    cabinet 10 cm further: 0 to 15%), a plan took many times the generated object's."""
    from mpl.core.rng import environment_seed, stream
    from mpl.jobs.components import build_components
    from mpl.method.interfaces import PlanningError

    cfg = compose_config(f"object={name}", "simulator=mujoco", "task.uncertainty=0", "planner.max_attempts=1")
    c = build_components(cfg)
    world, planner, task = c.simulator, c.planner, c.task
    planned = 0
    for i in range(40):
        world.reset(environment_seed(cfg.seeds.val, i))
        rng = stream(cfg.seed, "zoo-test", i)
        try:
            planner.plan(planner.sample_world(world.estimate(), rng), task.goal, rng)
            planned += 1
        except PlanningError:
            pass
    assert planned >= 10, (name, planned)


def test_a_file_with_its_own_sizes_builds_in_mujoco_without_a_warning(capfd, recwarn):
    """LIBERO's cabinets set ``<size njmax nconmax>``: attached to the world they take the world's
    sizes, and no build warns of the conflict (it did at every reset, twice)."""
    from mpl.jobs.components import build_simulator, build_task

    cfg = compose_config("object=libero_short_cabinet", "simulator=mujoco")
    world = build_simulator(cfg, build_task(cfg))
    capfd.readouterr()
    world.reset(0)
    world.reset(1)
    out, err = capfd.readouterr()
    assert "conflict" not in (out + err).lower() and not [w for w in recwarn if "conflict" in str(w.message).lower()]
    assert world.model.nbody > 10
