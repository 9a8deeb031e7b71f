# The baselines pipeline (mpl/jobs/baselines.py), then its report.
_target_: mpl.jobs.paper.run_pipeline
name: baselines
check: null  # no settings of its own beyond the schema's
