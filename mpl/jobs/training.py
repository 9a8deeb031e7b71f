"""``job=train``: fit the learned ``best`` on a collected dataset and register it in MLflow."""

from __future__ import annotations

import json
from pathlib import Path

import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from mpl.method.dataset import Dataset
from mpl.method.interfaces import FeatureSet
from mpl.method.learning import (
    MODEL_ARTIFACT,
    MODEL_FILE,
    AveragedRegressor,
    ProgressRegressor,
    TrainResult,
    featurize,
    split_by_episode,
    train_regressor,
)
from mpl.records.plots import pyplot, save_figure
from mpl.records.tracking import JobRun, already_exists


def build_model(cfg: DictConfig, features: FeatureSet, dataset: Dataset) -> ProgressRegressor:
    """Instantiate ``cfg.model`` with its ``???`` input size filled from the feature set, and its
    image size from the dataset's images where the feature set reads them."""
    shape = dataset.image_shape if features.images else None
    filled = {"input_dim": features.dim, "image_shape": None if shape is None else list(shape)}
    return instantiate(OmegaConf.merge(cfg.model, filled), feature_set=type(features).__name__, history=features.history)


def registered_name(features) -> str:
    return f"mpl-best-{type(features).__name__.lower()}"


def plot_losses(results: list[TrainResult], path: Path, title: str) -> Path:
    """Each member's training and validation loss, and its best epoch."""
    fig, ax = pyplot().subplots(figsize=(6, 3.8))
    for k, result in enumerate(results):
        member = f" ({k})" if len(results) > 1 else ""
        ax.plot(result.train_loss, color="C0", alpha=0.8, label=f"train{member}")
        ax.plot(result.val_loss, color="C1", alpha=0.8, label=f"validation{member}")
        ax.axvline(result.best_epoch, color="k", lw=0.8)
    ax.axhline(results[0].baseline_val_loss, color="grey", ls="--", label="predict the mean")
    ax.set_xlabel("epoch")
    ax.set_ylabel("MSE (rad^2)")
    ax.set_yscale("log")
    ax.legend(fontsize="small", ncol=2 if len(results) > 1 else 1)
    ax.set_title(title)
    return save_figure(fig, path)


def train(cfg: DictConfig, dataset: Dataset, features, out: Path, run: JobRun | None) -> tuple[list[TrainResult], Path]:
    """Train ``train.members`` networks, member k from seed ``seed + k`` (its split of episodes and
    its initial weights), and save the one network, or their :class:`AveragedRegressor`. Each
    trains on its episodes' choices (and probes, with ``train.probes``) and validates on the
    other episodes' choices: the states at which ``best`` is asked."""
    x, y, images = featurize(dataset, features)
    t, members = cfg.train, int(cfg.train.members)
    results = []
    with tqdm(total=int(t.epochs) * members, desc=f"train {type(features).__name__}", unit="epoch") as bar:
        def on_epoch(epoch: int, train_loss: float, val_loss: float) -> None:
            bar.update()
            bar.set_postfix(train=f"{train_loss:.4f}", val=f"{val_loss:.4f}")

        for seed in range(int(cfg.seed), int(cfg.seed) + members):
            train_mask, val_mask = split_by_episode(dataset.arrays["episode"], float(t.val_fraction), seed)
            train_mask, val_mask = train_mask & (dataset.choices | bool(t.probes)), val_mask & dataset.choices
            torch.manual_seed(seed)  # the initial weights come from torch's global stream
            results.append(train_regressor(x, y, train_mask, build_model(cfg, features, dataset), seed=seed, val_mask=val_mask,
                                           epochs=int(t.epochs), batch_size=int(t.batch_size), lr=float(t.lr),
                                           weight_decay=float(t.weight_decay), patience=int(t.patience), images=images,
                                           on_epoch=on_epoch))
            bar.total -= int(t.epochs) - len(results[-1].val_loss)  # early stopping left those epochs out
    model = results[0].model if members == 1 else AveragedRegressor([r.model for r in results])
    model_path = model.save(out / MODEL_FILE)
    figure = plot_losses(results, out / "loss.png", f"best on {type(features).__name__}")
    if run:
        log_training(run, results, figure, model_path)
        if cfg.train.register:
            register(run, registered_name(features))
    return results, model_path


def best_val_loss(results: list[TrainResult]) -> float:
    """The trained model's validation MSE: its members' best, averaged (each on its own split)."""
    return sum(min(r.val_loss) for r in results) / len(results)


def log_training(run: JobRun, results: list[TrainResult], figure: Path, model_path: Path) -> None:
    """The loss curves (member k's as ``train_loss_k``/``val_loss_k`` beyond the first), the
    validation MSE, the first member's other numbers, the figure and the model."""
    from mlflow.entities import Metric

    metrics = []
    for k, result in enumerate(results):
        suffix = f"_{k}" if k else ""
        metrics += [Metric(f"train_loss{suffix}", v, 0, i) for i, v in enumerate(result.train_loss)]
        metrics += [Metric(f"val_loss{suffix}", v, 0, i) for i, v in enumerate(result.val_loss)]
    for i in range(0, len(metrics), 900):  # MLflow takes at most 1000 metrics per batch
        run.client.log_batch(run.run_id, metrics=metrics[i : i + 900])
    first = results[0]
    run.log_metrics({"best_val_loss": best_val_loss(results), "best_epoch": first.best_epoch,
                     "baseline_val_loss": first.baseline_val_loss, "n_train": first.n_train, "n_val": first.n_val})
    run.log_artifact(figure)
    run.log_artifact(model_path, MODEL_ARTIFACT)


def dataset_input(dataset: Dataset, path: Path):
    """The dataset as an MLflow input entity (name, digest, source, schema, profile)."""
    from mlflow.entities import Dataset as MlflowDataset

    schema = {k: list(v.shape[1:]) for k, v in dataset.arrays.items()}
    profile = {"n_samples": len(dataset), "n_episodes": dataset.n_episodes,
               "split": dataset.metadata.get("split"), "uncertainty_axes": dataset.metadata.get("uncertainty_axes")}
    return MlflowDataset(name=f"triplets-{dataset.digest()[:8]}", digest=dataset.digest(), source_type="local",
                         source=str(Path(path).resolve()), schema=json.dumps(schema), profile=json.dumps(profile))


def log_dataset(run: JobRun, dataset: Dataset, path: Path) -> None:
    """The dataset as the run's training input. Two trainings on one dataset (side by side in a
    pipeline) may both find it absent from the store and both add it: MLflow refuses the second
    addition (a unique constraint) and undoes all of that call, so it is made again, which then
    finds the first training's entry and links the run to it."""
    from mlflow.entities import DatasetInput, InputTag
    from mlflow.exceptions import MlflowException

    inputs = [DatasetInput(dataset_input(dataset, path), [InputTag("mlflow.data.context", "training")])]
    try:
        run.client.log_inputs(run.run_id, inputs)
    except MlflowException as err:
        if "IntegrityError" not in f"{err} {err.__cause__!r}":
            raise
        run.client.log_inputs(run.run_id, inputs)


def register(run: JobRun, name: str) -> None:
    """A new version of the registered model ``name`` whose files are the run's ``model/`` artifact folder
    (a ``model.pt`` of weights and spec, loaded without running code)."""
    try:
        run.client.create_registered_model(name)
    except Exception as err:
        if not already_exists(err):
            raise
    source = f"{run.client.get_run(run.run_id).info.artifact_uri}/{MODEL_ARTIFACT}"
    run.client.create_model_version(name, source, run_id=run.run_id, await_creation_for=0)
