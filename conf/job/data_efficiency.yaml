# The data-efficiency pipeline (mpl/jobs/efficiency.py: LearnedF2 against the number of training episodes), then its report.
_target_: mpl.jobs.pipelines.run
name: data_efficiency
check: null  # no settings of its own beyond the schema's
