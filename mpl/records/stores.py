"""New SQLite tracking stores, copied from an empty one that MLflow made.

MLflow makes the tables of a new SQLite store by running all its schema migrations (alembic):
about 2.3 s on this project's 2-core machines, paid by every sweep, benchmark and test that
starts a store. Instead, the first new store of an MLflow version is made by MLflow itself in a
scratch folder and kept as a template (:func:`empty_store`), without the default experiment that
MLflow adds to a store that has none: MLflow adds it again when it first opens each copy, with
that store's own artifact root. A new store is then a copy of the template (about 50 ms).

A template is used only if SQLite finds it intact and it holds one schema revision and no
experiment; anything else is a miss, and MLflow makes it again. A copy lands by an atomic link
that never replaces a file, so an existing store is never overwritten, and two processes that
create one new store at once both open the same complete store (MLflow's migrations, run by
both at once on one file, failed).
"""

from __future__ import annotations

import os
import shutil
import sqlite3
import tempfile
from contextlib import closing
from pathlib import Path

from mpl.core.atomic import atomic_path


def template_path() -> Path:
    """Where this MLflow version's empty store is kept (beside the task URDFs, in the temporary folder)."""
    import mlflow

    return Path(tempfile.gettempdir()) / "mpl-mlflow" / f"empty-{mlflow.__version__}.db"


def trusted(template: Path) -> bool:
    """Whether ``template`` is an intact empty store: one schema revision, no experiment."""
    try:
        with closing(sqlite3.connect(f"{template.as_uri()}?mode=ro", uri=True)) as db:
            intact = db.execute("PRAGMA integrity_check").fetchall() == [("ok",)]
            revisions = db.execute("SELECT count(*) FROM alembic_version").fetchone()[0]
            experiments = db.execute("SELECT count(*) FROM experiments").fetchone()[0]
        return intact and revisions == 1 and experiments == 0
    except sqlite3.Error:
        return False


def empty_store() -> Path:
    """This MLflow version's empty store, made by MLflow if there is none that can be trusted."""
    template = template_path()
    if template.exists() and trusted(template):
        return template
    from mlflow import MlflowClient

    template.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=template.parent) as scratch:
        made = Path(scratch) / "store.db"
        MlflowClient(tracking_uri=f"sqlite:///{made}")  # runs the migrations, adds the default experiment
        with closing(sqlite3.connect(made)) as db, db:
            db.execute("DELETE FROM experiment_tags")
            db.execute("DELETE FROM experiments")
        with atomic_path(template) as tmp:
            shutil.copyfile(made, tmp)
    return template


def create_store(database: Path) -> None:
    """A new store at ``database`` (a copy of :func:`empty_store`), unless a file is there already.
    Where the template cannot be kept (a temporary folder that cannot be written), nothing is made
    here: MLflow makes the store itself, as it always could."""
    database.parent.mkdir(parents=True, exist_ok=True)
    if database.exists():
        return
    tmp = database.with_name(f".{database.name}.{os.getpid()}.new")
    try:
        template = empty_store()
    except OSError:
        return
    try:
        shutil.copyfile(template, tmp)
        os.link(tmp, database)  # atomic, and never replaces: another process's store stays
    except FileExistsError:
        pass
    finally:
        tmp.unlink(missing_ok=True)
