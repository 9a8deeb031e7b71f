"""What every pipeline is made of: steps, each a ``run.py`` process, and a report written from their folders.

A :class:`Pipeline` declares its steps (a function of the config and of the folders of the steps
that have run, since later steps name the files earlier ones wrote), its report and the sweep
figures copied beside it; :data:`mpl.jobs.pipelines.PIPELINES` registers them by ``job.name``.
Every step runs the pipeline's skill (its ``task``, ``planner`` and ``simulator`` choices, e.g.
from ``skill=drawer_close``: :func:`skill_args`). Each runs as its own ``run.py`` process
(exactly the command a user would type) in a folder ``<paper.root>/<task>/<step>-<key>``, where
the key hashes the step's command line, the files it names, the config files and the code
(:func:`mpl.jobs.keys.step_key`); the report is copied beside the steps. A folder that holds a ``DONE`` marker is reused; one without it (an
interrupted step) is cleared and run again. Settings of every pipeline are under ``paper.*``.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable, Mapping
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from hydra import compose
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from mpl import PROJECT_ROOT
from mpl.core.checks import ConfigError
from mpl.core.options import group_options
from mpl.jobs import keys
from mpl.jobs.claims import uncertainties
from mpl.jobs.components import build_task
from mpl.jobs.evaluation import resolve_workers
from mpl.jobs.schema import report_bad_input
from mpl.method.interfaces import Task, UncertaintyAxis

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


#: A pipeline's steps, from its config and the folders of the steps run so far (by step name).
Steps = Callable[[DictConfig, dict[str, Path]], list[Step]]


@dataclass(frozen=True)
class Results:
    """What a report is written from: the steps' folders (and whether each was reused), the
    pipeline's wall time, the report's folder, the task and the pipeline's config."""

    folders: dict[str, Path]
    reused: dict[str, bool]
    wall: float
    out: Path
    task: Task
    cfg: DictConfig

    @property
    def axis(self) -> UncertaintyAxis:
        """The task's main uncertainty axis (the sweeps' ``task.uncertainty``), which the reports print values of."""
        return self.task.uncertainty_axes["uncertainty"]

    def compare_at(self, rows: list[dict]) -> float:
        """``paper.compare_at``: the uncertainty where single comparisons are made, one that the
        sweep of ``rows`` ran (a report with no comparison in it is an error, not a report)."""
        at, ran = float(self.cfg.paper.compare_at), uncertainties(rows)
        if not any(abs(u - at) < 1e-9 for u in ran):
            raise ConfigError(f"paper.compare_at={at:g} is no task.uncertainty the sweep it compares ran: "
                              f"{', '.join(f'{u:g}' for u in ran)}")
        return at


@dataclass(frozen=True)
class Pipeline:
    """``steps``, then ``write`` (the report's path); ``figures``: step -> the sweep figure in its
    folder, copied beside the report as ``<step>.png`` (or a function of the config that says it)."""

    steps: Steps
    write: Callable[[Results], Path]
    figures: Mapping[str, str] | Callable[[DictConfig], Mapping[str, str]] = field(default_factory=dict)


def chain(*parts: Steps) -> Steps:
    """The steps of each of ``parts`` in turn, a step named as an earlier one left out (the same step: "collect")."""
    def steps(cfg: DictConfig, folders: dict[str, Path]) -> list[Step]:
        out: dict[str, Step] = {}
        for part in parts:
            for step in part(cfg, folders):
                out.setdefault(step.name, step)
        return list(out.values())
    return steps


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


# -- the steps' command lines -------------------------------------------------------------

def skill_args(simulator: str | None = None) -> list[str]:
    """The skill this pipeline runs, for every step: the ``task`` and ``planner`` choices (what
    ``skill=NAME`` chose, or the user's own), ``simulator`` (the pipeline's choice unless given;
    "" for none), and the search path that found them (a skill from an outside package)."""
    hydra = HydraConfig.get()
    choices = hydra.runtime.choices
    simulator = choices["simulator"] if simulator is None else simulator
    return [f"task={choices['task']}", f"planner={choices['planner']}", *([f"simulator={simulator}"] if simulator else []),
            *search_path()]


def simulators(cfg: DictConfig, least: int = 1) -> list[str]:
    """``paper.simulators``, each checked against the ``simulator=`` options there are, and at least ``least`` of them."""
    options, chosen = group_options("simulator"), [str(s) for s in cfg.paper.simulators]
    if unknown := [s for s in chosen if s not in options]:
        raise ConfigError(f"paper.simulators: no simulator= option {', '.join(unknown)}; the options: {', '.join(options)}")
    if len(set(chosen)) < len(chosen):
        raise ConfigError(f"paper.simulators: each simulator= option once, got {chosen}")
    if len(chosen) < least:
        raise ConfigError(f"paper.simulators: {least} or more simulator= options, got {chosen}; the options: {', '.join(options)}")
    return chosen


def search_path() -> list[str]:
    """The pipeline's ``hydra.searchpath`` override, if any (where an outside package's options are found)."""
    return [o for o in HydraConfig.get().overrides.hydra if o.startswith("hydra.searchpath=")]


def common_args(cfg: DictConfig) -> list[str]:
    """Overrides every step gets: the run's seed, store and cache, and ``paper.overrides``."""
    return [f"seed={cfg.seed}", f"tracking.enabled={str(cfg.tracking.enabled).lower()}", f"tracking.uri={cfg.tracking.uri}",
            f"cache.dir={cfg.cache.dir}", *cfg.paper.overrides]


def collect_step(name: str, cfg: DictConfig, simulator: str | None = None, extra: tuple[str, ...] = ()) -> Step:
    """A collection of ``paper.collect_envs`` training episodes (``+experiment=collect``)."""
    return Step(name, ["+experiment=collect", *skill_args(simulator), *extra, f"eval.n_envs={cfg.paper.collect_envs}",
                       *common_args(cfg)])


def train_step(name: str, cfg: DictConfig, features: str, data: Path, extra: tuple[str, ...] = ()) -> Step:
    """A training of the learned best on ``features`` from the dataset ``data`` (``+experiment=train``)."""
    return Step(name, ["+experiment=train", *skill_args(simulator=""), f"features={features}", f"train.dataset={data}", *extra,
                       *common_args(cfg)], cores=1)


@dataclass(frozen=True)
class Method:
    """A ``method=`` option as its steps run it: its label (what tables name it by) and its feature set."""

    option: str
    label: str
    features: str


@functools.cache
def _method(option: str, search: tuple[str, ...]) -> Method:
    cfg = compose("config", overrides=[*search, f"method={option}"], return_hydra_config=True)
    if not cfg.get("label"):
        raise ConfigError(f"method={option} has no label, which the reports would name it by (label: ... in its file)")
    return Method(option, str(cfg.label), str(cfg.hydra.runtime.choices.features))


def method(cfg: DictConfig, key: str) -> Method:
    """The ``method=`` option that ``paper.<key>`` names, composed as a step would (with the
    pipeline's search path: an outside package's method too); one it cannot find or compose is a
    ConfigError naming the key and the choices."""
    return methods(cfg, key)[0]


def methods(cfg: DictConfig, key: str) -> list[Method]:
    """The ``method=`` options of ``paper.<key>`` (one, or a list), as :func:`method`."""
    from hydra.errors import HydraException

    options = cfg.paper[key]
    out = []
    for option in [options] if isinstance(options, str) else options:
        try:
            out.append(_method(str(option), tuple(search_path())))
        except (HydraException, ConfigError) as err:  # an option it cannot find, or one that does not compose
            message = " ".join(str(err).split()).split(" Config search path:")[0]
            raise ConfigError(f"paper.{key}: {message}") from None
    return out


# -- running a pipeline ---------------------------------------------------------------------

def with_own_overrides(step: Step, own: dict) -> Step:
    """``step`` with ``paper.step_overrides.<its name>`` (``own``) after its other overrides, so they win."""
    return dataclasses.replace(step, args=[*step.args, *own[step.name]]) if step.name in own else step


def check_step_names(own: dict, folders: dict[str, Path]) -> None:
    """Every step that ``paper.step_overrides`` (``own``) names is one the pipeline ran (``folders``)."""
    if unknown := sorted(set(own) - set(folders)):
        raise ConfigError(f"paper.step_overrides names no step of this pipeline: {', '.join(unknown)} "
                          f"(its steps: {', '.join(folders)}); the steps it ran are kept, the report is not written")


def run_pipeline(pipeline: Pipeline, cfg: DictConfig, out: Path) -> dict:
    """Run ``pipeline``'s steps as they become ready, then write its report to ``out`` and beside the steps."""
    folders: dict[str, Path] = {}
    reused: dict[str, bool] = {}
    report_bad_input(lambda _: pipeline.steps(cfg, folders), cfg)  # a method= option it cannot find: before any step
    root = Path(str(cfg.paper.root)) / HydraConfig.get().runtime.choices["task"]  # one folder per skill
    root.mkdir(parents=True, exist_ok=True)
    version = pipeline_key(cfg)
    start = time.perf_counter()
    cores = cfg.paper.cores or os.cpu_count() or 1  # null: this machine's
    workers = resolve_workers(cfg.eval.workers, int(cfg.eval.n_envs))  # an episode step's, by the rule it runs by
    own = dict(cfg.paper.step_overrides or {})
    while pending := [with_own_overrides(s, own) for s in pipeline.steps(cfg, folders) if s.name not in folders]:
        for step, (folder, was_reused) in zip(pending, run_steps(pending, root, version, cores, workers)):
            folders[step.name], reused[step.name] = folder, was_reused
    report_bad_input(lambda _: check_step_names(own, folders), cfg)  # its steps are known once it has run them all
    wall = time.perf_counter() - start
    figures = pipeline.figures(cfg) if callable(pipeline.figures) else pipeline.figures
    for sweep, name in figures.items():  # each sweep's figure, beside the report as <step>.png
        shutil.copy(folders[sweep] / name, out / f"{sweep}.png")
    results = Results(folders, reused, wall, out, build_task(cfg), cfg)
    report = report_bad_input(lambda _: pipeline.write(results), cfg)  # one that compares where no sweep ran
    for path in (report, *out.glob("*.png")):  # the sweeps' figures and any the report drew
        shutil.copy(path, root / path.name)
    print(f"\n[{cfg.job.name}] {len(folders)} steps in {wall:.0f} s; report: {report} (and {root / report.name})")
    return {"report": str(report), "wall_time": wall}


# -- the reports' common lines ----------------------------------------------------------------

def steps_table(results: Results) -> list[str]:
    return ["| step | folder | |", "| --- | --- | --- |",
            *[f"| {name} | `{folder}` | {'reused' if results.reused[name] else 'ran'} |"
              for name, folder in results.folders.items()]]


def describe(task: Task) -> str:
    """The first line of the task's docstring (its one-line description), or its class name."""
    doc = (type(task).__doc__ or "").strip()
    return doc.splitlines()[0].rstrip(".") if doc else type(task).__name__


def skill_line(task: Task, simulator: str | None = None) -> str:
    """``Skill: <what the task does> (`task=... planner=...`).``"""
    return f"Skill: {describe(task)} (`{' '.join(skill_args(simulator))}`)."


def summary(folder: Path) -> dict:
    """A step's ``summary.json``."""
    return json.loads((folder / "summary.json").read_text())


def uncertainty_of(folder: Path) -> float:
    """The task's main uncertainty (``task.uncertainty``) that a step (not a sweep) ran at, from its ``.hydra/config.yaml``."""
    return float(OmegaConf.load(folder / ".hydra" / "config.yaml").task.uncertainty)
