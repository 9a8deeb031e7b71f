"""Aggregate episode records into the numbers the paper reports, and print them."""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from mpl.core.atomic import atomic_path

METRICS = ("success", "steps", "distance_to_goal")


@dataclass
class EpisodeRecord:
    """One row of the per-episode table."""

    index: int
    env_seed: int
    success: bool
    steps: int
    distance_to_goal: float
    n_switches: int
    choices: str
    switch_steps: str
    planning_time: float
    wall_time: float
    recording: str = ""
    error: str = ""
    #: Whether some plan of the ensemble, run alone from the start, reached the goal: known to a
    #: selector that tries them (:class:`mpl.method.interfaces.PlanOutcomes`); None otherwise.
    any_plan_succeeds: bool | None = None
    #: How it ended: "success", one of :data:`mpl.method.execution.ENDINGS`, or "error" ("": not analysed).
    ending: str = ""
    #: The contact mode of each chosen plan, in the order of ``choices`` (:attr:`Planner.modes`'s
    #: names; "" for a planner of one mode).
    modes: str = ""


def summarize(records: Sequence[EpisodeRecord]) -> dict[str, float]:
    """Means and (population) standard deviations of success, steps and distance to goal."""
    if not records:
        raise ValueError("no episodes to summarise")
    success = np.array([r.success for r in records], dtype=float)
    steps = np.array([r.steps for r in records], dtype=float)
    distance = np.array([r.distance_to_goal for r in records], dtype=float)
    return {
        "n_episodes": len(records),
        "success_rate": float(success.mean()),
        "success_std": float(success.std()),
        "mean_steps": float(steps.mean()),
        "std_steps": float(steps.std()),
        "mean_distance_to_goal": float(distance.mean()),
        "std_distance_to_goal": float(distance.std()),
        "mean_switches": float(np.mean([r.n_switches for r in records])),
        "n_errors": sum(1 for r in records if r.error),
        **_share("any_plan_succeeds", [r.any_plan_succeeds for r in records]),
    }


def _share(name: str, values: Sequence[bool | None]) -> dict[str, float]:
    """``{name: the share of the known values that are true}``; nothing where none is known."""
    known = [v for v in values if v is not None]
    return {name: float(np.mean(known))} if known else {}


def format_table(rows: Mapping[str, Mapping[str, float]]) -> str:
    """A fixed-width table: one row per method, mean +- std per metric."""
    header = f"{'method':<28} {'n':>4} {'success':>14} {'steps':>16} {'distance to goal':>18} {'switches':>9}"
    lines = [header, "-" * len(header)]
    for name, s in rows.items():
        lines.append(
            f"{name:<28} {s['n_episodes']:>4d} "
            f"{s['success_rate']:>6.2f} +- {s['success_std']:<4.2f} "
            f"{s['mean_steps']:>7.1f} +- {s['std_steps']:<5.1f} "
            f"{s['mean_distance_to_goal']:>8.3f} +- {s['std_distance_to_goal']:<5.3f} "
            f"{s['mean_switches']:>9.1f}"
        )
    return "\n".join(lines)


def write_summary(path: Path, summary: Mapping, breakdown: Mapping[str, Mapping], extra: Mapping) -> None:
    payload = {**summary, "breakdown": dict(breakdown), **extra}
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(payload, indent=2, sort_keys=True))


def write_episodes(path: Path, records: Sequence[EpisodeRecord], method: str | None = None) -> None:
    rows = [{**({"method": method} if method else {}), **asdict(r)} for r in records]
    with atomic_path(path) as tmp, tmp.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
