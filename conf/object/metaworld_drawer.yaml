# @package _global_
# Meta-World's drawer (`python run.py object=metaworld_drawer`): a drawer case of five boxes and a
# drawer of five boxes with a capsule handle; its STL meshes are visual only.
# Source: Meta-World 3.1.1 (https://github.com/Farama-Foundation/Metaworld, pip metaworld==3.1.1), MIT
# (plugins/zoo/metaworld/LICENSE). Files in the package: metaworld/assets/objects/assets/drawer.xml
# and drawer_dependencies.xml (<mujocoinclude> pieces) and objects/meshes/drawer/*.stl, copied
# unchanged (plugins/zoo/MANIFEST.sha256); plugins/zoo/metaworld/wrappers/drawer.xml is mpl's
# <mujoco> file that includes them (as Meta-World's objects/drawer.xml does, without its table scene).
# Copied, not installed: metaworld 3.1.1 pins mujoco==3.3.0 (mpl runs MuJoCo 4.0.1); wheel 37 MB.
# Measured (tests/zoo.py): joint `goal_slidey` -0.16..0 m along its root's y, closed at 0 (upper),
# opening towards negative values (its front, -y); front panel: the first box of body `drawer_link`
# (0.2 x 0.104 m); handle: its three capsules. The drawer task starts a drawer at a positive
# opening (task.initial_opening), which this slide does not have.
defaults:
  - override /skill: drawer_close
task:
  object:
    file: ${mpl_root:}/plugins/zoo/metaworld/wrappers/drawer.xml
    joint: goal_slidey
  # The object frame (its front facing the robot at the default yaw pi) placed so that the
  # drawer's front centre stands where the default drawer's does: (0.79, 0, 0.38).
  nominal_position: [0.782, 0.0, 0.282]
  initial_opening: 0.12        # m, of its 0.16
