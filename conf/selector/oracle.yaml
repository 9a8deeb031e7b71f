# The nearest hypothesis (no method, and no ceiling): follow the plan whose hypothesis lies nearest
# the true world, read through the simulator's privileged channel (truth()), which only privileged
# selectors are handed; nearness is the planner's distance() (the push planners': how far the pushed
# face's corners truly stand from where the hypothesis put them). Use it through method=oracle,
# labelled "Nearest hypothesis" in tables and figures; the ceiling is selector=hindsight.
_target_: plugins.selectors.OracleSelector
