# Re-select the plan every `interval` timesteps (the paper's "fixed").
_target_: plugins.switching.FixedInterval
interval: 10
