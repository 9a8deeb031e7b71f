# @package _global_
# Meta-World's drawer, closed, to be pulled open by its handle (`python run.py object=metaworld_drawer_open`):
# the file of object=metaworld_drawer (source, version, licence and measurements there) with the
# drawer-opening skill. Meta-World stands it on a table; here its root stands 0.45 m up, the
# handle's bar (level, 0.118 m long, 18 mm thick, 0.54 m up) within reach of a hand pointing at it.
# The bar lies 0.06 m under the case's top, no room for the hand above it: the grasp comes from the side.
defaults:
  - override /skill: drawer_open
task:
  object:
    file: ${mpl_root:}/plugins/zoo/metaworld/wrappers/drawer.xml
    joint: goal_slidey
  nominal_position: [0.75, 0.0, 0.45]
  initial_opening: 0.0
planner:
  grasp:
    side: true
    depth: 0.015             # the bar 15 mm into the fingers (chosen on raw environment seeds 0-9: at 0 it slips off their rounded tips)
