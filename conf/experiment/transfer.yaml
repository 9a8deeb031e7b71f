# @package _global_
# Cross-simulator transfer: collect 1000 train episodes in SAPIEN and in MuJoCo, train F2 on
# each, evaluate both models (and RandProgress) in both simulators at +-10 cm on 100 test
# environments. Steps shared with +experiment=paper (the SAPIEN collection and F2 training)
# are reused. Writes outputs/paper/transfer_report.md.
name: transfer
job: transfer
paper:
  root: ${mpl_root:}/outputs/paper
  collect_envs: 1000
  overrides: []
