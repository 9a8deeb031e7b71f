# Door opening from behind (plugins.push.PushPlanner on the door's inner face): the hand
# enters the gap behind the ajar door's free edge and sweeps it open. Every parameter as in
# door_push.yaml (documented there) but these.
defaults:
  - door_push
  - _self_
face: inner                      # the face the hand presses on: the door's inner face (towards the cabinet front)
# Contact fractions of the face (as door_push.yaml's), on the generated 0.35 x 0.40 m door: 0.29-0.33 m
# from the hinge, near the free edge; 0.34-0.38 m up, near its top edge, the wrist above the door.
contact_distance: [0.8285714285714285, 0.942857142857143]
contact_height: [0.85, 0.95]
approach_offset: 0.02            # pre-contact stand-off off the inner face, inside the gap (m)
entry_offset: [0.0, 0.0, 0.15]    # pre-entry pose from the pre-contact one (m): along the face normal, along the door away from the hinge, up
entry_waypoints: 6
push_past: 0.0                   # the sweep ends at the goal: the hinge's upper limit
