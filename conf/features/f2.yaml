# The paper's F2 (175 numbers): F1, plan-relative terms and 5 steps of history (layout in plugins/features.py).
_target_: plugins.features.F2
modes: ${mpl_modes:}   # the planner's contact modes, whose one-hot plan contexts end with (0: one mode)
