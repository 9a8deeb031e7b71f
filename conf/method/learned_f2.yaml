# @package _global_
# The paper's LearnedF2: mlp selection, progress switching, features f2.
defaults:
  - override /switching: progress
  - override /selector: mlp
  - override /features: f2
label: LearnedF2
selector:
  model: ${models.f2}
