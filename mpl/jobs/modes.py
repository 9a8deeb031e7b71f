"""``+experiment=modes``: does an ensemble that mixes contact modes beat the best single mode?

The skill's planner has several contact modes (``planner.weights``, e.g. ``skill=door_open_modes``).
For each mix of ``paper.mixes`` (null: each mode alone, then the planner's own weights as
``mix``; a mix is a ``planner.weights`` value): ``paper.baseline`` (RandProgress: the 10-plan
ensemble, the progress rule, random selection) at every ``task.uncertainty`` of
``paper.modes_at`` on the test environments; a collection of ``paper.collect_envs`` training
episodes with that mix; ``paper.method``'s features (F2, which end with the plan's mode) trained
on it; and that model run as the method at the same uncertainties. The report tabulates success
per mix and selection and, at each uncertainty and for each selection, the mix against the best
single mode there (the one that succeeded most often on those environments), paired-bootstrapped.
"""

from __future__ import annotations

import csv
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from mpl.core.checks import ConfigError
from mpl.jobs.claims import VERDICTS, claim, compare, find, sweep_rows
from mpl.jobs.steps import (
    Method,
    Pipeline,
    Results,
    Step,
    collect_step,
    common_args,
    method,
    skill_args,
    skill_line,
    steps_table,
    train_step,
)
from mpl.records.plots import pyplot, save_figure

FIGURE = "modes.png"
#: The name of the planner's own weights among the mixes.
MIX = "mix"


def mixes(cfg: DictConfig) -> dict[str, dict[str, float]]:
    """The mixes by name: ``paper.mixes``, or each mode alone and the planner's own weights; each
    a ``planner.weights`` of the planner's modes."""
    weights = OmegaConf.select(cfg, "planner.weights")
    if not isinstance(weights, DictConfig) or len(weights) < 2:
        raise ConfigError("the modes pipeline needs a planner of two or more contact modes (planner.weights), got planner="
                          f"{HydraConfig.get().runtime.choices['planner']} (the skills whose planners mix modes: docs/skills/modes.md)")
    names = list(weights)
    if cfg.paper.mixes is None:
        alone = {name: {other: float(other == name) for other in names} for name in names}
        return {**alone, MIX: {name: float(weights[name]) for name in names}}
    chosen = {str(name): mix for name, mix in cfg.paper.mixes.items()}
    for name, mix in chosen.items():
        if set(mix) != set(names):
            raise ConfigError(f"paper.mixes.{name} must give a weight to each of the planner's modes ({', '.join(names)}), got {dict(mix)}")
    return {name: {str(k): float(w) for k, w in mix.items()} for name, mix in chosen.items()}


def weights_arg(mix: dict[str, float]) -> str:
    """``planner.weights={a: 1.0, b: 0.0}``: a mix as an override."""
    return "planner.weights={" + ", ".join(f"{name}: {float(w)}" for name, w in mix.items()) + "}"


def _sweep(name: str, cfg: DictConfig, option: str, extra: list[str]) -> Step:
    at = ",".join(str(float(u)) for u in cfg.paper.modes_at)
    return Step(name, [f"method={option}", f"task.uncertainty={at}", "eval.n_envs=100", "record.episodes=[]",
                       "name=modes", *skill_args(), *extra, *common_args(cfg)], multirun=True)


def modes_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """Per mix: the baseline's sweep and the collection, then the training, then the method's sweep."""
    learned, baseline = method(cfg, "method"), method(cfg, "baseline")
    steps = []
    for name, mix in mixes(cfg).items():
        weights = weights_arg(mix)
        steps += [_sweep(f"random_{name}", cfg, baseline.option, [weights]),
                  collect_step(f"collect_{name}", cfg, extra=(weights,))]
        if f"collect_{name}" in folders:
            steps.append(train_step(f"train_{name}", cfg, learned.features, folders[f"collect_{name}"] / "dataset.npz",
                                    ("train.register=false",)))
        if f"train_{name}" in folders:
            steps.append(_sweep(f"learned_{name}", cfg, learned.option,
                                [weights, f"models.{learned.features}={folders[f'train_{name}'] / 'model.pt'}"]))
    return steps


def _rows(results: Results, names: list[str], selections: dict[str, Method]) -> dict[tuple[str, str], list[dict]]:
    """The sweeps' rows by (mix, selection step prefix)."""
    return {(name, prefix): sweep_rows(results.folders[f"{prefix}_{name}"]) for name in names for prefix in selections}


def comparisons(rows: dict[tuple[str, str], list[dict]], names: list[str], selections: dict[str, Method],
                at: list[float], results: Results) -> list[str]:
    """At each uncertainty and for each selection, the mix against the best single mode there."""
    singles = [n for n in names if n != MIX]
    lines = []
    for prefix, m in selections.items():
        for u in at:
            cells = {n: find(rows[n, prefix], m.label, u) for n in names}
            best = max(singles, key=lambda n: cells[n]["success_rate"])  # type: ignore[index]
            lines += claim(f"{m.label} at {results.axis.format(u)}: the mix beats the best single mode ({best})",
                           [compare("", cells[MIX], cells[best])])  # type: ignore[arg-type]
    return lines


def mode_changes(rows: dict[tuple[str, str], list[dict]], names: list[str], selections: dict[str, Method],
                 at: list[float], results: Results) -> list[str]:
    """Per mix of several modes and selection: at each uncertainty, the episodes whose chosen plans
    changed mode at least once (the ``modes`` of ``episodes.csv``), and how many of them succeeded."""
    head = ["mix", "selection", *[results.axis.format(u) for u in at]]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for name in names:
        for prefix, m in selections.items():
            cells = []
            for u in at:
                row = find(rows[name, prefix], m.label, u)
                with Path(row["episodes"]).open(newline="") as f:  # type: ignore[index]
                    changed = [e for e in csv.DictReader(f) if len(set(e["modes"].split())) > 1]
                cells.append(f"{len(changed)} ({sum(e['success'] == 'True' for e in changed)})")
            lines.append(f"| {name} | {m.label} | " + " | ".join(cells) + " |")
    return lines


def plot_modes(rows: dict[tuple[str, str], list[dict]], names: list[str], selections: dict[str, Method],
               results: Results) -> Path:
    """Success against the uncertainty: a line per mix, a panel per selection."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(selections), figsize=(4.5 * len(selections), 3.2), squeeze=False, sharey=True)
    for ax, (prefix, m) in zip(axes[0], selections.items()):
        for name in names:
            points = sorted((r["uncertainty"], r["success_rate"]) for r in rows[name, prefix])
            ax.plot([p[0] * results.axis.scale for p in points], [p[1] for p in points], marker="o", label=name)
        ax.set_title(m.label)
        ax.set_xlabel(f"{results.axis.label} ({results.axis.unit})")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("success rate")
    axes[0, 0].legend(fontsize=8)
    return save_figure(fig, results.out / FIGURE)


def write_modes_report(results: Results) -> Path:
    """``out/modes_report.md``: success per mix and selection, the mix against the best single mode, the figure."""
    cfg = results.cfg
    all_mixes = mixes(cfg)
    names = list(all_mixes)
    selections = {"random": method(cfg, "baseline"), "learned": method(cfg, "method")}
    rows = _rows(results, names, selections)
    at = sorted(float(u) for u in cfg.paper.modes_at)
    head = ["mix (planner.weights)", "selection", *[results.axis.format(u) for u in at]]
    table = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for name in names:
        for prefix, m in selections.items():
            cells = [find(rows[name, prefix], m.label, u) for u in at]
            table.append(f"| {name} `{weights_arg(all_mixes[name]).split('=', 1)[1]}` | {m.label} | "
                         + " | ".join(f"{c['success_rate']:.2f} ± {c['success_std']:.2f}" if c else "-" for c in cells) + " |")
    plot_modes(rows, names, selections, results)
    n = rows[names[0], "random"][0]["n_episodes"]
    lines = [f"# Contact modes: each alone and mixed ({len(names)} mixes, {n} test environments per point)", "",
             skill_line(results.task), "",
             f"Generated by `python run.py +experiment=modes` in {results.wall:.0f} s. Each mix is an ensemble of 10 plans whose "
             f"modes are drawn by its weights; {selections['random'].label} selects among them at random, "
             f"{selections['learned'].label} by a model trained on {cfg.paper.collect_envs} training episodes of the same mix "
             f"(its features end with each plan's mode).", "",
             "Success rate (± its standard deviation over the environments):", "", *table, "", f"![modes]({FIGURE})", "", VERDICTS, "",
             *comparisons(rows, names, selections, at, results), "",
             "Episodes whose chosen plans changed contact mode (of those, how many succeeded):", "",
             *mode_changes(rows, names, selections, at, results), "", "## Steps", "", *steps_table(results), ""]
    path = results.out / "modes_report.md"
    path.write_text("\n".join(lines))
    return path


MODES = Pipeline(modes_steps, write_modes_report)
