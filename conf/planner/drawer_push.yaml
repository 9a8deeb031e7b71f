# Pushes that close a drawer (plugins.push.PushPlanner, the door's planner on a prismatic
# acted joint): every parameter as in door_push.yaml (documented there) but these.
defaults:
  - door_push
  - _self_
# The contact ranges keep the pushing face off the front's corners. Under the slide's load the
# hand sags and drifts to the robot's right while it pushes; from contacts low on the left
# (below 0.07 m) or high on the right (above 0.11 m past 0.25 m, or anywhere past 0.28 m) it
# slides off the front and stalls (chosen on the train and val splits, both simulators; docs/skills/drawer-close.md).
# Fractions of the face (as door_push.yaml's), on the generated 0.34 x 0.16 m drawer front: 0.05-0.25 m
# from its left edge (as the robot sees it), 0.07-0.11 m above its bottom edge (the face spans it -0.04 to +0.02).
contact_distance: [0.14705882352941177, 0.7352941176470588]
contact_height: [0.43750000000000006, 0.6875]
push_past: 0.01                  # the last waypoint pushes the front this far past closed (m)
# Contact samples per hypothesis. Whether a drawer hypothesis is reachable depends on its position,
# hardly on the contact: 5.4% of train-split hypotheses (7-10 cm further, higher) fail every
# sample at the push's end, and 99% of those planned needed at most 5 (docs/skills/drawer-close.md).
max_attempts: 5
controller:
  object_weight: 2.0             # weight of the drawer's opening (m) when locating the robot on the plan
