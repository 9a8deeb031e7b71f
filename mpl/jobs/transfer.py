"""``+experiment=transfer``: the learned ``best`` across simulators.

Steps: collection and training of ``paper.method``'s features (F2) in each simulator of
``paper.simulators`` (two or more), then every model run as that method (labelled
``<its label>-<simulator>``), and ``paper.baseline`` (RandProgress), in every one of them. The
pipeline's own ``simulator=``'s collection and training steps are named as the paper's
(``collect``, ``train_f2``), so they are reused from it.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from mpl.jobs.claims import VERDICTS, averaged, claim, compare, labels, mean_success, part, sweep_rows
from mpl.jobs.steps import (
    Pipeline,
    Results,
    Step,
    collect_step,
    common_args,
    method,
    simulators,
    skill_args,
    skill_line,
    steps_table,
    train_step,
)
from mpl.records.stats import paired_bootstrap


def _suffix(sim: str) -> str:
    """The step names' suffix of ``sim``'s collection and training: none for the pipeline's own simulator."""
    return "" if sim == HydraConfig.get().runtime.choices["simulator"] else f"_{sim}"


def transfer_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """Collect and train in each simulator, then evaluate each model (and the baseline) in each."""
    learned, baseline, sims = method(cfg, "method"), method(cfg, "baseline"), simulators(cfg, least=2)
    train = {sim: f"train_{learned.features}{_suffix(sim)}" for sim in sims}
    pipeline = [collect_step(f"collect{_suffix(sim)}", cfg, sim) for sim in sims]
    pipeline += [train_step(train[sim], cfg, learned.features, folders[f"collect{_suffix(sim)}"] / "dataset.npz")
                 for sim in sims if f"collect{_suffix(sim)}" in folders]
    evaluate = ["+experiment=transfer_eval", *skill_args(simulator=",".join(sims)), *common_args(cfg)]  # a sweep
    if all(train[sim] in folders for sim in sims):
        pipeline += [Step(f"eval_trained_in_{sim}", [f"method={learned.option}", f"label={learned.label}-{sim}",
                                                     f"models.{learned.features}={folders[train[sim]] / 'model.pt'}",
                                                     *evaluate], multirun=True) for sim in sims]
        pipeline.append(Step("eval_baseline", [f"method={baseline.option}", *evaluate], multirun=True))
    return pipeline


def transfer_claims(cell: dict[tuple[str, str], dict], sims: list[str], learned: str, features: str,
                    baseline: str) -> tuple[list[str], list[str], list[str]]:
    """From the rows by (policy, tested in) of the simulators ``sims``: the same simulator against
    another on average; each gap (trained there against trained elsewhere); each model of the
    method labelled ``learned`` (``<learned>-<sim>``, trained on ``features``) against ``baseline``."""
    diagonal = [cell[f"{learned}-{s}", s] for s in sims]
    across = [cell[f"{learned}-{a}", s] for a in sims for s in sims if a != s]
    summary = claim(f"Trained and tested in the same simulator, {features} succeeds {mean_success(diagonal):.2f} on average; "
                    f"tested in another, {mean_success(across):.2f}; the same simulator is better",
                    [part("", paired_bootstrap(averaged(diagonal, "the diagonal"), averaged(across, "off the diagonal")), "+.2f")])
    gaps = [line for target in sims for s in sims if s != target for line in claim(
        f"In {target}, trained there beats trained in {s}", [compare("gap", cell[f"{learned}-{target}", target],
                                                                   cell[f"{learned}-{s}", target])])]
    against = [line for target in sims for line in claim(
        f"In {target}, each {learned} beats {baseline}",
        [compare(f"trained in {a}:", cell[f"{learned}-{a}", target], cell[baseline, target]) for a in sims])]
    return summary, gaps, against


def write_transfer_report(results: Results) -> Path:
    """``out/transfer_report.md``: every policy in every simulator, and the sim-to-sim gaps."""
    learned, baseline, sims = method(results.cfg, "method"), method(results.cfg, "baseline"), simulators(results.cfg)
    figures = [f"eval_trained_in_{sim}" for sim in sims]
    for step in figures:  # each model's sweep figure, beside the report
        shutil.copy(results.folders[step] / "transfer.png", results.out / f"{step}.png")
    rows = [r for step in ("eval_baseline", *figures) for r in sweep_rows(results.folders[step])]
    policies = labels(rows)
    cell = {(r["method"], r["simulator"]): r for r in rows}
    head = "| policy | " + " | ".join(f"in {s}: success / steps / distance" for s in sims) + " |"
    table = [head, "|" + " --- |" * (len(sims) + 1)]
    for m in policies:
        table.append(f"| {m} | " + " | ".join(
            f"{cell[m, s]['success_rate']:.2f} ± {cell[m, s]['success_std']:.2f} / {cell[m, s]['mean_steps']:.1f} / "
            f"{cell[m, s]['mean_distance_to_goal']:.3f}" for s in sims) + " |")
    matrix = ["| policy (trained in) | " + " | ".join(sims) + " |", "|" + " --- |" * (len(sims) + 1),
              *[f"| {m} | " + " | ".join(f"{cell[m, s]['success_rate']:.2f}" for s in sims) + " |" for m in policies]]
    summary, gaps, against = transfer_claims(cell, sims, learned.label, learned.features.upper(), baseline.label)
    at = results.axis.format(rows[0]["uncertainty"])
    lines = [
        f"# Cross-simulator transfer of the learned best ({learned.features.upper()}, {at}, 100 test environments each)",
        "", skill_line(results.task, simulator=""),
        "", f"Generated by `python run.py +experiment=transfer` in {results.wall:.0f} s.", "", *steps_table(results),
        "", "Success rate, trained in (rows) and tested in (columns):", "", *matrix, "", VERDICTS, "", *summary,
        "", "Success, steps and distance to goal:", "", *table,
        "", "Gaps (success rate, in-simulator minus transferred, in the tested simulator's environments):", "", *gaps,
        "", f"Against {baseline.label} in the same simulator:", "", *against, "",
        *[f"![{step}]({step}.png)" for step in figures], "",
    ]
    path = results.out / "transfer_report.md"
    path.write_text("\n".join(lines))
    return path


TRANSFER = Pipeline(transfer_steps, write_transfer_report)
