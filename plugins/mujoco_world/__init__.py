from plugins.mujoco_world.world import MujocoWorld

__all__ = ["MujocoWorld"]
