# Run episodes like evaluate and keep the learned best's training data (dataset.npz).
_target_: mpl.jobs.app.collect_job
name: collect
check: null  # no settings of its own beyond the schema's
