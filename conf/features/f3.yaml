# F3: F2 (175 numbers) and the depth image observed at each selection, encoded by a small CNN
# trained jointly with the best regressor (model.channels, model.embedding). Needs a camera:
# sensors=depth, with simulator=mujoco or simulator=pybullet.
_target_: plugins.features.F3
modes: ${mpl_modes:}   # the planner's contact modes, whose one-hot plan contexts end with (0: one mode)
