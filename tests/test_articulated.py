"""The articulated object as one URDF: a user's file loads in every simulator and the planner,
a plan for its true pose closes its door, and unsupported URDFs get one clear error."""

from pathlib import Path

import numpy as np
import pytest

from mpl.core.checks import ConfigError
from plugins.articulated import cabinet_urdf, write_urdf
from plugins.cabinet import CabinetDoorTask
from tests.conftest import SIMULATORS, compose_config, follow_true_pose_plan

FIXTURE = Path(__file__).parent / "fixtures" / "cabinet.urdf"
USER = (f"task.object.urdf={FIXTURE}", "task.object.joint=hinge", "task.uncertainty=0")


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_a_users_urdf_loads_and_a_plan_for_its_true_pose_closes_its_door(simulator):
    from mpl.jobs.components import build_components

    c = build_components(compose_config(f"simulator={simulator}", *USER))
    sim, planner, task = c.simulator, c.planner, c.task
    sim.reset(4)
    poses = sim.body_poses()
    assert {"small_cabinet/carcass", "small_cabinet/leaf"} <= set(poses)
    leaf = [s for s in sim.shapes() if s.body == "small_cabinet/leaf"][0]
    assert np.allclose(2 * leaf.half_size, [0.025, 0.32, 0.46], atol=1e-6)  # the file's leaf, not the generated door
    assert np.allclose(poses["small_cabinet/leaf"][:3], task.estimate.pose.to_world([0.0, -0.16, 0.30]), atol=1e-5)
    assert planner.collision.object.leaf.size == pytest.approx((0.32, 0.46))
    state = sim.estimate()
    assert np.isclose(state.object_joints[0], np.pi / 2, atol=1e-4)
    assert follow_true_pose_plan(sim, planner, task) < task.success_threshold


def test_the_generated_cabinet_carries_the_environments_hinge_dynamics(components):
    env = components.task.sample_environment(3)
    text = env.object.text()
    assert env.object.joint == "door_hinge" and env.object.name == "cabinet"
    assert f'damping="{env.damping!r}" friction="{env.friction!r}"' in text
    assert env.object.urdf == write_urdf(cabinet_urdf(env.cabinet.geometry, 2.0, env.friction, env.damping))


def _task(urdf: Path, joint: str) -> CabinetDoorTask:
    return CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05,
                           object={"urdf": str(urdf), "joint": joint})


@pytest.mark.parametrize("edit,joint,message", [
    (None, "nope", "task.object.joint: no joint 'nope' in task.object.urdf"),
    (('type="revolute"', 'type="fixed"'), "hinge", "'hinge' in task.object.urdf .* is 'fixed'; the acted joint must be one of"),
    (('<box size="0.025 0.32 0.46"/>', '<mesh filename="leaf.stl"/>'), "hinge",
     "link 'leaf' <collision> #0: mesh file '.*leaf.stl' does not exist"),
    (("</robot>", ""), "hinge", "not a readable URDF"),
], ids=["no such joint", "fixed joint", "missing mesh", "broken xml"])
def test_unsupported_urdfs_get_one_clear_error(tmp_path, edit, joint, message):
    text = FIXTURE.read_text()
    if edit is not None:
        text = text.replace(*edit)
    path = tmp_path / "object.urdf"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message):
        _task(path, joint)


def test_a_missing_file_and_width_errors_with_a_users_urdf_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="task.object.urdf: no such file"):
        _task(tmp_path / "none.urdf", "hinge")
    with pytest.raises(ConfigError, match="task.width_uncertainty must be 0 with task.object.file"):
        CabinetDoorTask({}, (0.6, -0.4, 0.0), np.pi, 0.0, (0.02, 0.1), (0.2, 1.0), 0.05, width_uncertainty=0.02,
                        object={"urdf": str(FIXTURE), "joint": "hinge"})
