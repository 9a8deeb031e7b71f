# @package _global_
# The ensemble methods of +experiment=baselines (which runs this sweep with its models): the hindsight
# ceiling, the nearest hypothesis (method=oracle), LearnedF2, LearnedF1 and RandProgress at +-0 and
# +-10 cm on 100 test environments (the pipeline sets the second to paper.compare_at).
name: baselines
eval:
  n_envs: 100
record:
  episodes: []
sweep_plot: uncertainty
hydra:
  sweeper:
    params:
      method: hindsight,oracle,learned_f2,learned_f1,rand_progress
      task.uncertainty: 0.0,0.10
