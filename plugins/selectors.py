"""Selectors: the ``best`` scores of a plan ensemble, random or learned."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mpl.method.execution import plan_context
from mpl.method.features import observation_window
from mpl.method.interfaces import FeatureSet, Observation, PlanPolicy


class RandomSelector:
    """``selector=random``: every plan equally likely, the paper's non-learning baseline."""

    history = 1
    predicts_progress = False
    fingerprint = ""
    image_shape = None

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        return rng.random(len(ensemble))


class LearnedSelector:
    """``selector=mlp``: the learned ``best``, the progress a trained regressor predicts.

    ``model`` is a file written by ``job=train`` or an MLflow model URI (``models:/NAME/latest``).
    It must have been trained on ``features``; otherwise loading fails with a clear error.
    """

    predicts_progress = True

    def __init__(self, model: str, features: FeatureSet, tracking_uri: str | None = None) -> None:
        import torch  # here, not at the top: the other selectors never pay for importing torch

        from mpl.method.learning import check_compatible
        from mpl.records.registry import load_regressor

        torch.set_num_threads(1)
        self.model = load_regressor(model, tracking_uri)
        check_compatible(self.model, features)
        self.fingerprint = self.model.digest()  # models:/NAME/latest names other weights after a training
        self.features = features
        self.history = features.history
        self.image_shape = self.model.image_shape

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        window = observation_window(history, self.history)
        contexts = np.stack([plan_context(history[-1], policy) for policy in ensemble])
        windows = np.broadcast_to(window, (len(ensemble), *window.shape))
        image = self.features.image(history[-1].depth[None]) if self.image_shape else None
        return self.model.predict(self.features(windows, contexts), image)
