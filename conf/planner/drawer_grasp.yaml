# Grasps that pull a drawer open (plugins.push.PushPlanner with a grasp): the fingers close on the
# handle's bar, then the hand pulls it along the slide. Every parameter as in drawer_push.yaml (and
# door_push.yaml, documented there) but these.
defaults:
  - drawer_push
  - _self_
approach_offset: 0.08            # the pre-grasp pose's stand-off out of the bar (m)
push_past: 0.01                  # the pull ends this far past the goal (m)
grasp:
  span: [0.3, 0.7]               # where along the bar the fingers close (fractions of its length)
  opening: 0.04                  # the hand's opening on the approach (m): its fingers either side of the bar, the back one clear of the front
  close_waypoints: 4             # waypoints over which the fingers close, the arm still
