"""What a run leaves behind: MLflow tracking and models, rerun recordings, summaries, figures."""
