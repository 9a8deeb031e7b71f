"""The code version that results are keyed and tagged with."""

from __future__ import annotations

import functools
import hashlib
import subprocess

from mpl import PROJECT_ROOT


def _git(*args: str) -> bytes:
    return subprocess.run(["git", *args], cwd=PROJECT_ROOT, capture_output=True, timeout=30, check=True).stdout


def git_commit() -> str:
    """The project's commit, with ``-dirty`` when tracked files have changes; ``unknown`` outside git."""
    try:
        commit = _git("rev-parse", "HEAD").decode().strip()
        return commit + ("-dirty" if _git("status", "--porcelain", "--untracked-files=no").strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


@functools.cache
def code_version() -> str:
    """Commit plus a hash of uncommitted changes to tracked files, so edits change the version.

    Cached per process: caches keyed by it must not mix results from different code.
    """
    commit = git_commit()
    if not commit.endswith("-dirty"):
        return commit
    return f"{commit}-{hashlib.sha256(_git('diff', 'HEAD')).hexdigest()[:12]}"
