# @package _global_
# One evaluation sweep of the transfer experiment (+experiment=transfer runs these): the
# configured method at +-10 cm on 100 test environments, in every simulator the pipeline sweeps
# (simulator=sapien,mujoco,pybullet on its command line: mpl/jobs/transfer.py, SIMULATORS).
name: transfer
task:
  uncertainty: 0.10
eval:
  n_envs: 100
record:
  episodes: []
