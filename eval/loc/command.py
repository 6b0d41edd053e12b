"""What the study commands (``eval.loc``, ``eval.envelope``) share on the command line:
the driver, env, seed, output and backend arguments, their checks, and the exit codes
(2: bad input, nothing written; 1: a Ray task failed past its retries; 130: Ctrl-C;
the finished blocks kept in the last two)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym

from tracked_env.runtime.ray_cluster import RayUnavailable

from .distributed import TASK_EPISODES


def add_driver_arguments(p: argparse.ArgumentParser) -> None:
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
        help="env id (default CVRT-Corner-v0; the gear driver's CVRT-CornerGear-v0, or --env "
        "in gear mode; a PPO driver's the one it was trained on)",
    )


def add_run_arguments(p: argparse.ArgumentParser, episodes_help: str) -> None:
    """--episodes, --seed, --out, --env-kwargs, --slots and the backend's arguments."""
    p.add_argument("--episodes", type=int, default=50, help=episodes_help)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--env-kwargs", nargs="*", default=[], metavar="KEY=VALUE")
    p.add_argument(
        "--slots", type=int, default=256, help="episodes run at once in the native vector env"
    )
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


def check_run_arguments(args) -> None:
    """The run arguments' own checks; with ``--backend ray``, the cluster is joined now,
    before any file is written. Raises ``ValueError`` (or ``RayUnavailable``)."""
    if args.episodes < 1:
        raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
    if args.slots < 1:
        raise ValueError(f"--slots must be >= 1, got {args.slots}")
    if args.task_episodes < 1:
        raise ValueError(f"--task-episodes must be >= 1, got {args.task_episodes}")
    if args.address and args.backend != "ray":
        raise ValueError(f"--address {args.address} needs --backend ray")
    if args.backend == "ray":
        from tracked_env.runtime.ray_cluster import connect

        try:  # RayUnavailable: no [ray] extra
            connect(args.address)
        except ConnectionError as e:
            raise ValueError(f"--backend ray: {e}") from None


def closing_line(stats: dict, rate: float | None, per_minute: bool, wrote: str) -> str:
    """The last line a study prints: episodes, time and rate, and what it wrote."""
    speed = f"{rate:.0f} episodes/s" + (f", {60 * rate:.0f} per minute" if per_minute else "")
    return (
        f"\n{stats['episodes_run']} episodes run in {stats['wall_s']:.1f} s"
        + (f" ({speed})" if rate else "")
        + wrote
    )


def run_command(args, check: Callable, run: Callable) -> int:
    """``run(args, check(args))`` with the exit codes of the module docstring."""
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
