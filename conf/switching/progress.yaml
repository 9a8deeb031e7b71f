# @package _global_
# Re-select when the last `window` timesteps made no progress (the paper's progress rule).
switching:
  _target_: plugins.switching.ProgressRule
  window: 10
  min_object_progress: 0.01   # rad of door closing within the window that counts as progress
  min_phase_progress: 0.02    # fraction of the plan advanced within the window that counts as progress
# The paper pairs this rule with noise for a single plan: each re-selection of the one plan
# re-plans it with the end effector shifted by U(+-unstick_noise) m per axis (0 turns it off).
# The loop applies it (mpl.method.execution.run_episode), so it is the ensemble's setting, chosen here.
ensemble:
  unstick_noise: 0.10
