# A ceiling, not a method: follow the plan whose hypothesis lies nearest the true world, read
# through the simulator's privileged channel (truth()), which only this selector is handed;
# nearness is the planner's distance() (the push planners': how far the pushed face's corners
# truly stand from where the hypothesis put them). Use it through method=oracle, whose label
# marks it as a ceiling in tables and figures.
_target_: plugins.selectors.OracleSelector
