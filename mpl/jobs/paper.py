"""Pipelines of steps with a report: ``+experiment=paper`` (the whole reproduction, against the
paper's claims), ``+experiment=transfer`` (the learned ``best`` across simulators) and
``+experiment=images`` (``best`` on the depth image, F3, beside F1 and F2).

Paper steps: the ablation sweep, data collection, training on F1 and on F2, the meta-policy
sweep. Transfer steps: collection and F2 training in each simulator, then every model (and
RandProgress) evaluated in every simulator. Image steps, in each simulator that renders: a
collection with the depth camera, F1, F2 and F3 trained on it, and the meta-policy sweep with
LearnedF3 beside the paper's four methods.
Every step runs the pipeline's skill (its ``task``, ``planner`` and ``simulator`` choices, e.g.
from ``skill=drawer_close``: :func:`skill_args`). Each runs as its own ``run.py`` process
(exactly the command a user would type) in a folder ``<paper.root>/<task>/<step>-<key>``, where
the key hashes the step's command line, the config files and the code version; the report is
copied beside the steps. A folder that holds a ``DONE`` marker is reused; one without it (an
interrupted step) is cleared and run again.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from mpl import PROJECT_ROOT
from mpl.core.version import code_version
from mpl.jobs.components import build_task
from mpl.jobs.efficiency import EFFICIENCY
from mpl.jobs.sweep import table
from mpl.method.interfaces import Task

DONE = "DONE"


@dataclass
class Step:
    name: str
    args: list[str]
    multirun: bool = False


def step_key(step: Step, version: str) -> str:
    h = hashlib.sha256(json.dumps([step.name, step.args, step.multirun, version]).encode())
    for path in sorted((PROJECT_ROOT / "conf").rglob("*.yaml")):
        h.update(path.read_bytes())
    return h.hexdigest()[:12]


def run_step(step: Step, root: Path, version: str) -> tuple[Path, bool]:
    """The step's folder, and whether it was reused."""
    folder = root / f"{step.name}-{step_key(step, version)}"
    if (folder / DONE).is_file():
        print(f"[{step.name}] reusing {folder}", flush=True)
        return folder, True
    if folder.exists():
        shutil.rmtree(folder)
    dir_key = "hydra.sweep.dir" if step.multirun else "hydra.run.dir"
    cmd = [sys.executable, str(PROJECT_ROOT / "run.py"), *(["-m"] if step.multirun else []), *step.args, f"{dir_key}={folder}"]
    print(f"[{step.name}] {' '.join(cmd[1:])}", flush=True)
    start = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=PROJECT_ROOT)
    (folder / DONE).write_text(json.dumps({"wall_time": time.perf_counter() - start, "cmd": cmd}))
    return folder, False


def skill_args(simulator: str | None = None) -> list[str]:
    """The skill this pipeline runs, for every step: the ``task`` and ``planner`` choices (what
    ``skill=NAME`` chose, or the user's own), ``simulator`` (the pipeline's choice unless given;
    "" for none), and the search path that found them (a skill from an outside package)."""
    hydra = HydraConfig.get()
    choices = hydra.runtime.choices
    simulator = choices["simulator"] if simulator is None else simulator
    search = [o for o in hydra.overrides.hydra if o.startswith("hydra.searchpath=")]
    return [f"task={choices['task']}", f"planner={choices['planner']}", *([f"simulator={simulator}"] if simulator else []), *search]


def _common(cfg: DictConfig) -> list[str]:
    """Overrides every step gets: the run's seed, store and cache, and ``paper.overrides``."""
    return [f"seed={cfg.seed}", f"tracking.enabled={str(cfg.tracking.enabled).lower()}", f"tracking.uri={cfg.tracking.uri}",
            f"cache.dir={cfg.cache.dir}", *cfg.paper.overrides]


def _collect(name: str, cfg: DictConfig, simulator: str | None = None, extra: tuple[str, ...] = ()) -> Step:
    return Step(name, ["+experiment=collect", *skill_args(simulator), *extra, f"eval.n_envs={cfg.paper.collect_envs}",
                       *_common(cfg)])


def _train(name: str, cfg: DictConfig, features: str, data: Path, extra: tuple[str, ...] = ()) -> Step:
    return Step(name, ["+experiment=train", *skill_args(simulator=""), f"features={features}", f"train.dataset={data}", *extra,
                       *_common(cfg)])


def paper_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """The reproduction; later steps name the files earlier ones produced."""
    pipeline = [Step("ablation", ["+experiment=ablation", *skill_args(), *_common(cfg)], multirun=True), _collect("collect", cfg)]
    if "collect" in folders:
        pipeline += [_train(f"train_{f}", cfg, f, folders["collect"] / "dataset.npz") for f in ("f1", "f2")]
    if "train_f1" in folders and "train_f2" in folders:
        models = [f"models.{f}={folders[f'train_{f}'] / 'model.pt'}" for f in ("f1", "f2")]
        pipeline.append(Step("meta_policy", ["+experiment=meta_policy", *skill_args(), *models, *_common(cfg)], multirun=True))
    return pipeline


#: The simulators of the transfer experiment; the first is the default one, so its collection
#: and training steps are the paper's own (and reused from it).
TRANSFER_SIMULATORS = ("sapien", "mujoco", "pybullet")


def transfer_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """Collect and train F2 in each simulator, then evaluate each model (and RandProgress) in each."""
    def suffix(sim: str) -> str:
        return "" if sim == TRANSFER_SIMULATORS[0] else f"_{sim}"

    pipeline = [_collect(f"collect{suffix(sim)}", cfg, sim) for sim in TRANSFER_SIMULATORS]
    pipeline += [_train(f"train_f2{suffix(sim)}", cfg, "f2", folders[f"collect{suffix(sim)}"] / "dataset.npz")
                 for sim in TRANSFER_SIMULATORS if f"collect{suffix(sim)}" in folders]
    evaluate = ["+experiment=transfer_eval", *skill_args(simulator=",".join(TRANSFER_SIMULATORS)), *_common(cfg)]  # a sweep
    if all(f"train_f2{suffix(sim)}" in folders for sim in TRANSFER_SIMULATORS):
        pipeline += [Step(f"eval_trained_in_{sim}", ["method=learned_f2", f"label=LearnedF2-{sim}",
                                                     f"models.f2={folders[f'train_f2{suffix(sim)}'] / 'model.pt'}",
                                                     *evaluate], multirun=True) for sim in TRANSFER_SIMULATORS]
        pipeline.append(Step("eval_baseline", ["method=rand_progress", *evaluate], multirun=True))
    return pipeline


#: The simulators of the image experiment: those that render a depth camera.
IMAGE_SIMULATORS = ("mujoco", "pybullet")
IMAGE_FEATURES = ("f1", "f2", "f3")


def image_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """In each simulator that renders: collect with the camera, train F1, F2 and F3 on that
    data, then the meta-policy sweep with LearnedF3."""
    pipeline = []
    for sim in IMAGE_SIMULATORS:
        pipeline.append(_collect(f"collect_{sim}", cfg, sim, ("sensors=depth",)))
        if f"collect_{sim}" in folders:
            data = folders[f"collect_{sim}"] / "dataset.npz"
            pipeline += [_train(f"train_{f}_{sim}", cfg, f, data) for f in IMAGE_FEATURES]
        if all(f"train_{f}_{sim}" in folders for f in IMAGE_FEATURES):
            models = [f"models.{f}={folders[f'train_{f}_{sim}'] / 'model.pt'}" for f in IMAGE_FEATURES]
            pipeline.append(Step(f"meta_policy_{sim}", ["+experiment=meta_policy_images", *skill_args(sim), *models,
                                                        *_common(cfg)], multirun=True))
    return pipeline


def run_pipeline(cfg: DictConfig, out: Path) -> dict:
    """Run ``cfg.job``'s pipeline (:data:`PIPELINES`: ``job=paper``, ``transfer``, ``images`` or
    ``data_efficiency``, the last in :mod:`mpl.jobs.efficiency`) and write its report."""
    steps, write, figures = PIPELINES[cfg.job.name]
    root = Path(str(cfg.paper.root)) / HydraConfig.get().runtime.choices["task"]  # one folder per skill
    root.mkdir(parents=True, exist_ok=True)
    version = code_version()
    folders: dict[str, Path] = {}
    reused: dict[str, bool] = {}
    start = time.perf_counter()
    while pending := [s for s in steps(cfg, folders) if s.name not in folders]:
        for step in pending:
            folders[step.name], reused[step.name] = run_step(step, root, version)
    wall = time.perf_counter() - start
    for step, name in figures.items():  # each sweep's figure, beside the report as <step>.png
        shutil.copy(folders[step] / name, out / f"{step}.png")
    report = write(folders, reused, wall, out, build_task(cfg))
    for path in (report, *out.glob("*.png")):  # the sweeps' figures and any the report drew
        shutil.copy(path, root / path.name)
    print(f"\n[{cfg.job.name}] {len(folders)} steps in {wall:.0f} s; report: {report} (and {root / report.name})")
    return {"report": str(report), "wall_time": wall}


def _steps_table(folders: dict[str, Path], reused: dict[str, bool]) -> list[str]:
    return ["| step | folder | |", "| --- | --- | --- |",
            *[f"| {name} | `{folder}` | {'reused' if reused[name] else 'ran'} |" for name, folder in folders.items()]]


# -- the report ---------------------------------------------------------------------------

def _rows(folder: Path) -> list[dict]:
    return json.loads((folder / "sweep_summary.json").read_text())["rows"]


def _find(rows: list[dict], method: str, uncertainty: float | None = None) -> dict | None:
    for r in rows:
        if r["method"] == method and (uncertainty is None or abs(r["uncertainty"] - uncertainty) < 1e-9):
            return r
    return None


def _verdict(holds: bool) -> str:
    return "**holds**" if holds else "**does not hold**"


def ablation_claims(rows: list[dict]) -> list[str]:
    get = {r["method"]: r for r in rows}
    names = ["single/fixed/random", "single/progress/random", "multi/fixed/random", "multi/progress/random"]
    if not all(n in get for n in names):
        return ["(ablation incomplete)"]
    sf, sp, mf, mp = (get[n] for n in names)
    best_success = max(rows, key=lambda r: r["success_rate"])["method"]
    best_distance = min(rows, key=lambda r: r["mean_distance_to_goal"])["method"]
    fewest_steps = min(rows, key=lambda r: r["mean_steps"])["method"]
    return [
        f"- Multi beats single (success): fixed {sf['success_rate']:.2f} -> {mf['success_rate']:.2f}, "
        f"progress {sp['success_rate']:.2f} -> {mp['success_rate']:.2f}: "
        f"{_verdict(mf['success_rate'] > sf['success_rate'] and mp['success_rate'] > sp['success_rate'])}.",
        f"- Progress beats fixed (success): single {sf['success_rate']:.2f} -> {sp['success_rate']:.2f}, "
        f"multi {mf['success_rate']:.2f} -> {mp['success_rate']:.2f}: "
        f"{_verdict(sp['success_rate'] > sf['success_rate'] and mp['success_rate'] > mf['success_rate'])}.",
        f"- Multi/progress has the best success ({best_success}), the best distance to goal ({best_distance}) "
        f"and the fewest steps ({fewest_steps}): "
        f"{_verdict(best_success == best_distance == fewest_steps == 'multi/progress/random')}.",
    ]


def meta_claims(rows: list[dict]) -> list[str]:
    lines = []
    uncertainties = sorted({r["uncertainty"] for r in rows})
    for baseline in ("RandNoProgress", "RandProgress"):
        for learned in ("LearnedF1", "LearnedF2"):
            pairs = [(_find(rows, learned, u), _find(rows, baseline, u)) for u in uncertainties]
            pairs = [(a, b) for a, b in pairs if a and b]
            if not pairs:
                continue
            at = {round(b["uncertainty"], 3): (a, b) for a, b in pairs}
            a10, b10 = at.get(0.1, pairs[-1])
            rel = (a10["success_rate"] - b10["success_rate"]) / max(b10["success_rate"], 1e-9)
            mean_gain = sum(a["success_rate"] - b["success_rate"] for a, b in pairs) / len(pairs)
            lines.append(
                f"- {learned} vs {baseline}: success at ±{b10['uncertainty'] * 100:.0f} cm "
                f"{b10['success_rate']:.2f} -> {a10['success_rate']:.2f} ({rel:+.0%} relative); mean gain over "
                f"{len(pairs)} uncertainties {mean_gain:+.3f}."
            )
    best10 = max((r for r in rows if abs(r["uncertainty"] - 0.1) < 1e-9), key=lambda r: r["success_rate"], default=None)
    rand10 = _find(rows, "RandProgress", 0.1)
    learned10 = [r for r in (_find(rows, "LearnedF1", 0.1), _find(rows, "LearnedF2", 0.1)) if r]
    top = max(learned10, key=lambda r: r["success_rate"], default=None)
    if rand10 and top:
        lines.append(
            f"- Learned selection beats RandProgress at ±10 cm: {top['method']} {top['success_rate']:.2f} vs "
            f"{rand10['success_rate']:.2f}: {_verdict(top['success_rate'] > rand10['success_rate'])}."
        )
    base = _find(rows, "RandNoProgress", 0.1)
    if base and top:
        rel = (top["success_rate"] - base["success_rate"]) / max(base["success_rate"], 1e-9)
        lines.append(
            f"- The paper's \"about 40% higher success than the non-learning baseline\": {top['method']} vs "
            f"RandNoProgress at ±10 cm is {rel:+.0%} relative: {_verdict(rel >= 0.3)} (measured against 30% or more)."
        )
    if best10:
        lines.append(f"- Best method at ±10 cm: {best10['method']} ({best10['success_rate']:.2f}).")
    return lines


def pivot(rows: list[dict], metric: str, std: str, fmt: str) -> str:
    methods = list(dict.fromkeys(r["method"] for r in rows))
    us = sorted({r["uncertainty"] for r in rows})
    head = "| method | " + " | ".join(f"±{u * 100:.0f} cm" for u in us) + " |"
    lines = [head, "|" + " --- |" * (len(us) + 1)]
    for m in methods:
        cells = []
        for u in us:
            r = _find(rows, m, u)
            cells.append(f"{r[metric]:{fmt}} ± {r[std]:{fmt}}" if r else "-")
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: Sweep figures a report shows: step -> the figure's file name in that step's folder.
FIGURES = {"ablation": "ablation.png", "meta_policy": "meta_policy.png"}


def _describe(task: Task) -> str:
    """The first line of the task's docstring (its one-line description), or its class name."""
    doc = (type(task).__doc__ or "").strip()
    return doc.splitlines()[0].rstrip(".") if doc else type(task).__name__


def write_report(folders: dict[str, Path], reused: dict[str, bool], wall: float, out: Path, task: Task) -> Path:
    """``out/report.md``; the sweeps' figures lie beside it and are linked relatively (``task``
    names the table's rows)."""
    ablation, meta = _rows(folders["ablation"]), _rows(folders["meta_policy"])
    collect = json.loads((folders["collect"] / "summary.json").read_text())
    trains = {f: json.loads((folders[f"train_{f}"] / "summary.json").read_text()) for f in ("f1", "f2")}
    lines = [
        "# mpl: reproduction of *Meta-Policy Learning over Plan Ensembles*",
        "",
        f"Skill: {_describe(task)} (`{' '.join(skill_args())}`).",
        "",
        f"Generated by `python run.py +experiment=paper` in {wall:.0f} s (steps reused from earlier runs take no time).",
        "Every number below was measured by this run's steps on the test split (100 environments per point unless",
        "overridden); error bars in the figures are 0.25 standard deviation, as in the paper.",
        "",
        *_steps_table(folders, reused),
        "",
        "## 1. Plan ensembles and the progress rule (±10 cm)",
        "",
        "![ablation](ablation.png)",
        "",
        "```", table(ablation, task), "```",
        "",
        "Against the paper:", "", *ablation_claims(ablation),
        "",
        "## 2. Learning a meta-policy",
        "",
        f"Training data: {collect['n_samples']} (state, plan, progress) triplets from {collect['n_episodes']} train-split",
        f"episodes at ±10 cm (random selection, progress rule; {collect['success_rate']:.2f} of them succeeded).",
        "",
        "| features | inputs | train / val samples | validation MSE | predicting the mean | best epoch |",
        "| --- | --- | --- | --- | --- | --- |",
        *[f"| {t['features']} | {t['input_dim']} | {t['n_train']} / {t['n_val']} | {t['best_val_loss']:.4f} | "
          f"{t['baseline_val_loss']:.4f} | {t['best_epoch']} |" for t in trains.values()],
        "",
        "![meta-policy](meta_policy.png)",
        "",
        "Success rate:", "", pivot(meta, "success_rate", "success_std", ".2f"),
        "", "Number of steps:", "", pivot(meta, "mean_steps", "std_steps", ".1f"),
        "", f"Distance to goal ({task.progress.unit}):", "", pivot(meta, "mean_distance_to_goal", "std_distance_to_goal", ".3f"),
        "",
        "Against the paper:", "", *meta_claims(meta),
        "",
    ]
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path


TRANSFER_FIGURES = {f"eval_trained_in_{sim}": "transfer.png" for sim in TRANSFER_SIMULATORS}


def write_transfer_report(folders: dict[str, Path], reused: dict[str, bool], wall: float, out: Path, task: Task) -> Path:
    """``out/transfer_report.md``: every policy in every simulator, and the sim-to-sim gaps."""
    rows = [r for step in ("eval_baseline", *TRANSFER_FIGURES) for r in _rows(folders[step])]
    sims = list(TRANSFER_SIMULATORS)
    methods = list(dict.fromkeys(r["method"] for r in rows))
    cell = {(r["method"], r["simulator"]): r for r in rows}
    head = "| policy | " + " | ".join(f"in {s}: success / steps / distance" for s in sims) + " |"
    table = [head, "|" + " --- |" * (len(sims) + 1)]
    for m in methods:
        table.append(f"| {m} | " + " | ".join(
            f"{cell[m, s]['success_rate']:.2f} ± {cell[m, s]['success_std']:.2f} / {cell[m, s]['mean_steps']:.1f} / "
            f"{cell[m, s]['mean_distance_to_goal']:.3f}" for s in sims) + " |")
    gaps = []
    for target in sims:
        native, base = cell[f"LearnedF2-{target}", target], cell["RandProgress", target]
        gaps += [f"- In {target}: trained there {native['success_rate']:.2f}, trained in {s} "
                 f"{cell[f'LearnedF2-{s}', target]['success_rate']:.2f} "
                 f"(gap {native['success_rate'] - cell[f'LearnedF2-{s}', target]['success_rate']:+.2f}); "
                 f"RandProgress {base['success_rate']:.2f}." for s in sims if s != target]
    matrix = ["| policy (trained in) | " + " | ".join(sims) + " |", "|" + " --- |" * (len(sims) + 1),
              *[f"| {m} | " + " | ".join(f"{cell[m, s]['success_rate']:.2f}" for s in sims) + " |" for m in methods]]
    diagonal = [cell[f"LearnedF2-{s}", s]["success_rate"] for s in sims]
    across = [cell[f"LearnedF2-{a}", s]["success_rate"] for a in sims for s in sims if a != s]
    summary = (f"Trained and tested in the same simulator, F2 succeeds {sum(diagonal) / len(diagonal):.2f} on average; "
               f"tested in another, {sum(across) / len(across):.2f}.")
    lines = [
        "# Cross-simulator transfer of the learned best (F2, ±10 cm, 100 test environments each)",
        "", f"Skill: {_describe(task)} (`{' '.join(skill_args(simulator=''))}`).",
        "", f"Generated by `python run.py +experiment=transfer` in {wall:.0f} s.", "", *_steps_table(folders, reused),
        "", "Success rate, trained in (rows) and tested in (columns):", "", *matrix, "", summary,
        "", "Success, steps and distance to goal:", "", *table,
        "", "Gaps (success rate, in-simulator minus transferred):", "", *gaps, "",
        *[f"![{step}]({step}.png)" for step in TRANSFER_FIGURES], "",
    ]
    path = out / "transfer_report.md"
    path.write_text("\n".join(lines))
    return path


IMAGE_FIGURES = {f"meta_policy_{sim}": "meta_policy_images.png" for sim in IMAGE_SIMULATORS}


def image_claims(rows: list[dict]) -> list[str]:
    """LearnedF3 against LearnedF2 at each uncertainty, and against the goals (0.99 at ±10 cm, 0.95 at ±15 cm)."""
    goals = {0.1: 0.99, 0.15: 0.95}
    lines = []
    for u in sorted({r["uncertainty"] for r in rows}):
        f2, f3 = _find(rows, "LearnedF2", u), _find(rows, "LearnedF3", u)
        if not (f2 and f3):
            continue
        diff = f3["success_rate"] - f2["success_rate"]
        goal = goals.get(round(u, 3))
        lines.append(f"- ±{u * 100:.0f} cm: LearnedF3 {f3['success_rate']:.2f} vs LearnedF2 {f2['success_rate']:.2f} "
                     f"({diff:+.2f})" + (f"; goal {goal:.2f}: {'met' if f3['success_rate'] >= goal else 'not met'}" if goal else "")
                     + ".")
    return lines


def write_image_report(folders: dict[str, Path], reused: dict[str, bool], wall: float, out: Path, task: Task) -> Path:
    """``out/images_report.md``: per simulator, the trainings and the sweep, F3 against F2."""
    lines = [
        "# The learned best on depth images (F3) beside F1 and F2",
        "", f"Skill: {_describe(task)} (`{' '.join(skill_args(simulator=''))}`).",
        "", f"Generated by `python run.py +experiment=images` in {wall:.0f} s. In each simulator that renders, one",
        "collection of train-split episodes at ±10 cm with the depth camera (`sensors=depth`); F1, F2 and F3 are",
        "trained on the same samples; every method then runs on the same 100 test environments per point.",
        "", *_steps_table(folders, reused), "",
    ]
    for sim in IMAGE_SIMULATORS:
        rows = _rows(folders[f"meta_policy_{sim}"])
        trains = [json.loads((folders[f"train_{f}_{sim}"] / "summary.json").read_text()) for f in IMAGE_FEATURES]
        collect = json.loads((folders[f"collect_{sim}"] / "summary.json").read_text())
        lines += [
            f"## {sim}", "",
            f"Training data: {collect['n_samples']} samples from {collect['n_episodes']} episodes.", "",
            "| features | inputs | train / val samples | validation MSE | predicting the mean | best epoch |",
            "| --- | --- | --- | --- | --- | --- |",
            *[f"| {t['features']} | {t['input_dim']}{' + image' if t['features'] == 'F3' else ''} | {t['n_train']} / "
              f"{t['n_val']} | {t['best_val_loss']:.4f} | {t['baseline_val_loss']:.4f} | {t['best_epoch']} |" for t in trains],
            "", f"![meta_policy_{sim}](meta_policy_{sim}.png)", "",
            "Success rate:", "", pivot(rows, "success_rate", "success_std", ".2f"), "",
            "F3 against F2:", "", *image_claims(rows), "",
        ]
    path = out / "images_report.md"
    path.write_text("\n".join(lines))
    return path


PIPELINES = {
    "paper": (paper_steps, write_report, FIGURES),
    "transfer": (transfer_steps, write_transfer_report, TRANSFER_FIGURES),
    "images": (image_steps, write_image_report, IMAGE_FIGURES),
    "data_efficiency": EFFICIENCY,
}
