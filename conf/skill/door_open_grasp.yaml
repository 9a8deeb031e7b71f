# @package _global_
# Skill preset: grasp a closed door's handle and pull it open (`python run.py skill=door_open_grasp`).
defaults:
  - override /task: door_open_grasp
  - override /planner: door_grasp
gym:
  gripper: 0.08     # its Gymnasium environment's actions open and close the hand too (the Panda Hand's 0.08 m)
