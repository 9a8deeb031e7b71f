from plugins.door_push.planner import DoorPushPlanner

__all__ = ["DoorPushPlanner"]
