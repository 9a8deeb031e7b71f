# The ceiling, not a method: at the start and at each re-selection, roll every plan forward from the
# true current state in a scratch copy of the world (the simulator's privileged snapshot() and
# restore(), which only this selector is handed, through mpl.method.execution.Rollouts) and follow
# the one that reaches the goal soonest, else the one that ends nearest it. Use it through
# method=hindsight, whose label marks it as a ceiling in tables and figures.
_target_: plugins.selectors.HindsightSelector
