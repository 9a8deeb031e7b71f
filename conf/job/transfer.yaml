# The cross-simulator transfer pipeline (mpl/paper.py), then its report.
_target_: mpl.paper.run_pipeline
name: transfer
