# The door-opening task from closed (plugins.door_open.DoorOpenTask), the door pulled open by a
# handle. Every parameter as in door_open.yaml (and cabinet_door.yaml, documented there) but these.
defaults:
  - door_open
  - _self_
geometry:
  handle:                    # a level bar near the free edge, under the top edge, on a post at each end (plugins.cabinet.Handle)
    length: 0.12             # m
    thickness: 0.012         # its square section (m)
    standout: 0.05           # its outer side from the door (m)
    inset: 0.08              # its centre from the door's free edge (m)
    below_top: 0.03          # its centre under the door's top edge (m): a hand closing on it from above stays clear of the door
initial_door_angle: 0.0      # rad: closed, in every environment
# End-effector quaternions (w, x, y, z) reach the features in this one's hemisphere (see cabinet_door.yaml):
# the mean of the nominal grasps' from the close to the end of the pull (the hand pointing down, turning with the door).
reference_orientation: [0.0, 0.4537769, -0.8911153, 0.0]
