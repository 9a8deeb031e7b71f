# @package _global_
# The meta-policy comparison with an error of the cabinet's and door's width turned on (+-0, 2, 4 cm,
# on top of +-10 cm of position error; no yaw error); hypotheses draw the same width error. As in
# +experiment=yaw, the learned models are those trained on the paper's data:
#   python run.py -m +experiment=width models.f1=PATH models.f2=PATH
defaults:
  - yaw
name: width
sweep_plot: width_uncertainty
hydra:
  sweeper:
    params:
      task.yaw_uncertainty: 0.0
      task.width_uncertainty: 0.0,0.02,0.04
