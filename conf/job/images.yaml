# The image-feature pipeline (mpl/jobs/images.py), then its report.
_target_: mpl.jobs.pipelines.run
name: images
check: null  # no settings of its own beyond the schema's
