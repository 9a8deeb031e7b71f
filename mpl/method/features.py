"""Observation windows for feature sets: the paper's history, padded at an episode's start."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mpl.method.interfaces import Observation


def observation_window(history: Sequence[Observation], length: int) -> np.ndarray:
    """The last ``length`` observations as rows, oldest first.

    Before ``length`` observations exist, the window is padded by repeating the episode's
    first observation: the robot stood still there, so every difference over the padding is 0.
    """
    trace = np.array([o.vector() for o in history[-length:]])
    return trace_window(trace, len(trace) - 1, length)


def trace_window(trace: np.ndarray, step: int, length: int) -> np.ndarray:
    """The same window cut from an episode's observation trace at timestep ``step``."""
    rows = trace[max(0, step - length + 1) : step + 1]
    return np.concatenate([np.repeat(rows[:1], length - len(rows), axis=0), rows])
