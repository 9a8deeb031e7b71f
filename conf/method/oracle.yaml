# @package _global_
# A ceiling, not one of the paper's methods: oracle selection (the plan whose hypothesis is
# nearest the true world, read through the simulator's privileged channel), progress switching.
# Its label marks it as a ceiling in every table and figure.
defaults:
  - override /switching: progress
  - override /selector: oracle
  - override /features: f1
label: Oracle (ceiling)
