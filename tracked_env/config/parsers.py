"""Value parsers: each checks one value and returns it in canonical form; ``name`` is
what the error message calls the value, ``describe()`` gives its type and bounds for
the docs. Also :func:`unknown_names`, the message for names not in a list."""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

#: a value drawn per episode, ``(low, high)`` (a fixed value: ``(v, v)``); :class:`Span`'s
Range = tuple[float, float]


def is_number(value: Any) -> bool:
    """A real number (int, float or NumPy's), not a bool."""
    return not isinstance(value, (bool, np.bool_)) and isinstance(
        value, (int, float, np.integer, np.floating)
    )


@dataclass(frozen=True)
class Number:
    """A finite number in ``[lo, hi]`` (``(lo, hi]`` if ``open_lo``); ``angle``: radians,
    a value > ``hi`` hints degrees."""

    lo: float = -math.inf
    hi: float = math.inf
    unit: str = ""
    angle: bool = False
    open_lo: bool = False

    def __call__(self, name: str, value: Any) -> float:
        if not is_number(value):
            raise ValueError(f"{name} must be a number, got {value!r}")
        v = float(value)
        if self.angle and math.isfinite(v) and abs(v) > self.hi:
            raise ValueError(
                f"{name} is in radians and must be <= {self.hi:.4g}, got {value!r} "
                f"(for degrees use math.radians)"
            )
        above = v > self.lo if self.open_lo else v >= self.lo
        if not (math.isfinite(v) and above and v <= self.hi):
            raise ValueError(
                f"{name} must be a finite number in {self._interval('g')}, got {value!r}"
            )
        return v

    def _interval(self, f: str) -> str:
        return f"{'(' if self.open_lo else '['}{self.lo:{f}}, {self.hi:{f}}]"

    def describe(self) -> str:
        unit = "rad" if self.angle else self.unit
        return f"number in {self._interval('.4g')}" + (f" {unit}" if unit else "")


@dataclass(frozen=True)
class Span:
    """A number (fixed) or a ``(low, high)`` range drawn per episode, within bounds."""

    lo: float
    hi: float
    unit: str = ""
    angle: bool = False

    @property
    def scalar(self) -> Number:
        return Number(self.lo, self.hi, self.unit, self.angle)

    def __call__(self, name: str, value: Any) -> Range:
        want = (
            f"{name} must be a number or a (low, high) pair ([low, high], or low,high on"
            f" the command line), got {value!r}"
        )
        if isinstance(value, str):  # "low,high" as a CLI's --env-kwargs item reads it
            parts = value.split(",")
            try:
                value = [float(p) for p in parts] if len(parts) == 2 else float(value)
            except ValueError:
                raise ValueError(want) from None
        if isinstance(value, (list, tuple, np.ndarray)):
            if len(value) != 2:
                raise ValueError(want)
            a, b = self.scalar(name, value[0]), self.scalar(name, value[1])
            if a > b:
                raise ValueError(f"{name} range must have low <= high, got {value!r}")
            return (a, b)
        if not is_number(value):
            raise ValueError(want)
        v = self.scalar(name, value)
        return (v, v)

    def describe(self) -> str:
        unit = "rad" if self.angle else self.unit
        pair = "(low, high) (`low,high` in --env-kwargs)"
        return f"number or {pair} in [{self.lo:.4g}, {self.hi:.4g}]" + (f" {unit}" if unit else "")


@dataclass(frozen=True)
class OrNone:
    """``None`` (meaning: as the docs of the setting say), or a value of ``inner``."""

    inner: Span
    meaning: str

    @property
    def scalar(self) -> Number:
        return self.inner.scalar

    def __call__(self, name: str, value: Any) -> Any:
        return None if value is None else self.inner(name, value)

    def describe(self) -> str:
        return f"`None` ({self.meaning}) or {self.inner.describe()}"


@dataclass(frozen=True)
class Integer:
    """An int in ``lo..hi``; ``odd``: an odd one only."""

    lo: int
    hi: int
    odd: bool = False

    def __call__(self, name: str, value: Any) -> int:
        want = f"{'an odd' if self.odd else 'an'} int in {self.lo}..{self.hi}"
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name} must be {want}, got {value!r}")
        if not self.lo <= value <= self.hi or (self.odd and value % 2 == 0):
            raise ValueError(f"{name} must be {want}, got {value!r}")
        return int(value)

    def describe(self) -> str:
        return f"{'odd ' if self.odd else ''}int in {self.lo}..{self.hi}"


@dataclass(frozen=True)
class Flag:
    def __call__(self, name: str, value: Any) -> bool:
        if not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"{name} must be True or False, got {value!r}")
        return bool(value)

    def describe(self) -> str:
        return "bool"


@dataclass(frozen=True)
class Choice:
    values: tuple

    def __call__(self, name: str, value: Any) -> Any:
        hashable = isinstance(value, (str, int, np.integer))
        if not hashable or isinstance(value, (bool, np.bool_)) or value not in self.values:
            raise ValueError(f"{name} must be one of {list(self.values)}, got {value!r}")
        return value

    def describe(self) -> str:
        return " / ".join(f"`{v!r}`" for v in self.values)


@dataclass(frozen=True)
class Distances:
    """A non-empty sequence of numbers in ``[lo, hi]`` -> tuple."""

    lo: float
    hi: float
    unit: str = "m"

    def __call__(self, name: str, value: Any) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple, np.ndarray)):
            raise ValueError(f"{name} must be a sequence of {self.unit}, got {value!r}")
        d = tuple(Number(self.lo, self.hi)(name, x) for x in value)
        if not d:
            raise ValueError(f"{name} must not be empty")
        return d

    def describe(self) -> str:
        return f"sequence of numbers in [{self.lo:g}, {self.hi:g}] {self.unit}"


def unknown_names(what: str, names: Iterable[str], valid: Iterable[str], where: str = "") -> str:
    """The message for unknown ``names`` of ``what`` (``"env kwarg"``, ...) ``where``:
    each with the closest valid name ("did you mean"), then the valid ones."""
    valid = [str(v) for v in valid]
    parts = []
    for name in names:
        close = difflib.get_close_matches(str(name), valid, n=1)
        parts.append(f"{name!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
    many = "s" if len(parts) > 1 else ""
    at = f" in {where}" if where else ""
    return f"unknown {what}{many} {', '.join(parts)}{at}; valid: {', '.join(valid)}"
