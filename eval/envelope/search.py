"""The envelope's search over the pace, on eval.loc's blocks: each pace a condition
with ``speed=v``, so its episodes have eval.loc's seeds, and a pace tested before (in
an earlier round, or an interrupted run) is loaded from its blocks, not run again.

Round 0 runs the coarse grid of paces for every driver and condition; each later
round runs the paces :func:`~.bracket.next_speeds` asks for, until none is asked for
(every bracket is refined to the resolution) or the round limit is reached. The
search is a function of the counts alone, so a resumed run asks for the same paces.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from agents import EpisodeOutcome
from eval.loc.conditions import Condition
from eval.loc.study import DriverEnv, run_driver
from eval.loc.sweep import blocks_of

from .bracket import Bracket, bracket, coarse_speeds, next_speeds


@dataclass(frozen=True)
class Search:
    """The search's settings: the paces' range [m/s], the failure-rate threshold [-],
    the resolution [m/s], the coarse grid's size and the refinement rounds allowed."""

    low: float
    high: float
    threshold: float
    resolution: float
    coarse: int
    rounds: int


@dataclass
class Cell:
    """One driver on one condition (its pace left open): the outcomes at each pace."""

    driver: str
    condition: Condition
    outcomes: dict[float, list[EpisodeOutcome]] = field(default_factory=dict)
    settled: bool = False  # the search asked for no more paces (False: round limit)

    def tallies(self) -> dict[float, tuple[int, int]]:
        """{pace: (failures, episodes)}: a failure is a loss of control or a cone strike."""
        return {v: (sum(o.failure for o in os), len(os)) for v, os in self.outcomes.items()}

    def bracket(self, search: Search) -> Bracket:
        return bracket(self.tallies(), search.threshold, search.low, search.high)


def run_search(
    drivers: list[DriverEnv],
    conditions: list[Condition],
    search: Search,
    episodes: int,
    seed: int,
    out,
    slots: int,
    progress: bool,
    backend,
    stats: dict,
) -> tuple[list[Cell], int]:
    """Every driver x condition's :class:`Cell`, and the rounds run (the coarse grid
    is round 0)."""
    cells = {(d.spec, c.key): Cell(d.spec, c) for d in drivers for c in conditions}
    asked = {k: coarse_speeds(search.low, search.high, search.coarse) for k in cells}
    rounds = 0
    while any(asked.values()) and rounds <= search.rounds:
        for d in drivers:
            paced = [replace(c, speed=v) for c in conditions for v in asked[(d.spec, c.key)]]
            if not paced:
                continue
            blocks = blocks_of([d.spec], paced, episodes)
            label = f"round {rounds}, {len(paced)} paces: "
            got = run_driver(d, blocks, seed, out, slots, progress, backend, stats, label)
            for b in blocks:  # in episode order within each pace
                cell = cells[(d.spec, replace(b.condition, speed=None).key)]
                cell.outcomes.setdefault(b.condition.speed, []).extend(got[b])
        asked = {
            k: next_speeds(
                cell.tallies(), search.threshold, search.low, search.high, search.resolution
            )
            for k, cell in cells.items()
        }
        rounds += 1
    for k, cell in cells.items():
        cell.settled = not asked[k]
    return list(cells.values()), rounds
