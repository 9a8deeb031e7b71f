# The door-opening task (plugins.door_open.DoorOpenTask): the door-closing task's cabinet, its door
# ajar, to be swept open from behind. Every parameter as in cabinet_door.yaml (documented there) but these.
defaults:
  - cabinet_door
  - _self_
_target_: plugins.door_open.DoorOpenTask
geometry:                    # lower than the closing task's: the hand, from its home pose, passes above the door's top edge
  height: 0.45
  door_bottom: 0.05
  door_height: 0.40
# Nearer the robot than the closing task's (hinge at x 0.55, y -0.05): the gap behind the ajar door within the hand's reach.
nominal_position: [0.55, -0.225, 0.0]
initial_door_angle: 0.7      # rad, the same in every environment: ajar, wide enough for the hand behind the free edge
success_threshold: 1.3       # door angle (rad) at or above which the door counts as open (the hinge's limit: pi/2)
# End-effector quaternions (w, x, y, z) reach the features in this one's hemisphere (see cabinet_door.yaml):
# the hand pointing down, halfway between its home orientation and its orientation in the middle of the
# sweep (the hook turns the hand about half a turn from home); every plan for the nominal pose stays within
# a rotation of 110 degrees from it (quaternion dot product >= 0.57).
reference_orientation: [0.0, 0.8192836, -0.5733885, 0.0]
