# Choose uniformly at random among the ensemble (the paper's non-learning baseline).
_target_: plugins.selectors.RandomSelector
