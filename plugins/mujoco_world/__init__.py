import plugins.mujoco_gl  # noqa: F401 - MuJoCo's OpenGL backend, picked before MuJoCo is first imported
from plugins.mujoco_world.world import MujocoWorld

__all__ = ["MujocoWorld"]
