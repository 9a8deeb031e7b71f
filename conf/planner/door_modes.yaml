# Door-opening plans of two contact modes (plugins.modes.ModalPlanner): grasp the handle and pull,
# or hook the door's inner face behind its free edge once it is ajar. Each plan draws its mode by
# planner.weights.
#   python run.py skill=door_open_modes 'planner.weights={grasp: 1, hook: 0}'
defaults:
  - door_grasp@modes.grasp.planner
  - door_hook@modes.hook.planner
  - _self_
_target_: plugins.modes.ModalPlanner
_recursive_: false           # each mode's planner is built by the modal planner, with the task
weights:                     # each mode's share of an ensemble's plans (>= 0; a weight of 0 leaves the mode out)
  grasp: 0.5
  hook: 0.5
modes:
  grasp:
    start: null              # the acted joint's value its plans start from at least; null: where the object is
  hook:
    start: 0.7               # rad: the hook's plans start with the door ajar this far (door_open.yaml's start; a closed door leaves no gap to enter)
