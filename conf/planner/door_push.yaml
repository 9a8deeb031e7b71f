# Perpendicular door pushes (plugins.push.PushPlanner): Pinocchio IK, coal, toppra.
_target_: plugins.push.PushPlanner
# Where on the pushed face the contact point is drawn: fractions of the face's width from its
# hinge's (a slide origin's) edge and of its height from its bottom edge, of the object's estimate
# (plugins.object_model reads the face off the object). Written to give whole centimetres on the
# generated 0.35 x 0.50 m door: 0.08-0.26 m from the hinge (the wrist overhangs the free edge
# beyond), 0.10-0.30 m up.
contact_distance: [0.2285714285714286, 0.7428571428571429]
contact_height: [0.2, 0.6]
# Where no sample of these ranges plans the object's estimate from the episode's start (checked
# once, at the first plan: an object whose handle the forearm strikes there, say), the contact is
# drawn from these fractions of the face on both axes instead; null: never.
widen: [0.05, 0.95]
approach_offset: 0.08            # pre-contact stand-off along the door normal (m)
push_past: 0.01                  # the last waypoint pushes this far past the closed plane (m)
approach_waypoints: 8
insert_waypoints: 4
push_waypoints: 24
max_joint_jump: 0.3              # rad between consecutive waypoints
collision_resolution: 0.01       # m (> 0): the motions between waypoints are checked for collisions wherever a point of the robot has moved this far
max_attempts: 20                 # contact samples per hypothesis
contact_links: [panda_hand, panda_leftfinger, panda_rightfinger]   # may touch the door
velocity_scale: 0.5              # of the Panda's joint velocity limits
acceleration_scale: 0.5          # of the Panda's joint acceleration limits
face: outer                      # the face the hand pushes: outer (the one a closing push touches) | inner
entry_offset: null               # null: no entry segment; else the pre-entry pose's offset from the pre-contact pose (m: normal, along the leaf, up)
entry_waypoints: 6               # waypoints of the entry's straight line (with entry_offset)
paddle:
  offset: 0.100                  # the pushing face's distance from the hand frame (m)
  center: 0.02                   # its centre along the hand's z (m)
  size: [0.064, 0.092]           # its extent across the hand and along its z (m): what stands out of the face under it (a handle) is pushed instead
controller:                      # waypoint tracking (plugins.push.policy.TrackingPolicy)
  kp: 0.5
  ki: 1.0
  integral_limit: 0.05           # rad s
  max_step: 0.1                  # rad per timestep
  lead: 4                        # samples the reference may run ahead of the robot
  window: 10                     # samples searched ahead when locating the robot
  object_weight: 2.0             # weight of the door angle when locating the robot (chosen on the val split)
grasp: null                      # null: push; else grasp the handle and pull (door_grasp.yaml, drawer_grasp.yaml)
