# @package _global_
# The method on each object (mpl/jobs/objects.py): for every object= option and, as the reference,
# the generated object of each skill they use, in each simulator: the true-pose single plan, the
# ablation sweep, a collection, F2 trained on it and LearnedF2 run, at paper.objects_at, on 100
# test environments each; a table per simulator. Writes outputs/paper/<task>/objects_report.md.
#   python run.py +experiment=objects
#   python run.py +experiment=objects 'paper.objects=[robosuite_door]' 'paper.simulators=[mujoco]'
defaults:
  - paper
  - override /job: objects
name: objects
paper:
  collect_envs: 200      # training episodes per object and simulator (the paper's own collection is 1000)
