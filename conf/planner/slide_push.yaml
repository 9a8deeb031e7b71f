# Pushes that close a sliding door on its edge (plugins.push.PushPlanner on the face that moves
# towards closed: the door's free edge). Every parameter as in door_push.yaml (documented there) but these.
defaults:
  - door_push
  - _self_
# Fractions of the edge: across its thickness from the door's back (the outer part, so that the
# hand's housing keeps off the body's front behind it), and of its height.
contact_distance: [0.6, 0.9]
contact_height: [0.3, 0.7]
push_past: 0.01                  # the last waypoint pushes the edge this far past closed (m)
max_attempts: 20                 # contact samples per hypothesis: on a 6 cm edge few plan (Kitchen's slide cabinet)
controller:
  object_weight: 2.0             # weight of the door's opening (m) when locating the robot on the plan
