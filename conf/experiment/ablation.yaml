# @package _global_
# The paper's first experiment ("Using Plan Ensembles and Progress Rule"): a single plan vs an
# ensemble of 10, fixed (every 10 steps) vs progress switching, random selection, at +-10 cm,
# on 100 test environments. Run with `python run.py -m +experiment=ablation`.
name: ablation
task:
  uncertainty: 0.10
eval:
  n_envs: 100
sweep_plot: methods
hydra:
  sweeper:
    params:
      ensemble.size: 1,10
      switching: fixed,progress
record:
  episodes: []
