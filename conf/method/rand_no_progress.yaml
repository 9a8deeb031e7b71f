# @package _global_
# The paper's RandNoProgress: random selection, fixed switching.
defaults:
  - override /switching: fixed
  - override /selector: random
  - override /features: f1
label: RandNoProgress
