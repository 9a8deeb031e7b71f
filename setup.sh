#!/usr/bin/env bash
# Set up the project on a fresh machine: a virtual environment in .venv with the pinned
# dependencies (requirements.lock) and this folder on its import path (a .pth file, so `mpl` and
# `plugins` are imported from here, as an editable install would, without building one). Safe to
# run again: it only reinstalls when requirements.lock or pyproject.toml changed.
set -euo pipefail
cd "$(dirname "$0")"
python=${PYTHON:-python3}
quiet() { { "$@"; } 2>&1 | { grep -v "is ignored: it is neither a file nor a directory" || true; }; }
[ -x .venv/bin/python ] || "$python" -m venv .venv
stamp=.venv/.mpl-installed
want=$(cat requirements.lock pyproject.toml | sha256sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: installing pinned dependencies into .venv (a few minutes on a fresh machine)"
  quiet .venv/bin/python -m pip install -q --upgrade pip
  quiet .venv/bin/python -m pip install -q --no-compile -r requirements.lock
  .venv/bin/python -m pip uninstall -q -y mpl 2>/dev/null || true  # an editable install by older versions
  site=$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  # The ~22,700 modules byte-compiled on every core, not by pip on one (pip's own step took 150 of its
  # 250 s on 2 cores). Compiled here, not at import, as PYTHONDONTWRITEBYTECODE would keep Python
  # from saving what it compiles. A file that does not compile (torch's Python 3.12-only test file)
  # is what pip skips too.
  .venv/bin/python -m compileall -qq -j 0 "$site" || true
  pwd > "$site/mpl-project.pth"
  .venv/bin/python -m pip check
  echo "$want" > "$stamp"
fi
