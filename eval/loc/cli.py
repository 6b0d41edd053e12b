"""``python -m eval.loc``: how often, and how, does each driver lose control at the pace
it is asked to keep, on each surface and corner?

    python -m eval.loc --driver path --driver path:assumed_friction=0.3 \\
        --grid friction=0.17,0.3,0.5,0.84 radius=15,30 speed=6,10 --episodes 100 --out out/loc
    python -m eval.loc --driver path --driver gear --set standard --out out/loc-standard

Writes ``results.csv``, ``results.json`` (rows and a run header), ``summary.md`` and
plots to ``--out``; run again with the same command to resume an interrupted sweep.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import platform
import sys
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import gymnasium as gym
import yaml

import tracked_env  # noqa: F401  (registers the ids)
from agents import load_driver, parse_spec
from agents.ppo import model_files, run_config
from tracked_env.cluster import RayUnavailable
from tracked_env.config import EnvConfig

from . import plots
from .conditions import SETS, Condition, check_conditions, conditions_of, named_set, parse_grid
from .distributed import TASK_EPISODES, RayBackend
from .paths import loss_episodes
from .results import atomic_write, row, to_csv, to_json, to_markdown
from .sweep import blocks_of, run_sweep

ENV_OF_KIND = {"path": "CVRT-Corner-v0", "gear": "CVRT-CornerGear-v0"}


def parse_env_kwargs(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, eq, text = item.partition("=")
        if not eq or not key:
            raise ValueError(f"--env-kwargs item {item!r} must be key=value")
        out[key] = yaml.safe_load(text)
    return out


def driver_env(spec: str, env: str | None) -> str:
    """The env id a driver runs on (a gear driver implies the gear env)."""
    s = parse_spec(spec)
    if s.kind in ENV_OF_KIND:
        want = ENV_OF_KIND[s.kind]
        if env is not None and env != want:
            raise ValueError(f"driver {spec!r} drives {want}, not --env {env}")
        return want
    if s.kind == "ppo":
        trained = run_config(s.path).get("env_id")
        if trained and env is not None and env != trained:
            raise ValueError(f"driver {spec!r} was trained on {trained}, not --env {env}")
        if trained:
            return trained
    return env or "CVRT-Corner-v0"


def model_digest(spec: str) -> dict:
    """A PPO driver's model and statistics, by content: a sweep resumed after the model
    in ``ppo:DIR`` changed is refused instead of mixing two models' blocks."""
    s = parse_spec(spec)
    if s.kind != "ppo":
        return {}
    files = [f for f in model_files(s.path) if f is not None]
    h = hashlib.sha256()
    for f in files:
        h.update(f.read_bytes())
    return {"model_sha256": h.hexdigest()}


def versions() -> dict:
    out = {"python": platform.python_version()}
    for pkg in ("tracked-env", "numpy", "numba", "gymnasium", "stable-baselines3", "torch"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def threading_layer() -> str | None:
    """The numba threading layer the parallel kernel ran on (None: it did not run)."""
    import numba

    try:
        return numba.threading_layer()
    except ValueError:
        return None


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m eval.loc", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--driver",
        action="append",
        required=True,
        metavar="SPEC",
        help="a driver spec (repeatable): path, path:assumed_friction=0.3, gear, random, ppo:DIR",
    )
    p.add_argument(
        "--env",
        default=None,
        help="env id for drivers that do not imply one (default CVRT-Corner-v0)",
    )
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument(
        "--grid",
        nargs="+",
        metavar="AXIS=V1,V2",
        help="axes: friction, radius, speed, patch, layout",
    )
    what.add_argument("--set", choices=sorted(SETS), help="a named, versioned evaluation set")
    p.add_argument("--episodes", type=int, default=50, help="episodes per driver and condition")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--env-kwargs", nargs="*", default=[], metavar="KEY=VALUE")
    p.add_argument(
        "--slots", type=int, default=256, help="episodes run at once in the native vector env"
    )
    p.add_argument("--paths", type=int, default=6, help="loss-of-control episodes to draw")
    p.add_argument(
        "--backend",
        choices=("serial", "ray"),
        default="serial",
        help="serial: one native batch here; ray: tasks on a Ray cluster (the [ray] extra)",
    )
    p.add_argument(
        "--address",
        default=None,
        help="Ray cluster to join (default: RAY_ADDRESS, else a new local loopback-only one)",
    )
    p.add_argument(
        "--task-episodes",
        type=int,
        default=TASK_EPISODES,
        help=f"episodes per Ray task, at least (default {TASK_EPISODES})",
    )
    p.add_argument("--no-progress", action="store_true")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        plan = check(args)
    except (ValueError, gym.error.Error, RayUnavailable) as e:
        # bad input (a driver spec, grid axis or value, env id or kwarg, another sweep's
        # directory): named, exit code 2, nothing written
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        return run(args, plan)
    except _ray_errors() as e:  # a task failed past its retries: the finished blocks stay
        print(
            f"error: a Ray task failed ({type(e).__name__}): {e}\nthe finished blocks are "
            f"saved in {args.out}; run the same command again to resume",
            file=sys.stderr,
        )
        return 1
    except KeyboardInterrupt:
        print(
            f"\ninterrupted: the finished blocks are saved in {args.out}; run the same "
            "command again to resume",
            file=sys.stderr,
        )
        return 130


def _ray_errors() -> tuple[type[BaseException], ...]:
    """Ray's exceptions, if Ray is loaded (it is only when the Ray backend runs)."""
    ray = sys.modules.get("ray")
    return (ray.exceptions.RayError,) if ray is not None else ()


@dataclass(frozen=True)
class Plan:
    """A checked sweep, ready to run."""

    what: str  # "set standard v1" or "grid friction=..."
    conditions: list[Condition]
    drivers: list[str]  # the specs, in command-line order, without repeats
    envs: dict[str, str]  # driver spec -> the env id it runs on
    configs: dict[str, EnvConfig]  # driver spec -> its env's config
    env_kwargs: dict
    definition: dict  # what sweep.json holds: a resumed sweep must match it


def check(args) -> Plan:
    """Everything checked before any work: the drivers (built once on their envs), the
    env kwargs, every condition's reset options, and ``--out`` (empty, or holding this
    very sweep). Raises ``ValueError`` naming the problem."""
    if args.episodes < 1:
        raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
    if args.slots < 1:
        raise ValueError(f"--slots must be >= 1, got {args.slots}")
    if args.task_episodes < 1:
        raise ValueError(f"--task-episodes must be >= 1, got {args.task_episodes}")
    if args.address and args.backend != "ray":
        raise ValueError(f"--address {args.address} needs --backend ray")
    if args.backend == "ray":
        from tracked_env.cluster import connect

        try:  # named now, before any file is written (RayUnavailable: no [ray] extra)
            connect(args.address)
        except ConnectionError as e:
            raise ValueError(f"--backend ray: {e}") from None
    env_kwargs = parse_env_kwargs(args.env_kwargs)
    if args.set:
        grid, version = named_set(args.set)
        what = f"set {args.set} v{version}"
    else:
        grid, version = parse_grid(args.grid), None
        what = "grid " + " ".join(args.grid)
    conditions = conditions_of(grid)
    drivers = list(dict.fromkeys(args.driver))
    envs = {d: driver_env(d, args.env) for d in drivers}
    configs = {}
    for d, env_id in envs.items():
        env = gym.make(env_id, **env_kwargs)  # checks the kwargs and the driver
        configs[d] = env.unwrapped.cfg
        load_driver(d, env.unwrapped)
        check_conditions(conditions, configs[d])
        env.close()
    definition = {
        "drivers": [{"spec": d, "env_id": envs[d], **model_digest(d)} for d in drivers],
        "env_kwargs": env_kwargs,
        "seed": args.seed,
        "episodes": args.episodes,
        "set": args.set,
        "set_version": version,
        "grid": {a: list(v) for a, v in grid.items()},
    }
    sweep_file = args.out / "sweep.json"
    if sweep_file.is_file():
        before = json.loads(sweep_file.read_text())
        if before != json.loads(json.dumps(definition)):
            raise ValueError(
                f"{args.out} holds another sweep ({sweep_file}); use a new --out or delete it"
            )
    elif args.out.exists() and (not args.out.is_dir() or any(args.out.iterdir())):
        raise ValueError(f"--out {args.out} exists and holds no sweep.json; use a new --out")
    return Plan(what, conditions, drivers, envs, configs, env_kwargs, definition)


def run(args, plan: Plan) -> int:
    """Run (or resume) the sweep ``check`` planned and write its files."""
    what, conditions, drivers = plan.what, plan.conditions, plan.drivers
    envs, configs, env_kwargs = plan.envs, plan.configs, plan.env_kwargs
    definition = plan.definition
    out: Path = args.out
    sweep_file = out / "sweep.json"
    if not sweep_file.is_file():
        atomic_write(sweep_file, json.dumps(definition, indent=2) + "\n")

    # ---- run (resuming what is done)
    rows, stats = [], {"episodes_run": 0, "wall_s": 0.0}
    results = {}
    backend = None
    if args.backend == "ray":
        backend = RayBackend(args.address, args.task_episodes)
    for d in drivers:
        blocks = blocks_of([d], conditions, args.episodes)
        cfg = configs[d]
        got, st = run_sweep(
            envs[d],
            env_kwargs,
            lambda c, cfg=cfg: c.options(cfg),
            blocks,
            args.seed,
            out,
            args.slots,
            progress=not args.no_progress,
            backend=backend,
        )
        stats["episodes_run"] += st["episodes_run"]
        stats["wall_s"] += st["wall_s"]
        if "tasks" in st:  # the Ray backend's: tasks, cluster CPUs, numba threads per worker
            stats["tasks"] = stats.get("tasks", 0) + st["tasks"]
            stats["workers"] = st["workers"]
            threads = set(stats.get("worker_numba_threads", [])) | set(st["worker_numba_threads"])
            stats["worker_numba_threads"] = sorted(threads)
            compiles = max(stats.get("worker_kernel_compiles", 0), st["worker_kernel_compiles"])
            stats["worker_kernel_compiles"] = compiles
        on = f" as {st['tasks']} Ray tasks on {st['workers']} CPUs" if "tasks" in st else ""
        print(
            f"{d} on {envs[d]}: {st['episodes_run']} episodes run{on} in {st['wall_s']:.1f} s "
            f"({st['episodes_per_s']:.0f} episodes/s); {st['blocks_loaded']} of {len(blocks)} "
            "blocks were done before"
        )
        for c in conditions:
            outcomes = [o for b in blocks if b.condition == c for o in got[b]]
            results[(d, c.key)] = outcomes
            rows.append({**row(d, c, outcomes), "env_id": envs[d]})

    header = {
        **definition,
        "conditions": len(conditions),
        "what": what,
        "env_id": ", ".join(dict.fromkeys(envs.values())),
        "versions": versions(),
        "run": {
            **stats,
            "episodes_per_s": stats["episodes_run"] / stats["wall_s"] if stats["wall_s"] else None,
            "numba_threading_layer": threading_layer(),
            "backend": args.backend,
        },
    }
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
    eps = loss_episodes(results, conditions, envs, env_kwargs, configs, args.seed, args.paths)
    if plots.loss_paths(eps, out / "loss_paths.png"):
        made.append("loss_paths.png")
    print(summary.split("\n\nPer condition")[0])
    rate = header["run"]["episodes_per_s"]
    print(
        f"\n{stats['episodes_run']} episodes run in {stats['wall_s']:.1f} s"
        + (f" ({rate:.0f} episodes/s, {60 * rate:.0f} per minute)" if rate else "")
        + f"; wrote results.csv, results.json, summary.md{''.join(', ' + m for m in made)} to {out}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
