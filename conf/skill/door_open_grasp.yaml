# @package _global_
# Skill preset: grasp a closed door's handle and pull it open (`python run.py skill=door_open_grasp`).
defaults:
  - override /task: door_open_grasp
  - override /planner: door_grasp
