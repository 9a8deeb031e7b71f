# Grasps that pull a door open (plugins.push.PushPlanner with a grasp): the fingers close on the
# handle's bar from above, then the hand pulls it round the hinge. Every parameter as in
# door_push.yaml (documented there) but these.
defaults:
  - door_push
  - _self_
approach_offset: 0.08            # the pre-grasp pose: this far above the grasp (m)
velocity_scale: 0.25             # of the Panda's joint velocity limits: half door_push's, so that a handle held by friction alone (an upright bar) stays in the fingers on the pull
push_past: 0.03                  # the pull ends this far (m at the handle) past where the door counts as open
grasp:
  span: [0.3, 0.7]               # where along the bar the fingers close (fractions of its length)
  clearance: 0.014               # each finger's stand-off from the bar on the approach (m): the hand opens to its thickness and twice this (at most 0.08)
  close_waypoints: 4             # waypoints over which the fingers close, the arm still
  side: false                    # true: a level bar from the side too, pointing at the face, the fingers closing up and down (no room above it); false: from above
  depth: 0.0                     # how far into the fingers a bar taken from the side sits (m): the fingertips' centre this far past its centre line
