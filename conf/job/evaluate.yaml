# Run the configured method on eval.n_envs environments of eval.split and summarise them
# (summary.json, episodes.csv, a door-angle figure, recordings).
_target_: mpl.jobs.app.evaluate_job
name: evaluate
check: null  # no settings of its own beyond the schema's
