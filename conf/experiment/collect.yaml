# @package _global_
# Training data for the learned best ("Learning a Meta Policy"): 1000 episodes on the train
# split at +-10 cm, 10 plans, progress rule, plans executed at random. Writes dataset.npz.
defaults:
  - override /job: collect
  - override /switching: progress
  - override /selector: random
name: collect
task:
  uncertainty: 0.10
ensemble:
  size: 10
eval:
  split: train
  n_envs: 1000
record:
  episodes: []
