# @package _global_
# Training data for the learned best ("Learning a Meta Policy"): 1000 episodes on the train
# split at +-10 cm, 10 plans, progress rule, plans executed at random. Writes dataset.npz: the
# choices (the paper's samples), and a probe every 5 timesteps of a running plan (which training
# reads only with train.probes=true; set collect.probe_every=0 for none).
defaults:
  - override /job: collect
  - override /switching: progress
  - override /selector: random
name: collect
task:
  uncertainty: 0.10
ensemble:
  size: 10
collect:
  probe_every: 5
eval:
  split: train
  n_envs: 1000
record:
  episodes: []
