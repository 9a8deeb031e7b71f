"""Figures in the paper's style: success rate, number of steps and distance to goal,
with error bars of 0.25 standard deviation."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from mpl.core.atomic import atomic_path
from mpl.method.interfaces import ProgressVariable

ERROR_BAR_STD = 0.25


def panels(unit: str) -> tuple[tuple[str, str, str], ...]:
    """(mean key, std key, title) of each panel; distances to goal are in the task's ``unit``."""
    return (
        ("success_rate", "success_std", "Success rate"),
        ("mean_steps", "std_steps", "Number of steps"),
        ("mean_distance_to_goal", "std_distance_to_goal", f"Distance to goal ({unit})"),
    )


def pyplot():
    """matplotlib's pyplot on the Agg backend, imported when the first figure is drawn: a spawned
    worker imports this module (``run.py`` is its main module) and draws none, and pyplot takes
    0.3-0.6 s of CPU to import."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path: Path, layout: bool = True) -> Path:
    """``fig`` laid out (``layout``: tight, which draws the figure once more to measure its text) and
    written to ``path`` (PNG, 120 dpi; atomically), then closed. zlib's level 1 writes the same
    pixels as matplotlib's default 6, a few percent sooner."""
    if layout:
        fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, pil_kwargs={"compress_level": 1})
    pyplot().close(fig)
    return path


def plot_methods(rows: Sequence[Mapping], path: Path, unit: str, title: str = "") -> Path:
    """One bar per row (labelled by ``row['method']``), one panel per metric."""
    labels = [str(r["method"]) for r in rows]
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(4 + 1.3 * len(rows), 3.8))
    x = np.arange(len(rows))
    colors = plt.cm.tab10(np.arange(len(rows)) % 10)
    for ax, (mean, std, name) in zip(axes, panels(unit)):
        ax.bar(x, [r[mean] for r in rows], yerr=[ERROR_BAR_STD * r[std] for r in rows], color=colors, capsize=4)
        ax.set_xticks(x, labels, rotation=30, ha="right")
        ax.set_title(name)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylim(0, 1.05)
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def plot_against(rows: Sequence[Mapping], x_key: str, path: Path, x_label: str, unit: str, title: str = "",
                 log_x: bool = False, baselines: Sequence[Mapping] = ()) -> Path:
    """One line per method over ``row[x_key]``, one panel per metric; ``log_x``: a log axis ticked at
    the rows' values; each of ``baselines`` (a row without ``x_key``) a dashed horizontal line."""
    by_method: dict[str, list[Mapping]] = defaultdict(list)
    for row in rows:
        by_method[str(row["method"])].append(row)
    fig, axes = pyplot().subplots(1, 3, figsize=(13, 3.8))
    for method, points in by_method.items():
        points = sorted(points, key=lambda r: float(r[x_key]))
        xs = [float(p[x_key]) for p in points]
        for ax, (mean, std, _) in zip(axes, panels(unit)):
            ax.errorbar(xs, [p[mean] for p in points], yerr=[ERROR_BAR_STD * p[std] for p in points],
                        marker="o", capsize=4, label=method)
    ticks = sorted({float(r[x_key]) for r in rows})
    for ax, (mean, _, name) in zip(axes, panels(unit)):
        for i, baseline in enumerate(baselines):
            ax.axhline(baseline[mean], ls="--", color=f"C{len(by_method) + i}", label=str(baseline["method"]))
        if log_x:
            ax.set_xscale("log")
            ax.set_xticks(ticks, [f"{x:g}" for x in ticks])
            ax.minorticks_off()
        ax.set_title(name)
        ax.set_xlabel(x_label)
        ax.grid(alpha=0.3)
    axes[0].set_ylim(0, 1.05)
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return save_figure(fig, path)


def plot_progress(traces: Sequence[np.ndarray], successes: Sequence[bool], progress: ProgressVariable, path: Path,
                  title: str = "") -> Path:
    """The task's progress variable against timestep in every episode of a job (green: success, red: failure)."""
    # Margins fixed for its one axes and short labels: each job draws this figure, and a tight layout
    # (a draw more) took a third of its time.
    from matplotlib.collections import LineCollection

    fig, ax = pyplot().subplots(figsize=(6, 3.8), gridspec_kw={"left": 0.11, "right": 0.97, "bottom": 0.13, "top": 0.92})
    # One collection, the traces in order (a later one over an earlier one) with a line's caps and
    # joins: the figure a Line2D per trace drew, in two thirds of the time.
    pairs = list(zip(traces, successes))
    lines = [np.column_stack([np.arange(len(trace)), trace]) for trace, _ in pairs]
    colors = ["tab:green" if ok else "tab:red" for _, ok in pairs]
    ax.add_collection(LineCollection(lines, colors=colors, alpha=0.35, linewidths=1, capstyle="projecting", joinstyle="round"))
    ax.autoscale_view()
    low, high = progress.bounds
    ax.set_xlabel("timestep")
    ax.set_ylabel(progress.label)
    ax.set_ylim(low - 0.03 * (high - low), high + 0.05 * (high - low))
    ax.grid(alpha=0.3)
    ax.set_title(title or f"{progress.name} per episode")
    return save_figure(fig, path, layout=False)
