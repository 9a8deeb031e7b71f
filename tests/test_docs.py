"""The documentation's commands compose on today's code.

Every line of a fenced shell block (``bash``, ``sh``, ``shell``, ``console``) in ``README.md`` and
``docs/**/*.md`` that runs ``.venv/bin/python run.py`` is composed as ``run.py ... --cfg job``
would compose it (Hydra's compose API, in this process: a subprocess per command would cost
seconds each), so an override naming a key or option that does not exist fails here. Multirun
lines are composed without ``-m`` (``--cfg`` cannot be combined with it), at the first value of
each swept key. A leading ``PYTHONPATH=...`` is put on the import path for that command; each command
of an ``a && b`` line is taken on its own.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.override_parser.overrides_parser import OverridesParser

import mpl.jobs.schema  # noqa: F401  (registers the schema, mpl_schema, that conf/config.yaml composes onto)

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
RUN = ".venv/bin/python run.py"
FENCE = re.compile(r"^(\s*)```(\w*)\s*$")
SHELLS = {"bash", "sh", "shell", "console"}
AND = re.compile(r"\s+&&\s+")  # ./setup.sh && .venv/bin/python run.py ...: each command on its own


def shell_lines(text: str) -> list[tuple[int, str]]:
    """(line number, command) of every shell-block line, continuation lines joined, comments dropped."""
    out, lang, pending, start = [], None, "", 0
    for number, line in enumerate(text.splitlines(), 1):
        fence = FENCE.match(line)
        if fence:
            lang = None if lang is not None else fence[2]
            continue
        if lang not in SHELLS:
            continue
        if not pending:
            start = number
        pending += line.strip().removeprefix("$ ")
        if pending.endswith("\\"):
            pending = pending[:-1] + " "
            continue
        out.append((start, pending))
        pending = ""
    return out


def documented_commands() -> list[tuple[str, str]]:
    """(where, command line) of every documented ``run.py`` command."""
    found = []
    for page in PAGES:
        for number, line in ((n, part) for n, full in shell_lines(page.read_text()) for part in AND.split(full)):
            words = shlex.split(line, comments=True)
            command = [w for i, w in enumerate(words) if "=" not in w or any("=" not in v for v in words[:i])]
            if shlex.join(command).startswith(RUN):
                found.append((f"{page.relative_to(ROOT)}:{number}", line))
    return found


#: run.py options that do not change what is composed (``--cfg job`` is what this test does).
SHOWING = {"--cfg": 1, "-c": 1, "--resolve": 0, "--help": 0, "-h": 0, "--hydra-help": 0}


def overrides_of(line: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The command's import paths (``PYTHONPATH=``) and the overrides ``--cfg job`` composes."""
    words = shlex.split(line, comments=True)
    n_env = next(i for i, w in enumerate(words) if "=" not in w)
    env = dict(w.split("=", 1) for w in words[:n_env])
    unknown = set(env) - {"PYTHONPATH"}
    assert not unknown, f"a documented command sets {sorted(unknown)}, which this test cannot apply"
    rest, args, multirun = words[n_env + 2:], [], False  # after .venv/bin/python run.py
    while rest:
        word = rest.pop(0)
        if word in ("-m", "--multirun"):
            multirun = True
        elif word in SHOWING:
            del rest[: SHOWING[word]]
        else:
            assert not word.startswith("-"), f"{word} in {line!r}: an option this test does not know"
            args.append(word)
    if multirun:
        parsed = OverridesParser.create().parse_overrides(args)
        args = [f"{o.get_key_element()}={next(iter(o.sweep_string_iterator()))}" if o.is_sweep_override() else a
                for o, a in zip(parsed, args)]
    paths = tuple(str(ROOT / p) for p in env.get("PYTHONPATH", "").split(":") if p)
    return paths, tuple(args)


def distinct_commands() -> dict[tuple, list[str]]:
    """Each distinct composition and where it is documented (pages repeat commands)."""
    out: dict[tuple, list[str]] = {}
    for where, line in documented_commands():
        out.setdefault(overrides_of(line), []).append(f"{where}: {line}")
    return out


COMMANDS = distinct_commands()


def test_the_site_documents_commands():
    """The extraction finds the pages' commands (a broken fence or prefix would silently find none)."""
    pages = {where.split(":")[0] for places in COMMANDS.values() for where in places}
    assert len(COMMANDS) >= 30 and {"README.md", "docs/getting-started.md", "docs/pipelines.md"} <= pages
    assert ("README.md", ("+experiment=paper",)) in {(p.split(":")[0], c[1]) for c, places in COMMANDS.items() for p in places}


@pytest.fixture(scope="module")
def conf():
    with initialize_config_dir(str(ROOT / "conf"), version_base="1.3"):
        yield


@pytest.mark.parametrize("command", COMMANDS, ids=[places[0].split(": ")[0] for places in COMMANDS.values()])
def test_documented_command_composes(conf, command, monkeypatch):
    paths, overrides = command
    for path in paths:
        monkeypatch.syspath_prepend(path)
    try:
        compose("config", overrides=list(overrides))
    except Exception as exc:  # Hydra's errors name the key; say where the command is documented
        places = "\n  ".join(COMMANDS[command])
        pytest.fail(f"does not compose: {type(exc).__name__}: {exc}\ndocumented at\n  {places}")


def test_a_key_that_does_not_exist_fails(conf):
    """The check above can fail: an override of a key the config does not have does not compose."""
    _, overrides = overrides_of(f"{RUN} -m +experiment=ablation eval.n_env=3 task.uncertainty=0.05,0.1 --cfg job")
    assert overrides == ("+experiment=ablation", "eval.n_env=3", "task.uncertainty=0.05")
    with pytest.raises(Exception, match="eval.n_env"):
        compose("config", overrides=list(overrides))


def test_shell_lines_join_continuations_and_skip_other_blocks():
    text = "```bash\n.venv/bin/python run.py a=1 \\\n    b=2   # c\n```\n```text\n.venv/bin/python run.py x=1\n```\n"
    assert shell_lines(text) == [(2, ".venv/bin/python run.py a=1  b=2   # c")]


def test_every_config_option_is_on_the_configuration_page():
    """Each option of each group under conf/ is named in the table of docs/configuration.md."""
    page = (ROOT / "docs" / "configuration.md").read_text()
    rows = {line.split("|")[1].strip().strip("`"): line for line in page.splitlines() if line.startswith("| `")}
    missing = [f"{group.name}={option.stem}" for group in sorted((ROOT / "conf").iterdir()) if group.is_dir()
               for option in sorted(group.glob("*.yaml")) if f"`{option.stem}`" not in rows.get(group.name, "")]
    assert not missing, f"options not in docs/configuration.md's table of config groups: {missing}"
