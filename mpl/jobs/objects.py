"""``+experiment=objects``: the method on every object of ``paper.objects`` in every simulator of ``paper.simulators``.

For each ``object=`` option (its own skill preset chooses task and planner) and, as the reference,
the project's generated object of each skill those options use (``skill=NAME`` alone), in each
simulator: the true-pose single plan on the test environments (``+experiment=single_plan
task.uncertainty=0``, plans made fresh, so that its episodes' wall time includes planning one plan),
the ablation sweep at ``paper.objects_at``, a collection of ``paper.collect_envs`` training
episodes there, ``paper.method``'s features (F2) trained on it, and that model run as the method
(LearnedF2) there. The report has a table per simulator, the method against ``paper.baseline``
(RandProgress: the ablation's ensemble with the progress rule and random selection, on the same
environments) with its paired-bootstrap interval, each row's episode time against its
skill's generated object's, and a figure of the success rates.
"""

from __future__ import annotations

import csv
import functools
import statistics
from pathlib import Path

from hydra import compose
from omegaconf import DictConfig

from mpl.core.checks import ConfigError
from mpl.core.options import group_options
from mpl.jobs.claims import VERDICTS, part, sample, sweep_rows
from mpl.jobs.steps import Method, Pipeline, Results, Step, common_args, method, search_path, simulators, steps_table, summary
from mpl.records.plots import pyplot, save_figure
from mpl.records.stats import paired_bootstrap

FIGURE = "objects.png"
#: The ablation's arms, by their labels' first two parts (ensemble size / switching), as the table heads them.
ARMS = {"single/fixed": "single, fixed", "single/progress": "single, progress", "multi/fixed": "10, fixed",
        "multi/progress": "10, progress"}


@functools.cache
def _skill(option: str, search: tuple[str, ...]) -> str:
    cfg = compose("config", overrides=[*search, f"object={option}"], return_hydra_config=True)
    skill = cfg.hydra.runtime.choices.get("skill")
    if not skill:
        raise ConfigError(f"paper.objects: object={option} chooses no skill= preset (defaults: - override /skill: NAME in its file)")
    return str(skill)


def rows(cfg: DictConfig) -> list[tuple[str, str, list[str]]]:
    """The table's rows as (name, skill, the overrides that choose them): every generated object
    of a skill first (the reference of that skill's rows), then each of ``paper.objects`` (null: every
    ``object=`` option), each checked against the options there are."""
    options = group_options("object")
    chosen = options if cfg.paper.objects is None else [str(o) for o in cfg.paper.objects]
    if unknown := [o for o in chosen if o not in options]:
        raise ConfigError(f"paper.objects: no object= option {', '.join(unknown)}; the options: {', '.join(options)}")
    skills = {o: _skill(o, tuple(search_path())) for o in chosen}
    generated = [(f"generated_{s}", s, [f"skill={s}"]) for s in dict.fromkeys(skills.values())]
    return generated + [(o, skills[o], [f"object={o}"]) for o in chosen]


def row_steps(cfg: DictConfig, folders: dict[str, Path], name: str, choose: list[str], sim: str) -> list[Step]:
    """One row's steps in ``sim``, each once the files it names exist."""
    learned = method(cfg, "method")
    args = [*choose, f"simulator={sim}", *search_path()]
    at = f"task.uncertainty={cfg.paper.objects_at}"
    tag = f"{name}_{sim}"
    steps = [Step(f"single_{tag}", ["+experiment=single_plan", "task.uncertainty=0", "cache.plans=false", *args, *common_args(cfg)]),
             Step(f"ablation_{tag}", ["+experiment=ablation", at, *args, *common_args(cfg)], multirun=True),
             Step(f"collect_{tag}", ["+experiment=collect", at, f"eval.n_envs={cfg.paper.collect_envs}", *args, *common_args(cfg)])]
    if f"collect_{tag}" in folders:
        steps.append(Step(f"train_{tag}", ["+experiment=train", *choose, *search_path(), f"features={learned.features}",
                                           f"train.dataset={folders[f'collect_{tag}'] / 'dataset.npz'}", "train.register=false",
                                           *common_args(cfg)], cores=1))
    if f"train_{tag}" in folders:
        steps.append(Step(f"learned_{tag}", [f"method={learned.option}", at, "eval.n_envs=100", "record.episodes=[]",
                                             f"models.{learned.features}={folders[f'train_{tag}'] / 'model.pt'}",
                                             *args, *common_args(cfg)]))
    return steps


def objects_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    return [step for name, _, choose in rows(cfg) for sim in simulators(cfg)
            for step in row_steps(cfg, folders, name, choose, sim)]


def _row(folder: Path, label: str) -> dict:
    """A single run's summary as a sweep's row: its ``episodes.csv``, named ``label``."""
    return summary(folder) | {"method": label, "episodes": str(folder / "episodes.csv")}


def episode_time(folder: Path) -> float:
    """The mean wall time of a run's episodes (s)."""
    with (folder / "episodes.csv").open(newline="") as f:
        return statistics.fmean(float(r["wall_time"]) for r in csv.DictReader(f))


@functools.cache
def _cells(folders: tuple[tuple[str, Path], ...], name: str, sim: str, learned: Method) -> dict:
    """One row's numbers in ``sim``: success of each arm, the method's row and RandProgress's, the episode time."""
    get = dict(folders)
    tag = f"{name}_{sim}"
    arms = {r["method"].rsplit("/", 1)[0]: r for r in sweep_rows(get[f"ablation_{tag}"])}
    return {"true": summary(get[f"single_{tag}"])["success_rate"], "arms": arms,
            "learned": _row(get[f"learned_{tag}"], learned.label), "time": episode_time(get[f"single_{tag}"])}


def simulator_table(results: Results, table_rows: list[tuple[str, str, list[str]]], sim: str, learned: Method) -> list[str]:
    """The rows in ``sim``: true pose, the ablation's arms and the method at ``paper.objects_at``, the method
    against RandProgress, and the true-pose episode time (s, and against its skill's generated object)."""
    folders = tuple(results.folders.items())
    head = ["object", "skill", "true pose", *ARMS.values(), learned.label, f"{learned.label} - 10, progress",
            "episode time (s)", "episode time (x generated)"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for name, skill, _ in table_rows:
        c, ref = _cells(folders, name, sim, learned), _cells(folders, f"generated_{skill}", sim, learned)
        versus = part("", paired_bootstrap(sample(c["learned"], "success"), sample(c["arms"]["multi/progress"], "success")), "+.2f")
        lines.append(f"| {name} | {skill} | {c['true']:.2f} | " + " | ".join(
            f"{c['arms'][a]['success_rate']:.2f}" for a in ARMS) + f" | {c['learned']['success_rate']:.2f} | "
            f"{versus.text}: {versus.verdict} | {c['time']:.3f} | x{c['time'] / ref['time']:.2f} |")
    return lines


def plot_objects(results: Results, table_rows: list[tuple[str, str, list[str]]], learned: Method) -> Path:
    """Success of the true-pose plan, the single plan, RandProgress and the method, per row, one panel per simulator."""
    sims = list(results.cfg.paper.simulators)
    folders = tuple(results.folders.items())
    bars = {"true pose": lambda c: c["true"], "single, fixed": lambda c: c["arms"]["single/fixed"]["success_rate"],
            "10, progress": lambda c: c["arms"]["multi/progress"]["success_rate"],
            learned.label: lambda c: c["learned"]["success_rate"]}
    plt = pyplot()
    fig, axes = plt.subplots(len(sims), 1, figsize=(2 + 0.9 * len(table_rows), 2.8 * len(sims)), squeeze=False)
    x = range(len(table_rows))
    for ax, sim in zip(axes[:, 0], sims):
        cells = [_cells(folders, name, sim, learned) for name, _, _ in table_rows]
        for i, (label, value) in enumerate(bars.items()):
            ax.bar([j + (i - 1.5) * 0.2 for j in x], [value(c) for c in cells], width=0.2, label=label)
        ax.set_xticks(list(x), [name for name, _, _ in table_rows], rotation=30, ha="right", fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_title(f"Success rate in {sim}")
        ax.grid(axis="y", alpha=0.3)
    axes[0, 0].legend(fontsize=8, ncol=len(bars))
    return save_figure(fig, results.out / FIGURE)


def write_objects_report(results: Results) -> Path:
    """``out/objects_report.md``: a table per simulator and the figure."""
    cfg, learned = results.cfg, method(results.cfg, "method")
    table_rows = rows(cfg)
    at = results.axis.format(float(cfg.paper.objects_at))
    lines = [f"# The method on each object ({at}, 100 test environments per point)", "",
             f"Generated by `python run.py +experiment=objects` in {results.wall:.0f} s. Rows `generated_<skill>` are the "
             f"project's generated objects of that skill, the reference of the episode time; the others `object=` options.",
             f"Columns: the true-pose single plan; the ablation's arms at {at} (plans, switching; random selection); "
             f"{learned.label} trained on {cfg.paper.collect_envs} training episodes of that object and simulator at {at}, "
             f"and its difference from the ensemble with the progress rule (RandProgress) on the same environments; the "
             f"mean wall time of a true-pose episode (one plan made fresh, then executed), and its ratio to the generated "
             f"object's of the same skill in the same simulator.", "", VERDICTS, "", f"![objects]({FIGURE})", ""]
    for sim in cfg.paper.simulators:
        lines += [f"## {sim}", "", *simulator_table(results, table_rows, sim, learned), ""]
    plot_objects(results, table_rows, learned)
    lines += ["## Steps", "", *steps_table(results), ""]
    path = results.out / "objects_report.md"
    path.write_text("\n".join(lines))
    return path


OBJECTS = Pipeline(objects_steps, write_objects_report)
