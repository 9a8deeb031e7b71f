# @package _global_
# The paper's second experiment: RandNoProgress, RandProgress, LearnedF1 and LearnedF2 at
# +-0/2/5/10/15 cm on 100 test environments, with models trained on the +-10 cm data; beside them
# the hindsight ceiling (method=hindsight) and the nearest hypothesis (method=oracle), which read
# the true world.
#   python run.py -m +experiment=meta_policy models.f1=PATH_OR_URI models.f2=PATH_OR_URI
# (by default the latest registered mpl-best-f1 / mpl-best-f2 models).
name: meta_policy
eval:
  n_envs: 100
sweep_plot: uncertainty
hydra:
  sweeper:
    params:
      method: hindsight,oracle,rand_no_progress,rand_progress,learned_f1,learned_f2
      task.uncertainty: 0.0,0.02,0.05,0.10,0.15
record:
  episodes: []
