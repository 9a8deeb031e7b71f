# @package _global_
# One plan per environment, executed to the end (with a single plan, fixed re-selection picks
# the same plan again): how far one geometric plan gets. Try task.uncertainty=0 and 0.10.
defaults:
  - override /switching: fixed
name: single_plan
ensemble:
  size: 1
eval:
  n_envs: 100
record:
  episodes: []
