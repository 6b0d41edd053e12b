"""``python -m eval.envelope``: the highest pace at which each driver stays safe, per
condition, as the bracket its episodes support.

    python -m eval.envelope --driver path --driver path:assumed_friction=0.3 \\
        --grid friction=0.3,0.5,0.84 radius=15 --speeds 4:14 --episodes 50 --out out/envelope

A failure is a loss of control or a cone strike. At each pace tested the failure
rate's Wilson 95% interval decides: safe (upper bound below ``--threshold``), unsafe
(lower bound above it) or undecided. The search runs a coarse grid over ``--speeds``,
then bisects next to the highest safe and the lowest unsafe pace until the gap is at
most ``--resolution``. Writes ``envelope.csv``, ``envelope.json`` and ``envelope.png``
to ``--out``; its blocks are eval.loc's (each pace a condition ``speed=v``), so the
same command resumes an interrupted search, and a changed threshold, range or episode
count reuses every pace already run.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass, replace
from pathlib import Path

from eval.loc.command import (
    add_driver_arguments,
    add_run_arguments,
    check_run_arguments,
    closing_line,
    run_command,
)
from eval.loc.conditions import AXES, BOUNDS, Condition, check_conditions, conditions_of, parse_grid
from eval.loc.distributed import RayBackend
from eval.loc.results import atomic_write, to_json
from eval.loc.study import (
    DriverEnv,
    check_out,
    identity_changes,
    parse_env_kwargs,
    prepare_drivers,
    run_header,
)

from ..independence import warning
from . import plots
from .bracket import parse_speeds
from .results import pace_rows, row, to_csv, to_markdown
from .search import Search, run_search

#: the file in ``--out`` that holds the search's definition
SEARCH_FILE = "search.json"

#: the grid axes the envelope takes: eval.loc's, but the pace, which it searches
GRID_AXES = tuple(a for a in AXES if a != "speed")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m eval.envelope", description=__doc__.split("\n\n")[0]
    )
    add_driver_arguments(p)
    p.add_argument(
        "--grid",
        nargs="+",
        default=[],
        metavar="AXIS=V1,V2",
        help=f"condition axes: {', '.join(GRID_AXES)} (default: the env's own draws)",
    )
    p.add_argument(
        "--speeds", default="4:12", metavar="LOW:HIGH", help="paces searched [m/s] (default 4:12)"
    )
    p.add_argument(
        "--threshold",
        type=float,
        default=0.1,
        help="the failure rate that counts as unsafe, in (0, 1) (default 0.1)",
    )
    p.add_argument(
        "--resolution",
        type=float,
        default=0.5,
        help="refine until the gap next to the bracket's ends is at most this [m/s] (0.5)",
    )
    p.add_argument("--coarse", type=int, default=5, help="paces of the first grid (default 5)")
    p.add_argument(
        "--rounds", type=int, default=6, help="refinement rounds after the first grid, at most (6)"
    )
    add_run_arguments(p, "episodes per driver, condition and pace")
    return p


def main(argv: list[str] | None = None) -> int:
    return run_command(build_parser().parse_args(argv), check, run)


@dataclass(frozen=True)
class Plan:
    """A checked search, ready to run."""

    what: str
    conditions: list[Condition]  # the pace left open
    drivers: list[DriverEnv]
    search: Search
    definition: dict


def search_changes(before: dict, now: dict) -> tuple[list[str], list[str]]:
    """Only what the blocks depend on must match (seed, env kwargs, a driver's env and
    model); the range, threshold, resolution, grid, drivers and episodes may change,
    reusing every pace already run."""
    return identity_changes(before, now), []


def check(args) -> Plan:
    """Everything checked before any work; raises ``ValueError`` naming the problem."""
    check_run_arguments(args)
    low, high = parse_speeds(args.speeds)
    lo, hi = BOUNDS["speed"]
    if not (lo <= low and high <= hi):
        raise ValueError(f"--speeds {args.speeds!r} must lie within [{lo:g}, {hi:g}] m/s")
    if not 0 < args.threshold < 1:
        raise ValueError(f"--threshold {args.threshold!r} must be a failure rate in (0, 1)")
    if not args.resolution > 0:
        raise ValueError(f"--resolution {args.resolution!r} must be > 0 m/s")
    if args.coarse < 2:
        raise ValueError(f"--coarse {args.coarse} must be at least 2 paces")
    if args.rounds < 0:
        raise ValueError(f"--rounds {args.rounds} must be >= 0")
    for item in args.grid:
        if item.partition("=")[0].strip() == "speed":
            raise ValueError(
                f"--grid {item!r}: the pace is what the envelope searches; give its range "
                "as --speeds LOW:HIGH"
            )
    grid = parse_grid(args.grid)
    conditions = conditions_of(grid)  # no axes: one condition, the env's own draws
    env_kwargs = parse_env_kwargs(args.env_kwargs)
    drivers = prepare_drivers(args.driver, args.env, env_kwargs)
    ends = [replace(c, speed=v) for c in conditions for v in (low, high)]
    for d in drivers:
        check_conditions(ends, d.cfg)  # the env's own bounds on the pace, and the axes
    search = Search(low, high, args.threshold, args.resolution, args.coarse, args.rounds)
    definition = {
        "drivers": [d.entry(env_kwargs) for d in drivers],
        "env_kwargs": env_kwargs,
        "seed": args.seed,
        "episodes": args.episodes,
        "grid": {a: list(v) for a, v in grid.items()},
        "speeds": [low, high],
        "threshold": args.threshold,
        "resolution": args.resolution,
        "coarse": args.coarse,
        "rounds": args.rounds,
    }
    hint = "a search in the same --out may change all but the seed, env kwargs and drivers' envs"
    check_out(args.out, SEARCH_FILE, definition, search_changes, hint)
    what = "grid " + " ".join(args.grid) if args.grid else "the env's own conditions"
    return Plan(what, conditions, drivers, search, definition)


def run(args, plan: Plan) -> int:
    """Run (or resume) the search ``check`` planned and write its files."""
    out: Path = args.out
    atomic_write(out / SEARCH_FILE, json.dumps(plan.definition, indent=2) + "\n")
    stats: dict = {"episodes_run": 0, "wall_s": 0.0}
    backend = RayBackend(args.address, args.task_episodes) if args.backend == "ray" else None
    cells, rounds = run_search(
        plan.drivers, plan.conditions, plan.search, args.episodes, args.seed, out,
        args.slots, not args.no_progress, backend, stats,
    )  # fmt: skip
    rows = [row(c, plan.search) for c in cells]
    about = {**plan.definition, "conditions": len(plan.conditions), "what": plan.what}
    header = run_header({**about, "rounds_run": rounds}, plan.drivers, stats, args.backend)
    atomic_write(out / "envelope.csv", to_csv(rows))
    detailed = [{**r, "paces": pace_rows(c, plan.search)} for r, c in zip(rows, cells, strict=True)]
    atomic_write(out / "envelope.json", to_json(header, detailed))
    made = ["envelope.csv", "envelope.json"]
    if plots.envelope(rows, plan.search.low, plan.search.high, out / "envelope.png"):
        made.append("envelope.png")
    if plots.margins(detailed, out / "margins.png"):
        made.append("margins.png")
    print(to_markdown(header, rows), end="")
    paces = {
        f"{c.driver} {c.condition.key} at {v:g} m/s": os
        for c in cells
        for v, os in c.outcomes.items()
    }
    said = warning(paces)
    if said:
        print(said)
    rate = header["run"]["episodes_per_s"]
    rounds_text = f" over {rounds} round{'' if rounds == 1 else 's'}"
    print(closing_line(stats, rate, False, f"{rounds_text}; wrote {', '.join(made)} to {out}"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
