"""The site's results pages, generated from real runs, never typed.

Each named result is a command and the file it writes: a pipeline's report (with its figures), a
sweep's ``sweep_table.txt``, or a benchmark's output. This script writes ``docs/results/<name>.md``
(or, for a benchmark, its section of ``docs/benchmarks.md``) embedding that file, with the command
on the page, and ``docs/results/index.md``, which lists every name and how to generate it.

    .venv/bin/python docs/gen_results.py                 # pages for every result whose output exists
    .venv/bin/python docs/gen_results.py --run NAME ...  # run the commands first, then write their pages
    .venv/bin/python docs/gen_results.py --list          # the names, their commands and outputs

Pipelines reuse their finished steps, so ``--run`` of a result that has run before only redoes what
changed. What depends on the machine is left out of the pages: the run's wall time, training
times, and the absolute path of the project (step folders are shown relative to it). A page the
nav of ``mkdocs.yml`` does not list is named at the end, to be added there.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
PAGES = DOCS / "results"
BENCHMARKS_PAGE = DOCS / "benchmarks.md"
#: Where sweeps and benchmarks of this script write (pipelines write under outputs/paper/).
OUT = "outputs/docs"


@dataclass(frozen=True)
class Result:
    """A command (``run.py`` arguments, or a script and its arguments) and the file it writes."""

    title: str
    args: tuple[str, ...]
    output: str  # relative to the project
    kind: str = "report"  # report (Markdown with figures) | table (text) | benchmark (stdout, into benchmarks.md)
    script: str = "run.py"

    @property
    def command(self) -> str:
        return shlex.join([".venv/bin/python", self.script, *self.args])


#: The depth camera framing the drawer-opening cabinet (the default frames the cabinet door).
DRAWER_CAMERA = '["sensors.position=[0.3,0.75,1.2]","sensors.look_at=[0.55,0.0,0.35]"]'


def _sweep(title: str, name: str, *args: str) -> Result:
    return Result(title, ("-m", *args, f"hydra.sweep.dir={OUT}/{name}"), f"{OUT}/{name}/sweep_table.txt", "table")


def _bench(title: str, name: str, script: str, *args: str) -> Result:
    return Result(title, args, f"{OUT}/{name}.txt", "benchmark", script)


#: The zoo's options of the closing skills (the per-object table of docs/objects/zoo.md).
ZOO_CLOSING = ("robosuite_door", "robosuite_door_lock", "metaworld_drawer", "kitchen_left_door", "kitchen_right_door",
               "kitchen_microwave", "kitchen_slide_cabinet", "libero_wooden_cabinet", "libero_short_cabinet")

RESULTS: dict[str, Result] = {
    "paper-door-close": Result("Paper, closing a door", ("+experiment=paper",), "outputs/paper/cabinet_door/report.md"),
    "paper-drawer-close": Result("Paper, closing a drawer", ("+experiment=paper", "skill=drawer_close"),
                                 "outputs/paper/drawer_close/report.md"),
    "paper-door-open": Result("Paper, opening a door", ("+experiment=paper", "skill=door_open"),
                              "outputs/paper/door_open/report.md"),
    "paper-drawer-open": Result("Paper, opening a drawer by its handle (the oracle ceiling only)",
                                ("+experiment=paper", "skill=drawer_open", "paper.ceilings=[oracle]", "tracking.enabled=false"),
                                "outputs/paper/drawer_open/report.md"),
    "paper-door-open-grasp": Result("Paper, opening a door by its handle (the oracle ceiling only)",
                                    ("+experiment=paper", "skill=door_open_grasp", "paper.ceilings=[oracle]",
                                     "tracking.enabled=false"),
                                    "outputs/paper/door_open_grasp/report.md"),
    "modes-door-open": Result("Contact modes, opening a door: grasp and hook (300 training episodes per mix)",
                              ("+experiment=modes", "skill=door_open_modes", "paper.collect_envs=300", "tracking.enabled=false"),
                              "outputs/paper/door_open_grasp/modes_report.md"),
    "modes-drawer-close": Result("Contact modes, closing a drawer: front and handle (300 training episodes per mix)",
                                 ("+experiment=modes", "skill=drawer_close_modes", "paper.collect_envs=300",
                                  "tracking.enabled=false"),
                                 "outputs/paper/drawer_close_handle/modes_report.md"),
    **{f"baselines-{skill.replace('_', '-')}": Result(
        f"Baselines, opening a {what} by its handle (300 training episodes, PPO, BC)",
        ("+experiment=baselines", f"skill={skill}", "paper.collect_envs=300", "paper.episodes=[300]",
         "paper.members=[1]", "paper.probes=[false]", '+paper.step_overrides.rl=["rl.algorithm=ppo"]',
         '+paper.step_overrides.bc=["bc.episodes=300"]',
         '+paper.step_overrides.methods=["method=oracle,learned_f2,learned_f1,rand_progress"]', "tracking.enabled=false"),
        f"outputs/paper/{skill}/baselines_report.md") for skill, what in (("drawer_open", "drawer"), ("door_open_grasp", "door"))},
    "data-efficiency": Result("Data efficiency, closing a door", ("+experiment=data_efficiency",),
                              "outputs/paper/cabinet_door/data_efficiency_report.md"),
    "baselines": Result("Baselines, closing a door", ("+experiment=baselines",),
                        "outputs/paper/cabinet_door/baselines_report.md"),
    "transfer": Result("Transfer across simulators, closing a door", ("+experiment=transfer",),
                       "outputs/paper/cabinet_door/transfer_report.md"),
    "images": Result("Depth images (F3), closing a door", ("+experiment=images",),
                     "outputs/paper/cabinet_door/images_report.md"),
    "images-drawer-open": Result("Depth images (F3), opening a drawer by its handle",
                                 ("+experiment=images", "skill=drawer_open", f"paper.camera={DRAWER_CAMERA}",
                                  "tracking.enabled=false"),
                                 "outputs/paper/drawer_open/images_report.md"),
    "images-door-open-grasp": Result("Depth images (F3), opening a door by its handle",
                                     ("+experiment=images", "skill=door_open_grasp", "tracking.enabled=false"),
                                     "outputs/paper/door_open_grasp/images_report.md"),
    "objects": Result("The method on each object", ("+experiment=objects", "tracking.enabled=false"),
                      "outputs/paper/cabinet_door/objects_report.md"),
    "objects-zoo": Result("The method on each zoo object, in every simulator",
                          ("+experiment=objects", "paper.simulators=[sapien,mujoco,pybullet]", f"paper.objects=[{','.join(ZOO_CLOSING)}]",
                           "tracking.enabled=false", "paper.root=outputs/paper/objects"),
                          "outputs/paper/objects/cabinet_door/objects_report.md"),
    "ablation-mujoco": _sweep("Ablation in MuJoCo, closing a door", "ablation-mujoco", "+experiment=ablation", "simulator=mujoco"),
    "ablation-pybullet": _sweep("Ablation in PyBullet, closing a door", "ablation-pybullet", "+experiment=ablation",
                                "simulator=pybullet"),
    "bench-plan-time": _bench("One plan: plan() + make_policy()", "bench-plan-time", "benchmarks/plan_time.py", "200"),
    "bench-throughput": _bench("Throughput", "bench-throughput", "benchmarks/throughput.py", "--no-sweep"),
}


def run(result: Result) -> None:
    """Run the result's command in the project; a benchmark's output is kept in its output file."""
    cmd = [sys.executable, result.script, *result.args]
    print(f"[gen_results] {result.command}", flush=True)
    if result.kind != "benchmark":
        subprocess.run(cmd, cwd=ROOT, check=True)
        return
    load = os.getloadavg()[0]  # how busy the machine was: other work slows a benchmark down
    done = subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True)
    path = ROOT / result.output
    path.parent.mkdir(parents=True, exist_ok=True)
    stamp = (f"{datetime.date.today()}, {_cpu_model()}, {_cpus()} CPUs, "
             f"load average {load:.1f} before and {os.getloadavg()[0]:.1f} after")
    path.write_text(f"# {stamp}\n{done.stdout}")


def _cpu_model() -> str:
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
        return next(line.split(":", 1)[1].strip() for line in lines if line.startswith("model name"))
    except (OSError, StopIteration):
        return platform.processor() or platform.machine()


def _cpus() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


# -- what depends on the machine, left out ------------------------------------------------

def machine_free(text: str) -> str:
    """``text`` without the run's wall time, with paths relative to the project, and without any
    table column of wall times."""
    text = re.sub(r"(Generated by `[^`]+`) in \d+ s(\s*\(steps reused from earlier runs\s+take no time\))?", r"\1", text)
    text = text.replace(f"{ROOT}/", "")
    return "\n".join(_drop_time_columns(text.splitlines()))


def _drop_time_columns(lines: list[str]) -> list[str]:
    out, drop = [], set()
    for i, line in enumerate(lines):
        if not line.startswith("|"):
            drop = set()
            out.append(line)
            continue
        cells = line.strip().strip("|").split("|")
        if i + 1 < len(lines) and re.fullmatch(r"\|( ?-+ ?\|)+", lines[i + 1].strip()):  # a header row
            drop = {k for k, c in enumerate(cells) if "wall time" in c or "time (s)" in c}
        if drop:
            cells = [c for k, c in enumerate(cells) if k not in drop]
            line = "|" + "|".join(cells) + "|"
        out.append(line)
    return out


# -- the pages ----------------------------------------------------------------------------

def _header(name: str, result: Result, source: Path) -> list[str]:
    written = datetime.datetime.fromtimestamp(source.stat().st_mtime, datetime.UTC).strftime("%Y-%m-%d")
    return [f"# {result.title}", "",
            f"Generated by `docs/gen_results.py` from `{result.output}`, which this command wrote on {written} "
            f"(`python docs/gen_results.py --run {name}` runs it again and regenerates the page):",
            "", "```bash", result.command, "```", ""]


def report_page(name: str, result: Result, source: Path) -> str:
    """The report, its headings one level down, its figures copied beside the page."""
    figures = PAGES / name
    shutil.rmtree(figures, ignore_errors=True)
    body = machine_free(source.read_text())

    def figure(match: re.Match) -> str:
        figures.mkdir(parents=True, exist_ok=True)
        shutil.copy(source.parent / match[2], figures / match[2])
        return f"![{match[1]}]({name}/{match[2]})"

    body = re.sub(r"!\[([^\]]*)\]\(([^)/]+\.png)\)", figure, body)
    body = re.sub(r"^(#+) ", r"#\1 ", body, flags=re.M)
    return "\n".join([*_header(name, result, source), body.rstrip(), ""])


def table_page(name: str, result: Result, source: Path) -> str:
    """The table, and the sweep's figure beside it (copied beside the page)."""
    figures = PAGES / name
    shutil.rmtree(figures, ignore_errors=True)
    lines = [*_header(name, result, source), "```text", machine_free(source.read_text()).rstrip(), "```", ""]
    for png in sorted(source.parent.glob("*.png")):
        figures.mkdir(parents=True, exist_ok=True)
        shutil.copy(png, figures / png.name)
        lines += [f"![{png.stem}]({name}/{png.name})", ""]
    return "\n".join(lines)


def benchmark_section(name: str, result: Result, source: Path) -> str:
    stamp, _, output = source.read_text().partition("\n")
    return "\n".join([f"### {result.title}", "", f"`{result.command}` ({stamp.lstrip('# ')}):", "",
                      "```text", output.rstrip(), "```", ""])


def write_benchmarks(sections: dict[str, str]) -> None:
    """Each benchmark's section between its markers at the end of ``docs/benchmarks.md``."""
    text = BENCHMARKS_PAGE.read_text()
    start, end = "<!-- gen_results: begin -->", "<!-- gen_results: end -->"
    head, _, rest = text.partition(start)
    _, _, tail = rest.partition(end)
    body = "\n".join(sections.values()) if sections else "No benchmark has been generated yet.\n"
    BENCHMARKS_PAGE.write_text(f"{head}{start}\n\n{body}\n{end}{tail}")


def index_page(written: set[str]) -> str:
    lines = ["# Results", "",
             "Every page here embeds what a named command wrote, generated by `docs/gen_results.py`; none is typed.",
             "The runs use the test split (100 environments per point) unless the command says otherwise, and every",
             "method of a page runs on the same environments. Regenerate a page, running its command first:", "",
             "```bash", ".venv/bin/python docs/gen_results.py --run paper-door-close", "```", "",
             "| result | command | page |", "| --- | --- | --- |"]
    for name, result in RESULTS.items():
        if result.kind == "benchmark":
            page = "[Benchmarks](../benchmarks.md#measured)" if name in written else f"`gen_results.py --run {name}`"
        else:
            page = f"[{result.title}]({name}.md)" if name in written else f"not generated: `gen_results.py --run {name}`"
        lines.append(f"| `{name}` | `{result.command}` | {page} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", help=f"results to (re)generate (default: every one whose output exists): {', '.join(RESULTS)}")
    parser.add_argument("--run", action="store_true", help="run their commands first")
    parser.add_argument("--list", action="store_true", help="print the names, commands and outputs")
    args = parser.parse_args(argv)
    if args.list:
        for name, result in RESULTS.items():
            print(f"{name}\n    {result.command}\n    -> {result.output}")
        return
    unknown = [n for n in args.names if n not in RESULTS]
    if unknown:
        parser.error(f"unknown result(s) {unknown}; known: {', '.join(RESULTS)}")
    if args.run and not args.names:
        parser.error("--run needs the names of the results to run (some take hours)")
    for name in args.names if args.run else ():
        run(RESULTS[name])
    PAGES.mkdir(parents=True, exist_ok=True)
    written, sections = set(), {}
    for name, result in RESULTS.items():
        source = ROOT / result.output
        if not source.is_file():
            continue
        written.add(name)
        if result.kind == "benchmark":
            sections[name] = benchmark_section(name, result, source)
        else:
            page = (report_page if result.kind == "report" else table_page)(name, result, source)
            (PAGES / f"{name}.md").write_text(page)
    write_benchmarks(sections)
    (PAGES / "index.md").write_text(index_page(written))
    nav = (ROOT / "mkdocs.yml").read_text()
    missing = [f"results/{n}.md" for n in written if RESULTS[n].kind != "benchmark" and f"results/{n}.md" not in nav]
    print(f"[gen_results] pages: {', '.join(sorted(written)) or 'none'}"
          + (f"; add to the nav of mkdocs.yml: {', '.join(missing)}" if missing else ""))


if __name__ == "__main__":
    main()
