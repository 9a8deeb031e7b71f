# @package _global_
# Skill preset: open a cabinet's ajar door by sweeping it from behind (`python run.py skill=door_open`).
defaults:
  - override /task: door_open
  - override /planner: door_hook
