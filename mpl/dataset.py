"""The meta-policy's training data: (state, plan, progress) triplets, one file per collection.

Schema (version 2), one row per segment of execution (a plan chosen, run until it lost control):

| array      | shape            | dtype   | meaning                                                        |
| ---------- | ---------------- | ------- | -------------------------------------------------------------- |
| `window`   | (M, WINDOW, 15)  | float64 | observations up to the choice, oldest first, padded at the start |
| `context`  | (M, 14)          | float64 | the chosen plan's next and final end-effector waypoints         |
| `progress` | (M,)             | float64 | distance to goal the plan covered (rad of door closing): label  |
| `plan`     | (M,)             | int64   | index of the chosen plan in its ensemble                        |
| `episode`  | (M,)             | int64   | episode index within the collection (train/val split unit)      |
| `env_seed` | (M,)             | int64   | the environment's seed                                          |
| `start`    | (M,)             | int64   | timestep at which the plan was chosen                           |
| `length`   | (M,)             | int64   | timesteps it ran                                                |

plus `metadata`, a JSON object: schema version, the collection's config, seeds, code version,
counts. Files are ``.npz``, written to a temporary name and renamed, so a file either is
complete or does not exist; ``load`` checks the schema and fails with :class:`DatasetError`.
"""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mpl.atomic import atomic_path

#: 2: quaternions in the task's reference hemisphere (1 had w >= 0, whose signs flipped).
SCHEMA_VERSION = 2
#: Observations kept per sample: enough for every feature set here (F2 reads 6).
WINDOW = 6
OBS_DIM = 15
CONTEXT_DIM = 14
FIELDS: dict[str, tuple[tuple[int | None, ...], type]] = {
    "window": ((None, WINDOW, OBS_DIM), np.floating),
    "context": ((None, CONTEXT_DIM), np.floating),
    "progress": ((None,), np.floating),
    "plan": ((None,), np.integer),
    "episode": ((None,), np.integer),
    "env_seed": ((None,), np.integer),
    "start": ((None,), np.integer),
    "length": ((None,), np.integer),
}


class DatasetError(ValueError):
    """A dataset file is missing, corrupt, or does not follow the schema."""


@dataclass
class Dataset:
    arrays: dict[str, np.ndarray]
    metadata: dict

    def __len__(self) -> int:
        return len(self.arrays["progress"])

    @property
    def n_episodes(self) -> int:
        return len(np.unique(self.arrays["episode"]))

    def digest(self) -> str:
        h = hashlib.sha256()
        for name in FIELDS:
            h.update(np.ascontiguousarray(self.arrays[name]).tobytes())
        return h.hexdigest()[:16]

    def save(self, path: Path) -> Path:
        """Write atomically: a crash leaves the old file (or none), never a truncated one."""
        _validate(self.arrays, self.metadata, str(path))
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp, tmp.open("wb") as f:
            np.savez(f, metadata=np.array(json.dumps(self.metadata, sort_keys=True)), **self.arrays)
            f.flush()
            os.fsync(f.fileno())
        return path

    @classmethod
    def load(cls, path: Path | str) -> Dataset:
        path = Path(path)
        if not path.is_file():
            raise DatasetError(f"dataset file not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as data:
                contents = {k: data[k] for k in data.files}
        except (zipfile.BadZipFile, OSError, ValueError, EOFError) as err:
            raise DatasetError(f"dataset {path} is not a readable .npz file ({err})") from err
        if "metadata" not in contents:
            raise DatasetError(f"dataset {path} has no metadata: not an mpl dataset")
        try:
            metadata = json.loads(str(contents.pop("metadata")))
        except json.JSONDecodeError as err:
            raise DatasetError(f"dataset {path}: metadata is not JSON ({err})") from err
        _validate(contents, metadata, str(path))
        return cls({k: contents[k] for k in FIELDS}, metadata)


def _validate(arrays: dict[str, np.ndarray], metadata: dict, where: str) -> None:
    version = metadata.get("schema_version")
    if version != SCHEMA_VERSION:
        raise DatasetError(f"dataset {where}: schema version {version!r}, this code reads {SCHEMA_VERSION}")
    missing = sorted(set(FIELDS) - set(arrays))
    if missing:
        raise DatasetError(f"dataset {where}: missing arrays {missing}")
    n = len(arrays["progress"])
    if n == 0:
        raise DatasetError(f"dataset {where}: no samples")
    for name, (shape, kind) in FIELDS.items():
        a = arrays[name]
        expected = tuple(n if s is None else s for s in shape)
        if a.shape != expected or not np.issubdtype(a.dtype, kind):
            raise DatasetError(f"dataset {where}: array {name!r} is {a.dtype}{a.shape}, expected {expected} of {kind.__name__}")
        if np.issubdtype(a.dtype, np.floating) and not np.all(np.isfinite(a)):
            raise DatasetError(f"dataset {where}: array {name!r} has non-finite values")
    if metadata.get("n_samples") != n:
        raise DatasetError(f"dataset {where}: metadata says {metadata.get('n_samples')} samples, arrays hold {n}")
