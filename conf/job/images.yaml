# The image-feature pipeline (mpl/jobs/paper.py: image_steps), then its report.
_target_: mpl.jobs.paper.run_pipeline
name: images
check: null  # no settings of its own beyond the schema's
