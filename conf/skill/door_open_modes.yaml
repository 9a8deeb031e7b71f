# @package _global_
# Skill preset: open a closed door by plans of two contact modes, grasping its handle or hooking
# its inner face once ajar (`python run.py skill=door_open_modes`; `+experiment=modes` compares the mixes).
defaults:
  - override /task: door_open_grasp
  - override /planner: door_modes
gym:
  gripper: 0.08     # its Gymnasium environment's actions open and close the hand too (the Panda Hand's 0.08 m)
