# Grasps that pull a door open (plugins.push.PushPlanner with a grasp): the fingers close on the
# handle's bar from above, then the hand pulls it round the hinge. Every parameter as in
# door_push.yaml (documented there) but these.
defaults:
  - door_push
  - _self_
approach_offset: 0.08            # the pre-grasp pose: this far above the grasp (m)
push_past: 0.0                   # the pull ends at the goal: the hinge's upper limit
grasp:
  span: [0.3, 0.7]               # where along the bar the fingers close (fractions of its length)
  opening: 0.04                  # the hand's opening on the approach (m): its fingers either side of the bar, the inner one clear of the door
  close_waypoints: 4             # waypoints over which the fingers close, the arm still
