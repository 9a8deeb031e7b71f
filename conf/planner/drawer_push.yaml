# Pushes that close a drawer (plugins.door_push.PushPlanner, the door's planner on a prismatic
# acted joint): every parameter as in door_push.yaml (documented there) but these.
defaults:
  - door_push
  - _self_
contact_distance: [0.05, 0.29]   # contact point: metres from the drawer front's left edge (as the robot sees it)
contact_height: [0.04, 0.12]     # contact point: metres above the drawer front's bottom edge
push_past: 0.01                  # the last waypoint pushes the front this far past closed (m)
controller:
  object_weight: 2.0             # weight of the drawer's opening (m) when locating the robot on the plan
