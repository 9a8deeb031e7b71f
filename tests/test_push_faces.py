"""The push planner on faces read off the object (plugins.object_model): a sliding door's edge
(skill=slide_close), a door whose handle the forearm strikes low on the face (the ranges widen),
and a drawer front flush with its neighbours (the push stops at the goal)."""

import numpy as np
import pytest
from conftest import SIMULATORS, compose_config, follow_true_pose_plan

from mpl.core.rng import stream
from mpl.jobs.components import build_components


def _built(*overrides: str):
    return build_components(compose_config("task.uncertainty=0", *overrides))


@pytest.mark.parametrize("simulator", SIMULATORS)
def test_skill_slide_close_pushes_the_generated_sliding_door_shut_on_its_edge(simulator):
    c = _built(f"simulator={simulator}", "skill=slide_close")
    leaf = c.planner.collision.object.leaf
    # The door's +y edge (0.03 thick, 0.40 tall), its normal +y: the face that moves towards closed.
    assert leaf.normal == 1 and leaf.signs[1] == 1.0 and leaf.size == pytest.approx((0.03, 0.40))
    c.simulator.reset(0)
    assert c.simulator.observe().object_joints[0] == pytest.approx(0.28, abs=1e-4)
    assert follow_true_pose_plan(c.simulator, c.planner, c.task) < c.task.success_threshold


def test_the_contact_ranges_widen_where_none_of_their_samples_plans_the_estimate():
    """Franka Kitchen's left door facing -x, its centre where the default cabinet's door's is: low
    on its face the forearm strikes the door's tall handle, and no sample of door_push's ranges
    plans; the first plan widens them to planner.widen of the face. The default cabinet's stay as
    they are."""
    kitchen = _built("object=kitchen_left_door", "simulator=pybullet", "task.nominal_position=[0.625,-0.596,0.35]",
                     f"task.nominal_yaw={np.pi}")
    default = _built("simulator=pybullet")
    for c in (kitchen, default):
        c.simulator.reset(0)
        before = (c.planner.contact_distance, c.planner.contact_height)
        path = c.planner.plan(c.planner.sample_world(c.simulator.estimate(), stream(0)), c.task.goal, stream(1))
        assert len(path.joints) > 0
        after = (c.planner.contact_distance, c.planner.contact_height)
        if c is default:
            assert after == before == ((0.08, 0.26), (0.1, 0.3))
        else:
            width, height = c.planner.collision.object.leaf.size
            assert after != before and np.allclose(after, ((0.05 * width, 0.95 * width), (0.05 * height, 0.95 * height)))


def test_a_push_on_a_front_flush_with_its_neighbours_stops_at_the_goal():
    """LIBERO's short cabinet: its top drawer's 4 cm front closes flush with the middle one's, so
    pushing it 1 cm past closed would drive the hand into that front; the push ends once the
    opening is within the goal's tolerance, and the true-pose plan shuts the drawer."""
    c = _built("object=libero_short_cabinet", "simulator=pybullet")
    c.simulator.reset(0)
    path = c.planner.plan(c.planner.sample_world(c.simulator.estimate(), stream(0)), c.task.goal, stream(1))
    end = float(path.object_joints[-1, 0])
    assert -c.planner.push_past < end <= c.task.goal.tolerance
    assert np.all(np.diff(path.object_joints[-c.planner.n_push // 2:, 0]) < 0)  # still pushing towards closed
    c.simulator.reset(0)
    assert follow_true_pose_plan(c.simulator, c.planner, c.task) < c.task.success_threshold


def test_the_hand_pushes_on_a_handle_squarely_or_not_at_all():
    """Meta-World's drawer: a U handle (two posts 0.02-0.04 m out, a bar to 0.069 m) stands out
    of its front. On the bar the hand stands off by the bar's height; with the paddle's edge
    over the bar but its centre beside it (the bar's rounded side, where the hand slid past and
    stalled on a post 2 cm short of closed), the contact sample is rejected."""
    from plugins.push.planner import Contact

    c = _built("object=metaworld_drawer", "simulator=pybullet")
    planner, cabinet = c.planner, c.task.estimate
    reliefs = planner.collision.object.reliefs
    bar = reliefs[np.argmax(reliefs[:, 4])]
    assert bar[4] == pytest.approx(0.069, abs=1e-3) and len(reliefs) == 3
    middle, height = (bar[0] + bar[1]) / 2, (bar[2] + bar[3]) / 2
    assert planner._relief(cabinet, Contact(middle, min(height, 0.06))) == pytest.approx(bar[4])
    assert planner._relief(cabinet, Contact(bar[1] + 0.02, 0.06)) is None
    c.simulator.reset(0)
    assert c.simulator.estimate().object_joints[0] > 0.1
    result = planner._plan_contact(c.simulator.estimate(), c.task.goal, Contact(bar[1] + 0.02, 0.06))
    assert str(result) == "a handle's edge under the hand at the contact"


def test_contacts_keep_clear_of_a_handle_where_the_ranges_allow():
    """Franka Kitchen's left door: its handle's round bar (0.105 m out, near the free edge) turned
    pushes on it aside; the door's face has room clear of it, so a contact under the handle is
    refused and every drawn contact keeps the paddle off it."""
    from plugins.push.planner import Contact

    c = _built("object=kitchen_left_door", "simulator=pybullet")
    planner, cabinet = c.planner, c.task.estimate
    bar = planner.collision.object.reliefs[np.argmax(planner.collision.object.reliefs[:, 4])]
    assert bar[4] == pytest.approx(0.105, abs=1e-3)
    assert planner._relief(cabinet, Contact((bar[0] + bar[1]) / 2, (bar[2] + bar[3]) / 2)) is None
    rng = stream(0)
    drawn = [planner._draw(cabinet, rng) for _ in range(50)]
    assert all(planner._relief(cabinet, contact) == 0.0 for contact in drawn)
