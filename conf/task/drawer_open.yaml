# The drawer-opening task (plugins.drawer.DrawerOpenTask): the drawer-closing task's cabinet, its
# drawer closed and a handle on its front, to be pulled open. Every parameter as in drawer_close.yaml
# (documented there) but these.
defaults:
  - drawer_close
  - _self_
_target_: plugins.drawer.DrawerOpenTask
geometry:
  height: 0.46               # the body's top level with the drawer front's (0.30-0.46 m): the hand above the handle clears it
  handle:                    # a bar across the front's middle, on a post at each end (plugins.cabinet.Handle)
    length: 0.12             # m
    thickness: 0.012         # its square section (m)
    standout: 0.05           # its outer side from the front (m)
    below_top: 0.03          # its centre under the front's top edge (m): a hand closing on it from above stays clear of the front
initial_opening: 0.0         # m: closed, in every environment
success_threshold: null      # opening (m) at or above which the drawer counts as open; null: success_fraction of its travel
success_fraction: 0.8        # of the travel (the generated drawer's 0.34 m: 0.272 m)
# Nearer the robot than the closing task's (0.80 m): the hand reaches the handle from above.
nominal_position: [0.65, 0.0, 0.0]
# End-effector quaternions (w, x, y, z) reach the features in this one's hemisphere (see cabinet_door.yaml):
# the grasp's, the hand pointing down, its fingers closing along the drawer's slide.
reference_orientation: [0.0, 0.7071067811865476, -0.7071067811865476, 0.0]
