# The cross-simulator transfer pipeline (mpl/jobs/transfer.py), then its report.
_target_: mpl.jobs.pipelines.run
name: transfer
check: null  # no settings of its own beyond the schema's
