# The paper's F1 (29 numbers): observation, next and final end-effector waypoint.
_target_: plugins.features.F1
