"""``+experiment=baselines``: what a researcher would pick instead of a learned ``best``, beside it,
on the same test environments at ±0 and ±10 cm: the oracle's ceiling, LearnedF2, LearnedF1 and
RandProgress (plan ensembles), and policies learnt end to end from the same experience: SAC and
PPO (``+experiment=rl_baseline``) and behaviour cloning (``+experiment=bc_baseline``); and how
LearnedF2 grows with its data (the steps of ``+experiment=data_efficiency``).

Steps: the paper's collection and F1/F2 trainings (the same steps as ``+experiment=paper``'s, so
their folders serve both), one sweep of the ensemble methods with those models, the RL sweep (its
``rl.timesteps`` the collection's timesteps: the skill's own experience budget), the BC sweep, and
the data-efficiency steps (:mod:`mpl.jobs.efficiency`) for ``paper.episodes``.
``paper.step_overrides.<step>`` adds overrides to one step only (e.g. a tiny ``rl.timesteps`` for
``rl``). The report has one table, each method against LearnedF2 at ±10 cm with its paired
interval, and the data-efficiency table and figure. :mod:`mpl.jobs.paper` registers this pipeline and holds the helpers its
steps are made with; they are imported where used, since that module imports this one.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from mpl.method.interfaces import Task
from mpl.records.stats import read_sample

#: The table's rows, in order: a ceiling first, then the method, then what one would use instead.
METHODS = ("Oracle (ceiling)", "LearnedF2", "LearnedF1", "RandProgress", "rl/sac", "rl/ppo", "BC")
UNCERTAINTIES = (0.0, 0.1)
SWEEPS = ("methods", "rl", "bc")


def baseline_steps(cfg: DictConfig, folders: dict[str, Path]) -> list:
    """Collect and train as the paper does, then the three sweeps."""
    from mpl.jobs.efficiency import efficiency_steps
    from mpl.jobs.paper import Step, _collect, _common, _train, skill_args

    def own(step: str) -> list[str]:
        return [*skill_args(), *_common(cfg), *(cfg.paper.step_overrides or {}).get(step, [])]

    pipeline = [_collect("collect", cfg), Step("bc", ["+experiment=bc_baseline", *own("bc")], multirun=True)]
    if "collect" in folders:
        pipeline += [_train(f"train_{f}", cfg, f, folders["collect"] / "dataset.npz") for f in ("f1", "f2")]
        budget = f"rl.timesteps={experience(folders['collect'])}"  # before own("rl"), whose overrides win
        pipeline.append(Step("rl", ["+experiment=rl_baseline", budget, *own("rl")], multirun=True))
    if "train_f1" in folders and "train_f2" in folders:
        models = [f"models.{f}={folders[f'train_{f}'] / 'model.pt'}" for f in ("f1", "f2")]
        pipeline.append(Step("methods", ["+experiment=baselines_eval", *models, *own("methods")], multirun=True))
    names = {step.name for step in pipeline}
    return pipeline + [step for step in efficiency_steps(cfg, folders) if step.name not in names]  # "collect" is shared


def experience(collection: Path) -> int:
    """The meta-policy's experience: the timesteps of the collection's episodes."""
    return int(read_sample(collection / "episodes.csv", "steps").values.sum())


def baseline_table(rows: list[dict]) -> list[str]:
    """Success ± std and distance to goal of each method at each uncertainty."""
    from mpl.jobs.paper import _find

    head = "| method | " + " | ".join(f"±{u * 100:.0f} cm: success / distance" for u in UNCERTAINTIES) + " |"
    lines = [head, "|" + " --- |" * (len(UNCERTAINTIES) + 1)]
    for method in METHODS:
        cells = [(r := _find(rows, method, u)) and f"{r['success_rate']:.2f} ± {r['success_std']:.2f} / "
                 f"{r['mean_distance_to_goal']:.3f}" or "-" for u in UNCERTAINTIES]
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    return lines


def baseline_claims(rows: list[dict]) -> list[str]:
    """LearnedF2 against each other row at ±10 cm, paired over the test environments."""
    from mpl.jobs.paper import _claim, _compare, _find

    learned = _find(rows, "LearnedF2", 0.1)
    return [line for method in METHODS if method != "LearnedF2" and learned and (other := _find(rows, method, 0.1))
            for line in _claim(f"LearnedF2 beats {method} at ±10 cm", [_compare("", learned, other)])]


def write_baseline_report(folders: dict[str, Path], reused: dict[str, bool], wall: float, out: Path, task: Task) -> Path:
    """``out/baselines_report.md``: the table, the comparisons, and the end-to-end policies' training."""
    from mpl.jobs.efficiency import efficiency_section, training_lines
    from mpl.jobs.paper import _describe, _rows, _steps_table, skill_args

    rows = [r for step in SWEEPS for r in _rows(folders[step])]
    trained = {r["method"]: r for r in rows if "train_wall_time" in r and abs(r["uncertainty"] - 0.1) < 1e-9}
    lines = [
        "# What one would use instead: the oracle, and policies learnt end to end",
        "", f"Skill: {_describe(task)} (`{' '.join(skill_args())}`).",
        "", f"Generated by `python run.py +experiment=baselines` in {wall:.0f} s. Every method runs on the same 100",
        "test environments per point. The oracle reads the true world (a ceiling, not a method); SAC and PPO train",
        "on the meta-policy's experience budget (the timesteps of its 1000 training episodes), BC on the",
        "(observation, action) pairs of that collection's successful episodes.",
        "", *_steps_table(folders, reused), "", *baseline_table(rows), "",
        "LearnedF2 against each (success at ±10 cm; verdicts from the paired bootstrap interval, see the README):", "",
        *baseline_claims(rows), "",
        "| policy learnt end to end | training timesteps | training episodes | training wall time (s) |",
        "| --- | --- | --- | --- |",
        *[f"| {m} | {r['train_timesteps']} | {r['train_episodes']} | {r['train_wall_time']:.0f} |" for m, r in trained.items()],
        "", "## Data efficiency (LearnedF2, ±10 cm)", "",
        *training_lines(folders),
        "", *efficiency_section(folders, out, task),
    ]
    path = out / "baselines_report.md"
    path.write_text("\n".join(lines))
    return path


BASELINES = (baseline_steps, write_baseline_report, {})
