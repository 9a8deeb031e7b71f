# @package _global_
# A skill from outside mpl: close a drawer that is open only 0.20 m, with this package's own task and
# planner options (`skill=short_drawer_close` once this package is installed).
defaults:
  - override /task: short_drawer
  - override /planner: short_drawer_push
