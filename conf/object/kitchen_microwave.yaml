# @package _global_
# Franka Kitchen's microwave, its door (`python run.py object=kitchen_microwave`).
# Source: gymnasium-robotics 1.4.2 (https://github.com/Farama-Foundation/Gymnasium-Robotics,
# pip gymnasium-robotics==1.4.2), MIT (plugins/zoo/gymnasium_robotics/LICENSE; the Franka Kitchen
# model comes from Google's relay-policy-learning, Apache-2.0: plugins/zoo/gymnasium_robotics/envs/assets/LICENSE.md).
# Files in the package: gymnasium_robotics/envs/assets/kitchen_franka/kitchen_assets/item_assets/microwave_chain.xml
# and microwave_asset.xml (<mujocoinclude> pieces) with its six STL meshes (visual only) and the texture metal1.png, copied unchanged (plugins/zoo/MANIFEST.sha256);
# plugins/zoo/gymnasium_robotics/wrappers/microwave.xml is mpl's <mujoco> file that includes them.
# Copied rather than installed (the package would install cleanly: +gymnasium-robotics, pettingzoo,
# imageio; wheel 26 MB), as the rest of the zoo is.
# Measured (tests/zoo.py): joint `microwave` -2.094..0 rad, closed at 0 (upper), opening towards
# negative values (towards its front, -y of its root); hinged on its left (seen from the front);
# panel: the box of body `microdoorroot` (0.518 x 0.37 x 0.048 m); handle: three capsules on the
# same body, standing 0.078 m off the panel's front.
defaults:
  - override /skill: door_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/gymnasium_robotics/wrappers/microwave.xml
    joint: microwave
  # The object frame (its front read off the file) placed so that the door's centre stands near the
  # default cabinet's door's, (0.59, -0.40, 0.55), and turned 0.5 rad (yaw pi + 0.5) so that the
  # open door's outer face faces the robot's base, as the Kitchen doors are: facing -x, the plans
  # that failed made an episode re-plan (6 to 19 times the generated door's time, benchmarks/throughput.py).
  nominal_position: [0.571, -0.486, 0.358]
  nominal_yaw: 3.641592653589793   # pi + 0.5
