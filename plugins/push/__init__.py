from plugins.push.planner import PushPlanner

__all__ = ["PushPlanner"]
