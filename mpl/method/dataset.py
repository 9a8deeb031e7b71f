"""The meta-policy's training data: (state, plan, progress) triplets, one file per collection.

Schema (version 5), one row per segment of execution (a plan chosen, run until it lost control),
and where the collection probed (``collect.probe_every``), one per probe of a running plan:

| array      | shape            | dtype   | meaning                                                        |
| ---------- | ---------------- | ------- | -------------------------------------------------------------- |
| `window`   | (M, WINDOW, D)   | float64 | observations up to the choice, oldest first, padded at the start |
| `context`  | (M, C)           | float64 | the chosen plan's next and final end-effector waypoints         |
| `progress` | (M,)             | float64 | distance to goal the plan covered (the task's unit): the label  |
| `plan`     | (M,)             | int64   | index of the chosen plan in its ensemble                        |
| `episode`  | (M,)             | int64   | episode index within the collection (train/val split unit)      |
| `env_seed` | (M,)             | int64   | the environment's seed                                          |
| `start`    | (M,)             | int64   | timestep of the sample's state (for a choice: the plan chosen)   |
| `length`   | (M,)             | int64   | timesteps the plan ran on from there                            |
| `offset`   | (M,)             | int64   | timesteps since the plan was chosen: 0 for a choice, > 0 a probe |
| `image`    | (M, H, W)        | float16 | the depth image (m) observed at the choice; only with a camera   |

plus `metadata`, a JSON object: schema version, the observation layout (`layout`: the size of
each part of an observation, whose sum is D, the context's size C, as the collecting task
stated them, and the image's (H, W), null where no camera was configured), the collection's
config, seeds, code version, counts. Files are ``.npz``, written to a temporary name and
renamed, so a file either is complete or does not exist;
``load`` checks the schema (against the file's own layout, and against the configured task's
when given one) and fails with :class:`DatasetError`. A version 4 file (before probes) reads as
choices only (``offset`` 0).
"""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import TypeGuard

import numpy as np

from mpl.core.atomic import atomic_path
from mpl.method.interfaces import ObservationLayout

#: 5: probes of running plans beside the choices (``offset``); 4: the depth image at each choice
#: (``image``) where a camera was configured; 3: array widths from the task's observation layout,
#: stored in the metadata (2 fixed them in the code);
#: 2: quaternions in the task's reference hemisphere (1 had w >= 0, whose signs flipped).
SCHEMA_VERSION = 5
#: The version before probes, read as a dataset of choices only.
CHOICES_ONLY_VERSION = 4
#: Observations kept per sample: enough for every feature set here (F2 reads 6).
WINDOW = 6
INTEGER_FIELDS = ("plan", "episode", "env_seed", "start", "length", "offset")
FIELDS = ("window", "context", "progress", *INTEGER_FIELDS)
#: How images are stored: depth to about 1 mm at 2 m, half the size of float32.
IMAGE_DTYPE = np.float16


def layout_metadata(layout: ObservationLayout, image: tuple[int, int] | None = None, modes: int = 0) -> dict:
    """The metadata's ``layout``: what the arrays' widths are made of (``image``: the camera's
    (height, width); ``modes``: the planner's contact modes, whose one-hot ends each context)."""
    return {"observation": layout.sizes, "context": layout.context_dim + modes, "image": None if image is None else list(image)}


def field_shapes(layout: dict) -> dict[str, tuple[tuple[int | None, ...], type]]:
    """Each array's shape (None: the number of samples) and kind, for a metadata ``layout``."""
    shapes: dict[str, tuple[tuple[int | None, ...], type]] = {
        "window": ((None, WINDOW, sum(layout["observation"].values())), np.floating),
        "context": ((None, layout["context"]), np.floating),
        "progress": ((None,), np.floating),
        **{name: ((None,), np.integer) for name in INTEGER_FIELDS},
    }
    if layout["image"] is not None:
        shapes["image"] = ((None, *layout["image"]), np.floating)
    return shapes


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

    @property
    def choices(self) -> np.ndarray:
        """Which samples are choices of a plan (the paper's samples), not probes of a running one."""
        return self.arrays["offset"] == 0

    @property
    def image_shape(self) -> tuple[int, int] | None:
        """(height, width) of the images at the choices; None when it holds none."""
        image = self.metadata["layout"]["image"]
        return None if image is None else tuple(image)

    def first_episodes(self, n: int) -> Dataset:
        """The samples of the ``n`` lowest episode indices that hold any, whole episodes only: of a
        collection, its episodes 0..n-1 (bar any that failed with an error), the same environments
        a collection of ``n`` episodes would run. Raises ValueError where it holds fewer."""
        ids = np.unique(self.arrays["episode"])
        if not 1 <= n <= len(ids):
            raise ValueError(f"asked for the first {n} episodes of a dataset that holds {len(ids)}")
        keep = np.isin(self.arrays["episode"], ids[:n])
        return Dataset({k: v[keep] for k, v in self.arrays.items()},
                       {**self.metadata, "n_samples": int(keep.sum()), "n_episodes": n})

    def digest(self) -> str:
        h = hashlib.sha256()
        for name in self.arrays:
            h.update(np.ascontiguousarray(self.arrays[name]).tobytes())
        return h.hexdigest()[:16]

    def save(self, path: Path) -> Path:
        """Write atomically: a crash leaves the old file (or none), never a truncated one."""
        _validate(self.arrays, self.metadata, str(path))
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp, tmp.open("wb") as f:
            # numpy's stub types its keyword allow_pickle, which an array name never is
            np.savez(f, metadata=np.array(json.dumps(self.metadata, sort_keys=True)), **self.arrays)  # type: ignore[arg-type]
            f.flush()
            os.fsync(f.fileno())
        return path

    @classmethod
    def load(cls, path: Path | str, layout: ObservationLayout | None = None, modes: int = 0) -> Dataset:
        """The dataset at ``path``; with ``layout`` (the configured task's), one collected with it
        and a planner of ``modes`` contact modes (their one-hot ends each context)."""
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
        if isinstance(metadata, dict) and metadata.get("schema_version") == CHOICES_ONLY_VERSION and "progress" in contents:
            contents["offset"] = np.zeros(len(contents["progress"]), dtype=np.int64)
            metadata = {**metadata, "schema_version": SCHEMA_VERSION}
        _validate(contents, metadata, str(path))
        stated = {k: metadata["layout"][k] for k in ("observation", "context")}
        if layout is not None and stated != (expected := {"observation": layout.sizes, "context": layout.context_dim + modes}):
            raise DatasetError(f"dataset {path}: collected with the observation layout {stated}, "
                               f"the configured task's is {expected}")
        return cls({k: contents[k] for k in field_shapes(metadata["layout"])}, metadata)


def _validate(arrays: dict[str, np.ndarray], metadata: dict, where: str) -> None:
    version = metadata.get("schema_version")
    if version != SCHEMA_VERSION:
        raise DatasetError(f"dataset {where}: schema version {version!r}, this code reads {SCHEMA_VERSION}")
    layout = metadata.get("layout")
    if not _is_layout(layout):
        raise DatasetError(f"dataset {where}: metadata 'layout' is {layout!r}, expected "
                           "{'observation': {part: size, ...}, 'context': size, 'image': null or [height, width]} "
                           "with positive integer sizes")
    missing = sorted(set(field_shapes(layout)) - set(arrays))
    if missing:
        raise DatasetError(f"dataset {where}: missing arrays {missing}")
    n = len(arrays["progress"])
    if n == 0:
        raise DatasetError(f"dataset {where}: no samples")
    for name, (shape, kind) in field_shapes(layout).items():
        a = arrays[name]
        expected = tuple(n if s is None else s for s in shape)
        if a.shape != expected or not np.issubdtype(a.dtype, kind):
            raise DatasetError(f"dataset {where}: array {name!r} is {a.dtype}{a.shape}, expected {expected} of {kind.__name__}")
        if np.issubdtype(a.dtype, np.floating) and not np.all(np.isfinite(a)):
            raise DatasetError(f"dataset {where}: array {name!r} has non-finite values")
    if metadata.get("n_samples") != n:
        raise DatasetError(f"dataset {where}: metadata says {metadata.get('n_samples')} samples, arrays hold {n}")


def _is_layout(layout: object) -> TypeGuard[dict]:
    if not (isinstance(layout, dict) and set(layout) == {"observation", "context", "image"}
            and isinstance(layout["observation"], dict)):
        return False
    image = layout["image"]
    if image is not None and not (isinstance(image, list) and len(image) == 2):
        return False
    sizes = [*layout["observation"].values(), layout["context"], *(image or [])]
    return len(layout["observation"]) > 0 and all(isinstance(n, int) and not isinstance(n, bool) and n > 0 for n in sizes)
