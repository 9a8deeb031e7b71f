# @package _global_
# Franka Kitchen's hinge cabinet, its right door (the cabinet's two doors are joints of one file) (`python run.py object=kitchen_right_door`).
# Source: gymnasium-robotics 1.4.2 (https://github.com/Farama-Foundation/Gymnasium-Robotics,
# pip gymnasium-robotics==1.4.2), MIT (plugins/zoo/gymnasium_robotics/LICENSE; the Franka Kitchen
# model comes from Google's relay-policy-learning, Apache-2.0: plugins/zoo/gymnasium_robotics/envs/assets/LICENSE.md).
# Files in the package: gymnasium_robotics/envs/assets/kitchen_franka/kitchen_assets/item_assets/hingecabinet_chain.xml
# and hingecabinet_asset.xml (<mujocoinclude> pieces) with the textures wood1.png and metal1.png, copied unchanged (plugins/zoo/MANIFEST.sha256);
# plugins/zoo/gymnasium_robotics/wrappers/hingecabinet.xml is mpl's <mujoco> file that includes them.
# Copied rather than installed (the package would install cleanly: +gymnasium-robotics, pettingzoo,
# imageio; wheel 26 MB), as the rest of the zoo is.
# Measured (tests/zoo.py): joint `right_hinge_cabinet` 0..1.57 rad, closed at 0 (lower), opening
# towards its front (-y of its root); hinged on its right (seen from the front); panel: the box of body
# `hingerightdoor` (0.386 x 0.40 x 0.06 m); handle: three cylinders standing 0.105 m off the panel's
# front. The other door (`left_hinge_cabinet`, -1.57..0) rests at 0, closed.
defaults:
  - override /skill: door_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/gymnasium_robotics/wrappers/hingecabinet.xml
    joint: right_hinge_cabinet
  # The object frame placed at (0.60, 0.60, 0.35) and turned 0.5 rad (yaw pi - 0.5) so that the
  # open door's outer face, where the push starts, faces the robot's base: the arm does not reach a
  # right-hinged door's outer face at the default cabinet's place (docs/objects.md), and with the
  # front facing -x the forearm meets the open door or the hand turns past the end of
  # panda_joint7's range as the door closes (1 to 2 in 40 contact samples planned there; 40 in 40
  # here, raw seeds 1000-1003, true pose and ±10 cm).
  nominal_position: [0.60, 0.60, 0.35]
  nominal_yaw: 2.641592653589793   # pi - 0.5
  initial_door_angle: 1.57     # rad: its range, wide open
