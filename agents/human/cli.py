"""``python -m agents.human``: drive, record, and compare with other drivers.

Drive (a person; ``--script FILE`` plays timed input instead, ``--fast`` without
waiting for the wall clock, as a headless run does by itself)::

    python -m agents.human --env CVRT-Corner-v0 --episodes 5 --seed 0 --out runs/me

Compare other drivers on the recorded episodes (same seeds and options)::

    python -m agents.human --compare runs/me --driver path --driver ppo:corner
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from tracked_env.config import parse_kwarg_items

from .. import recording
from .summary import table

DEFAULT_CONTROL_DT = 0.05


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m agents.human", description=__doc__.split("\n")[0])
    p.add_argument("--env", default="CVRT-Corner-v0", help="env id (either action mode)")
    p.add_argument(
        "--env-kwargs",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="env kwargs, values read as YAML (e.g. steering=variable), as every CLI's",
    )
    p.add_argument("--episodes", type=int, default=3, help="episodes in DIR when done")
    p.add_argument("--seed", type=int, default=0, help="episode k is reset with seed + k")
    p.add_argument("--out", default="runs/human", help="the recording directory DIR")
    p.add_argument(
        "--control-dt", type=float, default=DEFAULT_CONTROL_DT, help="[s] one step and frame"
    )
    p.add_argument("--script", help="a JSON-lines file of timed key and axis events")
    pace = p.add_mutually_exclusive_group()
    pace.add_argument("--fast", action="store_true", help="do not pace to the wall clock")
    pace.add_argument(
        "--realtime", action="store_true", help="pace to the wall clock even headless"
    )
    p.add_argument("--gamepad", action="store_true", help="require a gamepad or wheel")
    p.add_argument(
        "--screenshot", metavar="PNG", help="save the window as the first episode driven ends"
    )
    p.add_argument("--compare", metavar="DIR", help="run --driver specs on DIR's episodes")
    p.add_argument("--driver", action="append", default=[], help="a driver spec (repeat)")
    return p


def _headless() -> bool:
    return os.environ.get("SDL_VIDEODRIVER") == "dummy"


def save_png(pixels, path: Path) -> None:
    """``pixels`` (H, W, 3) uint8 to a PNG at ``path``."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(pixels).save(path)


def drive(args) -> int:
    from .loop import Quit, Run, Session, check_control_dt
    from .script import load_script

    check_control_dt(args.control_dt)
    if args.episodes < 1:
        raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
    kwargs = parse_kwarg_items(args.env_kwargs)
    kwargs = {**kwargs, "control_dt": args.control_dt}
    script = load_script(args.script) if args.script else None
    out = Path(args.out)
    done = recording.episode_files(out) if out.is_dir() else []
    if done:  # resume: the same command goes on with the next episode
        first = json.loads(done[0].read_text())
        mine = {"env_id": args.env, "env_kwargs": kwargs, "seed": args.seed}
        theirs = {
            "env_id": first["env_id"],
            "env_kwargs": first["env_kwargs"],
            "seed": first["seed"] - first["episode"],
        }
        if mine != theirs:
            raise ValueError(
                f"{out} holds episodes of {theirs}; this run is {mine}: use another --out"
            )
    run = Run(args.env, kwargs, args.episodes, args.seed, str(out), script)
    run.fast = args.fast or (script is not None and _headless() and not args.realtime)
    from tracked_env.envs.rendering import FRAME_SIZE

    from .window import Window

    window = Window((FRAME_SIZE, FRAME_SIZE), gamepad=True if args.gamepad else None)
    session = Session(run, window)
    outcomes = [recording.load_episode(f)["result"] for f in done]
    try:
        for index in range(len(done), args.episodes):
            header, arrays, outcome, conditions = session.episode(index)
            path = recording.write_episode(out, index, header, arrays, outcome, conditions)
            outcomes.append(outcome)
            print(f"episode {index}: {verdict(outcome)} -> {path}", flush=True)
            if args.screenshot and index == len(done):  # the window as the episode ended
                save_png(window.snapshot(), Path(args.screenshot))
    except Quit:
        print("quit: every finished episode is kept; rerun the command to go on", flush=True)
    finally:
        session.close()
        window.close()
    if outcomes:
        print()
        print(table({"person" if script is None else "script": outcomes}), end="")
    return 0


def verdict(o) -> str:
    """One line on how an episode ended: finished, its loss of control's kind, cone strike
    or time up (:attr:`~agents.outcomes.EpisodeOutcome.end`), its time and speed."""
    kind = {"success": "finished", "cone_strike": "cone strike", "time_out": "time up"}.get(
        o.end, o.loss_of_control
    )
    return (
        f"{kind}, {o.time_s:.1f} s, mean speed {o.mean_speed:.2f} m/s (pace {o.target_speed:.2f})"
    )


def compare(args) -> int:
    from agents.evaluate import run_jobs

    episodes = recording.load_episodes(args.compare)
    if not args.driver:
        raise ValueError("--compare needs at least one --driver spec (e.g. --driver path)")
    env_id, kwargs = episodes[0]["env_id"], episodes[0]["env_kwargs"]
    jobs = [(int(e["seed"]), e["options"]) for e in episodes]
    who = episodes[0].get("driver", "person")
    rows = {who: [e["result"] for e in episodes]}
    for spec in args.driver:
        # a replay drives one env at a time, its episodes in order
        slots = 1 if spec.startswith("replay:") else 256
        rows[spec] = run_jobs(spec, env_id, jobs, kwargs, slots=slots)
    print(f"{len(jobs)} recorded episodes of {env_id} {kwargs} in {args.compare}")
    print()
    print(table(rows), end="")
    return 0


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return compare(args) if args.compare else drive(args)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
