# @package _global_
# The whole paper, in order: ablation sweep, collection (1000 train episodes), training on F1
# and F2, meta-policy sweep; then a Markdown report that sets each result beside the paper's
# claims, in outputs/paper/<task>/report.md. Every step runs the chosen skill (default: closing
# the door). Steps whose command, configs and code are unchanged are reused, not rerun.
#   python run.py +experiment=paper
#   python run.py +experiment=paper skill=drawer_close
#   python run.py +experiment=paper 'paper.overrides=["eval.n_envs=10"]' paper.collect_envs=50   # a quick pass
defaults:
  - override /job: paper
name: paper
paper:
  root: ${mpl_root:}/outputs/paper   # step folders in <root>/<task>/ (cached by command, configs and code version)
  collect_envs: 1000                 # training episodes to collect
  overrides: []                      # extra overrides for every step
  episodes: null                     # training-set sizes in episodes (+experiment=data_efficiency sets them)
  members: [1]                       # the data-efficiency models' train.members: one model of each size for each
  probes: [false]                    # and their train.probes: also train on the collection's probes, for true
  cores: null                        # steps that need none of each other's output run side by side while the cores they
                                     # keep busy (eval.workers each; a training 1) fit in this many, each with its output
                                     # in <step folder>/step.log; null: this machine's cores; 1: one after another
  step_overrides: {}                 # extra overrides for one step only, by step name: '+paper.step_overrides.rl=["rl.timesteps=128"]'
  # What the reports compare, by method= option (conf/method/, or an outside package's): each is named
  # by its label, and the meta-policy sweeps run paper.ceilings, paper.against, then paper.methods (then paper.image_method).
  ceilings: [hindsight, oracle]               # beside them, in the tables only: selectors that read the true world
  methods: [learned_f1, learned_f2]           # the paper's method, its learned selection (the meta-policy claims) ...
  against: [rand_no_progress, rand_progress]  # ... set against these: the first is the paper's non-learning baseline
                                              # (its "about 40%" claim), the last the one the better method must beat
  method: learned_f2        # the method of the transfer, data-efficiency and baselines pipelines (they train its features)
  baseline: rand_progress   # their reference without learning
  image_method: learned_f3  # the image pipeline's method (features f3), set against paper.method
  image_goals: [[0.10, 0.99], [0.15, 0.95]]   # its goals: [uncertainty, success] pairs
  camera: []                # overrides of its camera (sensors.*) for its collections and sweeps, e.g. to frame another
                            # skill's object: '["sensors.position=[0.3,0.75,1.2]","sensors.look_at=[0.55,0.0,0.35]"]'
  compare_at: 0.10          # the task.uncertainty where the reports make their single comparisons (the paper's +-10 cm)
  # The per-object pipeline's (+experiment=objects):
  objects: null             # object= options (conf/object/, or an outside package's) to run; null: every one
  simulators: [sapien, mujoco, pybullet]   # simulator= options it runs each in (and the transfer pipeline's, two or more)
  objects_at: 0.05          # the task.uncertainty of its ablation, collection and learned method
  # The contact-modes pipeline's (+experiment=modes):
  mixes: null               # planner.weights values by name, e.g. {grasp: {grasp: 1, hook: 0}, ...}; null: each mode alone and the planner's own ("mix")
  modes_at: [0.05, 0.10, 0.15]  # the task.uncertainty values each mix's selections run at
