# @package _global_
# Contact modes, each alone and mixed (mpl/jobs/modes.py): for each mix of the skill's planner's
# modes (paper.mixes; by default each mode alone and the planner's own weights), RandProgress and
# LearnedF2 (trained on a collection of that mix) at paper.modes_at on 100 test environments; one
# table with the mix against the best single mode. Writes outputs/paper/<task>/modes_report.md.
#   python run.py +experiment=modes skill=door_open_modes
#   python run.py +experiment=modes skill=drawer_close_modes paper.collect_envs=300
defaults:
  - paper
  - override /job: modes
name: modes
