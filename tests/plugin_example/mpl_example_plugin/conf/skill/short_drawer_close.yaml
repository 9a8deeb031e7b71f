# @package _global_
# A skill from outside mpl: close a drawer that is open only 0.20 m, with this package's own task and
# planner options (`hydra.searchpath=[pkg://mpl_example_plugin.conf] skill=short_drawer_close`).
defaults:
  - override /task: short_drawer
  - override /planner: short_drawer_push
