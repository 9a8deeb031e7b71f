# The baselines pipeline (mpl/jobs/baselines.py), then its report.
_target_: mpl.jobs.pipelines.run
name: baselines
check: null  # no settings of its own beyond the schema's
