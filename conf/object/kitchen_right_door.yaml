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
  # The object frame (its front facing the robot at the default yaw pi) placed so that the door's
  # centre stands at (0.59, 0.50, 0.55): the default cabinet's door mirrored, as this door is hinged
  # on the other side (the arm does not reach a right-hinged door's outer face at y -0.40:
  # docs/objects.md), and 10 cm further out than the mirror: nearer, the open door's handles
  # stand where the arm's home pose is.
  nominal_position: [0.625, 0.695, 0.35]
  initial_door_angle: 1.57     # rad: its range, wide open
