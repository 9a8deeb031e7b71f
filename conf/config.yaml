# Root config. Swappable parts are config groups (one option each per file); every key can be
# overridden on the command line, e.g. `python run.py task.uncertainty=0.05 ensemble.size=1`.
defaults:
  - task: cabinet_door
  - simulator: sapien
  - planner: door_push
  - switching: progress
  - selector: random
  - _self_

# What this run does: evaluate (run episodes on a split and summarise them).
job: evaluate
# Experiment name: names the output folders (and, with tracking, the MLflow experiment).
name: default
# Root of the method's randomness (hypotheses, contact points, random selection).
seed: 0
# Root seeds of the environment splits. Environment i of a split is drawn from (root, i) only,
# so the splits are disjoint and every sweep point sees the same environments.
seeds:
  train: 1000
  val: 2000
  test: 3000

ensemble:
  size: 10            # plans per ensemble (N in Algorithm 1); 1 is the paper's "single"
  max_hypotheses: 20  # world hypotheses tried per plan before giving up

eval:
  split: test         # train | val | test
  n_envs: 4           # environments (episodes) to run
  max_steps: 200      # timesteps per episode (T in Algorithm 1)
  workers: null       # parallel episode workers; null means one per CPU core

tracking:
  enabled: true
  uri: null           # null: sqlite:///<project>/outputs/mlflow.db; or e.g. http://127.0.0.1:5000
  experiment: ${name} # MLflow experiment

# Sweep figure: `methods` (bars per configuration) or `uncertainty` (lines against task.uncertainty).
sweep_plot: methods

hydra:
  callbacks:
    sweep_report:
      _target_: mpl.sweep.SweepReport
  run:
    dir: outputs/${name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/${name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
