# @package _global_
# The ceiling, not one of the paper's methods: hindsight selection (every plan tried in a scratch
# copy of the true world before one is followed, see conf/selector/hindsight.yaml), progress
# switching. Its label marks it as a ceiling in every table and figure.
defaults:
  - override /switching: progress
  - override /selector: hindsight
  - override /features: f1
label: Hindsight (ceiling)
