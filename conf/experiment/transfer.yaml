# @package _global_
# Cross-simulator transfer: collect 1000 train episodes in SAPIEN and in MuJoCo, train F2 on
# each, evaluate both models (and RandProgress) in both simulators at +-10 cm on 100 test
# environments. Steps shared with +experiment=paper (the SAPIEN collection and F2 training)
# are reused: its paper settings (step folder, collection size) are the paper's own.
# Writes outputs/paper/<task>/transfer_report.md.
defaults:
  - paper
  - override /job: transfer
name: transfer
