# PyBullet in DIRECT mode (plugins.pybullet_world.PybulletWorld): the same task, robot, control and randomisation as sapien.
_target_: plugins.pybullet_world.PybulletWorld
home: [0.3, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398]   # the ready pose turned 0.3 rad to the left
timestep: 0.004166666666666667   # 1/240 s
control_dt: 0.05                 # one timestep of Algorithm 1: 200 timesteps are 10 s
stiffness: 1000.0                # joint drive stiffness (control=drive: the motors' position gain timestep * stiffness / damping)
damping: 100.0                   # joint drive damping
force_limit: 100.0               # joint drive force limit (N m; the fingers: gripper_force)
gripper_force: 70.0          # the fingers' drive force limit (N): the Panda Hand's continuous grasping force
control: drive                   # drive: PyBullet's position motors (a target and a target velocity, gains from stiffness/damping) set once a timestep | substep: a Python implicit PD law with gravity torques at every physics step (the law before drive; plugins/pybullet_world/world.py)
solver_iterations: 50            # the constraint solver's iterations a physics step (PyBullet's default): fewer make a step cheaper, its contacts and motors less exact
