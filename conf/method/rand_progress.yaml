# @package _global_
# The paper's RandProgress: random selection, progress switching.
defaults:
  - override /switching: progress
  - override /selector: random
  - override /features: f1
label: RandProgress
