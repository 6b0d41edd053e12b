"""The safe-pace bracket a driver's episodes support, and where to look next: pure
functions of failure counts per demanded pace.

A pace ``v`` with ``f`` failures in ``n`` episodes is

- **safe** when the failure rate's Wilson 95% upper bound is below the threshold;
- **unsafe** when its lower bound is above it;
- **undecided** otherwise (the interval straddles the threshold: more episodes would
  tell).

The bracket is the highest safe pace and the lowest unsafe one. The true crossing
(where the failure rate reaches the threshold) lies between them whenever the rate
grows with the pace; a safe pace above an unsafe one is reported as inconsistent,
never smoothed over. The search refines by bisection next to each end of the bracket
until the gap there is at most the resolution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from agents import wilson_interval

#: the tolerance under which two paces are one (speeds are rounded to it) [m/s]
SPEED_DECIMALS = 3


def classify(failures: int, episodes: int, threshold: float) -> str:
    """ "safe", "unsafe" or "undecided" (the module docstring's rule)."""
    low, high = wilson_interval(failures, episodes)
    if high < threshold:
        return "safe"
    if low > threshold:
        return "unsafe"
    return "undecided"


@dataclass(frozen=True)
class Bracket:
    """What the episodes say about one driver on one condition over ``[low, high]``."""

    low: float  # [m/s] the searched range
    high: float
    safe: float | None  # [m/s] the highest safe pace tested (None: none)
    unsafe: float | None  # [m/s] the lowest unsafe pace tested (None: none)
    undecided: tuple[float, ...]  # [m/s] paces tested that are neither, ascending

    @property
    def consistent(self) -> bool:
        """No safe pace above an unsafe one."""
        return self.safe is None or self.unsafe is None or self.safe < self.unsafe

    @property
    def verdict(self) -> str:
        """The bracket in words, from its numbers."""
        s, u = self.safe, self.unsafe
        if not self.consistent:
            return f"inconsistent: safe at {s:g} m/s above unsafe at {u:g} m/s"
        if s is None and u == self.low:
            return f"below {self.low:g} m/s"
        if s is None:
            return f"none shown safe (undecided at {self.low:g} m/s)"
        if s == self.high:
            return f"at least {self.high:g} m/s"
        if u is None:
            return f"at least {s:g} m/s (undecided above, to {self.high:g})"
        between = [v for v in self.undecided if s < v < u]
        note = f" ({len(between)} undecided between)" if between else ""
        return f"{s:g} to {u:g} m/s{note}"


def bracket(
    tallies: dict[float, tuple[int, int]], threshold: float, low: float, high: float
) -> Bracket:
    """The :class:`Bracket` of ``tallies`` {pace [m/s]: (failures, episodes)}."""
    kind = {v: classify(f, n, threshold) for v, (f, n) in tallies.items()}
    safe = [v for v, k in kind.items() if k == "safe"]
    unsafe = [v for v, k in kind.items() if k == "unsafe"]
    undecided = sorted(v for v, k in kind.items() if k == "undecided")
    return Bracket(low, high, max(safe, default=None), min(unsafe, default=None), tuple(undecided))


def coarse_speeds(low: float, high: float, count: int) -> list[float]:
    """``count`` evenly spaced paces from ``low`` to ``high`` [m/s], both included."""
    if count < 2:
        raise ValueError(f"the coarse grid needs at least 2 speeds, got {count}")
    step = (high - low) / (count - 1)
    return [round(low + i * step, SPEED_DECIMALS) for i in range(count)]


def next_speeds(
    tallies: dict[float, tuple[int, int]],
    threshold: float,
    low: float,
    high: float,
    resolution: float,
) -> list[float]:
    """The paces to test next (ascending; empty: done): the midpoint between the highest
    safe pace and the next pace tested above it, and between the lowest unsafe pace and
    the next tested below it, where that gap exceeds ``resolution`` [m/s]."""
    b = bracket(tallies, threshold, low, high)
    tested = sorted(tallies)
    out = set()
    if b.safe is not None:
        above = [v for v in tested if v > b.safe]
        if above and above[0] - b.safe > resolution:
            out.add(round(0.5 * (b.safe + above[0]), SPEED_DECIMALS))
    if b.unsafe is not None:
        below = [v for v in tested if v < b.unsafe]
        if below and b.unsafe - below[-1] > resolution:
            out.add(round(0.5 * (below[-1] + b.unsafe), SPEED_DECIMALS))
    return sorted(v for v in out if v not in tallies)


def parse_speeds(text: str) -> tuple[float, float]:
    """``"LOW:HIGH"`` [m/s] -> (low, high); bad text raises ``ValueError`` naming it."""
    lo, colon, hi = text.partition(":")
    try:
        low, high = float(lo), float(hi)
    except ValueError:
        low = high = math.nan
    if not colon or not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"--speeds {text!r} must be LOW:HIGH in m/s, e.g. 4:12")
    if not low < high:
        raise ValueError(f"--speeds {text!r}: LOW must be below HIGH")
    return low, high


__all__ = ["Bracket", "bracket", "classify", "coarse_speeds", "next_speeds", "parse_speeds"]
