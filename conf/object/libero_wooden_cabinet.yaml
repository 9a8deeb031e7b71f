# @package _global_
# LIBERO's wooden cabinet, its top drawer (`python run.py object=libero_wooden_cabinet`): a cabinet
# 0.25 x 0.22 x 0.22 m of three drawers (joints top_level, middle_level, bottom_level), collision boxes;
# its meshes (MuJoCo's .msh) and textures are visual.
# Source: LIBERO (https://github.com/Lifelong-Robot-Learning/LIBERO, commit
# 8f1084e3132a39270c3a13ebe37270a43ece2a01), MIT (plugins/zoo/libero/LICENSE). File in the
# repository: libero/libero/assets/articulated_objects/wooden_cabinet.xml, copied unchanged with the
# meshes and textures it names (plugins/zoo/MANIFEST.sha256). Copied, not installed: LIBERO installs
# from a clone of its repository (`pip install -e .`), whose requirements.txt pins numpy==1.22.4,
# robosuite==1.4.0, hydra-core==1.2.0 and torch 1.11.
# Measured (tests/zoo.py): joint `top_level` -0.16..0.01 m along its root's y, closed at 0.01 (upper),
# opening towards negative values (its front, -y); front panel: the first
# box of body `cabinet_top` (0.219 x 0.069 m); handle: three boxes on the same body. The other two
# drawers rest at 0. The drawer task starts a drawer at a positive opening (task.initial_opening),
# which this slide does not have.
defaults:
  - override /skill: drawer_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/libero/assets/articulated_objects/wooden_cabinet.xml
    joint: top_level
  # The object frame (its front facing the robot at the default yaw pi) placed so that the top
  # drawer's front centre stands where the default drawer's does: (0.79, 0, 0.38).
  nominal_position: [0.776, -0.001, 0.201]
  initial_opening: 0.12        # m, of its 0.17
