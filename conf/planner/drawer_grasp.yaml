# Grasps that pull a drawer open (plugins.push.PushPlanner with a grasp): the fingers close on the
# handle's bar, then the hand pulls it along the slide. Every parameter as in drawer_push.yaml (and
# door_push.yaml, documented there) but these.
defaults:
  - drawer_push
  - _self_
approach_offset: 0.08            # the pre-grasp pose's stand-off out of the bar (m)
push_past: 0.02                  # the pull ends this far past where the drawer counts as open (m)
grasp:
  span: [0.3, 0.7]               # where along the bar the fingers close (fractions of its length)
  clearance: 0.014               # each finger's stand-off from the bar on the approach (m): the hand opens to its thickness and twice this (at most 0.08)
  close_waypoints: 4             # waypoints over which the fingers close, the arm still
  side: false                    # true: a level bar from the side too, pointing at the face, the fingers closing up and down (no room above it); false: from above
  depth: 0.0                     # how far into the fingers a bar taken from the side sits (m): the fingertips' centre this far past its centre line
