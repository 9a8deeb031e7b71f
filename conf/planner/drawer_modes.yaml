# Drawer-closing plans of two contact modes (plugins.modes.ModalPlanner): push the front below the
# handle, or push the handle. Each plan draws its mode by planner.weights.
#   python run.py skill=drawer_close_modes 'planner.weights={front: 1, handle: 0}'
defaults:
  - drawer_push@modes.front.planner
  - drawer_push_handle@modes.handle.planner
  - _self_
_target_: plugins.modes.ModalPlanner
_recursive_: false           # each mode's planner is built by the modal planner, with the task
weights:                     # each mode's share of an ensemble's plans (>= 0; a weight of 0 leaves the mode out)
  front: 0.5
  handle: 0.5
modes:
  front:
    start: null              # the acted joint's value its plans start from at least; null: where the object is
  handle:
    start: null
