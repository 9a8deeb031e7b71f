# The cabinet-door task (plugins.cabinet.CabinetDoorTask): geometry, nominal pose, randomisation.
_target_: plugins.cabinet.CabinetDoorTask
geometry:
  depth: 0.40
  width: 0.35
  height: 0.80
  door_bottom: 0.30
  door_height: 0.50
  door_thickness: 0.02
# Cabinet frame (bottom centre of its front face) in the robot's base frame; yaw pi faces the robot.
nominal_position: [0.60, -0.40, 0.0]
nominal_yaw: 3.141592653589793   # pi
uncertainty: 0.10            # half-width (m) of the uniform position error, on x, y and z independently
yaw_uncertainty: 0.0         # half-width (rad) of a uniform yaw error about the vertical (off: the paper's setting)
width_uncertainty: 0.0       # half-width (m) of a uniform error of the cabinet's and door's width (off)
friction: [0.02, 0.10]       # door hinge friction (N m), drawn uniformly per environment
damping: [0.2, 1.0]          # door hinge damping (N m s/rad), drawn uniformly per environment
door_mass: 2.0               # kg, of the generated cabinet's door
# The articulated object (plugins.object_file): null file generates the cabinet above from its
# geometry; a path loads that URDF (<robot>) or MJCF (<mujoco>, converted by plugins.mjcf) file
# instead, with `joint` the acted joint (revolute or prismatic). `urdf` is an alias of `file`.
# `angle`: the unit of an MJCF file's angles: radian, degree, or auto (its <compiler angle>, else
# radians if every hinge range lies within +-2 pi, else degrees). What the task needs of the file
# is read off its geometry (plugins.object_model; auto), or given:
#   closed: which limit of the acted joint is closed: lower | upper | auto (the one where the parts it
#           moves stand nearest the shapes fixed to the root); the task's opening counts from it;
#   front:  the file's root axis the object's front faces: +x | -x | +y | -y | auto (the pushed
#           part's largest face, turned away from the root's shapes); the object frame (+x out of
#           the front, origin at the bottom centre of the root's shapes' front) stands at the
#           nominal pose plus the drawn error, whatever the file's root frame;
#   link:   the link to push (null: the largest face of whatever the acted joint moves that moves
#           towards closed, so a handle, smaller than its door, is not pushed).
# The file's other movable joints are held rigid (fixed in every simulator and the planner): at
# `hold`'s value ({name: radians or metres}), else at their rest value (0 clipped into the joint's
# limits: its closed limit where 0 is one); those named in `passive` move with their own dynamics
# instead, starting at their rest value.
object:
  file: null
  urdf: null
  joint: door_hinge
  angle: auto
  closed: auto
  front: auto
  link: null
  hold: null
  passive: []
success_threshold: 0.05      # door angle (rad) at or below which the door counts as closed
initial_door_angle: 1.5707963267948966   # pi/2: wide open
# Quaternions (w, x, y, z) that reach the features are taken in this one's hemisphere (q and -q are
# one rotation), so they move continuously: the hand pointing down, its x axis turned 45 degrees,
# the middle of the pushing hand's range (0 to 97 degrees on validation environments).
reference_orientation: [0.0, 0.9238795325112867, 0.3826834323650898, 0.0]
