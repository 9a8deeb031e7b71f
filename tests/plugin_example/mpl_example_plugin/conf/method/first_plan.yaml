# @package _global_
# A method of this package: its selector (always plan 0) with the progress rule, under its own
# label in every table and report (`method=first_plan`; `paper.methods=[first_plan]` makes it the
# method the paper pipeline's claims are about).
defaults:
  - override /switching: progress
  - override /selector: first_plan
  - override /features: f1
label: FirstPlan
