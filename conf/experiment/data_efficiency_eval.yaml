# @package _global_
# One evaluation of the data-efficiency experiment (+experiment=data_efficiency runs these):
# the configured method (LearnedF2 with one of its models, or RandProgress) at +-10 cm on 100
# test environments.
name: data_efficiency
task:
  uncertainty: 0.10
eval:
  split: test
  n_envs: 100
record:
  episodes: []
