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
  # The object frame (its front, read off the file, facing the robot at the default yaw pi) placed so
  # that the door's centre stands where the default cabinet's door's does: (0.59, -0.40, 0.55).
  nominal_position: [0.625, -0.596, 0.35]
  initial_door_angle: 1.57     # rad: its range, wide open
