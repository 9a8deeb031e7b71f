# @package _global_
# LIBERO's short cabinet, its top drawer (`python run.py object=libero_short_cabinet`): a cabinet
# 0.20 x 0.20 x 0.15 m of three drawers (joints top_region, middle_level, bottom_region), collision
# boxes; its meshes (MuJoCo's .msh) and texture are visual.
# Source: LIBERO (https://github.com/Lifelong-Robot-Learning/LIBERO, commit
# 8f1084e3132a39270c3a13ebe37270a43ece2a01), MIT (plugins/zoo/libero/LICENSE). File in the
# repository: libero/libero/assets/articulated_objects/short_cabinet.xml, copied unchanged with the
# meshes and texture it names (plugins/zoo/MANIFEST.sha256). Why copied and not installed: see
# libero_wooden_cabinet.yaml.
# Measured (tests/zoo.py): joint `top_region` -0.005..0.16 m, closed at -0.005 (lower), opening
# towards positive values (its front, -y of its root: the cabinet's body is turned by the file);
# front panel: the box of body `drawer_top` (0.193 x 0.041 m); handle: five small boxes on the
# same body, standing 0.010 m off the front. The other two drawers rest at 0.
defaults:
  - override /skill: drawer_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/libero/assets/articulated_objects/short_cabinet.xml
    joint: top_region
  # The object frame (its front facing the robot at the default yaw pi) placed so that the top
  # drawer's front centre stands where the default drawer's does: (0.79, 0, 0.38).
  nominal_position: [0.779, 0.0, 0.263]
  initial_opening: 0.12        # m, of its 0.165
