"""The reports' rows and claims: a sweep's rows, tables of them, and claim lines whose verdicts
come from paired bootstrap intervals over the same test environments (:mod:`mpl.records.stats`)."""

from __future__ import annotations

import csv
import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from mpl.method.execution import ENDINGS
from mpl.method.interfaces import UncertaintyAxis
from mpl.records.stats import (
    BETTER,
    LEVEL,
    RESAMPLES,
    Better,
    Interval,
    Sample,
    Verdict,
    average,
    combine,
    paired_bootstrap,
    read_sample,
    verdict,
)

#: How the reports decide their claims (printed above each list of claims).
VERDICTS = (f"Each comparison is over the same test environments: the difference of the means (claimed minus other; "
            "a relative gain divides it by the other's mean, a goal compares one mean), with its paired bootstrap "
            f"{LEVEL:.0%} interval over the environments ({RESAMPLES} resamples, seed 0); for steps and distance to goal "
            "lower is better. A claim **holds** when the interval lies entirely on the claimed side "
            "of 0 (or of the stated threshold), **does not hold** when it lies entirely on the other side, and is **a tie** "
            "when it contains it. A claim of several parts holds only if every part holds, does not hold if any part does "
            "not hold, and is a tie otherwise.")

#: Per-episode metric -> its mean's key in a sweep row, and how the reports print it.
SUMMARY_KEY = {"success": "success_rate", "steps": "mean_steps", "distance_to_goal": "mean_distance_to_goal"}
FORMAT = {"success": ".2f", "steps": ".1f", "distance_to_goal": ".3f"}
METRIC_NAME = {"success": "success", "steps": "steps", "distance_to_goal": "distance to goal"}


def sweep_rows(folder: Path) -> list[dict]:
    """A sweep's rows, each with the path of its job's ``episodes.csv`` (``episodes``)."""
    rows = json.loads((folder / "sweep_summary.json").read_text())["rows"]
    return [r | {"episodes": str(folder / r["job"] / "episodes.csv")} for r in rows]


def find(rows: list[dict], method: str, uncertainty: float | None = None) -> dict | None:
    """The row of ``method`` (its label) at ``uncertainty`` (any, for None)."""
    for r in rows:
        if r["method"] == method and (uncertainty is None or abs(r["uncertainty"] - uncertainty) < 1e-9):
            return r
    return None


def uncertainties(rows: list[dict]) -> list[float]:
    return sorted({r["uncertainty"] for r in rows})


def labels(rows: list[dict]) -> list[str]:
    """The rows' methods, in their order."""
    return list(dict.fromkeys(r["method"] for r in rows))


@dataclass(frozen=True)
class Part:
    """One comparison of a claim: what it shows and its verdict."""

    text: str
    verdict: Verdict


def endings_table(rows: list[dict], at: float, axis: UncertaintyAxis) -> list[str]:
    """How each method's failed episodes at ``at`` ended (:func:`mpl.method.execution.ending`,
    the ``ending`` of its ``episodes.csv``), counted; only the methods whose episodes were analysed
    (a policy learnt end to end runs no plan: its episodes have no ending), nothing if none was."""
    counts = {}
    for row in (r for r in rows if abs(r["uncertainty"] - at) < 1e-9):
        with Path(row["episodes"]).open(newline="") as f:
            ended = Counter(r.get("ending", "") for r in csv.DictReader(f))
        if set(ended) - {""}:
            counts[row["method"]] = ended
    columns = [*ENDINGS, "error"]
    if not counts:
        return []
    episodes = sum(next(iter(counts.values())).values())
    lines = [f"How the failed episodes ended at {axis.format(at)} (of each method's {episodes}):", "",
             "| method | failed | " + " | ".join(columns) + " |", "|" + " --- |" * (len(columns) + 2)]
    for method, c in counts.items():
        failed = sum(n for e, n in c.items() if e != "success")
        lines.append(f"| {method} | {failed} | " + " | ".join(str(c[e]) for e in columns) + " |")
    return [*lines, ""]


def sample(row: dict, metric: str) -> Sample:
    return read_sample(Path(row["episodes"]), metric, f"{row['method']} ({row['episodes']})")


def part(text: str, interval: Interval, spec: str, better: Better = "higher", boundary: float = 0.0) -> Part:
    return Part(f"{text}{interval.format(spec)}", verdict(interval, better, boundary))


def compare(label: str, a: dict, b: dict, metric: str = "success") -> Part:
    """The claim that row ``a`` is better than row ``b`` on ``metric``: ``label`` b's mean -> a's, the difference and its interval."""
    key, spec = SUMMARY_KEY[metric], FORMAT[metric]
    interval = paired_bootstrap(sample(a, metric), sample(b, metric))
    return part(f"{label + ' ' if label else ''}{b[key]:{spec}} -> {a[key]:{spec}}, ", interval, f"+{spec}", BETTER[metric])


def mean_success(rows: list[dict]) -> float:
    return sum(r["success_rate"] for r in rows) / len(rows)


def claim(text: str, parts: list[Part]) -> list[str]:
    """``- text: parts: **verdict**.``, the parts (each with its own verdict when there are several)
    inline, or one per line below when there are more than two."""
    overall = f"**{combine([p.verdict for p in parts])}**"
    if len(parts) == 1:
        return [f"- {text}: {parts[0].text}: {overall}."]
    if len(parts) == 2:
        return [f"- {text}: " + "; ".join(f"{p.text} ({p.verdict})" for p in parts) + f": {overall}."]
    return [f"- {text}: {overall}.", *[f"  - {p.text} ({p.verdict})" for p in parts]]


def averaged(rows: list[dict], name: str) -> Sample:
    """The rows' success averaged in each environment (the environments, not the rows, are resampled)."""
    return average([sample(r, "success") for r in rows], name)


def mean_gain(pairs: list[tuple[dict, dict]]) -> Part:
    """The success of the first rows minus the second's, averaged over the pairs' uncertainties."""
    a, b = ([pair[i] for pair in pairs] for i in (0, 1))
    interval = paired_bootstrap(averaged(a, f"{a[0]['method']} (mean)"), averaged(b, f"{b[0]['method']} (mean)"))
    return part(f"mean gain over {len(pairs)} uncertainties ", interval, "+.3f")


def pivot(rows: list[dict], metric: str, std: str, fmt: str, axis: UncertaintyAxis) -> str:
    """A row per method, a column per uncertainty (headed in ``axis``'s unit): ``metric`` ± ``std``."""
    us = uncertainties(rows)
    lines = ["| method | " + " | ".join(axis.format(u) for u in us) + " |", "|" + " --- |" * (len(us) + 1)]
    for m in labels(rows):
        cells = [f"{r[metric]:{fmt}} ± {r[std]:{fmt}}" if (r := find(rows, m, u)) else "-" for u in us]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def training_table(trains: list[dict], image: str = "") -> list[str]:
    """The trainings' summaries: features, inputs (``image`` after F3's), samples, validation MSE against the mean's, best epoch."""
    return ["| features | inputs | train / val samples | validation MSE | predicting the mean | best epoch |",
            "| --- | --- | --- | --- | --- | --- |",
            *[f"| {t['features']} | {t['input_dim']}{image if t['features'] == 'F3' else ''} | {t['n_train']} / {t['n_val']} | "
              f"{t['best_val_loss']:.4f} | {t['baseline_val_loss']:.4f} | {t['best_epoch']} |" for t in trains]]
