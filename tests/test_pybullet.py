"""PyBullet's world (simulator=pybullet) against MuJoCo's on what PyBullet's URDF importer and
defaults do differently: the acted joint's friction and damping, no hidden link damping, and the
contact friction of every link."""

import numpy as np
import pytest

from mpl.jobs.components import build_components
from tests.conftest import compose_config


def _coast(simulator: str, friction: float, damping: float) -> np.ndarray:
    """The acted joint's velocity over 6 timesteps, started at -1 from 0.8 with the arm at home."""
    sim = build_components(compose_config(f"simulator={simulator}", f"task.friction=[{friction},{friction}]",
                                          f"task.damping=[{damping},{damping}]")).simulator
    sim.reset(3)
    if simulator == "pybullet":
        import pybullet as p

        p.resetJointState(sim._object, sim._acted, 0.8, targetVelocity=-1.0, physicsClientId=sim._client)

        def velocity() -> float:
            return p.getJointState(sim._object, sim._acted, physicsClientId=sim._client)[1]
    else:
        joint = sim.model.joint(f"{sim.env.object.name}/{sim.env.object.joint}").id
        dof = sim.model.jnt_dofadr[joint]
        sim.data.qpos[sim._acted_q], sim.data.qvel[dof] = 0.8, -1.0

        def velocity() -> float:
            return sim.data.qvel[dof]
    out = []
    for _ in range(6):
        sim.execute(sim.home)
        out.append(velocity())
    return np.array(out)


@pytest.mark.parametrize("friction,damping,rtol", [(0.0, 0.0, 1e-6), (0.05, 0.0, 0.01), (0.0, 1.0, 0.2)],
                         ids=["free", "friction", "damping"])
def test_the_acted_joint_coasts_and_slows_as_in_mujoco(friction, damping, rtol):
    """Free, it keeps its speed (no PyBullet link damping); its URDF friction slows it at the
    same constant rate (a velocity motor capped at the friction); its URDF damping about as fast
    (PyBullet applies it explicitly, MuJoCo implicitly: a little faster here)."""
    pybullet, mujoco = _coast("pybullet", friction, damping), _coast("mujoco", friction, damping)
    assert np.allclose(pybullet, mujoco, rtol=rtol, atol=0), (pybullet, mujoco)
    if friction or damping:
        assert abs(pybullet[-1]) < 0.9


def test_every_link_has_the_contact_friction():
    import pybullet as p

    from plugins.pybullet_world.world import CONTACT_FRICTION

    sim = build_components(compose_config("simulator=pybullet")).simulator
    sim.reset(0)
    for body in (sim._robot, sim._object):
        for link in range(-1, p.getNumJoints(body, physicsClientId=sim._client)):
            assert p.getDynamicsInfo(body, link, physicsClientId=sim._client)[1] == pytest.approx(CONTACT_FRICTION)


def test_the_solver_iterations_hold_in_every_world_built():
    """``simulator.solver_iterations`` is PyBullet's own solver setting in each world that a reset
    builds (clearing the simulation puts PyBullet's default, 50, back)."""
    import pybullet as p

    sim = build_components(compose_config("simulator=pybullet", "simulator.solver_iterations=7")).simulator
    for seed in (3, 4):
        sim.reset(seed)
        assert p.getPhysicsEngineParameters(physicsClientId=sim._client)["numSolverIterations"] == 7
