# @package _global_
# Skill preset: grasp a closed drawer's handle and pull it open (`python run.py skill=drawer_open`).
defaults:
  - override /task: drawer_open
  - override /planner: drawer_grasp
gym:
  gripper: 0.08     # its Gymnasium environment's actions open and close the hand too (the Panda Hand's 0.08 m)
