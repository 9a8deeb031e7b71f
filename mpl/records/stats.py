"""Comparisons of methods over the same test environments, and the verdicts drawn from them.

Every method of a sweep runs on the same test environments (an environment's seed depends only
on its split and index: :mod:`mpl.core.rng`), so two methods are compared environment by
environment: a paired bootstrap resamples the environments (with replacement), and each
resample's difference of the two means gives the distribution whose central 95% is the
interval. A claim is decided by the interval, not by the point estimates: entirely on the
claimed side of the boundary (0 for a difference) it **holds**, entirely on the other side it
**does not hold**, and an interval that contains the boundary is **a tie**.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

Better = Literal["higher", "lower"]
Verdict = Literal["holds", "does not hold", "a tie"]

#: Which way is better for each per-episode metric of ``episodes.csv``.
BETTER: dict[str, Better] = {"success": "higher", "steps": "lower", "distance_to_goal": "lower"}

RESAMPLES = 10_000
LEVEL = 0.95
#: Resampled values drawn at a time (bounds the memory a comparison of many environments takes).
_BLOCK = 1 << 20


@dataclass(frozen=True)
class Sample:
    """One method's value of one metric in each test environment (``envs``: the environments' seeds)."""

    name: str
    envs: np.ndarray
    values: np.ndarray

    def __post_init__(self) -> None:
        if self.envs.ndim != 1 or self.envs.shape != self.values.shape or not len(self.envs):
            raise ValueError(f"{self.name}: a sample needs one value per environment, and at least one environment")
        if len(np.unique(self.envs)) != len(self.envs):
            raise ValueError(f"{self.name}: an environment appears more than once")


def read_sample(path: Path, metric: str, name: str | None = None) -> Sample:
    """``metric`` (one of :data:`BETTER`) of each episode in ``episodes.csv`` at ``path``, by ``env_seed``."""
    if metric not in BETTER:
        raise ValueError(f"metric={metric!r}: expected one of {', '.join(BETTER)}")
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    values = [float(r[metric] == "True") if metric == "success" else float(r[metric]) for r in rows]
    return Sample(name or str(path), np.array([int(r["env_seed"]) for r in rows], dtype=np.int64), np.array(values))


def aligned(samples: Sequence[Sample]) -> np.ndarray:
    """The samples' values as rows of one array, columns in the same environments' order; refuses
    samples that are not over the same environments."""
    first = samples[0]
    order = np.argsort(first.envs)
    rows = [first.values[order]]
    for s in samples[1:]:
        only_first, only_other = np.setdiff1d(first.envs, s.envs), np.setdiff1d(s.envs, first.envs)
        if len(only_first) or len(only_other):
            raise ValueError(
                f"{first.name} and {s.name} are not over the same test environments: {len(only_first)} only in the "
                f"first, {len(only_other)} only in the second (env_seed {int(np.concatenate([only_first, only_other])[0])}, ...); "
                "compare runs of the same split, seed and eval.n_envs")
        rows.append(s.values[np.argsort(s.envs)])
    return np.stack(rows)


def average(samples: Sequence[Sample], name: str) -> Sample:
    """The mean over ``samples`` in each environment (e.g. over a sweep's uncertainties), over the same environments."""
    values = aligned(samples)
    return Sample(name, np.sort(samples[0].envs), values.mean(axis=0))


@dataclass(frozen=True)
class Interval:
    """A point estimate and its bootstrap interval."""

    estimate: float
    low: float
    high: float

    def format(self, spec: str = "+.2f") -> str:
        """E.g. ``+0.12 [+0.05, +0.19]``."""
        return f"{self.estimate:{spec}} [{self.low:{spec}}, {self.high:{spec}}]"


def _resampled_means(values: np.ndarray, resamples: int, seed: int) -> np.ndarray:
    """``values`` (k samples x n environments): the k means in each of ``resamples`` resamples of
    the environments (the same resample for every row), shape (k, resamples)."""
    n = values.shape[1]
    rng = np.random.default_rng(seed)
    block = max(1, _BLOCK // n)
    return np.concatenate([np.take(values, rng.integers(0, n, size=(min(block, resamples - start), n)), axis=1).mean(axis=2)
                           for start in range(0, resamples, block)], axis=1)


def _interval(estimate: float, resampled: np.ndarray, level: float) -> Interval:
    """The resamples' central ``level``, between order statistics (never interpolated: a relative
    gain may be infinite in some resamples)."""
    low = np.quantile(resampled, (1 - level) / 2, method="lower")
    high = np.quantile(resampled, (1 + level) / 2, method="higher")
    return Interval(float(estimate), float(low), float(high))


def _check(resamples: int, level: float) -> None:
    if resamples < 1:
        raise ValueError(f"resamples={resamples}: expected at least 1")
    if not 0 < level < 1:
        raise ValueError(f"level={level}: expected a confidence level between 0 and 1")


def _relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(a - b) / b, 0 where both are 0 and infinite where only b is."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.nan_to_num((a - b) / b, nan=0.0, posinf=np.inf, neginf=-np.inf)


def paired_bootstrap(a: Sample, b: Sample, *, relative: bool = False, resamples: int = RESAMPLES, seed: int = 0,
                     level: float = LEVEL) -> Interval:
    """mean(a) - mean(b) (or, ``relative``, that over mean(b)) and its paired bootstrap interval
    over the environments both were measured in (refused unless they are the same)."""
    _check(resamples, level)
    values = aligned([a, b])
    means = _resampled_means(values, resamples, seed)
    if relative:
        return _interval(float(_relative(*values.mean(axis=1))), _relative(means[0], means[1]), level)
    return _interval(values[0].mean() - values[1].mean(), means[0] - means[1], level)


def bootstrap_mean(a: Sample, *, resamples: int = RESAMPLES, seed: int = 0, level: float = LEVEL) -> Interval:
    """mean(a) and its bootstrap interval over the environments (for a claim against a fixed goal)."""
    _check(resamples, level)
    return _interval(a.values.mean(), _resampled_means(a.values[None], resamples, seed)[0], level)


def verdict(interval: Interval, better: Better, boundary: float = 0.0) -> Verdict:
    """The claim that the value is on the ``better`` side of ``boundary`` (above it for "higher",
    below for "lower"): holds if the whole interval is on that side, does not hold if all of it is
    on the other, a tie if the interval contains the boundary."""
    above, below = interval.low > boundary, interval.high < boundary
    if not (above or below):
        return "a tie"
    return "holds" if above == (better == "higher") else "does not hold"


def combine(verdicts: Sequence[Verdict]) -> Verdict:
    """A claim of several parts holds if every part holds, does not hold if any part does not
    hold, and is a tie otherwise."""
    if not verdicts:
        raise ValueError("a claim needs at least one part")
    if all(v == "holds" for v in verdicts):
        return "holds"
    return "does not hold" if "does not hold" in verdicts else "a tie"
