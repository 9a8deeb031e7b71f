"""MJCF objects: converted once to URDF (plugins.mjcf), their links where MuJoCo's own compiled
model puts its bodies; loaded by `task.object.file` in every simulator, a true-pose plan closes
the door; bad files get one clear error naming the file and the element."""

import os
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from mpl.core.checks import ConfigError
from plugins import mjcf
from plugins.cabinet import CabinetDoorTask
from tests.conftest import SIMULATORS, compose_config, follow_true_pose_plan

FIXTURES = Path(__file__).parent / "fixtures"
#: Hand-written MJCF fixtures: a cabinet with one door, one with two (angles in degrees), a
#: drawer whose slide opens towards negative values (a mesh knob).
MJCF = ["cabinet_door.xml", "cabinet_two_doors.xml", "drawer_negative.xml"]


def _link_poses(urdf: str, q: dict[str, float]) -> dict[str, pin.SE3]:
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    config = pin.neutral(model)
    for name, value in q.items():
        config[model.joints[model.getJointId(name)].idx_q] = value
    pin.framesForwardKinematics(model, data, config)
    return {f.name: data.oMf[i] for i, f in enumerate(model.frames) if f.type == pin.FrameType.BODY}


@pytest.mark.parametrize("name", MJCF)
def test_converted_links_are_mujocos_bodies_at_five_joint_values(name):
    model = mjcf.compile_mjcf(FIXTURES / name)
    urdf = mjcf.model_to_urdf(model, "object", Path("/tmp/mpl-urdf/mjcf_meshes"), name)
    data = mujoco.MjData(model)
    movable = [model.joint(name).id for name in mjcf.movable_joints(model)]
    assert movable
    for t in np.linspace(0, 1, 5):
        q = {mjcf.joint_name(model, j): float((1 - t) * model.jnt_range[j][0] + t * model.jnt_range[j][1]) for j in movable}
        for j in movable:
            data.qpos[model.jnt_qposadr[j]] = q[mjcf.joint_name(model, j)]
        mujoco.mj_kinematics(model, data)
        links = _link_poses(urdf, q)
        for b in range(1, model.nbody):
            body = np.eye(4)
            body[:3, :3], body[:3, 3] = data.xmat[b].reshape(3, 3), data.xpos[b]
            expected = body @ mjcf.link_offset(model, b)
            assert np.abs(links[mjcf.body_name(model, b)].homogeneous - expected).max() < 1e-6, (name, b, t)


def test_angles_follow_the_files_compiler_else_the_documented_rule(tmp_path):
    two = mjcf.compile_mjcf(FIXTURES / "cabinet_two_doors.xml")  # no <compiler angle>, ranges beyond 2 pi: degrees
    assert np.allclose(two.jnt_range[two.joint("left_hinge").id], [0, np.pi / 2])
    text = (FIXTURES / "cabinet_two_doors.xml").read_text().replace('range="0 90"', 'range="0 1.2"').replace(
        'range="-10 80" ref="-10"', 'range="0 0.4"').replace('euler="0 0 10"', 'euler="0 0 0.1"').replace('euler="0 0 5"', "")
    path = tmp_path / "radian.xml"
    path.write_text(text)  # robosuite's style: no unit stated, ranges within 2 pi: radians
    assert np.allclose(mjcf.compile_mjcf(path).jnt_range[1], [0, 0.4])
    assert np.allclose(mjcf.compile_mjcf(path, "degree").jnt_range[1], np.radians([0, 0.4]))
    path.write_text(text.replace("<worldbody>", '<compiler angle="degree"/><worldbody>'))
    assert np.allclose(mjcf.compile_mjcf(path).jnt_range[1], np.radians([0, 0.4]))  # the file's own unit wins
    with pytest.raises(ConfigError, match=r"task.object.angle must be one of \['auto', 'radian', 'degree'\]"):
        mjcf.compile_mjcf(path, "grad")


def test_a_compiler_angle_in_an_included_file_is_the_files_unit(tmp_path):
    """Meta-World states ``<compiler angle="radian">`` in a piece its files include: a slide's
    drawer has no hinge range to tell the unit by, and its handle's bar (euler 1.57 about y)
    stood upright, read in degrees."""
    (tmp_path / "unit.xml").write_text('<mujocoinclude><compiler angle="radian"/></mujocoinclude>')
    wrapper = _write(tmp_path, '<mujoco model="drawer"><include file="unit.xml"/><worldbody><body name="drawer">'
                               '<joint name="slide" type="slide" axis="0 1 0" range="-0.16 0"/>'
                               '<geom type="capsule" size="0.009 0.05" euler="0 1.57 0"/></body></worldbody></mujoco>')
    model = mjcf.compile_mjcf(wrapper)
    assert np.allclose(model.geom_quat[0], [np.cos(0.785), 0.0, np.sin(0.785), 0.0], atol=1e-6)  # the bar lies level


def _task(path: Path, joint: str) -> CabinetDoorTask:
    return CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05,
                           object={"file": str(path), "joint": joint})


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "object.xml"
    path.write_text(text)
    return path


DOOR = (FIXTURES / "cabinet_door.xml").read_text()


@pytest.mark.parametrize("text,joint,message", [
    (DOOR, "nope", r"task.object.joint: no movable joint 'nope' in task.object.file '.*object.xml'; "
                   r"its movable joints: \['hinge'\]"),
    (DOOR.replace('type="hinge"', 'type="ball"').replace(' range="0 1.5707963267948966"', ""), "hinge",
     r"task.object.file '.*object.xml': no movable joint \(hinge or slide\)"),
    (DOOR.replace('<joint name="hinge" type="hinge"', '<joint name="hinge" type="hinge" nonsense="1"'), "hinge",
     r"task.object.file '.*object.xml': MuJoCo rejects it: .*nonsense"),
    (DOOR.replace('type="cylinder"', 'type="ellipsoid"').replace('size="0.01 0.015"', 'size="0.01 0.015 0.01"'), "hinge",
     r"task.object.file '.*object.xml': geom 'knob' of body 'leaf' is a mjGEOM_ELLIPSOID; collision geoms must be one of"),
    (DOOR.replace('<mujoco model="mjcf_cabinet">', '<mujocoinclude>').replace("</mujoco>", "</mujocoinclude>")
     .replace('<compiler angle="radian"/>', ""), "hinge",
     r"task.object.file '.*object.xml' is a <mujocoinclude> piece, not a model: write a <mujoco> file that includes it"),
    (DOOR.replace("</mujoco>", ""), "hinge", r"task.object.file: '.*object.xml' is not a readable URDF or MJCF file"),
    ("<sdf/>", "hinge", r"task.object.file '.*object.xml': root element <sdf>; expected <robot> \(URDF\) or <mujoco>"),
], ids=["no such joint", "no movable joint", "rejected by MuJoCo", "unsupported geom", "include piece", "broken xml",
        "neither"])
def test_a_bad_mjcf_gets_one_clear_error_naming_the_file_and_the_element(tmp_path, text, joint, message):
    with pytest.raises(ConfigError, match=message):
        _task(_write(tmp_path, text), joint)


def test_a_urdf_with_no_movable_joint_or_without_the_named_one_is_refused(tmp_path):
    urdf = (FIXTURES / "cabinet.urdf").read_text()
    path = tmp_path / "object.urdf"
    path.write_text(urdf)
    with pytest.raises(ConfigError, match=r"no joint 'nope' in task.object.file '.*'; its movable joints: \['hinge'\]"):
        _task(path, "nope")
    path.write_text(urdf.replace('type="revolute"', 'type="fixed"'))
    with pytest.raises(ConfigError, match=r"task.object.file '.*object.urdf': no movable joint \(revolute, prismatic"):
        _task(path, "nope")


def test_a_mujocoinclude_piece_loads_through_a_small_mujoco_wrapper(tmp_path):
    body = DOOR[DOOR.index("<worldbody>") + len("<worldbody>"):DOOR.index("</worldbody>")]
    (tmp_path / "piece.xml").write_text(f"<mujocoinclude>{body}</mujocoinclude>")
    defaults = DOOR[DOOR.index("<default>"):DOOR.index("<worldbody>")]
    wrapper = _write(tmp_path, f'<mujoco model="wrapped"><compiler angle="radian"/>{defaults}<worldbody>'
                               '<include file="piece.xml"/></worldbody></mujoco>')
    task = _task(wrapper, "hinge")
    assert task.sample_environment(0).object.name == "wrapped"


def test_an_mjcf_objects_assets_are_the_file_its_includes_and_their_meshes(tmp_path):
    """The task's ``assets`` (what cached results are keyed by) hold every file MuJoCo reads for it."""
    import trimesh

    (tmp_path / "parts").mkdir()
    trimesh.creation.box(extents=(0.02, 0.02, 0.1)).export(tmp_path / "parts" / "handle.stl")
    body = DOOR[DOOR.index("<worldbody>") + len("<worldbody>"):DOOR.index("</worldbody>")]
    (tmp_path / "piece.xml").write_text(f"<mujocoinclude>{body}</mujocoinclude>")
    defaults = DOOR[DOOR.index("<default>"):DOOR.index("<worldbody>")]
    wrapper = _write(tmp_path, f'<mujoco model="wrapped"><compiler angle="radian" meshdir="parts"/>{defaults}'
                               '<asset><mesh name="handle" file="handle.stl"/><mesh name="gone" file="gone.stl"/></asset>'
                               '<worldbody><include file="piece.xml"/></worldbody></mujoco>')
    assert set(mjcf.mjcf_assets(wrapper)) == {str(p.resolve()) for p in (wrapper, tmp_path / "piece.xml",
                                                                   tmp_path / "parts" / "handle.stl")}
    # Kept between calls, and found again when what it looked at changes: a mesh that was not
    # there appears, an included file is edited to include another that was not there.
    (tmp_path / "parts" / "gone.stl").write_bytes((tmp_path / "parts" / "handle.stl").read_bytes())
    assert str((tmp_path / "parts" / "gone.stl").resolve()) in mjcf.mjcf_assets(wrapper)
    (tmp_path / "piece.xml").write_text(f'<mujocoinclude>{body}<include file="more.xml"/></mujocoinclude>')
    (tmp_path / "more.xml").write_text("<mujocoinclude/>")
    assert str((tmp_path / "more.xml").resolve()) in mjcf.mjcf_assets(wrapper)


def test_urdf_is_still_read_under_its_old_key_and_two_different_files_are_refused():
    task = CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05,
                           object={"urdf": str(FIXTURES / "cabinet.urdf"), "joint": "hinge"})
    assert task.sample_environment(0).object.name == "small_cabinet"
    with pytest.raises(ConfigError, match="task.object.file and task.object.urdf .* name different files"):
        CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05,
                        object={"urdf": str(FIXTURES / "cabinet.urdf"), "file": str(FIXTURES / "cabinet_door.xml"),
                                "joint": "hinge"})


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_an_mjcf_cabinet_loads_and_a_plan_for_its_true_pose_closes_its_door(simulator):
    from mpl.jobs.components import build_components

    c = build_components(compose_config(f"simulator={simulator}", f"task.object.file={FIXTURES / 'cabinet_door.xml'}",
                                        "task.object.joint=hinge", "task.uncertainty=0"))
    sim, planner, task = c.simulator, c.planner, c.task
    sim.reset(4)
    poses = sim.body_poses()
    # MuJoCo reads the file: the leaf body's origin, 0.16 m from the hinge, swung out with the open
    # door; the others read the URDF, whose leaf link stands on the hinge axis (mjcf.link_offset).
    origin = [0.16, -0.16, 0.30] if simulator == "mujoco" else [0.0, -0.16, 0.30]
    assert np.allclose(poses["mjcf_cabinet/leaf"][:3], task.estimate.pose.to_world(origin), atol=1e-5)
    if simulator == "mujoco":  # the file itself: its own leaf, the environment's hinge dynamics
        model, hinge = sim.model, sim.model.joint("mjcf_cabinet/hinge").dofadr[0]
        assert model.body("mjcf_cabinet/leaf").mass == mjcf.compile_mjcf(FIXTURES / "cabinet_door.xml").body("leaf").mass
        assert (model.dof_damping[hinge], model.dof_frictionloss[hinge]) == (sim.env.damping, sim.env.friction)
    assert planner.collision.object.leaf.size == pytest.approx((0.32, 0.46))
    state = sim.estimate()
    assert np.isclose(state.object_joints[0], np.pi / 2, atol=1e-4)
    assert follow_true_pose_plan(sim, planner, task) < task.success_threshold


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_skill_drawer_close_takes_an_mjcf_drawer_that_opens_towards_negative_values(simulator):
    """The negative fixture as written (axis -x, range -0.3..0): its closed limit is read as the
    upper one (0), so the task's opening 0.28 is the slide at -0.28, and a true-pose plan shuts it."""
    from mpl.jobs.components import build_components

    c = build_components(compose_config(f"simulator={simulator}", "skill=drawer_close",
                                        f"task.object.file={FIXTURES / 'drawer_negative.xml'}",
                                        "task.object.joint=slide", "task.uncertainty=0"))
    sim, planner, task = c.simulator, c.planner, c.task
    assert (task._user.layout.zero, task._user.layout.sign) == (0.0, -1.0)
    sim.reset(4)
    assert sim.env.object.layout.value(task.initial_opening) == pytest.approx(-0.28)
    assert np.isclose(sim.estimate().object_joints[0], task.initial_opening, atol=1e-4)
    assert follow_true_pose_plan(sim, planner, task) < task.success_threshold


def test_a_drawers_opening_must_lie_within_the_users_slide():
    """The negative fixture's slide spans 0.3 m: an opening of 0.35 m does not lie within it."""
    from plugins.drawer import DrawerCloseTask

    with pytest.raises(ConfigError, match=r"task.initial_opening must .*, got 0.35"):
        DrawerCloseTask({}, (0.8, 0.0, 0.0), np.pi, 0.0, (1.0, 5.0), (2.0, 10.0), 0.01, initial_opening=0.35,
                        object={"file": str(FIXTURES / "drawer_negative.xml"), "joint": "slide"})


@pytest.mark.parametrize("body", ["body", ""], ids=["named", "unnamed"])
def test_mujoco_reading_the_file_and_sapien_reading_its_urdf_put_the_bodies_alike(tmp_path, body):
    """The two-door fixture (every joint at its body's origin, the right hinge's zero shifted by
    `ref`), its carcass body named or not (then `body1` in both): MuJoCo's bodies where SAPIEN's
    converted links are, the other door held at its rest value 0 in both."""
    from hydra.utils import instantiate

    from mpl.jobs.components import build_simulator

    path = _write(tmp_path, (FIXTURES / "cabinet_two_doors.xml").read_text().replace(' name="body"', f' name="{body}"'))
    poses = {}
    for simulator in ("mujoco", "sapien"):
        cfg = compose_config(f"simulator={simulator}", f"task.object.file={path}",
                             "task.object.joint=left_hinge", "task.uncertainty=0")
        world = build_simulator(cfg, instantiate(cfg.task, _convert_="all"))
        world.reset(4)
        poses[simulator] = {k: v for k, v in world.body_poses().items() if k.startswith("two_door_cabinet/")}
    assert set(poses["mujoco"]) == {f"two_door_cabinet/{b}" for b in (body or "body1", "left_door", "right_door")}
    for name, pose in poses["mujoco"].items():
        other = poses["sapien"][name]
        assert np.abs(pose[:3] - other[:3]).max() < 1e-5, name
        assert min(np.abs(pose[3:] - other[3:]).max(), np.abs(pose[3:] + other[3:]).max()) < 1e-6, name


def test_mujoco_reads_a_file_once_and_again_when_it_is_edited(tmp_path):
    """A world takes the file's spec at every reset: read and prepared once (a copy each time,
    the same compiled model), read again once the file is edited."""
    path = tmp_path / "two_doors.xml"
    path.write_text((FIXTURES / "cabinet_two_doors.xml").read_text())
    native = mjcf.MjcfFile(path, True, (("right_hinge", 0.5),))
    mjcf._prepared.cache_clear()
    first, second = (native.spec("left_hinge", 0.1, 0.2).compile() for _ in range(2))
    assert mjcf._prepared.cache_info().hits == 1 and first is not second
    assert np.array_equal(first.body_pos, second.body_pos) and np.array_equal(first.geom_size, second.geom_size)
    assert first.joint("left_hinge").frictionloss[0] == 0.1 and first.njnt == 1  # the held hinge is fixed
    path.write_text(path.read_text().replace('size="0.015"', 'size="0.02"'))
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 1_000_000))
    edited = native.spec("left_hinge", 0.1, 0.2).compile()
    assert mjcf._prepared.cache_info().misses == 2 and 0.02 in edited.geom_size[:, 0]
