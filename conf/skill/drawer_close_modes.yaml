# @package _global_
# Skill preset: close a drawer that has a handle, by pushes of two contact modes, the front or the
# handle (`python run.py skill=drawer_close_modes`; `+experiment=modes` compares the mixes).
defaults:
  - override /task: drawer_close_handle
  - override /planner: drawer_modes
