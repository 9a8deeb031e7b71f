# @package _global_
# Fit the learned best on a collected dataset:
#   python run.py +experiment=train features=f2 train.dataset=outputs/collect/<time>/dataset.npz
defaults:
  - override /job: train
name: train
