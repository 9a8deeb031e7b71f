# @package _global_
# The meta-policy sweep with the depth camera, LearnedF3 beside the paper's four methods
# (+experiment=images runs it in each simulator that renders, with the models it trained):
#   python run.py -m +experiment=meta_policy_images [simulator=pybullet] models.f1=... models.f2=... models.f3=...
defaults:
  - meta_policy
  - override /simulator: mujoco   # a simulator that renders
  - override /sensors: depth
name: meta_policy_images
hydra:
  sweeper:
    params:
      method: rand_no_progress,rand_progress,learned_f1,learned_f2,learned_f3
