# Fit the learned best on train.dataset (model.pt; registered in MLflow with train.register).
_target_: mpl.jobs.app.train_job
name: train
check: null  # no settings of its own beyond the schema's
