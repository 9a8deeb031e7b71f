# Train a stable-baselines3 agent on the Gymnasium environment of the configured skill (mpl.gym),
# on the train split, then run it on eval.n_envs environments of eval.split and summarise them
# like evaluate (summary.json, episodes.csv). Settings: rl (conf/experiment/rl_baseline.yaml).
_target_: mpl.gym.baseline.rl_job
name: rl_baseline
check: mpl.gym.baseline.check  # the environments and the algorithm's hyperparameters, before anything is written
