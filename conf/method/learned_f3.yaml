# @package _global_
# LearnedF3: mlp selection, progress switching, features f3 (F2 and the depth image at each
# selection); needs sensors=depth.
defaults:
  - override /switching: progress
  - override /selector: mlp
  - override /features: f3
label: LearnedF3
selector:
  model: ${models.f3}
