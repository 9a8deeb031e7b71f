# The per-object pipeline (mpl/jobs/objects.py), then its report.
_target_: mpl.jobs.pipelines.run
name: objects
check: null  # no settings of its own beyond the schema's
