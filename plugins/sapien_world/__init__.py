from plugins.sapien_world.world import SapienWorld

__all__ = ["SapienWorld"]
