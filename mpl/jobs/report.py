"""Redraw a sweep's figure from the MLflow store alone.

    .venv/bin/python -m mpl.jobs.report --experiment ablation [--sweep RUN_ID] [--uri URI] [--out FILE]

Without ``--sweep`` the experiment's latest sweep is used; ``--plot`` is ``methods`` (bars per
configuration) or one of the sweep's task's uncertainty axes (lines against that error; for the
cabinet door ``uncertainty``, ``yaw_uncertainty`` or ``width_uncertainty``). The task is built
from the first job run's logged ``config.yaml``.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path
from typing import cast

from omegaconf import DictConfig, OmegaConf

from mpl.core.checks import ConfigError
from mpl.jobs.components import build_task
from mpl.jobs.schema import check_sweep_plot
from mpl.jobs.sweep import draw, table
from mpl.method.interfaces import Task
from mpl.records.tracking import TAG_PARENT, TAG_ROLE, client_for, default_store_uri

METRICS = ("success_rate", "success_std", "mean_steps", "std_steps", "mean_distance_to_goal",
           "std_distance_to_goal", "mean_switches")


def run_task(client, run_id: str) -> Task:
    """The task a job run ran, built from its logged ``config.yaml``."""
    with tempfile.TemporaryDirectory() as tmp:
        return build_task(cast(DictConfig, OmegaConf.load(client.download_artifacts(run_id, "config.yaml", tmp))))


def sweep_rows(client, experiment: str, sweep: str | None) -> tuple[str, list[dict], Task]:
    exp = client.get_experiment_by_name(experiment)
    if exp is None:
        raise SystemExit(f"no MLflow experiment named {experiment!r} in this store")
    if sweep is None:
        parents = client.search_runs([exp.experiment_id], f"tags.`{TAG_ROLE}` = 'sweep'",
                                     order_by=["attributes.start_time DESC"], max_results=1)
        if not parents:
            raise SystemExit(f"experiment {experiment!r} has no sweep runs")
        sweep = parents[0].info.run_id
    runs = client.search_runs([exp.experiment_id], f"tags.`{TAG_PARENT}` = '{sweep}'",
                              order_by=["attributes.start_time ASC"])
    finished = [r for r in runs if r.info.status == "FINISHED"]
    if not finished:
        raise SystemExit(f"sweep {sweep} has no finished job runs")
    task = run_task(client, finished[0].info.run_id)
    rows = [
        {"method": r.data.params["method"],
         **{axis: float(r.data.params.get(f"task.{axis}", 0.0)) for axis in task.uncertainty_axes},
         "simulator": r.data.params.get("simulator"),
         "n_episodes": int(r.data.params["eval.n_envs"]), **{m: r.data.metrics[m] for m in METRICS}}
        for r in finished
    ]
    return sweep, rows, task


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--experiment", required=True, help="MLflow experiment name (the run's `name`)")
    parser.add_argument("--sweep", help="parent run id of the sweep (default: the latest)")
    parser.add_argument("--uri", default=default_store_uri(), help="tracking URI")
    parser.add_argument("--plot", default="methods", help="methods, or one of the task's uncertainty axes")
    parser.add_argument("--out", type=Path, help="PNG to write (default: <experiment>_<sweep>.png)")
    args = parser.parse_args(argv)
    sweep, rows, task = sweep_rows(client_for(args.uri), args.experiment, args.sweep)
    out = args.out or Path(f"{args.experiment}_{sweep[:8]}.png")
    try:
        check_sweep_plot(args.plot, task, "--plot")
    except ConfigError as err:
        parser.error(str(err))
    draw(rows, args.plot, out, f"{args.experiment} ({len(rows)} jobs, from MLflow)", task)
    print(table(rows, task))
    print(f"figure: {out}")
    return out


if __name__ == "__main__":
    main()
