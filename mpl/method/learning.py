"""The learned ``best``: a regressor from features to the progress a plan will make.

The paper's network: three fully connected layers with batch normalisation, 64 hidden units,
trained on mean squared error. Inputs are normalised with the training split's mean and
standard deviation, stored inside the model so a saved model is self-contained.
"""

from __future__ import annotations

import copy
import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from torch import nn

from mpl.core.atomic import atomic_path
from mpl.core.checks import integer
from mpl.method.dataset import WINDOW, Dataset
from mpl.method.interfaces import FeatureSet

MODEL_FORMAT = 1
#: The model file (:meth:`ProgressRegressor.save`), and the run's artifact folder that holds it.
MODEL_FILE = "model.pt"
MODEL_ARTIFACT = "model"


class ModelError(ValueError):
    """A model file or URI is missing, unreadable, or does not fit the configured features."""


class ProgressRegressor(nn.Module):
    """``layers`` fully connected layers (the last one linear), batch norm and ReLU between."""

    def __init__(self, input_dim: int, hidden: int = 64, layers: int = 3, feature_set: str = "", history: int = 1):
        super().__init__()
        self.input_dim = integer("model.input_dim", input_dim, 1)
        self.hidden = integer("model.hidden", hidden, 1)
        self.layers = integer("model.layers", layers, 2)
        self.feature_set, self.history = feature_set, history
        blocks: list[nn.Module] = []
        width = input_dim
        for _ in range(layers - 1):
            blocks += [nn.Linear(width, hidden), nn.BatchNorm1d(hidden), nn.ReLU()]
            width = hidden
        blocks.append(nn.Linear(width, 1))
        self.net = nn.Sequential(*blocks)
        self.register_buffer("mean", torch.zeros(input_dim))
        self.register_buffer("std", torch.ones(input_dim))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net((x - self.mean) / self.std).squeeze(-1)

    @torch.no_grad()
    def predict(self, x: np.ndarray) -> np.ndarray:
        self.eval()
        return self(torch.as_tensor(np.atleast_2d(x), dtype=torch.float32)).numpy()

    def digest(self) -> str:
        """A hash of the spec and every weight: equal for equal models, wherever they were loaded from."""
        h = hashlib.sha256(json.dumps(self.spec(), sort_keys=True).encode())
        for name, tensor in self.state_dict().items():
            h.update(name.encode())
            h.update(tensor.detach().cpu().numpy().tobytes())
        return h.hexdigest()[:20]

    def spec(self) -> dict:
        return {"format": MODEL_FORMAT, "input_dim": self.input_dim, "hidden": self.hidden,
                "layers": self.layers, "feature_set": self.feature_set, "history": self.history}

    def save(self, path: Path) -> Path:
        with atomic_path(path) as tmp:
            torch.save({"spec": self.spec(), "state_dict": self.state_dict()}, tmp)
        return Path(path)


def read_regressor(path: Path, source: str) -> ProgressRegressor:
    """The model in the ``model.pt`` file at ``path`` (named ``source`` in errors), read with
    ``weights_only``: reading it runs no code."""
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
        spec = payload["spec"]
        if spec.get("format") != MODEL_FORMAT:
            raise ModelError(f"selector.model: {source} has model format {spec.get('format')!r}, expected {MODEL_FORMAT}")
        model = ProgressRegressor(spec["input_dim"], spec["hidden"], spec["layers"], spec["feature_set"], spec["history"])
        model.load_state_dict(payload["state_dict"])
    except ModelError:
        raise
    except Exception as err:  # torch raises many kinds for a bad file, an UnpicklingError for one that holds code
        raise ModelError(f"selector.model: {source} is not an mpl model file ({type(err).__name__}: {err})") from err
    return model.eval()


def check_compatible(model: ProgressRegressor, features: FeatureSet) -> None:
    name = type(features).__name__
    if model.input_dim != features.dim or (model.feature_set and model.feature_set != name):
        raise ModelError(
            f"selector.model was trained on {model.feature_set or '?'} ({model.input_dim} inputs) but "
            f"features={name.lower()} gives {features.dim}: choose the matching features or model"
        )


@dataclass
class TrainResult:
    model: ProgressRegressor
    train_loss: list[float] = field(default_factory=list)
    val_loss: list[float] = field(default_factory=list)
    best_epoch: int = 0
    baseline_val_loss: float = 0.0
    n_train: int = 0
    n_val: int = 0


def featurize(dataset: Dataset, features: FeatureSet) -> tuple[np.ndarray, np.ndarray]:
    if features.history > WINDOW:
        raise ValueError(f"features need {features.history} observations, the dataset keeps {WINDOW}")
    window = dataset.arrays["window"][:, WINDOW - features.history :]
    return features(window, dataset.arrays["context"]), dataset.arrays["progress"]


def split_by_episode(episodes: np.ndarray, val_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Boolean masks (train, val): whole episodes go to one side, so no episode leaks."""
    ids = np.unique(episodes)
    if len(ids) < 2:
        raise ValueError("need at least 2 episodes to split into train and validation")
    shuffled = np.random.default_rng(seed).permutation(ids)
    n_val = max(1, int(round(val_fraction * len(ids))))
    val = np.isin(episodes, shuffled[:n_val])
    return ~val, val


def train_regressor(
    x: np.ndarray,
    y: np.ndarray,
    train_mask: np.ndarray,
    model: ProgressRegressor,
    seed: int,
    epochs: int = 300,
    batch_size: int = 256,
    lr: float = 1e-3,
    weight_decay: float = 1e-4,
    patience: int = 30,
    on_epoch: Callable[[int, float, float], None] | None = None,
) -> TrainResult:
    """Adam on MSE with early stopping on the validation loss; returns the best model."""
    torch.manual_seed(seed)
    xt, yt = torch.as_tensor(x[train_mask], dtype=torch.float32), torch.as_tensor(y[train_mask], dtype=torch.float32)
    xv, yv = torch.as_tensor(x[~train_mask], dtype=torch.float32), torch.as_tensor(y[~train_mask], dtype=torch.float32)
    model.mean.copy_(xt.mean(0))
    model.std.copy_(xt.std(0).clamp_min(1e-6))
    optimiser = torch.optim.Adam(model.parameters(), lr=lr, weight_decay=weight_decay)
    generator = torch.Generator().manual_seed(seed)
    result = TrainResult(model, baseline_val_loss=float(((yv - yt.mean()) ** 2).mean()), n_train=len(xt), n_val=len(xv))
    best, best_state = float("inf"), copy.deepcopy(model.state_dict())
    for epoch in range(epochs):
        model.train()
        order = torch.randperm(len(xt), generator=generator)
        total = 0.0
        for i in range(0, len(xt), batch_size):
            idx = order[i : i + batch_size]
            if len(idx) < 2:  # batch norm needs two samples
                continue
            loss = nn.functional.mse_loss(model(xt[idx]), yt[idx])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item() * len(idx)
        model.eval()
        with torch.no_grad():
            val = float(nn.functional.mse_loss(model(xv), yv))
        result.train_loss.append(total / len(xt))
        result.val_loss.append(val)
        if on_epoch:
            on_epoch(epoch, result.train_loss[-1], val)
        if val < best - 1e-9:
            best, best_state, result.best_epoch = val, copy.deepcopy(model.state_dict()), epoch
        elif epoch - result.best_epoch >= patience:
            break
    model.load_state_dict(best_state)
    model.eval()
    return result
