# @package _global_
# One evaluation sweep of the transfer experiment (+experiment=transfer runs these): the
# configured method in every simulator, at +-10 cm on 100 test environments.
name: transfer
task:
  uncertainty: 0.10
eval:
  n_envs: 100
record:
  episodes: []
hydra:
  sweeper:
    params:
      simulator: sapien,mujoco
