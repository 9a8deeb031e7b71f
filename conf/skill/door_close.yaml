# @package _global_
# Skill preset: close a cabinet door by pushing it (the default task and planner).
defaults:
  - override /task: cabinet_door
  - override /planner: door_push
