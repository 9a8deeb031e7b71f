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
# face: skill=slide_close pushes it on its free edge along the slide.
defaults:
  - override /skill: slide_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/gymnasium_robotics/wrappers/slidecabinet.xml
    joint: slide_cabinet
    closed: lower              # at 0 it covers the open half, at 0.44 m the closed one: the bounding boxes cannot tell
  # The object frame (its front facing the robot at the default yaw pi) placed so that the door's
  # edge runs in front of the robot, from y 0.28 (closed) to -0.02 (open 0.3 m): 10 cm nearer and
  # lower than at (0.65, 0, 0.35), where 1 of 40 contact samples planned (their pre-contact poses
  # out of the IK's reach); 40 of 40 here (raw seeds 1000-1003, true pose and ±5 cm).
  nominal_position: [0.55, 0.05, 0.25]
  initial_opening: 0.3         # m, of its 0.44
