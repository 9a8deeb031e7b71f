"""What ``run.py`` runs: the job chosen in the ``job`` group (``cfg.job._target_``), with results in
Hydra's output folder."""

from __future__ import annotations

import shutil
import time
from pathlib import Path
from typing import cast

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from hydra.utils import get_method, instantiate
from omegaconf import DictConfig, OmegaConf

from mpl.jobs.collection import collect
from mpl.jobs.components import axis_values, build_components, build_task
from mpl.jobs.evaluation import iter_episodes, prestart
from mpl.jobs.faults import fail_job
from mpl.jobs.schema import training_data, validate
from mpl.jobs.store import job_key
from mpl.method.execution import Episode
from mpl.method.interfaces import Task
from mpl.records.plots import plot_progress
from mpl.records.summary import format_table, summarize, write_episodes, write_summary
from mpl.records.tracking import JobRun, flatten, job_run, log_config, size_suffix

#: Config keys logged as MLflow params of every job (the whole config is an artifact), with the
#: task's uncertainty axes (``task.<axis>``).
PARAM_KEYS = ("name", "seed", "ensemble.size", "eval.split", "eval.n_envs", "eval.max_steps")
GROUPS = ("task", "simulator", "planner", "switching", "selector", "features", "executor")


def choices(cfg: DictConfig) -> dict[str, str]:
    """The option chosen in each config group (the class name where Hydra did not compose)."""
    picked = HydraConfig.get().runtime.choices if HydraConfig.initialized() else {}
    return {g: picked.get(g) or cfg[g]._target_.rsplit(".", 1)[-1] for g in GROUPS if g in cfg}


def method_label(cfg: DictConfig) -> str:
    """``cfg.label`` if set, else ``single|multi / switching / selector``, e.g. ``multi/progress/random``."""
    if cfg.get("label"):
        return str(cfg.label)
    picked = choices(cfg)
    size = "single" if int(cfg.ensemble.size) == 1 else "multi"
    selector = picked["selector"] + (f"-{picked['features']}" if picked["selector"] == "mlp" else "")
    return f"{size}/{picked['switching']}/{selector}"


def job_params(cfg: DictConfig, label: str, task: Task) -> dict[str, object]:
    flat = flatten(cast(dict, OmegaConf.to_container(cfg, resolve=True, throw_on_missing=False)))
    keys = (*PARAM_KEYS, *(f"task.{axis}" for axis in task.uncertainty_axes))
    params: dict[str, object] = {"method": label, "job": cfg.job.name, **{k: flat[k] for k in keys}}
    params.update(choices(cfg))
    params.update({k: v for k, v in flat.items() if k.startswith(("switching.", "selector.", "train."))
                   and not k.endswith("_target_")})
    return params


def resolve_recording(cfg: DictConfig, out: Path) -> None:
    """Fill ``record.episodes`` (``auto``: [0, 1] unless in a sweep; :func:`validate` has checked
    it) and ``record.dir``."""
    episodes = cfg.record.episodes
    if episodes == "auto":
        multirun = HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN
        episodes = [] if multirun else [0, 1]
    cfg.record.episodes = list(episodes)
    cfg.record.dir = str(Path(cfg.record.dir or out / "recordings").resolve())


def task_point(cfg: DictConfig, task: Task) -> str:
    """The task's main uncertainty axis and its value, as run names show it: ``u=0.10``."""
    axis, value = next(iter(axis_values(cfg, task).items()))
    return f"{task.uncertainty_axes[axis].short}={value:.2f}"


def _start(cfg: DictConfig, out: Path, label: str, task: Task, run: JobRun | None) -> None:
    if run:
        run.log_params(job_params(cfg, label, task))
        log_config(run, cfg, out)
    fail_job(cfg)


def report_errors(records) -> None:
    failed = [r for r in records if r.error]
    if failed:
        print(f"{len(failed)} episode(s) failed with an error (counted as failures; see episodes.csv):")
        for r in failed[:5]:
            print(f"  episode {r.index}: {r.error}")


def evaluate_job(cfg: DictConfig, out: Path) -> dict:
    resolve_recording(cfg, out)
    components = build_components(cfg)  # a bad plugin setting or model fails before any run exists
    prestart(cfg, components)
    label, task = method_label(cfg), components.task
    with job_run(cfg, f"{cfg.name} {label} {task_point(cfg, task)}{size_suffix(cfg)}", out,
                 job_key(cfg, components.selector.fingerprint, components.task.assets)) as run:
        _start(cfg, out, label, task, run)
        start = time.perf_counter()
        records, traces = [], []
        for record, episode in iter_episodes(cfg, range(cfg.eval.n_envs), desc=label, components=components):
            records.append(record)
            if isinstance(episode, Episode):
                traces.append(task.progress.values(episode.observations, task.observation_layout))
        summary = summarize(records)
        extra = {"method": label, **axis_values(cfg, task),
                 "simulator": choices(cfg)["simulator"], "ensemble_size": int(cfg.ensemble.size),
                 "split": cfg.eval.split, "seed": int(cfg.seed), "wall_time": time.perf_counter() - start}
        write_episodes(out / "episodes.csv", records)
        write_summary(out / "summary.json", summary, {label: summary}, extra)
        figure = plot_progress(traces, [r.success for r in records if not r.error], task.progress,
                               out / f"{task.progress.key}.png", title=label)
        if run:
            run.log_metrics({**summary, "wall_time": extra["wall_time"]})
            for path in (out / "episodes.csv", out / "summary.json", figure):
                run.log_artifact(path)
            for record in records:
                if record.recording:
                    run.log_artifact(Path(record.recording), "recordings")
    report_errors(records)
    recordings = [r.recording for r in records if r.recording]
    if recordings:
        print(f"recordings (open with `rerun FILE`): {', '.join(recordings)}")
    errors = ", ".join(f"{axis} {value:g}" for axis, value in axis_values(cfg, task).items())
    print(f"\n{cfg.name}: {errors}, {cfg.eval.split} split -> {out}")
    print(format_table({label: summary}))
    return summary


def collect_job(cfg: DictConfig, out: Path) -> dict:
    resolve_recording(cfg, out)
    components = build_components(cfg)
    prestart(cfg, components)
    label = method_label(cfg)
    with job_run(cfg, f"{cfg.name} {label} {task_point(cfg, components.task)} n={cfg.eval.n_envs}", out,
                 job_key(cfg, components.selector.fingerprint, components.task.assets)) as run:
        _start(cfg, out, label, components.task, run)
        dataset, records = collect(cfg, components=components)
        path = dataset.save(out / "dataset.npz")
        summary = summarize(records)
        stats = {"n_samples": len(dataset), "n_choices": int(dataset.choices.sum()), "n_episodes": dataset.n_episodes,
                 "probe_every": int(cfg.collect.probe_every), "mean_progress": float(dataset.arrays["progress"].mean())}
        write_episodes(out / "episodes.csv", records)
        write_summary(out / "summary.json", summary, {label: summary}, {"method": label, "dataset": str(path), **stats})
        if run:
            run.log_metrics({**summary, **stats})
            for artifact in (path, out / "episodes.csv", out / "summary.json"):
                run.log_artifact(artifact)
    print(f"\ncollected {stats['n_samples']} triplets from {stats['n_episodes']} {cfg.eval.split} episodes -> {path}")
    print(format_table({label: summary}))
    return {**summary, **stats, "dataset": str(path)}


def train_job(cfg: DictConfig, out: Path) -> dict:
    from mpl.jobs.training import best_val_loss, build_model, log_dataset, registered_name, train
    from mpl.method.learning import featurize

    task = build_task(cfg)
    dataset = training_data(cfg, task)  # a bad dataset (or train.episodes) fails here, before any run exists
    features = instantiate(cfg.features)
    featurize(dataset, features)  # a feature set the dataset cannot feed fails here too
    build_model(cfg, features, dataset)
    label = f"best-{type(features).__name__}"
    key = job_key(cfg, "", task.assets, ("train", "model"), {"dataset": dataset.digest()})
    with job_run(cfg, f"{cfg.name} {label} ({len(dataset)} samples)", out, key) as run:
        _start(cfg, out, label, task, run)
        if run:
            log_dataset(run, dataset, Path(cfg.train.dataset))
        results, model_path = train(cfg, dataset, features, out, run)
    first = results[0]
    summary = {"model": str(model_path), "features": type(features).__name__, "input_dim": features.dim,
               "best_val_loss": best_val_loss(results), "baseline_val_loss": first.baseline_val_loss,
               "first_val_loss": first.val_loss[0], "best_epoch": first.best_epoch, "epochs": len(first.val_loss),
               "n_train": first.n_train, "n_val": first.n_val, "val_fraction": float(cfg.train.val_fraction),
               "n_episodes": dataset.n_episodes,
               "members": len(results), "member_val_losses": [min(r.val_loss) for r in results],
               "probes": bool(cfg.train.probes),
               "registered_model": registered_name(features) if cfg.tracking.enabled and cfg.train.register else None}
    write_summary(out / "summary.json", summary, {}, {})
    average = f"the mean of {len(results)} members' " if len(results) > 1 else ""
    print(f"\ntrained {label} on {first.n_train} samples: {average}validation MSE {summary['best_val_loss']:.4f} "
          f"(predicting the mean: {first.baseline_val_loss:.4f}), best epoch {first.best_epoch} -> {model_path}")
    return summary


def main(cfg: DictConfig) -> dict:
    """Run the chosen job, ``cfg.job._target_(cfg, out)``. If it fails before writing any result,
    its output folder (which then holds only Hydra's own files) is removed, so bad input leaves
    nothing behind."""
    out = Path(HydraConfig.get().runtime.output_dir)
    try:
        validate(cfg)
        out.mkdir(parents=True, exist_ok=True)
        return get_method(cfg.job._target_)(cfg, out)
    except Exception:
        remove_if_only_hydra_files(out)
        raise


def remove_if_only_hydra_files(out: Path) -> None:
    if out.is_dir() and all(p.name == ".hydra" or p.suffix == ".log" for p in out.iterdir()):
        shutil.rmtree(out)
