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
the key hashes the step's command line, the files it names, the config files and the code
(:func:`mpl.jobs.keys.step_key`); the report is
copied beside the steps. A folder that holds a ``DONE`` marker is reused; one without it (an
interrupted step) is cleared and run again.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from mpl import PROJECT_ROOT
from mpl.core.checks import ConfigError
from mpl.jobs import keys
from mpl.jobs.baselines import BASELINES
from mpl.jobs.components import build_task
from mpl.jobs.efficiency import EFFICIENCY
from mpl.jobs.evaluation import resolve_workers
from mpl.jobs.schema import report_bad_input
from mpl.jobs.sweep import table
from mpl.method.interfaces import Task
from mpl.records.stats import (
    BETTER,
    LEVEL,
    RESAMPLES,
    Better,
    Interval,
    Sample,
    Verdict,
    average,
    bootstrap_mean,
    combine,
    paired_bootstrap,
    read_sample,
    verdict,
)

DONE = "DONE"
#: A step run beside another writes its output here, in its folder.
STEP_LOG = "step.log"


@dataclass
class Step:
    name: str
    args: list[str]
    multirun: bool = False
    #: The cores it keeps busy, for running steps side by side (:func:`run_steps`); None: its
    #: episodes' workers (``eval.workers``). A training runs no episodes: about one.
    cores: int | None = None


def step_key(step: Step, version: str) -> str:
    """The step's key (:func:`mpl.jobs.keys.step_key`) under its pipeline's (``version``: :func:`pipeline_key`)."""
    return keys.step_key(step.name, step.args, step.multirun, version)[:12]


def pipeline_key(cfg: DictConfig) -> str:
    """What every step starts from: the config files of the search path, the code they name, the task's files."""
    return keys.pipeline_key(keys.search_path_folders(HydraConfig.get().runtime.config_sources), build_task(cfg).assets)


def run_step(step: Step, root: Path, version: str, log: bool = False) -> tuple[Path, bool]:
    """The step's folder, and whether it was reused. With ``log``, the step's output goes to
    ``<folder>/step.log`` (a step run beside another), and its last lines are printed when it ends."""
    folder = root / f"{step.name}-{step_key(step, version)}"
    if (folder / DONE).is_file():
        print(f"[{step.name}] reusing {folder}", flush=True)
        return folder, True
    if folder.exists():
        shutil.rmtree(folder)
    dir_key = "hydra.sweep.dir" if step.multirun else "hydra.run.dir"
    cmd = [sys.executable, str(PROJECT_ROOT / "run.py"), *(["-m"] if step.multirun else []), *step.args, f"{dir_key}={folder}"]
    start = time.perf_counter()
    print(f"[{step.name}] {' '.join(cmd[1:])}" + (f"  (output: {folder / STEP_LOG})" if log else ""), flush=True)
    if log:
        folder.mkdir(parents=True)
        # Threads of OpenMP (torch's trainings) that wait for work by spinning take the cores the
        # step beside them needs: two F1/F2 trainings side by side took 21 s each instead of 9.
        env = {"OMP_WAIT_POLICY": "PASSIVE", **os.environ}
        with (folder / STEP_LOG).open("w") as out:
            done = subprocess.run(cmd, cwd=PROJECT_ROOT, stdout=out, stderr=subprocess.STDOUT, env=env)
        print(f"[{step.name}] {'failed' if done.returncode else 'done'} after {time.perf_counter() - start:.0f} s:\n"
              f"{_tail(folder / STEP_LOG)}", flush=True)
        done.check_returncode()
    else:
        subprocess.run(cmd, check=True, cwd=PROJECT_ROOT)
    (folder / DONE).write_text(json.dumps({"wall_time": time.perf_counter() - start, "cmd": cmd}))
    return folder, False


def _tail(log: Path, lines: int = 12) -> str:
    """The last ``lines`` lines of a step's output, its progress bars left out."""
    text = log.read_bytes().decode(errors="replace").split("\n")  # not read_text, which reads each \r as a line's end
    return "\n".join([line for line in text if "\r" not in line][-lines:]).strip("\n")  # a bar redraws itself after \r


def run_steps(steps: list[Step], root: Path, version: str, cores: int, workers: int) -> list[tuple[Path, bool]]:
    """Run ``steps``, none of which needs another's output, side by side as long as the cores
    they keep busy (:attr:`Step.cores`, or ``workers``: their episodes' workers) add up to at most
    ``cores``; a step's results do not depend on what runs beside it. Where no two fit together,
    one after another with their output on this terminal. A step that fails raises once the steps
    beside it have ended (those are kept: a rerun reuses them); no further step starts."""
    need = {step.name: step.cores or workers for step in steps}
    if len(steps) == 1 or sum(sorted(need.values())[:2]) > cores:
        return [run_step(step, root, version) for step in steps]
    waiting, running, ended = list(steps), dict[Future, Step](), dict[str, Future]()
    with ThreadPoolExecutor(len(steps)) as pool:
        while waiting or running:
            while waiting and (not running or sum(need[s.name] for s in running.values()) + need[waiting[0].name] <= cores):
                step = waiting.pop(0)
                running[pool.submit(run_step, step, root, version, True)] = step
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in done:
                ended[running.pop(future).name] = future
                if future.exception():
                    waiting.clear()
    return [ended[step.name].result() for step in steps if step.name in ended]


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
                       *_common(cfg)], cores=1)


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
        # no probes: F3 would need an image at each, rendered and stored (25 kB at 128 x 96 float16)
        pipeline.append(_collect(f"collect_{sim}", cfg, sim, ("sensors=depth", "collect.probe_every=0")))
        if f"collect_{sim}" in folders:
            data = folders[f"collect_{sim}"] / "dataset.npz"
            pipeline += [_train(f"train_{f}_{sim}", cfg, f, data) for f in IMAGE_FEATURES]
        if all(f"train_{f}_{sim}" in folders for f in IMAGE_FEATURES):
            models = [f"models.{f}={folders[f'train_{f}_{sim}'] / 'model.pt'}" for f in IMAGE_FEATURES]
            pipeline.append(Step(f"meta_policy_{sim}", ["+experiment=meta_policy_images", *skill_args(sim), *models,
                                                        *_common(cfg)], multirun=True))
    return pipeline


def with_own_overrides(step: Step, own: dict) -> Step:
    """``step`` with ``paper.step_overrides.<its name>`` (``own``) after its other overrides, so they win."""
    return dataclasses.replace(step, args=[*step.args, *own[step.name]]) if step.name in own else step


def check_step_names(own: dict, folders: dict[str, Path]) -> None:
    """Every step that ``paper.step_overrides`` (``own``) names is one the pipeline ran (``folders``)."""
    if unknown := sorted(set(own) - set(folders)):
        raise ConfigError(f"paper.step_overrides names no step of this pipeline: {', '.join(unknown)} "
                          f"(its steps: {', '.join(folders)}); the steps it ran are kept, the report is not written")


def run_pipeline(cfg: DictConfig, out: Path) -> dict:
    """Run ``cfg.job``'s pipeline (:data:`PIPELINES`: ``job=paper``, ``transfer``, ``images`` or
    ``data_efficiency``, the last in :mod:`mpl.jobs.efficiency`) and write its report."""
    steps, write, figures = PIPELINES[cfg.job.name]
    root = Path(str(cfg.paper.root)) / HydraConfig.get().runtime.choices["task"]  # one folder per skill
    root.mkdir(parents=True, exist_ok=True)
    version = pipeline_key(cfg)
    folders: dict[str, Path] = {}
    reused: dict[str, bool] = {}
    start = time.perf_counter()
    cores = cfg.paper.cores or os.cpu_count() or 1  # null: this machine's
    workers = resolve_workers(cfg.eval.workers, int(cfg.eval.n_envs))  # an episode step's, by the rule it runs by
    own = dict(cfg.paper.step_overrides or {})
    while pending := [with_own_overrides(s, own) for s in steps(cfg, folders) if s.name not in folders]:
        for step, (folder, was_reused) in zip(pending, run_steps(pending, root, version, cores, workers)):
            folders[step.name], reused[step.name] = folder, was_reused
    report_bad_input(lambda _: check_step_names(own, folders), cfg)  # its steps are known once it has run them all
    wall = time.perf_counter() - start
    for sweep, name in figures.items():  # each sweep's figure, beside the report as <step>.png
        shutil.copy(folders[sweep] / name, out / f"{sweep}.png")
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
    """A sweep's rows, each with the path of its job's ``episodes.csv`` (``episodes``)."""
    rows = json.loads((folder / "sweep_summary.json").read_text())["rows"]
    return [r | {"episodes": str(folder / r["job"] / "episodes.csv")} for r in rows]


def _find(rows: list[dict], method: str, uncertainty: float | None = None) -> dict | None:
    for r in rows:
        if r["method"] == method and (uncertainty is None or abs(r["uncertainty"] - uncertainty) < 1e-9):
            return r
    return None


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


@dataclass(frozen=True)
class Part:
    """One comparison of a claim: what it shows and its verdict."""

    text: str
    verdict: Verdict


def _sample(row: dict, metric: str) -> Sample:
    return read_sample(Path(row["episodes"]), metric, f"{row['method']} ({row['episodes']})")


def _part(text: str, interval: Interval, spec: str, better: Better = "higher", boundary: float = 0.0) -> Part:
    return Part(f"{text}{interval.format(spec)}", verdict(interval, better, boundary))


def _compare(label: str, a: dict, b: dict, metric: str = "success") -> Part:
    """The claim that row ``a`` is better than row ``b`` on ``metric``: ``label`` b's mean -> a's, the difference and its interval."""
    key, spec = SUMMARY_KEY[metric], FORMAT[metric]
    interval = paired_bootstrap(_sample(a, metric), _sample(b, metric))
    return _part(f"{label + ' ' if label else ''}{b[key]:{spec}} -> {a[key]:{spec}}, ", interval, f"+{spec}", BETTER[metric])


def _mean_success(rows: list[dict]) -> float:
    return sum(r["success_rate"] for r in rows) / len(rows)


def _claim(text: str, parts: list[Part]) -> list[str]:
    """``- text: parts: **verdict**.``, the parts (each with its own verdict when there are several)
    inline, or one per line below when there are more than two."""
    overall = f"**{combine([p.verdict for p in parts])}**"
    if len(parts) == 1:
        return [f"- {text}: {parts[0].text}: {overall}."]
    if len(parts) == 2:
        return [f"- {text}: " + "; ".join(f"{p.text} ({p.verdict})" for p in parts) + f": {overall}."]
    return [f"- {text}: {overall}.", *[f"  - {p.text} ({p.verdict})" for p in parts]]


def ablation_claims(rows: list[dict]) -> list[str]:
    get = {r["method"]: r for r in rows}
    names = ["single/fixed/random", "single/progress/random", "multi/fixed/random", "multi/progress/random"]
    if not all(n in get for n in names):
        return ["(ablation incomplete)"]
    sf, sp, mf, mp = (get[n] for n in names)
    return [
        *_claim("Multi beats single (success)", [_compare("fixed", mf, sf), _compare("progress", mp, sp)]),
        *_claim("Progress beats fixed (success)", [_compare("single", sp, sf), _compare("multi", mp, mf)]),
        *_claim("Multi/progress has the best success, the best distance to goal and the fewest steps (against each other arm)",
                [_compare(f"{METRIC_NAME[m]} against {r['method']}:", mp, r, m)
                 for m in ("success", "distance_to_goal", "steps") for r in (sf, sp, mf)]),
    ]


def _averaged(rows: list[dict], name: str) -> Sample:
    """The rows' success averaged in each environment (the environments, not the rows, are resampled)."""
    return average([_sample(r, "success") for r in rows], name)


def _mean_gain(pairs: list[tuple[dict, dict]]) -> Part:
    """The success of the first rows minus the second's, averaged over the pairs' uncertainties."""
    a, b = ([pair[i] for pair in pairs] for i in (0, 1))
    interval = paired_bootstrap(_averaged(a, f"{a[0]['method']} (mean)"), _averaged(b, f"{b[0]['method']} (mean)"))
    return _part(f"mean gain over {len(pairs)} uncertainties ", interval, "+.3f")


def meta_claims(rows: list[dict]) -> list[str]:
    lines = []
    uncertainties = sorted({r["uncertainty"] for r in rows})
    for baseline in ("RandNoProgress", "RandProgress"):
        for learned in ("LearnedF1", "LearnedF2"):
            found = [(_find(rows, learned, u), _find(rows, baseline, u)) for u in uncertainties]
            pairs = [(a, b) for a, b in found if a and b]
            if not pairs:
                continue
            at = {round(b["uncertainty"], 3): (a, b) for a, b in pairs}
            a10, b10 = at.get(0.1, pairs[-1])
            lines += _claim(f"{learned} beats {baseline} (success)",
                            [_compare(f"at ±{b10['uncertainty'] * 100:.0f} cm", a10, b10), _mean_gain(pairs)])
    rand10 = _find(rows, "RandProgress", 0.1)
    learned10 = [r for r in (_find(rows, "LearnedF1", 0.1), _find(rows, "LearnedF2", 0.1)) if r]
    top = max(learned10, key=lambda r: r["success_rate"], default=None)
    if rand10 and top:
        lines += _claim(f"Learned selection beats RandProgress at ±10 cm (the better learned one, {top['method']})",
                        [_compare("", top, rand10)])
    base = _find(rows, "RandNoProgress", 0.1)
    if base and top:
        relative = paired_bootstrap(_sample(top, "success"), _sample(base, "success"), relative=True)
        lines += _claim(f"The paper's \"about 40% higher success than the non-learning baseline\" ({top['method']} against "
                        "RandNoProgress at ±10 cm, the relative gain against 30%)",
                        [_part(f"{base['success_rate']:.2f} -> {top['success_rate']:.2f}, ", relative, "+.0%", boundary=0.3)])
    at10 = [r for r in rows if abs(r["uncertainty"] - 0.1) < 1e-9]
    best10 = max(at10, key=lambda r: r["success_rate"], default=None)
    if best10 and len(at10) > 1:
        lines += _claim(f"Best method at ±10 cm: {best10['method']} ({best10['success_rate']:.2f}), against each other method",
                        [_compare(f"{r['method']}:", best10, r) for r in at10 if r is not best10])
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
        "Against the paper:", "", VERDICTS, "", *ablation_claims(ablation),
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
        "Against the paper (decided as in section 1):", "", *meta_claims(meta),
        "",
    ]
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path


TRANSFER_FIGURES = {f"eval_trained_in_{sim}": "transfer.png" for sim in TRANSFER_SIMULATORS}


def transfer_claims(cell: dict[tuple[str, str], dict]) -> tuple[list[str], list[str], list[str]]:
    """From the rows by (policy, tested in): the same simulator against another on average; each
    gap (trained there against trained elsewhere); each LearnedF2 against RandProgress."""
    sims = TRANSFER_SIMULATORS
    diagonal = [cell[f"LearnedF2-{s}", s] for s in sims]
    across = [cell[f"LearnedF2-{a}", s] for a in sims for s in sims if a != s]
    summary = _claim(f"Trained and tested in the same simulator, F2 succeeds {_mean_success(diagonal):.2f} on average; tested in another, "
                     f"{_mean_success(across):.2f}; the same simulator is better",
                     [_part("", paired_bootstrap(_averaged(diagonal, "the diagonal"), _averaged(across, "off the diagonal")),
                            "+.2f")])
    gaps = [line for target in sims for s in sims if s != target for line in _claim(
        f"In {target}, trained there beats trained in {s}", [_compare("gap", cell[f"LearnedF2-{target}", target],
                                                                    cell[f"LearnedF2-{s}", target])])]
    against = [line for target in sims for line in _claim(
        f"In {target}, each LearnedF2 beats RandProgress",
        [_compare(f"trained in {a}:", cell[f"LearnedF2-{a}", target], cell["RandProgress", target]) for a in sims])]
    return summary, gaps, against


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
    matrix = ["| policy (trained in) | " + " | ".join(sims) + " |", "|" + " --- |" * (len(sims) + 1),
              *[f"| {m} | " + " | ".join(f"{cell[m, s]['success_rate']:.2f}" for s in sims) + " |" for m in methods]]
    summary, gaps, against = transfer_claims(cell)
    lines = [
        "# Cross-simulator transfer of the learned best (F2, ±10 cm, 100 test environments each)",
        "", f"Skill: {_describe(task)} (`{' '.join(skill_args(simulator=''))}`).",
        "", f"Generated by `python run.py +experiment=transfer` in {wall:.0f} s.", "", *_steps_table(folders, reused),
        "", "Success rate, trained in (rows) and tested in (columns):", "", *matrix, "", VERDICTS, "", *summary,
        "", "Success, steps and distance to goal:", "", *table,
        "", "Gaps (success rate, in-simulator minus transferred, in the tested simulator's environments):", "", *gaps,
        "", "Against RandProgress in the same simulator:", "", *against, "",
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
        lines += _claim(f"LearnedF3 beats LearnedF2 at ±{u * 100:.0f} cm", [_compare("", f3, f2)])
        if goal := goals.get(round(u, 3)):
            lines += _claim(f"LearnedF3 reaches the goal {goal:.2f} at ±{u * 100:.0f} cm",
                            [_part("", bootstrap_mean(_sample(f3, "success")), ".2f", boundary=goal)])
    return lines


def write_image_report(folders: dict[str, Path], reused: dict[str, bool], wall: float, out: Path, task: Task) -> Path:
    """``out/images_report.md``: per simulator, the trainings and the sweep, F3 against F2."""
    lines = [
        "# The learned best on depth images (F3) beside F1 and F2",
        "", f"Skill: {_describe(task)} (`{' '.join(skill_args(simulator=''))}`).",
        "", f"Generated by `python run.py +experiment=images` in {wall:.0f} s. In each simulator that renders, one",
        "collection of train-split episodes at ±10 cm with the depth camera (`sensors=depth`); F1, F2 and F3 are",
        "trained on the same samples; every method then runs on the same 100 test environments per point.",
        "", *_steps_table(folders, reused), "", VERDICTS, "",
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
    "baselines": BASELINES,
}
