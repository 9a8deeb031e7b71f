# The whole reproduction, step by step (mpl/paper.py), then a report against the paper's claims.
_target_: mpl.paper.run_pipeline
name: paper
