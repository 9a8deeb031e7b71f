# @package _global_
# Franka Kitchen's slide cabinet, its door sliding along its own face (`python run.py object=kitchen_slide_cabinet`).
# Source: gymnasium-robotics 1.4.2 (https://github.com/Farama-Foundation/Gymnasium-Robotics,
# pip gymnasium-robotics==1.4.2), MIT (plugins/zoo/gymnasium_robotics/LICENSE; the Franka Kitchen
# model comes from Google's relay-policy-learning, Apache-2.0: plugins/zoo/gymnasium_robotics/envs/assets/LICENSE.md).
# Files in the package: gymnasium_robotics/envs/assets/kitchen_franka/kitchen_assets/item_assets/slidecabinet_chain.xml
# and slidecabinet_asset.xml (<mujocoinclude> pieces) with the texture metal1.png, copied unchanged (plugins/zoo/MANIFEST.sha256);
# plugins/zoo/gymnasium_robotics/wrappers/slidecabinet.xml is mpl's <mujoco> file that includes them.
# Copied rather than installed (the package would install cleanly: +gymnasium-robotics, pettingzoo,
# imageio; wheel 26 MB), as the rest of the zoo is.
# Measured (tests/zoo.py): joint `slide_cabinet` 0..0.44 m along +x of its root, closed at 0
# (lower: the door covers the cabinet's open half; Franka Kitchen's goal for opening it is 0.37 m);
# panel: the box of body `slidelink` (0.45 x 0.39 x 0.06 m); handle: three cylinders on the same
# body, standing 0.095 m off the panel's front (-y of its root). This door slides along its own
# face: it needs skill=slide_close (a push on its free edge along the slide); the preset named below
# is door_close.
defaults:
  - override /skill: door_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/gymnasium_robotics/wrappers/slidecabinet.xml
    joint: slide_cabinet
  # The front (-y of its root) faces the robot at yaw -pi/2: the door then opens towards the robot's
  # right (-y); its front centre at (0.58, 0.20, 0.55) closed, (0.58, -0.24, 0.55) open.
  nominal_position: [0.95, -0.025, 0.55]
  nominal_yaw: -1.5707963267948966
  initial_door_angle: 0.44     # m: its upper limit, wide open
