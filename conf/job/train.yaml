# Fit the learned best on train.dataset (model.pt; registered in MLflow with train.register).
_target_: mpl.app.train_job
name: train
