"""What ``run.py`` runs: the job named by ``cfg.job``, with results in Hydra's output folder."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from mpl.evaluation import evaluate
from mpl.summary import format_table, summarize, write_episodes, write_summary


def method_label(cfg: DictConfig) -> str:
    """``single|multi / switching / selector``, e.g. ``multi/progress/random``."""
    choices = HydraConfig.get().runtime.choices if HydraConfig.initialized() else {}
    size = "single" if int(cfg.ensemble.size) == 1 else "multi"
    switching = choices.get("switching") or cfg.switching._target_.rsplit(".", 1)[-1]
    selector = choices.get("selector") or cfg.selector._target_.rsplit(".", 1)[-1]
    return f"{size}/{switching}/{selector}"


def output_dir() -> Path:
    return Path(HydraConfig.get().runtime.output_dir)


def evaluate_job(cfg: DictConfig) -> dict:
    label = method_label(cfg)
    records = evaluate(cfg, desc=label)
    summary = summarize(records)
    out = output_dir()
    extra = {
        "method": label,
        "uncertainty": float(cfg.task.uncertainty),
        "ensemble_size": int(cfg.ensemble.size),
        "split": cfg.eval.split,
        "seed": int(cfg.seed),
    }
    write_episodes(out / "episodes.csv", records)
    write_summary(out / "summary.json", summary, {label: summary}, extra)
    print(f"\n{cfg.name}: uncertainty {cfg.task.uncertainty} m, {cfg.eval.split} split -> {out}")
    print(format_table({label: summary}))
    return summary


JOBS: dict[str, Callable[[DictConfig], dict]] = {"evaluate": evaluate_job}


def main(cfg: DictConfig) -> dict:
    if cfg.job not in JOBS:
        raise ValueError(f"job must be one of {sorted(JOBS)}, got {cfg.job!r}")
    return JOBS[cfg.job](cfg)
