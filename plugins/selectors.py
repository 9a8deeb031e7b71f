"""Selectors: the ``best`` scores of a plan ensemble, random or learned, and the oracle's ceiling."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from mpl.method.execution import plan_context
from mpl.method.features import observation_window
from mpl.method.interfaces import FeatureSet, Observation, PlanPolicy, Selector, WorldState


class RandomSelector:
    """``selector=random``: every plan equally likely, the paper's non-learning baseline."""

    privileged: ClassVar[bool] = False
    history = 1
    predicts_progress = False
    fingerprint = ""
    image_shape: tuple[int, ...] | None = None

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        return rng.random(len(ensemble))


class LearnedSelector:
    """``selector=mlp``: the learned ``best``, the progress a trained regressor predicts.

    ``model`` is a file written by ``job=train`` or an MLflow model URI (``models:/NAME/latest``).
    It must have been trained on ``features``; otherwise loading fails with a clear error.
    """

    privileged: ClassVar[bool] = False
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
        image = None
        if self.image_shape:
            depth = history[-1].depth
            assert depth is not None, "a selector that reads images is built with a camera (check_images)"
            image = self.features.image(depth[None])
        return self.model.predict(self.features(windows, contexts), image)


class OracleSelector:
    """``selector=oracle``: a ceiling, not a method. Each plan scores minus the distance of the
    world it was planned for (``path.info["hypothesis"]``) from the true world, so the plan whose
    hypothesis lies nearest the truth is followed first; each re-selection (once the switching
    rule sees no progress) passes to the nearest plan not yet chosen in the episode (the plans
    chosen already score -inf), and once every plan has had its turn the order starts over.
    Always re-choosing the nearest would leave a stalled plan in control for good.

    The truth comes through the simulator's privileged channel, ``truth``
    (:class:`mpl.method.interfaces.Privileged`), which ``build_components`` hands only to a selector
    that declares ``privileged``; ``distance`` is the planner's (:meth:`mpl.method.interfaces.Planner.distance`),
    since what a hypothesis holds is the planner's business. ``history`` is 2 so that an episode's
    first choice, made from its first observation alone, is told from its re-selections.
    """

    privileged: ClassVar[bool] = True
    history = 2
    predicts_progress = False
    fingerprint = ""
    image_shape: tuple[int, ...] | None = None

    def __init__(self, truth: Callable[[], WorldState], distance: Callable[[WorldState, WorldState], float]) -> None:
        self.truth = truth
        self.distance = distance
        self._chosen: set[int] = set()

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        if len(history) == 1 or len(self._chosen) >= len(ensemble):
            self._chosen = set()
        truth = self.truth()
        scores = -np.array([self.distance(policy.path.info["hypothesis"], truth) for policy in ensemble])
        scores[list(self._chosen)] = -np.inf
        self._chosen.add(int(np.argmax(scores)))
        return scores


if TYPE_CHECKING:  # the type checker holds them to the Protocol (mpl.method.interfaces.Selector)
    _selectors: list[type[Selector]] = [RandomSelector, LearnedSelector, OracleSelector]
