# @package _global_
# RL baselines: stable-baselines3 SAC and PPO on the skill's Gymnasium environment (mpl.gym), trained
# on the meta-policy's experience budget (the timesteps of its 1000 training episodes) on the train
# split at +-10 cm, evaluated on the same 100 test environments as the other methods at +-0 and +-10 cm.
#   python run.py -m +experiment=rl_baseline          (both algorithms at both errors: 4 jobs, 2 trainings)
#   python run.py +experiment=rl_baseline rl.algorithm=ppo task.uncertainty=0
# A trained policy is kept in cache.dir (with cache.episodes), so the second error reuses it.
defaults:
  - override /job: rl_baseline
name: rl_baseline
rl:
  algorithm: sac        # sac | ppo
  # Environment steps of training: the meta-policy's data for door closing, the 94204 timesteps of its
  # 1000 collected episodes (+experiment=baselines sets it from the skill's own collection). PPO collects
  # whole rollouts (n_steps each), so it ends at the next multiple of n_steps (94208 at its default 2048).
  timesteps: 94204
  train_uncertainty: 0.10   # task.uncertainty of the training environments (the meta-policy's data: +-10 cm)
  train_envs: 1000          # training episodes draw their environment from the first train_envs of the train split
  # Keyword arguments of the algorithm (stable_baselines3.SAC / PPO), over its defaults. SAC takes one
  # gradient step every 4 environment steps (its default is every step), so that it trains in under 30
  # minutes on 2 CPU cores.
  hyperparameters:
    sac:
      train_freq: 4
    ppo: {}
  progress_bar: true        # a progress bar over the training timesteps
eval:
  split: test
  n_envs: 100
record:
  episodes: []
sweep_plot: uncertainty
hydra:
  sweeper:
    params:
      rl.algorithm: sac,ppo
      task.uncertainty: 0.0,0.10
