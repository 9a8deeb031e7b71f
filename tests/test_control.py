"""The worlds' control laws (``simulator.control``): checked, both running, the default one
holding a target and costing Python a fixed number of engine calls per timestep."""

import numpy as np
import pytest
from conftest import compose_config
from hydra.errors import InstantiationException
from hydra.utils import instantiate

from mpl.core.checks import ConfigError
from plugins.world_base import CONTROLS

#: A held target away from home: every arm joint moved.
OFFSET = np.array([0.2, -0.15, 0.1, 0.2, -0.1, 0.15, 0.1])


def _world(components, simulator: str, control: str):
    """A world of ``simulator`` (the fixture's own, for its task) under the control law ``control``."""
    cfg = compose_config(f"simulator={simulator}", f"simulator.control={control}")
    return instantiate(cfg.simulator, task=components.task, _convert_="all")


def _name(components) -> str:
    return type(components.simulator).__module__.split(".")[1].removesuffix("_world")


def test_an_unknown_control_law_is_one_error_naming_the_key_and_the_laws(world_components):
    with pytest.raises(InstantiationException) as raised:  # Hydra's, around the plugin's own error (reported alone)
        _world(world_components, _name(world_components), "bad")
    assert isinstance(raised.value.__cause__, ConfigError)
    assert str(raised.value.__cause__) == "simulator.control must be one of ['drive', 'substep'], got 'bad'"


def test_the_default_law_is_drive(world_components):
    assert CONTROLS[0] == "drive" and world_components.simulator.control == "drive"


@pytest.mark.parametrize("control", CONTROLS)
def test_each_law_holds_a_target_it_is_given(world_components, control):
    """From home to a target 0.1-0.2 rad away on every joint: within 1 mrad after 1 s."""
    world = _world(world_components, _name(world_components), control)
    world.reset(0)
    target = world.home + OFFSET
    for _ in range(20):
        world.execute(target)
    assert np.abs(world.observe().joints - target).max() < 1e-3
    world.close()


def _counting(monkeypatch, owner, name: str) -> list[int]:
    """Counts the calls of ``owner.name`` (the engine's own function, still called)."""
    calls: list[int] = []
    original = getattr(owner, name)

    def counted(*args, **kwargs):
        calls.append(kwargs.get("nstep", 1))
        return original(*args, **kwargs)

    monkeypatch.setattr(owner, name, counted)
    return calls


def test_drive_steps_mujoco_once_a_timestep(components, monkeypatch):
    """MuJoCo under ``drive``: one ``mj_step`` call a timestep, stepping all its physics steps."""
    import mujoco

    world = _world(components, "mujoco", "drive")
    world.reset(0)
    steps = _counting(monkeypatch, mujoco, "mj_step")
    for _ in range(3):
        world.execute(world.home + OFFSET)
    assert steps == [world.substeps] * 3 and world.substeps == 12


def test_drive_sets_pybullets_motors_once_a_timestep(components, monkeypatch):
    """PyBullet under ``drive``: the motors set once a timestep, no mass matrix (the Python drive
    law of ``substep`` computes one at every physics step)."""
    from plugins.pybullet_world import world as module

    counts = {}
    for control in CONTROLS:
        world = _world(components, "pybullet", control)
        world.reset(0)
        motors = _counting(monkeypatch, module.p, "setJointMotorControlArray")
        masses = _counting(monkeypatch, module.p, "calculateMassMatrix")
        for _ in range(3):
            world.execute(world.home + OFFSET)
        counts[control] = (len(motors), len(masses))
        monkeypatch.undo()
    assert counts == {"drive": (3, 0), "substep": (36, 36)}
