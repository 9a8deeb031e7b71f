"""``job=train``: fit the learned ``best`` on a collected dataset and register it in MLflow."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import torch  # noqa: E402
from hydra.utils import instantiate  # noqa: E402
from omegaconf import DictConfig, OmegaConf  # noqa: E402
from tqdm import tqdm  # noqa: E402

from mpl.method.dataset import Dataset  # noqa: E402
from mpl.method.learning import (  # noqa: E402
    MODEL_ARTIFACT,
    MODEL_FILE,
    TrainResult,
    featurize,
    split_by_episode,
    train_regressor,
)
from mpl.records.tracking import JobRun  # noqa: E402


def build_model(cfg: DictConfig, features, dataset: Dataset) -> object:
    """Instantiate ``cfg.model`` with its ``???`` input size filled from the feature set, and its
    image size from the dataset's images where the feature set reads them."""
    filled = {"input_dim": features.dim, "image_shape": list(dataset.image_shape) if features.images else None}
    return instantiate(OmegaConf.merge(cfg.model, filled), feature_set=type(features).__name__, history=features.history)


def registered_name(features) -> str:
    return f"mpl-best-{type(features).__name__.lower()}"


def plot_losses(result: TrainResult, path: Path, title: str) -> Path:
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ax.plot(result.train_loss, label="train")
    ax.plot(result.val_loss, label="validation")
    ax.axhline(result.baseline_val_loss, color="grey", ls="--", label="predict the mean")
    ax.axvline(result.best_epoch, color="k", lw=0.8)
    ax.set_xlabel("epoch")
    ax.set_ylabel("MSE (rad^2)")
    ax.set_yscale("log")
    ax.legend()
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def train(cfg: DictConfig, dataset: Dataset, features, out: Path, run: JobRun | None) -> tuple[TrainResult, Path]:
    x, y, images = featurize(dataset, features)
    train_mask, _ = split_by_episode(dataset.arrays["episode"], float(cfg.train.val_fraction), int(cfg.seed))
    t = cfg.train
    torch.manual_seed(int(cfg.seed))  # the initial weights come from torch's global stream
    with tqdm(total=int(t.epochs), desc=f"train {type(features).__name__}", unit="epoch") as bar:
        def on_epoch(epoch: int, train_loss: float, val_loss: float) -> None:
            bar.update()
            bar.set_postfix(train=f"{train_loss:.4f}", val=f"{val_loss:.4f}")

        result = train_regressor(x, y, train_mask, build_model(cfg, features, dataset), seed=int(cfg.seed),
                                 epochs=int(t.epochs), batch_size=int(t.batch_size), lr=float(t.lr),
                                 weight_decay=float(t.weight_decay), patience=int(t.patience), images=images,
                                 on_epoch=on_epoch)
    model_path = result.model.save(out / MODEL_FILE)
    figure = plot_losses(result, out / "loss.png", f"best on {type(features).__name__}")
    if run:
        from mlflow.entities import Metric

        metrics = [Metric("train_loss", v, 0, i) for i, v in enumerate(result.train_loss)]
        metrics += [Metric("val_loss", v, 0, i) for i, v in enumerate(result.val_loss)]
        for i in range(0, len(metrics), 900):  # MLflow takes at most 1000 metrics per batch
            run.client.log_batch(run.run_id, metrics=metrics[i : i + 900])
        run.log_metrics({"best_val_loss": min(result.val_loss), "best_epoch": result.best_epoch,
                         "baseline_val_loss": result.baseline_val_loss, "n_train": result.n_train, "n_val": result.n_val})
        run.log_artifact(figure)
        run.log_artifact(model_path, MODEL_ARTIFACT)
        if cfg.train.register:
            register(run, registered_name(features))
    return result, model_path


def dataset_input(dataset: Dataset, path: Path):
    """The dataset as an MLflow input entity (name, digest, source, schema, profile)."""
    from mlflow.entities import Dataset as MlflowDataset

    schema = {k: list(v.shape[1:]) for k, v in dataset.arrays.items()}
    profile = {"n_samples": len(dataset), "n_episodes": dataset.n_episodes,
               "split": dataset.metadata.get("split"), "uncertainty_axes": dataset.metadata.get("uncertainty_axes")}
    return MlflowDataset(name=f"triplets-{dataset.digest()[:8]}", digest=dataset.digest(), source_type="local",
                         source=str(Path(path).resolve()), schema=json.dumps(schema), profile=json.dumps(profile))


def log_dataset(run: JobRun, dataset: Dataset, path: Path) -> None:
    from mlflow.entities import DatasetInput, InputTag

    run.client.log_inputs(run.run_id, [DatasetInput(dataset_input(dataset, path), [InputTag("mlflow.data.context", "training")])])


def register(run: JobRun, name: str) -> None:
    """A new version of the registered model ``name`` whose files are the run's ``model/`` artifact folder
    (a ``model.pt`` of weights and spec, loaded without running code)."""
    from mlflow.exceptions import MlflowException
    from mlflow.protos.databricks_pb2 import RESOURCE_ALREADY_EXISTS, ErrorCode

    try:
        run.client.create_registered_model(name)
    except MlflowException as err:
        if err.error_code != ErrorCode.Name(RESOURCE_ALREADY_EXISTS):
            raise
    source = f"{run.client.get_run(run.run_id).info.artifact_uri}/{MODEL_ARTIFACT}"
    run.client.create_model_version(name, source, run_id=run.run_id, await_creation_for=0)
