# @package _global_
# What one would use instead, beside the learned best, on the same 100 test environments at +-0 and
# +-10 cm: the oracle (a ceiling), LearnedF2, LearnedF1, RandProgress, SAC and PPO (+experiment=rl_baseline)
# and behaviour cloning (+experiment=bc_baseline). The collection and F1/F2 trainings are the paper's own
# steps (reused from +experiment=paper). Writes outputs/paper/<task>/baselines_report.md.
#   python run.py +experiment=baselines
defaults:
  - paper
  - override /job: baselines
name: baselines
paper:
  episodes: [50, 100, 250, 500, 1000]   # the data-efficiency sizes (training episodes)
  members: [1, 5]                      # one network (the paper's), and the average of 5 (train.members=5)
  probes: [false, true]                # on the choices (the paper's samples), and on the probes of the same episodes too
