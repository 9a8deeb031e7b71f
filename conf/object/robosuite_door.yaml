# @package _global_
# robosuite's door (`python run.py object=robosuite_door`): a door in a frame of two cylinders,
# hinged on its right (seen from its front), a handle bar on a cylinder base; collision boxes and cylinders.
# Source: robosuite 1.5.2 (https://github.com/ARISE-Initiative/robosuite, pip robosuite==1.5.2), MIT
# (plugins/zoo/robosuite/LICENSE; the file's comment credits vikashplus/mj_envs). File in the
# package: robosuite/models/assets/objects/door.xml, copied unchanged (plugins/zoo/MANIFEST.sha256)
# with the three textures its <asset> names. Copied, not installed: robosuite 1.5.2 would replace
# numpy 2 with 1.26.4 (mink==0.0.5 wants numpy<2) and add numba, llvmlite and opencv-python 4.11
# (wheels: robosuite 157 MB, llvmlite 60 MB, opencv-python 63 MB).
# The file states no angle unit: read in radians (robosuite's world), as task.object.angle=auto decides.
# Measured (tests/zoo.py): joint `hinge` 0..0.4 rad, closed at 0 (lower), opening towards the front;
# panel: body `door`, geom `panel` (0.58 x 0.44 x 0.04 m); handle: body `latch`; front: -x of its root.
# Command-line skill=, task= or planner= choices win over this file's skill (docs/objects/zoo.md).
defaults:
  - override /skill: door_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/robosuite/models/assets/objects/door.xml
    joint: hinge
  # The object frame (its front facing the robot at the default yaw pi) placed so that the door's
  # centre stands at (0.59, 0.40, 0.55): the default cabinet's door mirrored, as this door is
  # hinged on the other side (the arm does not reach a right-hinged door's outer face at y -0.40: docs/objects.md).
  nominal_position: [0.56, 0.40, 0.25]
  initial_door_angle: 0.4      # rad: its range, wide open
