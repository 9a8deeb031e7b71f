# The contact-modes pipeline (mpl/jobs/modes.py), then its report.
_target_: mpl.jobs.pipelines.run
name: modes
check: null  # no settings of its own beyond the schema's
