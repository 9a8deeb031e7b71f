# The whole reproduction, step by step (mpl/jobs/paper.py), then a report against the paper's claims.
_target_: mpl.jobs.pipelines.run
name: paper
check: null  # no settings of its own beyond the schema's
