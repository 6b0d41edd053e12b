"""Gears by number, for the evaluation tools (the paper's Table 1 through the physics)."""

from __future__ import annotations

from tracked_env.physics import Gear, gear_table


def gear(number: int, third_gear_ratio: str = "measured") -> Gear:
    """Gear ``number`` (1..7) of [P] Table 1; ``third_gear_ratio`` as :func:`gear_table`."""
    for g in gear_table(third_gear_ratio):
        if g.number == number:
            return g
    numbers = [g.number for g in gear_table(third_gear_ratio)]
    raise ValueError(f"gear must be one of {numbers}, got {number!r}")
