# Re-select when the last `window` timesteps made no progress (the paper's progress rule).
_target_: plugins.switching.ProgressRule
window: 10
min_object_progress: 0.01   # rad of door closing within the window that counts as progress
min_phase_progress: 0.02    # fraction of the plan advanced within the window that counts as progress
unstick_noise: 0.10         # single plan only: re-plan with this much end-effector noise (m)
