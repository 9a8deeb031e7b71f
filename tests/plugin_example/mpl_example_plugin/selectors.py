from collections.abc import Sequence

import numpy as np


class FirstPlan:
    """Always prefers plan 0 (a deliberately simple selector)."""

    privileged = False
    history = 1
    predicts_progress = False
    fingerprint = ""
    image_shape = None

    def best(self, history: Sequence, ensemble: Sequence, rng: np.random.Generator) -> np.ndarray:
        scores = np.zeros(len(ensemble))
        scores[0] = 1.0
        return scores
