# MuJoCo (plugins.mujoco_world.MujocoWorld): the same task, robot, control and randomisation as sapien.
_target_: plugins.mujoco_world.MujocoWorld
home: [0.3, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398]   # the ready pose turned 0.3 rad to the left
timestep: 0.004166666666666667   # 1/240 s
control_dt: 0.05                 # one timestep of Algorithm 1: 200 timesteps are 10 s
stiffness: 1000.0                # joint drive (position actuator) stiffness
damping: 100.0                   # joint drive damping
force_limit: 100.0               # joint drive force limit (N m; the fingers: gripper_force)
gripper_force: 70.0          # the fingers' drive force limit (N): the Panda Hand's continuous grasping force
control: drive                   # drive: the arm's targets set once a timestep (as the velocity MuJoCo's integrated-velocity actuators move them at), its 12 physics steps in one mj_step call | substep: the targets interpolated and set at every physics step (the law before drive; plugins/world_base.py)
integrator: implicitfast         # euler | implicit | implicitfast
# Friction (MuJoCo's own options): its soft friction lets a round handle held by friction alone creep out of
# the fingers (Kitchen's door and microwave, Meta-World's drawer: docs/skills/grasping.md); an elliptic cone and
# the noslip solver, run after the main one, hold it. Not the default: they change the other skills' numbers.
cone: pyramidal                  # pyramidal | elliptic: the friction cone
noslip_iterations: 0             # iterations of the noslip solver after each step's (0: none)
