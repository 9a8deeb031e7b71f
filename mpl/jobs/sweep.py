"""Sweep-level results: a Hydra callback that groups a multirun's jobs and draws its figure.

At the start of a multirun it creates a parent MLflow run that every job of the sweep names
as its parent (through a marker file in the sweep folder, so this also works for launchers
that run jobs in other processes). At the end it collects the jobs' ``summary.json`` files
into ``sweep_summary.json``, a table and a figure, and logs them to the parent run.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from mpl.core.version import git_commit
from mpl.jobs.components import build_task
from mpl.jobs.keys import result_key
from mpl.jobs.schema import check_sweep_plot
from mpl.method.interfaces import Task
from mpl.records.plots import plot_against, plot_methods
from mpl.records.summary import format_table
from mpl.records.tracking import (
    PARENT_FILE,
    TAG_COMMIT,
    TAG_ROLE,
    client_for,
    open_run,
    override_key,
    reachable,
    server_errors,
    tracking_uri,
)

#: Override keys left out of a sweep's run name: where and how it runs, not what it computes (and its name).
UNNAMED = ("name", "experiment", "tracking", "cache", "record", "hydra", "eval.workers", "executor",
           "sweep_plot")


def varying(task: Task) -> dict[str, str]:
    """Row fields that tell sweep points apart in labels, with their short names: the task's
    uncertainty axes and the simulator."""
    return {**{key: axis.short for key, axis in task.uncertainty_axes.items()}, "simulator": "sim"}


def row_label(row: Mapping, rows: Sequence[Mapping], task: Task) -> str:
    """The method, plus whichever of the task's uncertainty axes and the simulator vary across ``rows``."""
    parts = [str(row["method"])]
    for key, short in varying(task).items():
        if len({r.get(key) for r in rows}) > 1:
            value = row.get(key)
            parts.append(f"{short}={value:.2f}" if isinstance(value, float) else f"{short}={value}")
    return " ".join(parts)


def collect_rows(sweep_dir: Path) -> list[dict]:
    """One row per finished job of the sweep, in job order."""
    rows = []
    for summary in sorted(sweep_dir.glob("*/summary.json"), key=lambda p: (len(p.parent.name), p.parent.name)):
        data = json.loads(summary.read_text())
        rows.append({k: v for k, v in data.items() if k != "breakdown"} | {"job": summary.parent.name})
    return rows


def draw(rows: Sequence[Mapping], plot: str, path: Path, title: str, task: Task) -> Path:
    """The sweep figure ``plot``: ``methods``, or one of ``task``'s uncertainty axes (anything else raises ConfigError)."""
    unit = task.progress.unit
    if check_sweep_plot(plot, task) in task.uncertainty_axes:
        return plot_against(rows, plot, path, task.uncertainty_axes[plot].label, unit, title)
    return plot_methods([dict(r, method=row_label(r, rows, task)) for r in rows], path, unit, title)


def table(rows: Sequence[Mapping], task: Task) -> str:
    return format_table({row_label(r, rows, task): r for r in rows})


def sweep_key(config: DictConfig) -> str:
    """The same sweep command (overrides and grid) and code give the same parent run."""
    params = OmegaConf.to_container(config.hydra.sweeper.params, resolve=False) if config.hydra.sweeper.get("params") else {}
    return result_key(None, extra={"name": config.name, "overrides": list(config.hydra.overrides.task), "grid": params})


def sweep_name(config: DictConfig) -> str:
    """``<name> sweep`` and the command line's overrides that change results, e.g. ``ablation sweep eval.n_envs=20``."""
    named = [o for o in config.hydra.overrides.task
             if not any(override_key(o) == k or override_key(o).startswith(f"{k}.") for k in UNNAMED)]
    return " ".join([f"{config.name} sweep", *named])


class SweepReport(Callback):
    """``hydra.callbacks.sweep_report``: see the module docstring."""

    def __init__(self) -> None:
        self._start = 0.0

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        self._start = time.perf_counter()
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        if not config.tracking.enabled:
            return
        uri = tracking_uri(config)
        client = client_for(uri)
        tags = {TAG_ROLE: "sweep", "mpl.sweep_status": "incomplete", TAG_COMMIT: git_commit(),
                "mpl.sweep_dir": str(sweep_dir.resolve()), "mpl.sweep_overrides": " ".join(config.hydra.overrides.task)}
        with server_errors(uri):
            run_id = open_run(client, str(config.tracking.experiment), sweep_key(config), sweep_name(config), tags)
            # The parent only groups its jobs: it is closed at once, so an interrupted sweep never
            # leaves it RUNNING, and updated with its artifacts at the end.
            client.set_terminated(run_id, "FINISHED")
        (sweep_dir / PARENT_FILE).write_text(run_id)

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        rows = collect_rows(sweep_dir)
        if not rows:
            return
        wall = time.perf_counter() - self._start
        (sweep_dir / "sweep_summary.json").write_text(json.dumps({"rows": rows, "wall_time": wall}, indent=2))
        task = build_task(config)
        text = table(rows, task)
        (sweep_dir / "sweep_table.txt").write_text(text + "\n")
        figure = draw(rows, config.sweep_plot, sweep_dir / f"{config.name}.png", f"{config.name} ({len(rows)} jobs)", task)
        print(f"\n{config.name}: {len(rows)} jobs in {wall:.0f} s -> {sweep_dir}\n{text}\nfigure: {figure}")
        marker = sweep_dir / PARENT_FILE
        if not (config.tracking.enabled and marker.is_file() and reachable(tracking_uri(config))):
            return
        uri = tracking_uri(config)
        client = client_for(uri)
        run_id = marker.read_text().strip()
        with server_errors(uri):
            for path in (figure, sweep_dir / "sweep_summary.json", sweep_dir / "sweep_table.txt"):
                client.log_artifact(run_id, str(path))
            client.set_tag(run_id, "mpl.sweep_status", "complete")
            client.log_metric(run_id, "wall_time", wall)
