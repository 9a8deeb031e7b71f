"""What the benchmarks share: the project's configs, composed the way a benchmark runs them."""

from __future__ import annotations

from pathlib import Path

import torch
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

from mpl.method.learning import ProgressRegressor
from plugins.features import F2

ROOT = Path(__file__).resolve().parents[1]
#: Validation environments (never the test split), nothing cached or recorded: each run does
#: the work it measures.
BENCHMARK_OVERRIDES = ("eval.split=val", "cache.episodes=false", "cache.plans=false", "record.episodes=[]")


def config(*overrides: str) -> DictConfig:
    """The project's config with :data:`BENCHMARK_OVERRIDES`, then ``overrides``."""
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=[*BENCHMARK_OVERRIDES, *overrides])


def untrained_f2(folder: Path, seed: int = 0) -> Path:
    """An untrained LearnedF2 model saved in ``folder``: the trained one's architecture, so it
    costs the same. Its weights are drawn from ``seed``: its choices decide how long episodes run,
    and unseeded they changed the mean episode length of one benchmark between runs (28 to 71
    timesteps)."""
    f2 = F2()
    with torch.random.fork_rng():
        torch.manual_seed(seed)
        model = ProgressRegressor(f2.dim, feature_set="F2", history=f2.history)
    return model.save(folder / "f2.pt")
