# @package _global_
# robosuite's locked door (`python run.py object=robosuite_door_lock`): robosuite's door with a
# latch on the handle's body, on the passive joint `latch_joint` (-1.57..1.57 rad, a spring to 0);
# at 0 the latch catches the frame and stops the door near 0.19 rad.
# Source: robosuite 1.5.2 (https://github.com/ARISE-Initiative/robosuite, pip robosuite==1.5.2), MIT
# (plugins/zoo/robosuite/LICENSE). File in the package: robosuite/models/assets/objects/door_lock.xml,
# copied unchanged (plugins/zoo/MANIFEST.sha256) with its three textures. Why copied and not
# installed: see robosuite_door.yaml.
# Measured (tests/zoo.py): as robosuite_door, and the latch's geoms `latch` and `latch_tip` on body `latch`.
defaults:
  - override /skill: door_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/robosuite/models/assets/objects/door_lock.xml
    joint: hinge
    hold: {latch_joint: 1.57}  # the latch turned open: at rest (0) it meets the frame and stops the door
  nominal_position: [0.56, 0.40, 0.25]   # as robosuite_door.yaml
  initial_door_angle: 0.4      # rad: its range, wide open
