# @package _global_
# Skill preset: push a cabinet's sliding door shut on its edge (`python run.py skill=slide_close`).
defaults:
  - override /task: slide_close
  - override /planner: slide_push
