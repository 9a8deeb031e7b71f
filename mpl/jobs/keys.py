"""The keys of cached and reused results: one function, :func:`result_key`, for all of them.

A result (an episode, a plan, a job's MLflow run, a pipeline step, a trained policy) is keyed by
everything that decides it:

- **config**: the sections of the composed config that decide it, resolved (interpolations filled);
- **files**: the content of every file it reads: each string of those sections that names a file
  (a model, a dataset, an object's URDF) and the files the task declares it reads
  (:attr:`mpl.method.interfaces.Task.assets`: an object's description and the meshes it names;
  which files those are is the plugin's business, their content is hashed here);
- **code**: the project's version (:func:`mpl.core.version.code_version`) and, for each package
  that a ``_target_`` of those sections resolves to outside the project, a fingerprint of that
  whole package (so the plugin's imports within its package count too): its installed
  distribution's name, version and file hashes (``RECORD``), or, for a source folder (a
  ``PYTHONPATH`` or an editable install), the content of every file in it.

Content hashes cost next to nothing: a file's hash is kept per process by its ``stat`` (inode,
size, modification and change times), so it is read once unless it changes; a package's
fingerprint is taken once per process, which is the code the process runs (imported once).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib.metadata
import importlib.util
import json
import os
import re
import site
import sys
import sysconfig
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, ListConfig, OmegaConf

from mpl import PROJECT_ROOT
from mpl.core.version import code_version

#: Top-level packages of the project itself, whose code :func:`code_version` covers.
PROJECT_PACKAGES = ("mpl", "plugins")
#: Files in a package folder that are not its code.
_SKIPPED_DIRS = ("__pycache__", ".git", ".mypy_cache", ".pytest_cache")
_TARGET_LINE = re.compile(rb"^\s*_target_:\s*['\"]?([\w.]+)", re.MULTILINE)


def _array_bytes(array: np.ndarray) -> dict[str, Any]:
    """An array as its dtype, shape and a hash of its bytes (fast for large ones)."""
    data = np.ascontiguousarray(array)
    return {"dtype": str(data.dtype), "shape": list(data.shape), "sha256": hashlib.sha256(data.tobytes()).hexdigest()}


def canonical(obj: Any, array: Callable[[np.ndarray], Any] = np.ndarray.tolist) -> Any:
    """JSON-ready form with full float precision: dataclasses to dicts, arrays by ``array`` (to lists)."""
    if isinstance(obj, np.ndarray):
        return array(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: canonical(getattr(obj, f.name), array) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [canonical(o, array) for o in obj]
    if isinstance(obj, dict):
        return {str(k): canonical(v, array) for k, v in obj.items()}
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def canonical_json(payload: Any) -> str:
    """``payload``'s :func:`canonical` JSON form, keys sorted: what :func:`digest` hashes."""
    return json.dumps(canonical(payload), sort_keys=True, default=str)


def digest(payload: Any) -> str:
    """A short hash of ``payload``'s :func:`canonical` JSON form."""
    return digest_json(canonical_json(payload))


def digest_json(text: str) -> str:
    """:func:`digest` of the payload whose :func:`canonical_json` is ``text``."""
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def value_digest(value: Any) -> str:
    """A hash of a result's content (arrays by their bytes): what tells two values of one key apart."""
    return hashlib.sha256(json.dumps(canonical(value, _array_bytes), sort_keys=True, default=repr).encode()).hexdigest()[:20]


def section(cfg: DictConfig, key: str) -> Any:
    """The config at ``key``, resolved, as plain data (None where absent)."""
    node = OmegaConf.select(cfg, key)
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, (DictConfig, ListConfig)) else node


# -- files ----------------------------------------------------------------------------------

_FILE_HASHES: dict[str, tuple[tuple[int, int, int, int], str]] = {}


def file_digest(path: str | Path) -> str:
    """The sha256 of a file's bytes (``missing`` if there is none), read again only when its
    ``stat`` changed."""
    name = os.path.abspath(path)
    try:
        st = os.stat(name)
    except OSError:
        return "missing"
    stamp = (st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
    cached = _FILE_HASHES.get(name)
    if cached and cached[0] == stamp:
        return cached[1]
    h = hashlib.sha256()
    with open(name, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    _FILE_HASHES[name] = (stamp, h.hexdigest())
    return h.hexdigest()


def _strings(node: Any, key: str = "") -> Iterator[tuple[str, str]]:
    """Every (key, string) pair in plain config data."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _strings(v, str(k))
    elif isinstance(node, list):
        for v in node:
            yield from _strings(v, key)
    elif isinstance(node, str):
        yield key, node


def named_files(config: Any) -> set[str]:
    """The strings of plain config data (not ``_target_``s) that name an existing file."""
    return {value for key, value in _strings(config) if key != "_target_" and value and os.path.isfile(os.path.expanduser(value))}


# -- code -----------------------------------------------------------------------------------

def targets(config: Any) -> set[str]:
    """Every ``_target_`` in plain config data."""
    return {value for key, value in _strings(config) if key == "_target_"}


def _under(path: Path, roots: Iterable[str]) -> bool:
    return any(path.is_relative_to(root) for root in roots if root)


def _site_dirs() -> tuple[str, ...]:
    paths = sysconfig.get_paths()
    return tuple({paths["purelib"], paths["platlib"], *site.getsitepackages(), site.getusersitepackages()})


def _folder_digest(folders: Iterable[Path]) -> str:
    """The content of every file under ``folders`` (their caches left out), by relative path."""
    h = hashlib.sha256()
    for folder in folders:
        for root, dirs, files in os.walk(folder):
            dirs[:] = sorted(d for d in dirs if d not in _SKIPPED_DIRS)
            for name in sorted(files):
                if not name.endswith((".pyc", ".pyo")):
                    path = os.path.join(root, name)
                    h.update(f"{os.path.relpath(path, folder)}\0{file_digest(path)}\0".encode())
    return h.hexdigest()[:20]


@functools.cache
def _distributions() -> Mapping[str, list[str]]:
    """The installed distributions by the top-level packages they install (read once per process)."""
    return importlib.metadata.packages_distributions()


def _distribution_digest(package: str) -> str | None:
    """``name==version`` and the hash of the file list (with hashes) of the distribution installing ``package``."""
    for name in _distributions().get(package, []):
        dist = importlib.metadata.distribution(name)
        record = dist.read_text("RECORD") or ""
        return f"{dist.metadata['Name']}=={dist.version}:{hashlib.sha256(record.encode()).hexdigest()[:20]}"
    return None


@functools.cache
def package_fingerprint(package: str) -> str | None:
    """What identifies the code of top-level ``package``: None for the project's own (its version
    covers them) and the standard library's (the interpreter's version covers them); an installed
    distribution's version and file hashes; else the content of its source folder(s).
    Taken once per process: the code this process runs is the code it imported."""
    if package in PROJECT_PACKAGES or package in sys.builtin_module_names:
        return None
    try:
        spec = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        spec = None
    if spec is None:
        return "not importable"
    places = [Path(p) for p in (spec.submodule_search_locations or ([spec.origin] if spec.origin else []))]
    if not places or spec.origin in ("built-in", "frozen"):
        return None
    stdlib = (sysconfig.get_paths()["stdlib"], sysconfig.get_paths()["platstdlib"])
    if all(_under(p, stdlib) for p in places) and not any(_under(p, _site_dirs()) for p in places):
        return None
    if all(_under(p, _site_dirs()) for p in places) and (installed := _distribution_digest(package)):
        return installed
    if len(places) == 1 and places[0].is_file():  # a top-level module
        return file_digest(places[0])
    return _folder_digest(places)


def code_fingerprint(names: Iterable[str]) -> dict[str, Any]:
    """The project's version and the fingerprint of every outside package of the ``names``
    (``_target_``s: ``package.module.Class``)."""
    packages = sorted({name.split(".")[0] for name in names if name})
    return {"project": code_version(),
            "outside": {p: fp for p in packages if (fp := package_fingerprint(p)) is not None}}


# -- the key --------------------------------------------------------------------------------

def result_key(
    cfg: DictConfig | None,
    sections: Iterable[str] = (),
    reads: Iterable[str | Path] = (),
    extra: Any = None,
    code: Iterable[str] = (),
) -> str:
    """The key of a result decided by ``cfg``'s ``sections`` (resolved), the files it ``reads``
    (beside those the sections name), the code their ``_target_``s (and ``code``) resolve to, and
    ``extra`` (plain data the caller computed: a model's weights, a job's scale, a command line)."""
    config = {k: section(cfg, k) for k in sections} if cfg is not None else {}
    files = sorted({*named_files(config), *(str(p) for p in reads)})
    return digest({"config": config, "files": {f: file_digest(f) for f in files},
                   "code": code_fingerprint({*targets(config), *code}), "extra": extra})


def provenance(cfg: DictConfig | None) -> dict[str, Any]:
    """Where a value written now comes from: the code, a digest of the whole config, the command,
    the process and the time (named in the error of a key given two values)."""
    whole = {str(k): section(cfg, str(k)) for k in cfg if k != "hydra"} if cfg is not None else {}
    return {"code": code_version(), "config": digest(whole),
            "command": " ".join(sys.argv), "pid": os.getpid(),
            "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}


# -- pipeline steps ---------------------------------------------------------------------------

@functools.cache
def _named_targets(path: str, content: str) -> frozenset[str]:
    """The ``_target_``s a config file of that ``content`` hash names (read once per content)."""
    return frozenset(m.decode() for m in _TARGET_LINE.findall(Path(path).read_bytes()))


def search_path_folders(sources: Iterable[Any]) -> list[Path]:
    """The folders of Hydra's config sources (``HydraConfig.get().runtime.config_sources``: the
    project's ``conf/`` and every ``hydra.searchpath`` entry, ``file://`` or ``pkg://``)."""
    folders = [PROJECT_ROOT / "conf"]
    for source in sources:
        scheme, path = str(source.schema), str(source.path)
        if scheme == "file":
            folders.append(Path(path))
        elif scheme == "pkg":
            spec = importlib.util.find_spec(path.replace("/", "."))
            folders += [Path(p) for p in (spec.submodule_search_locations or [])] if spec else []
    return sorted({f.resolve() for f in folders if f.is_dir()})


def pipeline_key(folders: Iterable[Path], reads: Iterable[str | Path] = ()) -> str:
    """What every step of a pipeline starts from: the config files of its search path (``folders``),
    the code of every ``_target_`` they name, and the files the pipeline's task ``reads``."""
    files: dict[str, str] = {}
    named: set[str] = set()
    for folder in folders:
        for path in sorted(Path(folder).rglob("*.yaml")):
            files[str(path)] = file_digest(path)
            named |= _named_targets(str(path), files[str(path)])
    return result_key(None, reads=reads, extra={"config_files": files}, code=named)


def step_key(name: str, args: list[str], multirun: bool, pipeline: str) -> str:
    """A pipeline step's (a ``run.py`` command's): its command line, the content of the files its
    overrides name (``key=value``), the code of the ``_target_``s they set, and its ``pipeline``'s key."""
    values = [arg.split("=", 1) for arg in args if "=" in arg]
    files = {value for _, value in values if os.path.isfile(value)}
    code = {value for key, value in values if key.lstrip("+~").endswith("_target_")}
    return result_key(None, reads=files, extra={"step": [name, args, multirun], "pipeline": pipeline}, code=code)
