# SAPIEN 3 on the CPU (plugins.sapien_world.SapienWorld). 240 Hz physics, 20 Hz control.
_target_: plugins.sapien_world.SapienWorld
home: [0.3, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398]   # the ready pose turned 0.3 rad to the left, clear of the open door
timestep: 0.004166666666666667   # 1/240 s
control_dt: 0.05             # one timestep of Algorithm 1: 200 timesteps are 10 s
stiffness: 1000.0            # joint drive stiffness
damping: 100.0               # joint drive damping
force_limit: 100.0           # joint drive force limit (N m; the fingers: gripper_force)
gripper_force: 70.0          # the fingers' drive force limit (N): the Panda Hand's continuous grasping force
control: drive                   # drive: PhysX's drive targets set once a timestep, 12 physics steps after it | substep: the targets interpolated and set at every physics step (the law before drive; plugins/world_base.py)
