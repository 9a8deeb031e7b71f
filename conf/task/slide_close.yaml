# The sliding-door task (plugins.slide.SlideCloseTask): a cabinet whose door slid open along its
# front, pushed shut on its edge. The keys are drawer_close.yaml's (documented there) but the geometry.
_target_: plugins.slide.SlideCloseTask
geometry:                    # metres, in the cabinet frame (plugins.slide: origin at the bottom centre of the body's front)
  depth: 0.40                # the body box
  width: 0.60
  height: 0.60
  door_bottom: 0.10          # the door's bottom edge above the floor
  door_height: 0.40
  door_width: 0.30           # closed, it covers the front's -y half (the viewer's left)
  door_thickness: 0.03
  gap: 0.03                  # between the body's front and the door's back (its track)
  opening: 0.28              # the slide's upper limit: open, the door covers the front's other half
# Cabinet frame in the robot's base frame; yaw pi faces the robot. The door's edge then runs from
# y 0.20 (closed) to -0.08 (open) in front of the robot.
nominal_position: [0.60, 0.20, 0.0]
nominal_yaw: 3.141592653589793   # pi
uncertainty: 0.10            # half-width (m) of the uniform position error, on x, y and z independently
friction: [1.0, 5.0]         # slide friction (N), drawn uniformly per environment
damping: [2.0, 10.0]         # slide damping (N s/m), drawn uniformly per environment
drawer_mass: 2.0             # kg, of the door
object:                      # a user's object instead (as in drawer_close.yaml)
  file: null
  urdf: null
  joint: door_slide
  angle: auto
  closed: auto
  front: auto
  link: null
  hold: null
  passive: []
success_threshold: 0.01      # opening (m) at or below which the door counts as closed
initial_opening: 0.28        # m, the same in every environment: wide open
reference_orientation: [0.0, 0.9238795325112867, 0.3826834323650898, 0.0]   # as drawer_close.yaml's
