# The cross-simulator transfer pipeline (mpl/jobs/paper.py), then its report.
_target_: mpl.jobs.paper.run_pipeline
name: transfer
check: null  # no settings of its own beyond the schema's
