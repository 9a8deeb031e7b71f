# The paper's F1 (29 numbers): observation, next and final end-effector waypoint.
_target_: plugins.features.F1
modes: ${mpl_modes:}   # the planner's contact modes, whose one-hot plan contexts end with (0: one mode)
