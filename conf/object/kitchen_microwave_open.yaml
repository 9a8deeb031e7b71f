# @package _global_
# Franka Kitchen's microwave, closed, to be pulled open by its handle (`python run.py object=kitchen_microwave_open`):
# the file of object=kitchen_microwave (source, version, licence and measurements there) with the
# door-opening grasp skill. Its handle, an upright round bar 4 cm across 0.475 m from the hinge, is
# taken from the side and pulled along a long arc: placed as the closing option places it (the door
# where the default cabinet's is), no pull the arm follows was found in 2 of 8 environments and the
# hand struck the door's top edge on the way to the bar in others. Its front stands 0.60 m straight
# ahead of the robot here, and the pull goes at 0.35 of the joint velocity limits (door_grasp's 0.25
# ran out of time: the door opened at 185-199 of the 200 timesteps). Both chosen on raw environment
# seeds 0-7 (SAPIEN and PyBullet 8/8 at true pose).
defaults:
  - override /skill: door_open_grasp
task:
  object:
    file: ${mpl_root:}/plugins/zoo/gymnasium_robotics/wrappers/microwave.xml
    joint: microwave
  nominal_position: [0.60, 0.0, 0.358]
planner:
  velocity_scale: 0.35
