# @package _global_
# Not one of the paper's methods, and no ceiling: follow the plan whose hypothesis is nearest the
# true world (read through the simulator's privileged channel), progress switching. The plan nearest
# the truth is not always one that succeeds; the ceiling is method=hindsight.
defaults:
  - override /switching: progress
  - override /selector: oracle
  - override /features: f1
label: Nearest hypothesis
