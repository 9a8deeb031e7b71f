# @package _global_
# Cross-simulator transfer: collect 1000 train episodes in SAPIEN, MuJoCo and PyBullet, train F2
# on each, evaluate every model (and RandProgress) in every simulator at +-10 cm on 100 test
# environments: a 3 x 3 matrix. Steps shared with +experiment=paper (the SAPIEN collection and F2 training)
# are reused: its paper settings (step folder, collection size) are the paper's own.
# Writes outputs/paper/<task>/transfer_report.md.
defaults:
  - paper
  - override /job: transfer
name: transfer
