"""``+experiment=paper``: the whole reproduction, against the paper's claims.

Steps: the ablation sweep, data collection, training on F1 and on F2, the meta-policy sweep of
``paper.against`` and ``paper.methods`` (``method=`` options, the paper's RandNoProgress and
RandProgress, LearnedF1 and LearnedF2), whose labels name them in the report; its single
comparisons are at ``paper.compare_at`` of the task's main uncertainty.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from omegaconf import DictConfig

from mpl.jobs.claims import (
    METRIC_NAME,
    VERDICTS,
    claim,
    compare,
    endings_table,
    find,
    mean_gain,
    part,
    pivot,
    sample,
    sweep_rows,
    training_table,
    uncertainties,
)
from mpl.jobs.steps import (
    Pipeline,
    Results,
    Step,
    collect_step,
    common_args,
    methods,
    skill_args,
    skill_line,
    steps_table,
    summary,
    train_step,
    uncertainty_of,
)
from mpl.jobs.sweep import table
from mpl.method.interfaces import UncertaintyAxis
from mpl.records.stats import paired_bootstrap

FEATURES = ("f1", "f2")


def compared(cfg: DictConfig) -> list[str]:
    """The meta-policy sweep's ``method=`` options: ``paper.ceilings``, ``paper.against``, then
    ``paper.methods`` (each checked)."""
    return [m.option for key in ("ceilings", "against", "methods") for m in methods(cfg, key)]


def paper_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """The reproduction; later steps name the files earlier ones produced."""
    swept = compared(cfg)  # checked before any step runs
    pipeline = [Step("ablation", ["+experiment=ablation", *skill_args(), *common_args(cfg)], multirun=True),
                collect_step("collect", cfg)]
    if "collect" in folders:
        pipeline += [train_step(f"train_{f}", cfg, f, folders["collect"] / "dataset.npz") for f in FEATURES]
    if all(f"train_{f}" in folders for f in FEATURES):
        models = [f"models.{f}={folders[f'train_{f}'] / 'model.pt'}" for f in FEATURES]
        pipeline.append(Step("meta_policy", ["+experiment=meta_policy", f"method={','.join(swept)}", *skill_args(),
                                             *models, *common_args(cfg)], multirun=True))
    return pipeline


def ablation_claims(rows: list[dict]) -> list[str]:
    """The ablation's arms by ensemble size and switching (``single/fixed/<selector>``...), whatever the selector."""
    get = {r["method"].rsplit("/", 1)[0]: r for r in rows}
    names = ["single/fixed", "single/progress", "multi/fixed", "multi/progress"]
    if not all(n in get for n in names):
        return ["(ablation incomplete)"]
    sf, sp, mf, mp = (get[n] for n in names)
    return [
        *claim("Multi beats single (success)", [compare("fixed", mf, sf), compare("progress", mp, sp)]),
        *claim("Progress beats fixed (success)", [compare("single", sp, sf), compare("multi", mp, mf)]),
        *claim("Multi/progress has the best success, the best distance to goal and the fewest steps (against each other arm)",
               [compare(f"{METRIC_NAME[m]} against {r['method']}:", mp, r, m)
                for m in ("success", "distance_to_goal", "steps") for r in (sf, sp, mf)]),
    ]


def meta_claims(rows: list[dict], learned: list[str], against: list[str], at: float, axis: UncertaintyAxis,
                ceilings: Sequence[str] = ()) -> list[str]:
    """Each of ``learned`` (labels) against each of ``against`` at ``at`` and on average over the
    uncertainties; the better of them (of several) against the last of ``against``, and against the first (the
    paper's "about 40%" over its non-learning baseline); the best method at ``at`` against each other
    (the rows of ``ceilings``, ``paper.ceilings``' labels, read the true world: they are no method)."""
    lines = []
    where = axis.format(at)
    for baseline in against:
        for method in learned:
            found = [(find(rows, method, u), find(rows, baseline, u)) for u in uncertainties(rows)]
            pairs = [(a, b) for a, b in found if a and b]
            if not pairs:
                continue
            a, b = next(((a, b) for a, b in pairs if abs(b["uncertainty"] - at) < 1e-9), pairs[-1])
            lines += claim(f"{method} beats {baseline} (success)",
                           [compare(f"at {axis.format(b['uncertainty'])}", a, b), mean_gain(pairs)])
    tops = [r for m in learned if (r := find(rows, m, at))]
    top = max(tops, key=lambda r: r["success_rate"], default=None)
    strong, weak = (find(rows, against[i], at) if against else None for i in (-1, 0))
    if strong and top and len(learned) > 1:  # for one method, its own claim against each baseline says it
        lines += claim(f"The better of {' and '.join(learned)} at {where} ({top['method']}) beats {strong['method']}",
                       [compare("", top, strong)])
    if weak and top:
        relative = paired_bootstrap(sample(top, "success"), sample(weak, "success"), relative=True)
        lines += claim(f"The paper's \"about 40% higher success than the non-learning baseline\" ({top['method']} against "
                       f"{weak['method']} at {where}, the relative gain against 30%)",
                       [part(f"{weak['success_rate']:.2f} -> {top['success_rate']:.2f}, ", relative, "+.0%", boundary=0.3)])
    there = [r for r in rows if abs(r["uncertainty"] - at) < 1e-9 and r["method"] not in ceilings]
    best = max(there, key=lambda r: r["success_rate"], default=None)
    if best and len(there) > 1:
        lines += claim(f"Best method at {where}: {best['method']} ({best['success_rate']:.2f}), against each other method",
                       [compare(f"{r['method']}:", best, r) for r in there if r is not best])
    return lines


def ceiling_lines(rows: list[dict], ceilings: list[str], axis: UncertaintyAxis) -> list[str]:
    """What the ceilings' rows (``paper.ceilings``) say beside the methods: each ceiling's success
    against the best method's at each uncertainty, and, where a ceiling reports it
    (``any_plan_succeeds``), how often at least one plan alone, run from the start, succeeds."""
    others = [r for r in rows if r["method"] not in ceilings]
    lines = []
    for label in ceilings:
        for u in uncertainties(rows):
            if (r := find(rows, label, u)) is None:
                continue
            best = max((o for o in others if abs(o["uncertainty"] - u) < 1e-9), key=lambda o: o["success_rate"], default=None)
            gap = f"; best method {best['method']} {best['success_rate']:.2f}" if best else ""
            plans = f"; one plan alone succeeds in {r['any_plan_succeeds']:.2f}" if "any_plan_succeeds" in r else ""
            lines.append(f"- {label} at {axis.format(u)}: success {r['success_rate']:.2f}{gap}{plans}")
    return ["Ceilings (they read the true world; no method can):", "", *lines, ""] if lines else []


#: Sweep figures the report shows: step -> the figure's file name in that step's folder.
FIGURES = {"ablation": "ablation.png", "meta_policy": "meta_policy.png"}


def write_report(results: Results) -> Path:
    """``out/report.md``; the sweeps' figures lie beside it and are linked relatively (the task
    names the table's rows and units)."""
    folders, task, axis = results.folders, results.task, results.axis
    ablation, meta = sweep_rows(folders["ablation"]), sweep_rows(folders["meta_policy"])
    at = results.compare_at(meta)
    collect = summary(folders["collect"])
    trains = [summary(folders[f"train_{f}"]) for f in FEATURES]
    learned, against, ceilings = ([m.label for m in methods(results.cfg, key)] for key in ("methods", "against", "ceilings"))
    collected_at = axis.format(uncertainty_of(folders["collect"]))
    lines = [
        "# mpl: reproduction of *Meta-Policy Learning over Plan Ensembles*",
        "",
        skill_line(task),
        "",
        f"Generated by `python run.py +experiment=paper` in {results.wall:.0f} s (steps reused from earlier runs take no time).",
        "Every number below was measured by this run's steps on the test split (100 environments per point unless",
        "overridden); error bars in the figures are 0.25 standard deviation, as in the paper.",
        "",
        *steps_table(results),
        "",
        f"## 1. Plan ensembles and the progress rule ({axis.format(ablation[0]['uncertainty'])})",
        "",
        "![ablation](ablation.png)",
        "",
        "```", table(ablation, task), "```",
        "",
        "Against the paper:", "", VERDICTS, "", *ablation_claims(ablation),
        "", *endings_table(ablation, ablation[0]["uncertainty"], axis),
        "## 2. Learning a meta-policy",
        "",
        f"Training data: {collect['n_samples']} (state, plan, progress) triplets from {collect['n_episodes']} train-split",
        f"episodes at {collected_at} (random selection, progress rule; {collect['success_rate']:.2f} of them succeeded).",
        "",
        *training_table(trains),
        "",
        "![meta-policy](meta_policy.png)",
        "",
        "Success rate:", "", pivot(meta, "success_rate", "success_std", ".2f", axis),
        "", "Number of steps:", "", pivot(meta, "mean_steps", "std_steps", ".1f", axis),
        "", f"Distance to goal ({task.progress.unit}):", "", pivot(meta, "mean_distance_to_goal", "std_distance_to_goal", ".3f", axis),
        "", *ceiling_lines(meta, ceilings, axis),
        *endings_table(meta, at, axis),
        "Against the paper (decided as in section 1):", "",
        *meta_claims(meta, learned, against, at, axis, ceilings),
        "",
    ]
    path = results.out / "report.md"
    path.write_text("\n".join(lines))
    return path


PAPER = Pipeline(paper_steps, write_report, FIGURES)
