# @package _global_
# Skill preset: push a cabinet's open drawer shut along its slide (`python run.py skill=drawer_close`).
defaults:
  - override /task: drawer_close
  - override /planner: drawer_push
