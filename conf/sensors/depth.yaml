# A depth camera (plugins.sensors.DepthCamera): every observation then carries its depth image, in
# metres along the optical axis (float32, height x width), clipped to [near, far]. Fixed in the world
# frame (the robot's base frame, z up). Rendered by simulator=mujoco (EGL); simulator=sapien cannot.
# By default it looks down from above the robot's left at the nominal cabinet_door door: the
# cabinet, the open door and the hand pushing it are in view throughout an episode (from the +-0.1 m
# position error too); for another task's object, set position and look_at.
_target_: plugins.sensors.DepthCamera
width: 128                   # image width (pixels), 1 to 4096
height: 96                   # image height (pixels), 1 to 4096
position: [0.3, 0.6, 1.7]    # camera centre (m), world frame
look_at: [0.45, -0.3, 0.45]  # the point it looks at (m), world frame; must differ from position
up: [0.0, 0.0, 1.0]          # towards the image's top; not along the line of sight
fov_y: 60.0                  # vertical field of view (degrees), in (0, 180)
near: 0.05                   # nearest depth rendered (m), > 0; nearer surfaces read near
far: 3.0                     # farthest depth (m), > near; farther surfaces (and empty space) read far
