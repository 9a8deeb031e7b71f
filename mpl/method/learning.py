"""The learned ``best``: a regressor from features to the progress a plan will make.

The paper's network: three fully connected layers with batch normalisation, 64 hidden units,
trained on mean squared error. Inputs are normalised with the training split's mean and
standard deviation, stored inside the model so a saved model is self-contained.

A feature set that reads images (F3) adds a branch: a small CNN encodes the depth image at the
selection into ``embedding`` numbers, which join the normalised features at the network's
input; both are trained jointly on the same loss. The image is the same for every plan of a
selection, so it is encoded once and broadcast to the plans.
"""

from __future__ import annotations

import copy
import hashlib
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np
import torch
from torch import nn

from mpl.core.atomic import atomic_path
from mpl.core.checks import integer
from mpl.method.dataset import WINDOW, Dataset
from mpl.method.interfaces import FeatureSet

#: 2: the optional image branch (1 had none, and reads as a model without one). 3: an
#: :class:`AveragedRegressor`, ``members`` networks of one format-2 spec.
MODEL_FORMAT, AVERAGED_FORMAT = 2, 3
READABLE_FORMATS = (1, 2, 3)
#: The model file (:meth:`ProgressRegressor.save`), and the run's artifact folder that holds it.
MODEL_FILE = "model.pt"
MODEL_ARTIFACT = "model"


class ModelError(ValueError):
    """A model file or URI is missing, unreadable, or does not fit the configured features."""


class DepthEncoder(nn.Module):
    """Three strided convolutions (ReLU), pooled to a 6 x 8 grid (which keeps where things are in
    the image, unlike a global pool), then a linear layer to ``embedding`` numbers. Depth is
    normalised by the training images' mean and standard deviation."""

    GRID = (6, 8)
    mean: torch.Tensor  # buffers (register_buffer)
    std: torch.Tensor

    def __init__(self, channels: tuple[int, ...], embedding: int):
        super().__init__()
        convs: list[nn.Module] = []
        width = 1
        for i, c in enumerate(channels):
            convs += [nn.Conv2d(width, c, 5 if i == 0 else 3, stride=2, padding=2 if i == 0 else 1), nn.ReLU()]
            width = c
        self.net = nn.Sequential(*convs, nn.AdaptiveAvgPool2d(self.GRID), nn.Flatten(),
                                 nn.Linear(width * self.GRID[0] * self.GRID[1], embedding), nn.ReLU())
        self.register_buffer("mean", torch.zeros(()))
        self.register_buffer("std", torch.ones(()))

    def forward(self, image: torch.Tensor) -> torch.Tensor:
        return self.net(((image - self.mean) / self.std).unsqueeze(1))


class Regressor(nn.Module):
    """What every learned ``best`` model offers: predictions from numpy, a digest of its weights
    and a file that :func:`read_regressor` reads back (its ``spec`` and ``state_dict``)."""

    input_dim: int
    feature_set: str
    history: int
    image_shape: tuple[int, ...] | None

    def spec(self) -> dict:
        raise NotImplementedError

    @torch.no_grad()
    def predict(self, x: np.ndarray, image: np.ndarray | None = None) -> np.ndarray:
        if self.training:  # batch norm's running statistics, not the batch's
            self.eval()
        pixels = None if image is None else torch.as_tensor(image, dtype=torch.float32)
        return self(torch.as_tensor(np.atleast_2d(x), dtype=torch.float32), pixels).numpy()

    def numpy_predict(self) -> Callable[[np.ndarray], np.ndarray] | None:
        """:meth:`predict` for a model that reads no image, as a numpy function of its weights as
        they are now (eval mode: batch norm folded into the layer before it), in float64: on the
        few rows of a selection it costs a tenth of torch's call; its numbers are torch's to float
        tolerance. None where the model reads images (then :meth:`predict`)."""
        return None

    def digest(self) -> str:
        """A hash of the spec and every weight: equal for equal models, wherever they were loaded from."""
        h = hashlib.sha256(json.dumps(self.spec(), sort_keys=True).encode())
        for name, tensor in self.state_dict().items():
            h.update(name.encode())
            h.update(tensor.detach().cpu().numpy().tobytes())
        return h.hexdigest()[:20]

    def save(self, path: Path) -> Path:
        with atomic_path(path) as tmp:
            torch.save({"spec": self.spec(), "state_dict": self.state_dict()}, tmp)
        return Path(path)


class ProgressRegressor(Regressor):
    """``layers`` fully connected layers (the last one linear), batch norm and ReLU between; with
    ``image_shape`` (height, width), a :class:`DepthEncoder` of ``channels`` and ``embedding`` too."""

    mean: torch.Tensor  # buffers (register_buffer)
    std: torch.Tensor

    def __init__(self, input_dim: int, hidden: int = 64, layers: int = 3, feature_set: str = "", history: int = 1,
                 image_shape: list[int] | None = None, channels: Sequence[int] = (8, 16, 16), embedding: int = 32):
        super().__init__()
        self.input_dim = integer("model.input_dim", input_dim, 1)
        self.hidden = integer("model.hidden", hidden, 1)
        self.layers = integer("model.layers", layers, 2)
        self.feature_set, self.history = feature_set, history
        self.image_shape = None if image_shape is None else tuple(integer("model.image_shape", n, 1) for n in image_shape)
        self.channels = tuple(integer("model.channels", c, 1) for c in channels)
        self.embedding = integer("model.embedding", embedding, 1)
        self.encoder = DepthEncoder(self.channels, self.embedding) if self.image_shape else None
        blocks: list[nn.Module] = []
        width = input_dim + (self.embedding if self.image_shape else 0)
        for _ in range(layers - 1):
            blocks += [nn.Linear(width, hidden), nn.BatchNorm1d(hidden), nn.ReLU()]
            width = hidden
        blocks.append(nn.Linear(width, 1))
        self.net = nn.Sequential(*blocks)
        self.register_buffer("mean", torch.zeros(input_dim))
        self.register_buffer("std", torch.ones(input_dim))

    def forward(self, x: torch.Tensor, image: torch.Tensor | None = None) -> torch.Tensor:
        """Predicted progress of each row of ``x``; ``image``: one per row, or one for all rows."""
        x = (x - self.mean) / self.std
        if self.encoder is not None:
            code = self.encoder(image)
            x = torch.cat([x, code.expand(len(x), -1)], dim=-1)
        return self.net(x).squeeze(-1)

    def numpy_predict(self) -> Callable[[np.ndarray], np.ndarray] | None:
        if self.encoder is not None:
            return None
        layers: list[list[np.ndarray]] = []  # [weight (in, out), bias], one per Linear
        for module in self.net:
            if isinstance(module, nn.Linear):
                layers.append([module.weight.detach().double().numpy().T.copy(), module.bias.detach().double().numpy()])
            elif isinstance(module, nn.BatchNorm1d):  # y = (x - mean) * gamma / sqrt(var + eps) + beta
                var = cast(torch.Tensor, module.running_var).double().numpy()
                mean = cast(torch.Tensor, module.running_mean).double().numpy()
                scale = module.weight.detach().double().numpy() / np.sqrt(var + module.eps)
                weight, bias = layers[-1]
                layers[-1] = [weight * scale, (bias - mean) * scale + module.bias.detach().double().numpy()]
        mean, std = self.mean.double().numpy(), self.std.double().numpy()
        last = len(layers) - 1

        def predict(x: np.ndarray) -> np.ndarray:
            h = (np.atleast_2d(x) - mean) / std
            for i, (weight, bias) in enumerate(layers):
                h = h @ weight + bias
                if i < last:
                    np.maximum(h, 0.0, out=h)
            return h[:, 0]

        return predict

    def spec(self) -> dict:
        return {"format": MODEL_FORMAT, "input_dim": self.input_dim, "hidden": self.hidden,
                "layers": self.layers, "feature_set": self.feature_set, "history": self.history,
                "image_shape": None if self.image_shape is None else list(self.image_shape),
                "channels": list(self.channels), "embedding": self.embedding}


class AveragedRegressor(Regressor):
    """The mean prediction of ``members``, networks of one spec trained from different seeds, each
    on its own split of episodes (``train.members``). On a small training set single networks
    choose differently from seed to seed, which an average may smooth (README, Data efficiency, says
    where it did and where it did not)."""

    def __init__(self, members: Sequence[ProgressRegressor]):
        super().__init__()
        if len(members) < 2 or len({json.dumps(m.spec(), sort_keys=True) for m in members}) != 1:
            raise ValueError("an AveragedRegressor needs two or more members of one spec")
        self.members = nn.ModuleList(members)
        first = members[0]
        self.input_dim, self.feature_set, self.history, self.image_shape = (first.input_dim, first.feature_set,
                                                                             first.history, first.image_shape)

    def forward(self, x: torch.Tensor, image: torch.Tensor | None = None) -> torch.Tensor:
        return torch.stack([member(x, image) for member in self.members]).mean(0)

    def numpy_predict(self) -> Callable[[np.ndarray], np.ndarray] | None:
        members = [cast(ProgressRegressor, m).numpy_predict() for m in self.members]
        if any(m is None for m in members):
            return None
        return lambda x: np.mean([m(x) for m in members if m is not None], axis=0)

    def spec(self) -> dict:
        return {**cast(ProgressRegressor, self.members[0]).spec(), "format": AVERAGED_FORMAT, "members": len(self.members)}


def read_regressor(path: Path, source: str) -> Regressor:
    """The model in the ``model.pt`` file at ``path`` (named ``source`` in errors), read with
    ``weights_only``: reading it runs no code."""
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
        spec = payload["spec"]
        if spec.get("format") not in READABLE_FORMATS:
            raise ModelError(f"selector.model: {source} has model format {spec.get('format')!r}, this code reads "
                             f"{' or '.join(map(str, READABLE_FORMATS))}")
        member = {k: v for k, v in spec.items() if k not in ("format", "members")}
        model = (ProgressRegressor(**member) if spec["format"] < AVERAGED_FORMAT
                 else AveragedRegressor([ProgressRegressor(**member) for _ in range(spec["members"])]))
        model.load_state_dict(payload["state_dict"])
    except ModelError:
        raise
    except Exception as err:  # torch raises many kinds for a bad file, an UnpicklingError for one that holds code
        raise ModelError(f"selector.model: {source} is not an mpl model file ({type(err).__name__}: {err})") from err
    return model.eval()


def check_compatible(model: Regressor, features: FeatureSet) -> None:
    name = type(features).__name__
    if (model.input_dim != features.dim or (model.feature_set and model.feature_set != name)
            or (model.image_shape is not None) != features.images):
        raise ModelError(
            f"selector.model was trained on {model.feature_set or '?'} ({model.input_dim} inputs"
            f"{', images' if model.image_shape else ''}) but features={name.lower()} gives {features.dim}"
            f"{' and images' if features.images else ''}: choose the matching features or model"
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


def featurize(dataset: Dataset, features: FeatureSet) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """The inputs, labels and (for a feature set that reads them) images of ``dataset``'s samples."""
    if features.history > WINDOW:
        raise ValueError(f"features need {features.history} observations, the dataset keeps {WINDOW}")
    if features.images and dataset.image_shape is None:
        raise ValueError(f"features={type(features).__name__.lower()} reads depth images, and this dataset holds "
                         "none: collect it with a camera (sensors=depth)")
    window = dataset.arrays["window"][:, WINDOW - features.history :]
    images = features.image(dataset.arrays["image"]) if features.images else None
    return features(window, dataset.arrays["context"]), dataset.arrays["progress"], images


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
    val_mask: np.ndarray | None = None,
    epochs: int = 300,
    batch_size: int = 256,
    lr: float = 1e-3,
    weight_decay: float = 1e-4,
    patience: int = 30,
    on_epoch: Callable[[int, float, float], None] | None = None,
    images: np.ndarray | None = None,
) -> TrainResult:
    """Adam on MSE with early stopping on the loss over ``val_mask``'s samples (default: all
    those outside ``train_mask``); returns the best model. ``images`` (one per sample) feed the
    model's image branch."""
    torch.manual_seed(seed)
    val_mask = ~train_mask if val_mask is None else val_mask
    xt, yt = torch.as_tensor(x[train_mask], dtype=torch.float32), torch.as_tensor(y[train_mask], dtype=torch.float32)
    xv, yv = torch.as_tensor(x[val_mask], dtype=torch.float32), torch.as_tensor(y[val_mask], dtype=torch.float32)
    it = iv = None
    if model.encoder is not None:
        if images is None:
            raise ValueError("a model with an image branch (image_shape) trains on images: pass images=")
        it, iv = torch.as_tensor(images[train_mask]), torch.as_tensor(images[val_mask])
        model.encoder.mean.copy_(it.mean())
        model.encoder.std.copy_(it.std().clamp_min(1e-6))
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
            loss = nn.functional.mse_loss(model(xt[idx], None if it is None else it[idx]), yt[idx])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item() * len(idx)
        model.eval()
        with torch.no_grad():
            val = float(nn.functional.mse_loss(model(xv, iv), yv))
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
