from plugins.door_push.planner import PushPlanner

__all__ = ["PushPlanner"]
