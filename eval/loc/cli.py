"""``python -m eval.loc``: how often, and how, does each driver lose control at the pace
it is asked to keep, on each surface and corner?

    python -m eval.loc --driver path --driver path:assumed_friction=0.3 \\
        --grid friction=0.17,0.3,0.5,0.84 radius=15,30 speed=6,10 --episodes 100 --out out/loc
    python -m eval.loc --driver path --driver gear --set standard --out out/loc-standard

Writes ``results.csv``, ``results.json`` (rows and a run header), ``summary.md`` and
plots to ``--out``; run again with the same command to resume an interrupted sweep,
or with more drivers, conditions or episodes to grow it (the finished blocks are kept).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

from ..independence import warning
from . import plots
from .command import (
    add_driver_arguments,
    add_run_arguments,
    check_run_arguments,
    closing_line,
    run_command,
)
from .conditions import SETS, Condition, check_conditions, conditions_of, named_set, parse_grid
from .distributed import RayBackend
from .paths import loss_episodes
from .results import atomic_write, row, to_csv, to_json, to_markdown
from .study import (
    DriverEnv,
    check_out,
    growth,
    identity_changes,
    parse_env_kwargs,
    prepare_drivers,
    run_driver,
    run_header,
    shrinkage,
)
from .sweep import blocks_of

#: the file in ``--out`` that holds the sweep's definition
SWEEP_FILE = "sweep.json"
GROW_HINT = "a sweep in the same --out may only grow (add drivers, conditions or episodes)"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m eval.loc", description=__doc__.split("\n\n")[0])
    add_driver_arguments(p)
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument(
        "--grid",
        nargs="+",
        metavar="AXIS=V1,V2",
        help="axes: friction, radius, speed, patch, layout",
    )
    what.add_argument("--set", choices=sorted(SETS), help="a named, versioned evaluation set")
    add_run_arguments(p, "episodes per driver and condition")
    p.add_argument("--paths", type=int, default=6, help="loss-of-control episodes to draw")
    return p


def main(argv: list[str] | None = None) -> int:
    return run_command(build_parser().parse_args(argv), check, run)


@dataclass(frozen=True)
class Plan:
    """A checked sweep, ready to run."""

    what: str  # "set standard v1" or "grid friction=..."
    conditions: list[Condition]
    drivers: list[DriverEnv]  # in command-line order, without repeats
    definition: dict  # what sweep.json holds: a resumed sweep must match it
    grows: list[str]  # what this sweep adds to the one in --out (empty: none there)


def _grid_of(definition: dict) -> dict[str, tuple]:
    return {a: tuple(v) for a, v in definition["grid"].items()}


def _condition_keys(definition: dict) -> list[str]:
    return [c.key for c in conditions_of(_grid_of(definition))]


def sweep_changes(before: dict, now: dict) -> tuple[list[str], list[str]]:
    """(refused differences, growth) of the sweep ``now`` over the one saved ``before``."""
    refused = identity_changes(before, now) + shrinkage(before, now, _condition_keys)
    return refused, growth(before, now, _condition_keys)


def check(args) -> Plan:
    """Everything checked before any work: the drivers (built once on their envs), the
    env kwargs, every condition's reset options, and ``--out`` (empty, or holding this
    sweep or one it grows). Raises ``ValueError`` naming the problem."""
    check_run_arguments(args)
    env_kwargs = parse_env_kwargs(args.env_kwargs)
    if args.set:
        grid, version = named_set(args.set)
        what = f"set {args.set} v{version}"
    else:
        grid, version = parse_grid(args.grid), None
        what = "grid " + " ".join(args.grid)
    conditions = conditions_of(grid)
    drivers = prepare_drivers(args.driver, args.env, env_kwargs)
    for d in drivers:
        check_conditions(conditions, d.cfg)
    definition = {
        "drivers": [d.entry(env_kwargs) for d in drivers],
        "env_kwargs": env_kwargs,
        "seed": args.seed,
        "episodes": args.episodes,
        "set": args.set,
        "set_version": version,
        "grid": {a: list(v) for a, v in grid.items()},
    }
    grows = check_out(args.out, SWEEP_FILE, definition, sweep_changes, GROW_HINT)
    return Plan(what, conditions, drivers, definition, grows)


def run(args, plan: Plan) -> int:
    """Run (or resume, or grow) the sweep ``check`` planned and write its files."""
    what, conditions, drivers = plan.what, plan.conditions, plan.drivers
    out: Path = args.out
    if plan.grows:
        print(f"growing the sweep in {out} by {', '.join(plan.grows)}; finished blocks are kept")
    atomic_write(out / SWEEP_FILE, json.dumps(plan.definition, indent=2) + "\n")

    # ---- run (resuming what is done)
    rows, stats, results = [], {"episodes_run": 0, "wall_s": 0.0}, {}
    backend = RayBackend(args.address, args.task_episodes) if args.backend == "ray" else None
    for d in drivers:
        blocks = blocks_of([d.spec], conditions, args.episodes)
        progress = not args.no_progress
        got = run_driver(d, blocks, args.seed, out, args.slots, progress, backend, stats)
        for c in conditions:
            outcomes = [o for b in blocks if b.condition == c for o in got[b]]
            results[(d.spec, c.key)] = outcomes
            rows.append({**row(d.spec, c, outcomes), "env_id": d.env_id})

    about = {**plan.definition, "conditions": len(conditions), "what": what}
    header = run_header(about, drivers, stats, args.backend)
    atomic_write(
        out / "results.csv", to_csv([{k: v for k, v in r.items() if k != "env_id"} for r in rows])
    )
    atomic_write(out / "results.json", to_json(header, rows))
    summary = to_markdown(header, rows)
    atomic_write(out / "summary.md", summary)
    made = []
    if plots.loc_against_friction(rows, out / "loc_vs_friction.png"):
        made.append("loc_vs_friction.png")
    if plots.heat_maps(rows, out / "loc_heatmap.png"):
        made.append("loc_heatmap.png")
    eps = loss_episodes(results, conditions, drivers, args.seed, args.paths)
    if plots.loss_paths(eps, out / "loss_paths.png"):
        made.append("loss_paths.png")
    print(summary.split("\n\nPer condition")[0])
    said = warning({f"{spec} {key}": os for (spec, key), os in results.items()})
    if said:
        print(said)
    rate = header["run"]["episodes_per_s"]
    wrote = f"; wrote results.csv, results.json, summary.md{''.join(', ' + m for m in made)}"
    print(closing_line(stats, rate, True, f"{wrote} to {out}"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
