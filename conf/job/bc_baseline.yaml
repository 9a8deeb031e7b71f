# Behaviour cloning (mpl.gym.bc): a policy network fitted to the (observation, action) pairs of the
# successful episodes of the meta-policy's training collection, then run on eval.n_envs environments of
# eval.split and summarised like evaluate (summary.json, episodes.csv). Settings: bc (conf/experiment/bc_baseline.yaml).
_target_: mpl.gym.bc.bc_job
name: bc_baseline
check: mpl.gym.bc.check  # the bc settings are there, before anything is written
