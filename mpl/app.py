"""What ``run.py`` runs: the job named by ``cfg.job``, with results in Hydra's output folder."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from mpl.evaluation import iter_episodes, resolve_workers, split_root
from mpl.plots import plot_door_angles
from mpl.summary import format_table, summarize, write_episodes, write_summary
from mpl.tracking import JobRun, flatten, job_run, log_config

#: Config keys logged as MLflow params of every job (the whole config is an artifact).
PARAM_KEYS = ("name", "seed", "task.uncertainty", "ensemble.size", "eval.split", "eval.n_envs", "eval.max_steps")
GROUPS = ("task", "simulator", "planner", "switching", "selector")


def choices(cfg: DictConfig) -> dict[str, str]:
    """The option chosen in each config group (the class name where Hydra did not compose)."""
    picked = HydraConfig.get().runtime.choices if HydraConfig.initialized() else {}
    return {g: picked.get(g) or cfg[g]._target_.rsplit(".", 1)[-1] for g in GROUPS if g in cfg}


def method_label(cfg: DictConfig) -> str:
    """``single|multi / switching / selector``, e.g. ``multi/progress/random``."""
    picked = choices(cfg)
    size = "single" if int(cfg.ensemble.size) == 1 else "multi"
    return f"{size}/{picked['switching']}/{picked['selector']}"


def output_dir() -> Path:
    return Path(HydraConfig.get().runtime.output_dir)


def job_params(cfg: DictConfig, label: str) -> dict[str, object]:
    flat = flatten(cfg)
    params: dict[str, object] = {"method": label, **{k: flat[k] for k in PARAM_KEYS}}
    params.update({f"{group}": option for group, option in choices(cfg).items()})
    params.update({k: v for k, v in flat.items() if k.startswith("switching.") and not k.endswith("_target_")})
    return params


def check_eval(cfg: DictConfig) -> None:
    """Reject bad evaluation settings before anything is written."""
    for key in ("n_envs", "max_steps"):
        value = cfg.eval[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"eval.{key} must be an integer >= 1, got {value!r}")
    resolve_workers(cfg.eval.workers, 1)
    split_root(cfg, cfg.eval.split)


def evaluate_job(cfg: DictConfig) -> dict:
    label = method_label(cfg)
    out = output_dir()
    out.mkdir(parents=True, exist_ok=True)
    check_eval(cfg)
    run_name = f"{cfg.name} {label} u={float(cfg.task.uncertainty):.2f}"
    with job_run(cfg, run_name, out) as run:
        if run:
            run.log_params(job_params(cfg, label))
            log_config(run, cfg, out)
        summary = _evaluate(cfg, label, out, run)
    print(f"\n{cfg.name}: uncertainty {cfg.task.uncertainty} m, {cfg.eval.split} split -> {out}")
    print(format_table({label: summary}))
    return summary


def _evaluate(cfg: DictConfig, label: str, out: Path, run: JobRun | None) -> dict:
    start = time.perf_counter()
    records, traces = [], []
    for record, episode in iter_episodes(cfg, range(cfg.eval.n_envs), desc=label):
        records.append(record)
        traces.append(episode.observations[:, -1])
    summary = summarize(records)
    extra = {
        "method": label,
        "uncertainty": float(cfg.task.uncertainty),
        "ensemble_size": int(cfg.ensemble.size),
        "split": cfg.eval.split,
        "seed": int(cfg.seed),
        "wall_time": time.perf_counter() - start,
    }
    write_episodes(out / "episodes.csv", records)
    write_summary(out / "summary.json", summary, {label: summary}, extra)
    figure = plot_door_angles(traces, [r.success for r in records], out / "door_angle.png", title=label)
    if run:
        run.log_metrics({**summary, "wall_time": extra["wall_time"]})
        for path in (out / "episodes.csv", out / "summary.json", figure):
            run.log_artifact(path)
    return summary


JOBS: dict[str, Callable[[DictConfig], dict]] = {"evaluate": evaluate_job}


def main(cfg: DictConfig) -> dict:
    if cfg.job not in JOBS:
        raise ValueError(f"job must be one of {sorted(JOBS)}, got {cfg.job!r}")
    return JOBS[cfg.job](cfg)
