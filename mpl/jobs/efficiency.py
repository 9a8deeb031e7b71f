"""``+experiment=data_efficiency``: the learned ``best`` (F2) against the number of training episodes.

Steps: the paper's collection (the same step as ``+experiment=paper``'s, so one folder serves
both), F2 trained on the first N of its episodes for each N in ``paper.episodes`` and each K in
``paper.members`` (``train.episodes=N train.members=K``: one network, the paper's, or the average
of K; kept out of the model registry so that ``models:/mpl-best-f2/latest`` stays a model of all
the data), trained on the choices alone (the paper's samples) and, for ``true`` in ``paper.probes``,
on the collection's probes of the same episodes too (``train.probes=true``), each model run as
LearnedF2 (or LearnedF2 xK, +probes) at ±10 cm on the test environments
(``+experiment=data_efficiency_eval``), and RandProgress there as the reference without learning.
The report has a table and a figure of success (and steps, distance to goal) against episodes.
:mod:`mpl.jobs.paper` registers this pipeline and holds the helpers its steps are made with;
they are imported where used, since that module imports this one.
"""

from __future__ import annotations

import json
from itertools import product
from pathlib import Path

from omegaconf import DictConfig

from mpl.method.interfaces import Task
from mpl.records.plots import plot_against
from mpl.records.stats import Sample, bootstrap_mean, paired_bootstrap, read_sample

#: The goal: LearnedF2's success at ±10 cm reaches GOAL_SUCCESS with GOAL_EPISODES training episodes or fewer.
GOAL_SUCCESS, GOAL_EPISODES = 0.95, 250
FIGURE = "data_efficiency.png"
BASELINE = "eval_rand_progress"


def _size(n: int, members: int, probes: bool) -> str:
    return f"{n}ep" + (f"_x{members}" if members > 1 else "") + ("_probes" if probes else "")


def train_step(n: int, members: int, probes: bool) -> str:
    return f"train_f2_{_size(n, members, probes)}"


def eval_step(n: int, members: int, probes: bool) -> str:
    return f"eval_f2_{_size(n, members, probes)}"


def method_name(members: int, probes: bool) -> str:
    """LearnedF2; LearnedF2 x5 for the average of 5 networks; "+probes" where trained on the probes too."""
    return "LearnedF2" + (f" x{members}" if members > 1 else "") + (" +probes" if probes else "")


def efficiency_steps(cfg: DictConfig, folders: dict[str, Path]) -> list:
    """Collect (the paper's step), train on each size once that exists, evaluate each model once trained."""
    from mpl.jobs.paper import Step, _collect, _common, _train, skill_args

    evaluate = ["+experiment=data_efficiency_eval", *skill_args(), *_common(cfg)]
    pipeline = [_collect("collect", cfg), Step(BASELINE, ["method=rand_progress", *evaluate])]
    for probes, members, n in product(cfg.paper.probes, cfg.paper.members, cfg.paper.episodes):
        train = train_step(n, members, probes)
        if "collect" in folders:
            pipeline.append(_train(train, cfg, "f2", folders["collect"] / "dataset.npz",
                                   (f"train.episodes={n}", f"train.members={members}",
                                    f"train.probes={str(probes).lower()}", "train.register=false")))
        if train in folders:
            label = method_name(members, probes).replace(" +", "-").replace(" ", "-")
            pipeline.append(Step(eval_step(n, members, probes), [
                "method=learned_f2", f"label={label}-{n}ep", f"models.f2={folders[train] / 'model.pt'}", *evaluate]))
    return pipeline


def _summary(folder: Path) -> dict:
    return json.loads((folder / "summary.json").read_text())


def efficiency_rows(folders: dict[str, Path]) -> list[dict]:
    """One row per model (training-set size and members), in the pipeline's order: the evaluation's
    summary (as method LearnedF2, LearnedF2 xK, +probes), with ``episodes``, ``members``, the
    training's summary under ``train`` and the path of the evaluation's ``episodes.csv`` (``csv``)."""
    rows = []
    for name, folder in folders.items():
        if name.startswith("eval_f2_"):  # its model's folder is train_f2_...
            train, evaluation = _summary(folders["train" + name.removeprefix("eval")]), _summary(folder)
            rows.append({**evaluation, "method": method_name(train["members"], train["probes"]),
                         "episodes": train["n_episodes"], "members": train["members"], "train": train,
                         "csv": str(folder / "episodes.csv")})
    return rows


def goal_line(rows: list[dict]) -> str:
    """Whether some size of at most GOAL_EPISODES episodes reached GOAL_SUCCESS, and which."""
    small = [r for r in rows if r["episodes"] <= GOAL_EPISODES]
    reached = [r for r in small if r["success_rate"] >= GOAL_SUCCESS]
    goal = f"LearnedF2 at {GOAL_SUCCESS:.2f} or more at ±10 cm with {GOAL_EPISODES} training episodes or fewer"
    if reached:
        return (f"- {goal}: **met** by the mean ({reached[0]['success_rate']:.2f}, {reached[0]['method']} with "
                f"{reached[0]['episodes']} episodes; the claims below give each such mean's interval).")
    if not small:
        return f"- {goal}: not measured (no size of {GOAL_EPISODES} episodes or fewer)."
    top = max(small, key=lambda r: r["success_rate"])
    return f"- {goal}: **not met** (at most {top['success_rate']:.2f}, {top['method']} with {top['episodes']} episodes)."


def efficiency_claims(rows: list[dict]) -> list[str]:
    """Each model of GOAL_EPISODES episodes against the goal, and each +probes model against the
    same model without probes, with paired bootstrap intervals over the test environments."""
    from mpl.jobs.paper import _claim, _part

    def success(r: dict) -> Sample:
        return read_sample(Path(r["csv"]), "success", r["method"])

    lines = []
    for r in rows:
        if r["episodes"] == GOAL_EPISODES:
            lines += _claim(f"{r['method']} with {GOAL_EPISODES} episodes reaches {GOAL_SUCCESS:.2f} at ±10 cm",
                            [_part("", bootstrap_mean(success(r)), ".2f", boundary=GOAL_SUCCESS)])
    for r in rows:
        plain = [p for p in rows if (p["episodes"], p["members"], p["train"]["probes"]) == (r["episodes"], r["members"], False)]
        if r["train"]["probes"] and plain:
            lines += _claim(f"{r['method']} beats {plain[0]['method']} with {r['episodes']} episodes",
                            [_part(f"{plain[0]['success_rate']:.2f} -> {r['success_rate']:.2f}, ",
                                   paired_bootstrap(success(r), success(plain[0])), "+.2f")])
    return lines


def _row(cells: tuple[str, ...], r: dict) -> str:
    return (f"| {' | '.join(cells)} | {r['success_rate']:.2f} ± {r['success_std']:.2f} | "
            f"{r['mean_steps']:.1f} ± {r['std_steps']:.1f} | {r['mean_distance_to_goal']:.3f} ± {r['std_distance_to_goal']:.3f} |")


def efficiency_table(rows: list[dict], baseline: dict, unit: str) -> list[str]:
    """A row per model; the validation MSE of an average is its members' mean (each on its own split)."""
    def cells(r: dict) -> tuple[str, ...]:
        t = r["train"]
        return (r["method"], str(r["episodes"]), f"{t['n_train'] + t['n_val']} ({t['n_train']} / {t['n_val']})",
                f"{t['best_val_loss']:.4f} ({t['baseline_val_loss']:.4f})")

    return [
        f"| model | training episodes | samples (train / val) | validation MSE (predicting the mean) | success | steps | "
        f"distance to goal ({unit}) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
        _row(("RandProgress (no learning)", "0", "-", "-"), baseline),
        *[_row(cells(r), r) for r in rows],
    ]


def efficiency_section(folders: dict[str, Path], out: Path, task: Task) -> list[str]:
    """The table, the figure (drawn to ``out/data_efficiency.png``), the goal and the claims, as report lines."""
    from mpl.jobs.paper import VERDICTS

    rows, baseline = efficiency_rows(folders), {**_summary(folders[BASELINE]), "method": "RandProgress"}
    plot_against(rows, "episodes", out / FIGURE, "training episodes", task.progress.unit,
                 f"the learned best (F2) at ±10 cm against training episodes ({rows[0]['n_episodes']} test environments)",
                 log_x=True, baselines=[baseline])
    return [*efficiency_table(rows, baseline, task.progress.unit),
            "", "(mean ± standard deviation over the test environments; the figure's error bars are 0.25 of it)",
            "", f"![data efficiency]({FIGURE})", "", "Against the goal:", "", goal_line(rows), "",
            VERDICTS, "", *efficiency_claims(rows), ""]


def write_efficiency_report(folders: dict[str, Path], reused: dict[str, bool], wall: float, out: Path, task: Task) -> Path:
    """``out/data_efficiency_report.md`` and its figure ``out/data_efficiency.png``."""
    from mpl.jobs.paper import _describe, _steps_table, skill_args

    lines = [
        "# Data efficiency of the learned best (F2, ±10 cm)",
        "", f"Skill: {_describe(task)} (`{' '.join(skill_args())}`).",
        "", f"Generated by `python run.py +experiment=data_efficiency` in {wall:.0f} s (steps reused from earlier runs "
        "take no time).",
        *training_lines(folders),
        "", *_steps_table(folders, reused),
        "", *efficiency_section(folders, out, task),
    ]
    path = out / "data_efficiency_report.md"
    path.write_text("\n".join(lines))
    return path


def training_lines(folders: dict[str, Path]) -> list[str]:
    """What the sizes are subsets of, and how each model is trained (the share of episodes its
    training held out, ``train.val_fraction``) and tested."""
    collect, n_test = _summary(folders["collect"]), _summary(folders[BASELINE])["n_episodes"]
    shares = " or ".join(f"{share:.0%}" for share in sorted({r["train"]["val_fraction"] for r in efficiency_rows(folders)}))
    return [
        f"Training data: the first N of the {collect['n_episodes']} train-split episodes at ±10 cm that `+experiment=paper`",
        f"collects ({collect['n_choices']} choices of a plan in all, the paper's samples), whole episodes only",
        f"(`train.episodes=N`); {shares} of each subset's episodes are held out for validation and early stopping "
        "(`train.val_fraction`), so each",
        "validation MSE is on the choices of its own subset. A model marked +probes trains on the probes of its training",
        f"episodes too ({collect['n_samples'] - collect['n_choices']} in all, `train.probes=true`): the states a running plan "
        f"passed every `collect.probe_every` = {collect['probe_every']} timesteps, each labelled with the progress the plan "
        "went on to make. Every model",
        f"then runs as LearnedF2 on the same {n_test} test environments at ±10 cm, as does RandProgress. LearnedF2 xK",
        "is the average of K networks, network k trained from seed `seed + k` on its own split (`train.members=K`): a",
        "small training set gives networks that choose differently from seed to seed, which an average may smooth.",
    ]


#: What :data:`mpl.jobs.paper.PIPELINES` holds for ``job=data_efficiency``: steps, report, sweep figures (none).
EFFICIENCY = (efficiency_steps, write_efficiency_report, dict[str, str]())
