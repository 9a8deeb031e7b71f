from plugins.pybullet_world.world import PybulletWorld

__all__ = ["PybulletWorld"]
