# @package _global_
# The behaviour-cloning baseline: a policy trained on the (observation, action) pairs of the successful
# episodes of the meta-policy's 1000-episode training collection (the same episodes +experiment=collect
# runs: train split, +-10 cm, random selection among 10 plans, progress rule), evaluated on the same
# 100 test environments as the other methods at +-0 and +-10 cm, through the skill's Gymnasium environment.
#   python run.py -m +experiment=bc_baseline
#   python run.py +experiment=bc_baseline task.uncertainty=0.1
defaults:
  - override /job: bc_baseline
  - override /switching: progress   # the collection's, which the demonstrations are
  - override /selector: random
name: bc_baseline
label: BC
collect:
  probe_every: 5            # the collection's: with the rest of its settings, its episodes' cache key
bc:
  episodes: 1000            # the collection's episodes (their successful ones are the demonstrations)
  train_uncertainty: 0.10   # task.uncertainty of the collection
  hidden: [256, 256]        # ReLU layers of the policy network
  epochs: 200
  patience: 20              # epochs without a better validation loss before stopping
  batch_size: 256
  lr: 0.001
  val_fraction: 0.2         # share of the successful episodes held out for early stopping
eval:
  split: test
  n_envs: 100
record:
  episodes: []
sweep_plot: uncertainty
hydra:
  sweeper:
    params:
      task.uncertainty: 0.0,0.10
