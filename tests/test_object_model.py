"""What plugins.object_model reads off an object's geometry: the closed limit, the front, the
object frame and the pushed face, for any root frame, hinge side or axis sign."""

from pathlib import Path

import numpy as np
import pytest
from conftest import compose_config, follow_true_pose_plan

from mpl.core.checks import ConfigError
from plugins.articulated import Layout
from plugins.object_file import user_object
from plugins.object_model import load_object

FIXTURES = Path(__file__).parent / "fixtures"
CABINET = FIXTURES / "cabinet.urdf"


def _model(spec: dict):
    found = user_object(spec)
    assert found is not None
    return found.layout, load_object(found.articulated(0.0, 0.0))


@pytest.mark.parametrize("skill", ["door_close", "drawer_close", "door_open"])
def test_the_generated_cabinets_read_as_the_identity_layout(skill):
    """The rules read the generated cabinets as they are written (closed at 0, front +x, origin
    at their front's bottom centre), so reading a user's file is the same convention."""
    from hydra.utils import instantiate

    from plugins.object_model import layout

    task = instantiate(compose_config(f"skill={skill}").task)
    obj = task.articulated_object(task.geometry)
    found = layout(obj, None, "auto", "auto", "generated")
    assert (found.zero, found.sign, found.yaw, found.origin) == (0.0, 1.0, 0.0, (0.0, 0.0, 0.0))
    leaf = load_object(obj).leaf
    assert (leaf.index, leaf.normal, leaf.width, leaf.height, list(leaf.signs)) == (1, 0, 1, 2, [1, 1, 1])


def _turned(tmp_path: Path) -> Path:
    """cabinet.urdf under a new root link: its old root turned a quarter turn about z and moved,
    so that its front faces the new root's +y."""
    mount = ('<link name="base"/>\n  <joint name="mount" type="fixed"><parent link="base"/><child link="carcass"/>'
             '<origin xyz="0.3 -0.2 0.1" rpy="0 0 1.5707963267948966"/></joint>\n  <link name="carcass">')
    text = CABINET.read_text().replace('<link name="carcass">', mount, 1)
    path = tmp_path / "turned.urdf"
    path.write_text(text)
    return path


def test_any_root_frame_puts_the_object_frame_at_the_nominal_pose(tmp_path):
    """The turned file's front is read as +y, its object frame where the plain file's root is:
    the planner places every shape of both at the same world poses."""
    from hydra.utils import instantiate

    plain, turned = (instantiate(compose_config(f"task.object.file={f}", "task.object.joint=hinge", "task.uncertainty=0").task)
                     for f in (CABINET, _turned(tmp_path)))
    layout = turned._user.layout
    assert layout.yaw == pytest.approx(np.pi / 2) and layout.origin == pytest.approx((-0.2, -0.3, 0.1))  # in the root turned by the yaw
    from plugins.panda import PandaModel
    from plugins.push.collision import CabinetCollisionModel

    robot = PandaModel(collision=True)
    for angle in (0.0, 0.7):
        poses = [CabinetCollisionModel(robot, t, ["panda_hand"]).world_placements(t.estimate, angle) for t in (plain, turned)]
        for a, b in zip(*poses):
            assert np.allclose(a.homogeneous, b.homogeneous, atol=1e-9)
    from mpl.jobs.components import build_components

    leaves = []
    for f in (CABINET, tmp_path / "turned.urdf"):  # and a simulator puts the leaf where the plain file's is
        sim = build_components(compose_config("simulator=pybullet", f"task.object.file={f}", "task.object.joint=hinge",
                                              "task.uncertainty=0")).simulator
        sim.reset(0)
        leaves.append(sim.body_poses()["small_cabinet/leaf"])
    assert np.allclose(leaves[0][:3], leaves[1][:3], atol=1e-6) and abs(leaves[0][3:] @ leaves[1][3:]) == pytest.approx(1.0, abs=1e-6)


def test_a_right_hinged_door_is_read_mirrored_and_pushed_closed():
    """The mirrored fixture: its leaf's width runs from its right hinge to the left; a true-pose
    plan at the mirrored pose (the arm's reach: see docs/objects.md) closes it."""
    from mpl.jobs.components import build_components

    c = build_components(compose_config("simulator=pybullet", f"task.object.file={FIXTURES / 'right_cabinet.urdf'}",
                                        "task.object.joint=hinge", "task.uncertainty=0", "task.nominal_position=[0.6,0.4,0]"))
    leaf = c.planner.collision.object.leaf
    assert list(leaf.along()) == [0.0, -1.0, 0.0]
    c.simulator.reset(0)
    assert follow_true_pose_plan(c.simulator, c.planner, c.task) < c.task.success_threshold


def test_the_closed_limit_can_be_given():
    """`closed=upper` counts the opening from the hinge's upper limit, towards negative values."""
    layout, _ = _model({"file": str(CABINET), "joint": "hinge", "closed": "upper"})
    assert (layout.zero, layout.sign) == (np.pi / 2, -1.0)
    assert layout.value(0.5) == pytest.approx(np.pi / 2 - 0.5) and layout.opening(np.array([0.0]))[0] == pytest.approx(np.pi / 2)


def test_the_pushed_link_can_be_named_and_a_handle_is_not_pushed():
    """The shaped cabinet's leaf carries a cylinder, a capsule, a sphere and a U-shaped mesh
    handle: the leaf's box is pushed, whether named or not."""
    spec = {"file": str(FIXTURES / "shapes_cabinet.urdf"), "joint": "hinge"}
    for link in (None, "leaf"):
        _, model = _model({**spec, "link": link})
        assert model.leaf.size == pytest.approx((0.32, 0.46)) and model.link_of(model.leaf.index) == "leaf"


@pytest.mark.parametrize(("key", "value", "message"), [
    ("closed", "sideways", r"task.object.closed must be one of \['auto', 'lower', 'upper'\], got 'sideways'"),
    ("front", "up", r"task.object.front must be one of \['auto', '\+x', '-x', '\+y', '-y'\], got 'up'"),
    ("link", "carcass", r"task.object.link: 'carcass' is not a link .* that the acted joint moves; those: \['leaf'\]"),
])
def test_bad_layout_keys_get_one_clear_error(key, value, message):
    with pytest.raises(ConfigError, match=message):
        _model({"file": str(CABINET), "joint": "hinge", key: value})


def test_a_file_with_no_static_part_needs_its_closed_limit(tmp_path):
    text = CABINET.read_text()
    start = text.index("<collision>", text.index('<link name="carcass">'))
    path = tmp_path / "bare.urdf"
    path.write_text(text[:start] + text[text.index("</collision>", start) + len("</collision>"):])
    with pytest.raises(ConfigError, match=r"task.object.closed: .*bare.urdf' has no static part .*\['lower', 'upper'\]"):
        _model({"file": str(path), "joint": "hinge"})
    assert _model({"file": str(path), "joint": "hinge", "closed": "lower"})[0].zero == 0.0


def test_the_layout_maps_openings_to_joint_values():
    layout = Layout(zero=-0.2, sign=-1.0)
    assert layout.value(0.3) == pytest.approx(-0.5)
    assert layout.opening(np.array([-0.5]))[0] == pytest.approx(0.3)
