# Root config. Swappable parts are config groups (one option each per file); every key can be
# overridden on the command line, e.g. `python run.py task.uncertainty=0.05 ensemble.size=1`.
# The values below are the defaults (the schema in mpl/jobs/schema.py holds types and ranges, no values).
defaults:
  - mpl_schema        # types and ranges of every key (mpl/jobs/schema.py), checked before a run starts
  - _self_            # then these values; the groups below (and +experiment) override them
  # What this run does (conf/job/): evaluate (run episodes and summarise them), collect (training
  # data for the learned best), train (fit it), paper (the whole reproduction), transfer (across simulators),
  # images (F3 on depth), data_efficiency (LearnedF2 against the number of training episodes).
  - job: evaluate
  - task: cabinet_door
  - simulator: sapien
  - planner: door_push
  - skill: null       # optional preset of task + planner: door_close | drawer_close | ... (conf/skill/, docs/skills/)
  - object: null      # optional third-party object (conf/object/, docs/objects/zoo.md), e.g. object=robosuite_door: its skill preset and task.object
  - switching: progress
  - selector: random
  - features: f1
  - method: null      # optional preset of switching/selector/features, e.g. method=learned_f2
  - executor: local   # where episodes run: local (worker processes) | ray (Ray actors)
  - sensors: null     # optional camera whose image observations carry: depth (conf/sensors/; simulator=mujoco)
  - override hydra/job_logging: stdout   # log to the console only (mpl prints its results; run.log stayed empty)

# Method name in tables and figures; null derives it (e.g. multi/progress/random).
label: null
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
  size: 10            # plans per ensemble (N in Algorithm 1), 1 to 1000; 1 is the paper's "single"
  max_hypotheses: 20  # world hypotheses tried per plan before giving up

eval:
  split: test         # train | val | test
  n_envs: 4           # environments (episodes) to run
  max_steps: 200      # timesteps per episode (T in Algorithm 1), >= 1
  workers: null       # parallel episode workers (executor=local|ray); null means one per CPU core

# Training data (job=collect): beside each choice of a plan (the paper's samples), every
# `probe_every`-th state a running plan passes, labelled with the progress it went on to make.
collect:
  probe_every: 0      # timesteps between probes, >= 1; 0: the choices only (the paper's data)

# Caches under `dir`: finished episodes (an interrupted run resumes where it stopped; the
# same command run again reuses them) and plans (sweep points that share environments plan
# each hypothesis once). Keys cover every setting that changes a result, and the code version.
cache:
  dir: ${mpl_root:}/outputs/cache
  episodes: true
  plans: true

# Deliberate failures for testing the failure paths: episode indices whose run raises, whose
# simulator returns NaN, whose planner finds no IK solution, or whose worker process dies (once);
# `job: true` makes the job itself fail once its MLflow run is open.
faults:
  exception: []
  nan: []
  ik: []
  crash: []
  job: false

# Rerun recordings (.rrd, one per episode): which episode indices; `auto` is [0, 1] for a
# single run and none for sweeps. `dir` null puts them in <output dir>/recordings.
record:
  episodes: auto
  dir: null

# MLflow. A server that stops answering ends the job with one line after bounded retries
# (MLFLOW_HTTP_REQUEST_MAX_RETRIES etc., see docs/tracking.md); the same command resumes once it is back.
tracking:
  enabled: true
  uri: ${mpl_store:}  # the project's SQLite store (outputs/mlflow.db); or e.g. http://127.0.0.1:5000
  experiment: ${name} # MLflow experiment

# Trained best networks used by the learned selectors: model.pt files or MLflow model URIs in
# tracking.uri (models:/NAME/VERSION, models:/NAME/latest, runs:/RUN_ID/model). Either way only
# weights are read (torch.load with weights_only): loading a model never runs code.
models:
  f1: models:/mpl-best-f1/latest
  f2: models:/mpl-best-f2/latest
  f3: models:/mpl-best-f3/latest

# Training of the learned best (job=train).
train:
  dataset: ???          # a dataset.npz written by job=collect
  episodes: null        # null: all its episodes; N (>= 2): only the samples of its first N episodes (0..N-1)
  val_fraction: 0.2     # share of episodes held out for validation and early stopping
  epochs: 300
  batch_size: 256
  lr: 0.001
  weight_decay: 0.0001
  patience: 30          # epochs without a better validation loss before stopping
  members: 1            # networks trained (member k from seed + k, on its own split) and averaged; 1: the paper's one
  probes: false         # also train on the dataset's probes (collect.probe_every > 0); validation is on choices only
  register: true        # register the model in MLflow's registry as mpl-best-<features>

# The Gymnasium environments (mpl.gym: `gymnasium.make("mpl/DoorClose-v0", overrides=[...])`, see docs/gym.md).
# An action is 7 numbers in [-1, 1], one per arm joint (components outside are clipped to it; a
# non-finite one is an error): `delta` moves each joint's target from its position by up to
# max_delta rad per timestep; `absolute` maps [-1, 1] onto the joint's range. Targets are then
# clipped to the joint limits of `robot`. With `gripper` above 0 an eighth number in [-1, 1] sets the
# hand's opening, [-1, 1] onto [0, gripper] m (the grasping skills' presets set it).
gym:
  action: delta         # delta | absolute
  max_delta: 0.1        # rad per timestep (0.05 s): 2 rad/s, about the Panda's velocity limits (2.175-2.61 rad/s)
  gripper: 0.0          # the hand's widest opening (m) the eighth action number maps onto; 0: no eighth number
  robot:                # whose `lower` and `upper` are the arm's joint limits (rad)
    _target_: plugins.panda.PandaModel
    collision: false

# The RL baselines' settings (set by +experiment=rl_baseline, documented there).
rl: null
# The behaviour-cloning baseline's settings (set by +experiment=bc_baseline, documented there).
bc: null

# The settings of every pipeline (job=paper, transfer, images, data_efficiency, baselines; set by +experiment=paper,
# on which the other pipelines' experiments build).
paper: null

# The best network (mpl.method.learning.ProgressRegressor); input_dim comes from the feature set,
# image_shape from the dataset's images where the feature set reads them (features=f3).
model:
  _target_: mpl.method.learning.ProgressRegressor
  input_dim: ???
  image_shape: null
  hidden: 64
  layers: 3
  channels: [8, 16, 16]  # the depth encoder's convolutions (F3 only): output channels of each
  embedding: 32          # numbers the depth encoder gives the regressor (F3 only)

# Sweep figure: `methods` (bars per configuration), or lines against one of the task's errors:
# `uncertainty`, `yaw_uncertainty` or `width_uncertainty`.
sweep_plot: methods

hydra:
  help:
    app_name: mpl
    template: |-
      mpl: meta-policy learning over plan ensembles (Chamzas et al.), one command per experiment.

      Usage: python run.py [+experiment=NAME] [group=option ...] [key=value ...]
             python run.py -m +experiment=NAME ...     (a sweep: the experiment's grid, or key=a,b,c)

      Start here:
        python run.py                                  a few episodes of the default method (seconds)
        python run.py +experiment=single_plan          one plan for the estimate (the paper's single/fixed)
        python run.py -m +experiment=ablation          single vs multi x fixed vs progress (the paper's Fig. 3)
        python run.py +experiment=paper                the whole reproduction -> outputs/paper/<task>/report.md
        python -m mpl.records.ui                       browse the results in the MLflow UI

      Experiments (+experiment=NAME) and the other config groups (group=option):
      $APP_CONFIG_GROUPS
      Every key and its default: python run.py --cfg job   (one experiment's: add +experiment=NAME)
      Documentation of each option: the YAML files under conf/ (and installed plugin packages' conf/), and the site in docs/ (docs/configuration.md).
  callbacks:
    check_config:
      _target_: mpl.jobs.schema.CheckConfig
    sweep_report:
      _target_: mpl.jobs.sweep.SweepReport
  run:
    dir: outputs/${name}/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: multirun/${name}/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
