# @package _global_
# The meta-policy comparison with a yaw error of the cabinet turned on (+-0, 0.1, 0.2 rad, on top
# of +-10 cm of position error); hypotheses draw the same yaw error. The learned models are those
# trained on the paper's data (no yaw): pass them as models.f1=... models.f2=... (default: the
# latest registered mpl-best-f1/f2).
#   python run.py -m +experiment=yaw models.f1=PATH models.f2=PATH
name: yaw
task:
  uncertainty: 0.10
eval:
  n_envs: 100
record:
  episodes: []
sweep_plot: yaw_uncertainty
hydra:
  sweeper:
    params:
      method: rand_no_progress,rand_progress,learned_f1,learned_f2
      task.yaw_uncertainty: 0.0,0.1,0.2
