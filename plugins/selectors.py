"""Selectors that need no training: ``best`` scores of the plan ensemble."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mpl.interfaces import Observation, PlanPolicy


class RandomSelector:
    """``selector=random``: every plan equally likely, the paper's non-learning baseline."""

    history = 1

    def best(
        self, history: Sequence[Observation], ensemble: Sequence[PlanPolicy], rng: np.random.Generator
    ) -> np.ndarray:
        return rng.random(len(ensemble))
