# @package _global_
# Data efficiency of the learned best: F2 trained on the first 50, 100, 250, 500 and 1000
# episodes of the paper's collection (train split, +-10 cm; reused from +experiment=paper),
# each model then run as LearnedF2 at +-10 cm on 100 test environments, beside RandProgress.
# Writes outputs/paper/<task>/data_efficiency_report.md and data_efficiency.png.
#   python run.py +experiment=data_efficiency
#   python run.py +experiment=data_efficiency paper.collect_envs=100 'paper.episodes=[10,50,100]'
defaults:
  - paper
  - override /job: data_efficiency
name: data_efficiency
paper:
  episodes: [50, 100, 250, 500, 1000]
  members: [1, 5]                      # one network (the paper's), and the average of 5 (train.members=5)
  probes: [false, true]                # on the choices (the paper's samples), and on the probes of the same episodes too
