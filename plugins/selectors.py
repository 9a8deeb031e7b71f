"""Selectors: the ``best`` scores of a plan ensemble, random or learned; and two that read the
true world: the nearest hypothesis (``selector=oracle``) and the hindsight ceiling."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from mpl.method.execution import Rollouts, plan_context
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
        self._numpy = self.model.numpy_predict()  # a selection's few rows: numpy's forward pass, a tenth of torch's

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
        x = self.features(windows, contexts)
        return self.model.predict(x, image) if self._numpy is None else self._numpy(x)


class OracleSelector:
    """``selector=oracle``, the nearest hypothesis: not a method, and no ceiling either (the plan
    whose hypothesis lies nearest the truth is not always one that succeeds: a learned ``best``
    can beat it; :class:`HindsightSelector` is the ceiling). Each plan scores minus the distance of the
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


class HindsightSelector:
    """``selector=hindsight``: the ceiling. At an episode's first selection and at each
    re-selection it rolls every plan forward from the true current state in a scratch copy of the
    world (``rollouts``, :class:`mpl.method.execution.Rollouts`: as the episode would follow it,
    under the switching rule) and scores each by how its rollout ended: a plan that reaches the
    goal scores minus its timesteps to the goal (the soonest wins), one that does not scores
    below every such plan, minus its final distance to the goal (the nearest wins). Since the
    scratch world steps exactly as the real one, the episode then does what the chosen rollout did.

    Branch and bound: once a plan has reached the goal in k timesteps, the later ones are rolled
    forward for at most k - 1 (only a sooner one could win). ``any_plan_succeeds``
    (:class:`mpl.method.interfaces.PlanOutcomes`) says whether some plan reached the goal at the
    episode's first selection, run alone from the start. ``history`` is 2 so that the first
    selection, made from the first observation alone, is told from the re-selections.
    """

    privileged: ClassVar[bool] = True
    history = 2
    predicts_progress = False
    fingerprint = ""
    image_shape = None

    def __init__(self, rollouts: Rollouts) -> None:
        self.rollouts = rollouts
        self.any_plan_succeeds: bool | None = None
        self._running: int | None = None  # the plan the episode follows since the last selection

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        if len(history) == 1:
            self._running = None
        start = self.rollouts.snapshot()
        remaining = self.rollouts.max_steps - start.steps
        scores, bound = np.full(len(ensemble), -np.inf), remaining
        for i, policy in enumerate(ensemble):
            if bound < 1:
                break
            outcome = self.rollouts(start, policy, running=i == self._running, steps=bound)
            if outcome.reached:
                scores[i], bound = -outcome.steps, outcome.steps - 1
            else:
                scores[i] = -(remaining + 1) - outcome.distance
        if len(history) == 1:
            self.any_plan_succeeds = bool(scores.max() > -(remaining + 1))
        self._running = int(np.argmax(scores))
        return scores


if TYPE_CHECKING:  # the type checker holds them to the Protocol (mpl.method.interfaces.Selector)
    _selectors: list[type[Selector]] = [RandomSelector, LearnedSelector, OracleSelector, HindsightSelector]
