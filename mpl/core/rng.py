"""Named, independent random streams: every random choice is a pure function of its keys.

An environment's seed depends only on its split's root seed and its index; the method's
streams (hypotheses, contacts, selection) on the run's ``seed`` and that environment. So the
same test environments are shared by every sweep point, and results do not depend on how
episodes are spread over workers.
"""

from __future__ import annotations

import zlib

import numpy as np


def _key(key: int | str) -> int:
    return zlib.crc32(key.encode()) if isinstance(key, str) else int(key)


def stream(*keys: int | str) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([_key(k) for k in keys]))


def environment_seed(split_root: int, index: int) -> int:
    """Seed of environment ``index`` of the split whose root seed is ``split_root``."""
    return int(np.random.SeedSequence([int(split_root), int(index)]).generate_state(1, np.uint32)[0])
