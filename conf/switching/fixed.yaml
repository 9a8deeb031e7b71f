# @package _global_
# Re-select the plan every `interval` timesteps (the paper's "fixed").
switching:
  _target_: plugins.switching.FixedInterval
  interval: 10
# No unstick noise: with a single plan, fixed re-selection keeps the one plan (the paper's single/fixed).
ensemble:
  unstick_noise: 0.0
