# @package _global_
# The paper's LearnedF1: mlp selection, progress switching, features f1.
defaults:
  - override /switching: progress
  - override /selector: mlp
  - override /features: f1
label: LearnedF1
selector:
  model: ${models.f1}
