"""``+experiment=data_efficiency``: the learned ``best`` (``paper.method``, LearnedF2) against the number of training episodes.

Steps: the paper's collection (the same step as ``+experiment=paper``'s, so one folder serves
both), the method's features (F2) trained on the first N of its episodes for each N in
``paper.episodes`` and each K in ``paper.members`` (``train.episodes=N train.members=K``: one
network, the paper's, or the average of K; kept out of the model registry so that
``models:/mpl-best-f2/latest`` stays a model of all the data), trained on the choices alone (the
paper's samples) and, for ``true`` in ``paper.probes``, on the collection's probes of the same
episodes too (``train.probes=true``), each model run as the method (LearnedF2, LearnedF2 xK,
+probes) at ±10 cm on the test environments (``+experiment=data_efficiency_eval``), and
``paper.baseline`` (RandProgress) there as the reference without learning. The report has a
table and a figure of success (and steps, distance to goal) against episodes; :func:`appendix`
is the same section in another pipeline's report (``+experiment=baselines``).
"""

from __future__ import annotations

from itertools import product
from pathlib import Path

from omegaconf import DictConfig

from mpl.jobs.claims import VERDICTS, claim, part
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
    summary,
    train_step,
    uncertainty_of,
)
from mpl.method.interfaces import UncertaintyAxis
from mpl.records.plots import plot_against
from mpl.records.stats import Sample, bootstrap_mean, paired_bootstrap, read_sample

#: The goal: the method's success reaches GOAL_SUCCESS with GOAL_EPISODES training episodes or fewer.
GOAL_SUCCESS, GOAL_EPISODES = 0.95, 250
FIGURE = "data_efficiency.png"


def _size(n: int, members: int, probes: bool) -> str:
    return f"{n}ep" + (f"_x{members}" if members > 1 else "") + ("_probes" if probes else "")


def train_name(learned: Method, n: int, members: int, probes: bool) -> str:
    return f"train_{learned.features}_{_size(n, members, probes)}"


def eval_name(learned: Method, n: int, members: int, probes: bool) -> str:
    return f"eval_{learned.features}_{_size(n, members, probes)}"


def baseline_name(baseline: Method) -> str:
    return f"eval_{baseline.option}"


def method_name(learned: Method, members: int, probes: bool) -> str:
    """LearnedF2; LearnedF2 x5 for the average of 5 networks; "+probes" where trained on the probes too."""
    return learned.label + (f" x{members}" if members > 1 else "") + (" +probes" if probes else "")


def efficiency_steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
    """Collect (the paper's step), train on each size once that exists, evaluate each model once trained."""
    learned, baseline = method(cfg, "method"), method(cfg, "baseline")
    evaluate = ["+experiment=data_efficiency_eval", *skill_args(), *common_args(cfg)]
    pipeline = [collect_step("collect", cfg), Step(baseline_name(baseline), [f"method={baseline.option}", *evaluate])]
    for probes, members, n in product(cfg.paper.probes, cfg.paper.members, cfg.paper.episodes):
        train = train_name(learned, n, members, probes)
        if "collect" in folders:
            pipeline.append(train_step(train, cfg, learned.features, folders["collect"] / "dataset.npz",
                                       (f"train.episodes={n}", f"train.members={members}",
                                        f"train.probes={str(probes).lower()}", "train.register=false")))
        if train in folders:
            label = method_name(learned, members, probes).replace(" +", "-").replace(" ", "-")
            pipeline.append(Step(eval_name(learned, n, members, probes), [
                f"method={learned.option}", f"label={label}-{n}ep", f"models.{learned.features}={folders[train] / 'model.pt'}",
                *evaluate]))
    return pipeline


def efficiency_rows(folders: dict[str, Path], learned: Method) -> list[dict]:
    """One row per model (training-set size and members), in the pipeline's order: the evaluation's
    summary (as method LearnedF2, LearnedF2 xK, +probes), with ``episodes``, ``members``, the
    training's summary under ``train`` and the path of the evaluation's ``episodes.csv`` (``csv``)."""
    rows = []
    for name, folder in folders.items():
        if name.startswith(f"eval_{learned.features}_"):  # its model's folder is train_<features>_...
            train, evaluation = summary(folders["train" + name.removeprefix("eval")]), summary(folder)
            rows.append({**evaluation, "method": method_name(learned, train["members"], train["probes"]),
                         "episodes": train["n_episodes"], "members": train["members"], "train": train,
                         "csv": str(folder / "episodes.csv")})
    return rows


def goal_line(rows: list[dict], learned: Method, at: str) -> str:
    """Whether some size of at most GOAL_EPISODES episodes reached GOAL_SUCCESS, and which."""
    small = [r for r in rows if r["episodes"] <= GOAL_EPISODES]
    reached = [r for r in small if r["success_rate"] >= GOAL_SUCCESS]
    goal = f"{learned.label} at {GOAL_SUCCESS:.2f} or more at {at} with {GOAL_EPISODES} training episodes or fewer"
    if reached:
        return (f"- {goal}: **met** by the mean ({reached[0]['success_rate']:.2f}, {reached[0]['method']} with "
                f"{reached[0]['episodes']} episodes; the claims below give each such mean's interval).")
    if not small:
        return f"- {goal}: not measured (no size of {GOAL_EPISODES} episodes or fewer)."
    top = max(small, key=lambda r: r["success_rate"])
    return f"- {goal}: **not met** (at most {top['success_rate']:.2f}, {top['method']} with {top['episodes']} episodes)."


def efficiency_claims(rows: list[dict], at: str) -> list[str]:
    """Each model of GOAL_EPISODES episodes against the goal, and each +probes model against the
    same model without probes, with paired bootstrap intervals over the test environments."""
    def success(r: dict) -> Sample:
        return read_sample(Path(r["csv"]), "success", r["method"])

    lines = []
    for r in rows:
        if r["episodes"] == GOAL_EPISODES:
            lines += claim(f"{r['method']} with {GOAL_EPISODES} episodes reaches {GOAL_SUCCESS:.2f} at {at}",
                           [part("", bootstrap_mean(success(r)), ".2f", boundary=GOAL_SUCCESS)])
    for r in rows:
        plain = [p for p in rows if (p["episodes"], p["members"], p["train"]["probes"]) == (r["episodes"], r["members"], False)]
        if r["train"]["probes"] and plain:
            lines += claim(f"{r['method']} beats {plain[0]['method']} with {r['episodes']} episodes",
                           [part(f"{plain[0]['success_rate']:.2f} -> {r['success_rate']:.2f}, ",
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
        _row((f"{baseline['method']} (no learning)", "0", "-", "-"), baseline),
        *[_row(cells(r), r) for r in rows],
    ]


class Efficiency:
    """The pieces of the report: the method and the baseline (``paper.method``, ``paper.baseline``),
    their steps' folders, and where they ran (the evaluations' uncertainty, in the task's unit)."""

    def __init__(self, results: Results) -> None:
        self.results, self.folders = results, results.folders
        self.learned, self.baseline = method(results.cfg, "method"), method(results.cfg, "baseline")
        self.rows = efficiency_rows(self.folders, self.learned)
        self.reference = {**summary(self.folders[baseline_name(self.baseline)]), "method": self.baseline.label}
        self.at = results.axis.format(self.reference["uncertainty"])

    @property
    def title(self) -> str:
        return f"{self.learned.features.upper()}, {self.at}"

    def section(self) -> list[str]:
        """The table, the figure (drawn to ``out/data_efficiency.png``), the goal and the claims, as report lines."""
        rows, task = self.rows, self.results.task
        plot_against(rows, "episodes", self.results.out / FIGURE, "training episodes", task.progress.unit,
                     f"the learned best ({self.learned.features.upper()}) at {self.at} against training episodes "
                     f"({rows[0]['n_episodes']} test environments)", log_x=True, baselines=[self.reference])
        return [*efficiency_table(rows, self.reference, task.progress.unit),
                "", "(mean ± standard deviation over the test environments; the figure's error bars are 0.25 of it)",
                "", f"![data efficiency]({FIGURE})", "", "Against the goal:", "", goal_line(rows, self.learned, self.at), "",
                VERDICTS, "", *efficiency_claims(rows, self.at), ""]

    def training_lines(self) -> list[str]:
        return training_lines(self.folders, self.learned, self.baseline, self.results.axis)


def training_lines(folders: dict[str, Path], learned: Method, baseline: Method, axis: UncertaintyAxis) -> list[str]:
    """What the sizes are subsets of, and how each model is trained (the share of episodes its
    training held out, ``train.val_fraction``) and tested."""
    collect, test = summary(folders["collect"]), summary(folders[baseline_name(baseline)])
    shares = " or ".join(f"{share:.0%}" for share in sorted({r["train"]["val_fraction"] for r in efficiency_rows(folders, learned)}))
    return [
        f"Training data: the first N of the {collect['n_episodes']} train-split episodes at "
        f"{axis.format(uncertainty_of(folders['collect']))} that `+experiment=paper`",
        f"collects ({collect['n_choices']} choices of a plan in all, the paper's samples), whole episodes only",
        f"(`train.episodes=N`); {shares} of each subset's episodes are held out for validation and early stopping "
        "(`train.val_fraction`), so each",
        "validation MSE is on the choices of its own subset. A model marked +probes trains on the probes of its training",
        f"episodes too ({collect['n_samples'] - collect['n_choices']} in all, `train.probes=true`): the states a running plan "
        f"passed every `collect.probe_every` = {collect['probe_every']} timesteps, each labelled with the progress the plan "
        "went on to make. Every model",
        f"then runs as {learned.label} on the same {test['n_episodes']} test environments at {axis.format(test['uncertainty'])}, "
        f"as does {baseline.label}. {learned.label} xK",
        "is the average of K networks, network k trained from seed `seed + k` on its own split (`train.members=K`): a",
        "small training set gives networks that choose differently from seed to seed, which an average may smooth.",
    ]


def write_efficiency_report(results: Results) -> Path:
    """``out/data_efficiency_report.md`` and its figure ``out/data_efficiency.png``."""
    report = Efficiency(results)
    lines = [
        f"# Data efficiency of the learned best ({report.title})",
        "", skill_line(results.task),
        "", f"Generated by `python run.py +experiment=data_efficiency` in {results.wall:.0f} s (steps reused from earlier runs "
        "take no time).",
        *report.training_lines(),
        "", *steps_table(results),
        "", *report.section(),
    ]
    path = results.out / "data_efficiency_report.md"
    path.write_text("\n".join(lines))
    return path


def appendix(results: Results) -> list[str]:
    """This pipeline's section in another's report (whose steps include these)."""
    report = Efficiency(results)
    return [f"## Data efficiency ({report.learned.label}, {report.at})", "", *report.training_lines(), "", *report.section()]


EFFICIENCY = Pipeline(efficiency_steps, write_efficiency_report)
