"""Argument checks shared by the config schema and the plugins.

Each helper returns the value converted (``float``, ``int``, a ``(low, high)`` tuple) or raises
one :class:`ConfigError` that names the config key, what is allowed and what it got. Numbers must
be finite: NaN and infinity are refused everywhere.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Literal, TypeVar, overload

T = TypeVar("T")


class ConfigError(ValueError):
    """A config value outside what is allowed."""


def _bounds(low: float | None, high: float | None, ends: str) -> str:
    """How a range reads in an error: ``>= 0``, ``< 1``, ``in (0, 1]``, or nothing."""
    if low is not None and high is not None:
        return f" in {ends[0]}{low}, {high}{ends[1]}"
    if low is not None:
        return f" {'>=' if ends[0] == '[' else '>'} {low}"
    if high is not None:
        return f" {'<=' if ends[1] == ']' else '<'} {high}"
    return ""


def _within(value: float, low: float | None, high: float | None, ends: str) -> bool:
    above = low is None or (value >= low if ends[0] == "[" else value > low)
    below = high is None or (value <= high if ends[1] == "]" else value < high)
    return above and below


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def number(key: str, value: Any, low: float | None = None, high: float | None = None, ends: str = "[]") -> float:
    """A finite number within ``low``..``high`` (either may be None: unbounded); ``ends`` says
    which ends are included, as in interval notation: ``[]``, ``(]``, ``[)`` or ``()``, so
    ``number(key, x, 0, ends="(]")`` is ``x > 0``."""
    if not _is_number(value) or not _within(value, low, high, ends):
        raise ConfigError(f"{key} must be a finite number{_bounds(low, high, ends)}, got {value!r}")
    return float(value)


@overload
def integer(key: str, value: Any, low: int | None = None, high: int | None = None, optional: Literal[False] = False) -> int: ...
@overload
def integer(key: str, value: Any, low: int | None = None, high: int | None = None, *, optional: bool) -> int | None: ...
def integer(key: str, value: Any, low: int | None = None, high: int | None = None, optional: bool = False) -> int | None:
    """An integer within ``low``..``high`` (both included); with ``optional``, None too."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or not _within(value, low, high, "[]"):
        extra = " or null" if optional else ""
        raise ConfigError(f"{key} must be an integer{_bounds(low, high, '[]')}{extra}, got {value!r}")
    return value


def interval(key: str, bounds: Any, low: float = 0.0) -> tuple[float, float]:
    """``[a, b]`` of finite numbers with ``low <= a <= b``: a range that values are drawn from."""
    pair = list(bounds) if isinstance(bounds, Iterable) and not isinstance(bounds, str) else []
    if len(pair) != 2 or not all(_is_number(b) for b in pair) or not low <= pair[0] <= pair[1]:
        raise ConfigError(f"{key} must be [low, high] of finite numbers with {low} <= low <= high, got {bounds!r}")
    return float(pair[0]), float(pair[1])


@overload
def choice(key: str, value: Any, options: Mapping[str, T]) -> T: ...
@overload
def choice(key: str, value: Any, options: Sequence[str]) -> str: ...
def choice(key: str, value: Any, options: Mapping[str, T] | Sequence[str]) -> T | str:
    """``value``, one of the names ``options`` lists (in the error, in their order): what a
    mapping holds for it, else the name itself."""
    if not isinstance(value, str) or value not in options:
        raise ConfigError(f"{key} must be one of {list(options)}, got {value!r}")
    return options[value] if isinstance(options, Mapping) else value


def vector(key: str, values: Any, length: int) -> list[float]:
    """``length`` finite numbers (a position, a joint configuration)."""
    items = list(values) if isinstance(values, Iterable) and not isinstance(values, str) else []
    if len(items) != length or not all(_is_number(v) for v in items):
        raise ConfigError(f"{key} must be a list of {length} finite numbers, got {values!r}")
    return [float(v) for v in items]


def indices(key: str, value: Any, allow_auto: bool = False) -> None:
    """A list of episode indices >= 0 (or ``'auto'`` where allowed)."""
    if allow_auto and value == "auto":
        return
    items = list(value) if isinstance(value, Iterable) and not isinstance(value, str) else None
    if items is None or any(isinstance(i, bool) or not isinstance(i, int) or i < 0 for i in items):
        allowed = "'auto' or " if allow_auto else ""
        raise ConfigError(f"{key} must be {allowed}a list of episode indices >= 0, got {value!r}")
