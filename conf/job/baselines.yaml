# The baselines pipeline (mpl/jobs/baselines.py), then its report.
_target_: mpl.jobs.paper.run_pipeline
name: baselines
