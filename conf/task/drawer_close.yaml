# The drawer-closing task (plugins.drawer.DrawerCloseTask): geometry, nominal pose, randomisation.
_target_: plugins.drawer.DrawerCloseTask
geometry:                    # metres, in the cabinet frame (plugins.drawer: origin at the bottom centre of the body's front)
  depth: 0.40                # the body box
  width: 0.40
  height: 0.60
  drawer_bottom: 0.30        # the drawer front's bottom edge above the floor
  drawer_width: 0.34         # the drawer front (the face a closing push touches)
  drawer_height: 0.16
  drawer_depth: 0.34         # the tray behind the front; also the slide's upper limit
  front_thickness: 0.02
# Cabinet frame in the robot's base frame; yaw pi faces the robot (the drawer opens towards it).
nominal_position: [0.80, 0.0, 0.0]
nominal_yaw: 3.141592653589793   # pi
uncertainty: 0.10            # half-width (m) of the uniform position error, on x, y and z independently
friction: [1.0, 5.0]         # slide friction (N), drawn uniformly per environment
damping: [2.0, 10.0]         # slide damping (N s/m), drawn uniformly per environment
drawer_mass: 2.0             # kg
# A user's object instead of the generated one (every key as in cabinet_door.yaml): its acted joint
# prismatic, opening towards either sign; `initial_opening` must lie within its range.
object:
  file: null
  urdf: null
  joint: drawer_slide
  angle: auto
  closed: auto
  front: auto
  link: null
  hold: null                 # the other joints held, or passive (see cabinet_door.yaml)
  passive: []
success_threshold: 0.01      # opening (m) at or below which the drawer counts as closed
initial_opening: 0.28        # m, the same in every environment
# End-effector quaternions (w, x, y, z) reach the features in this one's hemisphere (see cabinet_door.yaml).
reference_orientation: [0.0, 0.9238795325112867, 0.3826834323650898, 0.0]
