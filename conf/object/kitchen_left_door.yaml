# @package _global_
# Franka Kitchen's hinge cabinet, its left door (the cabinet's two doors are joints of one file) (`python run.py object=kitchen_left_door`).
# Source: gymnasium-robotics 1.4.2 (https://github.com/Farama-Foundation/Gymnasium-Robotics,
# pip gymnasium-robotics==1.4.2), MIT (plugins/zoo/gymnasium_robotics/LICENSE; the Franka Kitchen
# model comes from Google's relay-policy-learning, Apache-2.0: plugins/zoo/gymnasium_robotics/envs/assets/LICENSE.md).
# Files in the package: gymnasium_robotics/envs/assets/kitchen_franka/kitchen_assets/item_assets/hingecabinet_chain.xml
# and hingecabinet_asset.xml (<mujocoinclude> pieces) with the textures wood1.png and metal1.png, copied unchanged (plugins/zoo/MANIFEST.sha256);
# plugins/zoo/gymnasium_robotics/wrappers/hingecabinet.xml is mpl's <mujoco> file that includes them.
# Copied rather than installed (the package would install cleanly: +gymnasium-robotics, pettingzoo,
# imageio; wheel 26 MB), as the rest of the zoo is.
# Measured (tests/zoo.py): joint `left_hinge_cabinet` -1.57..0 rad, closed at 0 (upper), opening
# towards negative values (towards its front, -y of its root); hinged on its left (seen from the front);
# panel: the box of body `hingeleftdoor` (0.386 x 0.40 x 0.06 m); handle: three cylinders standing
# 0.105 m off the panel's front. The other door (`right_hinge_cabinet`, 0..1.57) rests at 0, closed.
defaults:
  - override /skill: door_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/gymnasium_robotics/wrappers/hingecabinet.xml
    joint: left_hinge_cabinet
  # The object frame placed at (0.60, -0.60, 0.35) and turned 0.5 rad (yaw pi + 0.5), the mirror
  # of the right door's placement, so that the open door's outer face faces the robot's base. Facing
  # -x with the door's centre where the default cabinet's is, the plans that failed made an episode
  # re-plan: it took 6 to 12 times the generated door's time (benchmarks/throughput.py).
  nominal_position: [0.60, -0.60, 0.35]
  nominal_yaw: 3.641592653589793   # pi + 0.5
  initial_door_angle: 1.57     # rad: its range, wide open
