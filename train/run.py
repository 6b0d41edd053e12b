"""One training run of ``python -m train.ppo`` (without ``--seeds``): build the env and
the model, train (Ctrl-C and SIGTERM save and stop), draw the curve, evaluate. The
command line and what a run directory holds: :mod:`train.ppo`; several seeds:
:mod:`train.seeds`."""

from __future__ import annotations

import argparse
import datetime as dt
import os
import shlex
import signal
import sys
import time
from pathlib import Path
from typing import Any

from . import config_io
from .report import CLASSICAL, table
from .settings import (
    CONFIG,
    MODEL,
    VECNORM,
    config_record,
    resolve,
    trained_steps,
    vecnormalize_for,
    versions,
)

INTERRUPTED = 128 + signal.SIGINT  # exit status after Ctrl-C (SIGTERM: 128 + 15), as a shell


# ---------------------------------------------------------------- building


def configure_threads(n: int) -> None:
    import numba
    import torch

    torch.set_num_threads(n)
    numba.set_num_threads(min(n, numba.config.NUMBA_NUM_THREADS))


def make_env(s: dict[str, Any], start: int):
    """The training env: native batch, ``VecMonitor`` writing ``train_<start>.monitor.csv``,
    then ``VecNormalize`` (fresh, or the saved statistics on resume)."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from tracked_env.adapters.sb3 import make_vec_env

    # A resumed segment draws new episodes: seeds continue from where the run stands.
    venv = make_vec_env(
        s["env_id"], s["n_envs"], seed=s["seed"] + start, monitor=False, **s["env_kwargs"]
    )
    wrapper = s["hyperparams"].get("env_wrapper")
    if wrapper is not None:  # the policy's action parametrisation (adapters.pace_relative)
        from tracked_env.adapters.pace_relative import WRAPPERS
        from tracked_env.adapters.sb3 import VecPaceRelativeAction

        if wrapper not in WRAPPERS:
            raise ValueError(f"env_wrapper {wrapper!r} is not supported; only {WRAPPERS}")
        venv = VecPaceRelativeAction(venv)
    venv = VecMonitor(
        venv,
        filename=str(s["out"] / f"train_{start}"),
        info_keywords=("is_success", "loss_of_control", "failure"),
    )
    norm = config_io.normalize_kwargs(s["hyperparams"])
    if norm is None:
        return venv
    if s["resume"]:
        stats = vecnormalize_for(s["model_path"])
        if not stats.exists():
            raise FileNotFoundError(f"{stats} missing: the run normalises observations")
        venv = VecNormalize.load(str(stats), venv)
        venv.training = True
        return venv
    norm.setdefault("gamma", s["hyperparams"]["gamma"])  # as the zoo does
    return VecNormalize(venv, **norm)


def _tensorboard_dir(out: Path) -> str | None:
    try:
        import tensorboard  # noqa: F401
    except ImportError:
        print("note: tensorboard is not installed; no TensorBoard logs (pip install tensorboard)")
        return None
    return str(out / "tb")


def _progress_bar(requested: bool) -> bool:
    if not requested:
        return False
    try:
        import rich  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError:
        print("note: no progress bar (it needs tqdm and rich: pip install rich)")
        return False
    return True


def make_model(s: dict[str, Any], venv, verbose: int):
    from stable_baselines3 import PPO

    kw = config_io.ppo_kwargs(s["hyperparams"])
    tb = _tensorboard_dir(s["out"])
    if not s["resume"]:
        return PPO(
            env=venv, seed=s["seed"], device="cpu", verbose=verbose, tensorboard_log=tb, **kw
        )
    # The schedules from the config, not unpickled from the zip (same values, no
    # dependence on how an older version pickled them).
    custom = {k: kw[k] for k in ("learning_rate", "clip_range", "clip_range_vf")}
    model = PPO.load(
        s["model_path"], env=venv, device="cpu", custom_objects=custom,
        verbose=verbose, tensorboard_log=tb,
    )  # fmt: skip
    model.num_timesteps = s["start"]  # whole rollouts (settings.trained_steps)
    model.set_random_seed(s["seed"] + model.num_timesteps)
    return model


def save(model, out: Path) -> None:
    from stable_baselines3.common.vec_env import VecNormalize

    model.save(out / MODEL)
    if isinstance(model.get_env(), VecNormalize):
        model.get_env().save(str(out / VECNORM))


def raise_on_sigterm(signum, frame):
    raise KeyboardInterrupt(signum)


# ---------------------------------------------------------------- main


def train(s: dict[str, Any], args: argparse.Namespace) -> tuple[Any, int]:
    """Train to the planned timesteps; returns the model and 0, or the exit status of
    the signal that interrupted it (130 for Ctrl-C, 143 for SIGTERM).
    Whatever happens, the model, its statistics and ``config.yml`` are saved."""
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    from .callbacks import StopWhen, TaskStats, line_interval

    out: Path = s["out"]
    venv = make_env(s, s["start"])
    model = make_model(s, venv, args.verbose)
    start = model.num_timesteps
    rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
    # the short lines stand in for SB3's tables; with --verbose 1 the tables show it all
    every = None if args.verbose else args.log_every or line_interval(s["timesteps"] // rollout)
    checkpoints = CheckpointCallback(
        save_freq=max(args.checkpoint_freq // s["n_envs"], 1), save_path=str(out / "checkpoints"),
        name_prefix="model", save_vecnormalize=True,
    )  # fmt: skip
    # SIGTERM handled from here on (a config.yml saying "running" means it is).
    previous = signal.signal(signal.SIGTERM, raise_on_sigterm)
    s["run"].update(status="running", started_utc=dt.datetime.now(dt.timezone.utc).isoformat())
    s["run"]["versions"] = versions()
    here = s.get("command") or command_line(sys.argv[1:])
    if s["resume"]:  # the command that made the run stays; each resumption is added
        s["run"]["resumed_with"] = [*s["run"].get("resumed_with", []), here]
    else:
        s["run"]["command"] = here
    config_io.write_yaml(out / CONFIG, config_record(s))
    interrupted = 0
    t0 = time.perf_counter()
    try:
        model.learn(
            total_timesteps=s["timesteps"] - start,
            callback=CallbackList(
                [
                    TaskStats(line_every=every, total=s["timesteps"]),
                    checkpoints,
                    *([StopWhen(s["stop"])] if s.get("stop") else []),
                ]
            ),
            reset_num_timesteps=False,  # the count and the schedule continue on resume
            tb_log_name="PPO",
            progress_bar=_progress_bar(not args.no_progress_bar),
        )
    except KeyboardInterrupt as e:
        signum = e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
        interrupted = 128 + signum
        # the rollout being collected is lost (nothing was trained on it)
        rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
        model.num_timesteps = max(trained_steps(model.num_timesteps, rollout), start)
        print(f"\ninterrupted at {model.num_timesteps} steps: saving to {out}", file=sys.stderr)
    finally:
        wall = time.perf_counter() - t0
        signal.signal(signal.SIGTERM, previous)
        save(model, out)
        run = s["run"]
        run["segments"] = [*run.get("segments", []), [start, model.num_timesteps, round(wall, 2)]]
        run["num_timesteps"] = model.num_timesteps
        run["train_wall_time_s"] = round(sum(seg[2] for seg in run["segments"]), 2)
        done = sum(seg[1] - seg[0] for seg in run["segments"])
        run["steps_per_s"] = round(done / max(run["train_wall_time_s"], 1e-9), 1)
        run["status"] = "interrupted" if interrupted else "finished"
        config_io.write_yaml(out / CONFIG, config_record(s))
    model.get_env().close()
    return model, interrupted


def draw_curve(out: Path) -> None:
    """``out/curve.png`` from the run's Monitor CSVs (a notice if no episode ended)."""
    from .curve import plot

    try:
        print(f"training curve: {plot(out)}")
    except FileNotFoundError as e:
        print(f"note: no training curve ({e})")


def evaluate(s: dict[str, Any], episodes: int, seed: int) -> str | None:
    """The table of the trained model beside the env's classical driver, or None (with a
    notice) when the ``agents`` package is missing."""
    try:
        import agents
    except ImportError as e:
        print(f"note: evaluation skipped ({e})")
        return None
    specs = {"ppo": f"ppo:{s['out']}"}
    if s["env_id"] in CLASSICAL:
        specs[CLASSICAL[s["env_id"]]] = CLASSICAL[s["env_id"]]
    results = {
        name: agents.evaluate(spec, s["env_id"], episodes, seed, env_kwargs=s["env_kwargs"])
        for name, spec in specs.items()
    }
    s["eval"] = {"episodes": episodes, "seed": seed, "results": results}
    config_io.write_yaml(s["out"] / CONFIG, config_record(s))
    return table(results, s["env_id"], seed)


def command_line(argv: list[str]) -> str:
    """The command ``config.yml`` records: ``python -m train.ppo`` with ``argv``."""
    return shlex.join(["python", "-m", "train.ppo", *argv])


def run_one(args: argparse.Namespace, command: str | None = None, stop=None) -> int:
    """One training run (``--seed``), as ``python -m train.ppo`` without ``--seeds``;
    ``command`` is what ``config.yml`` records as the command that made it; ``stop()``,
    if given, is asked after every rollout whether to stop as Ctrl-C does."""
    s = resolve(args)
    s["command"], s["stop"] = command, stop
    if s["timesteps"] != s["timesteps_requested"]:
        rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
        print(f"note: {s['timesteps_requested']} steps rounded up to {s['timesteps']} "
              f"(whole rollouts of {rollout})")  # fmt: skip
    configure_threads(args.threads)
    os.makedirs(s["out"], exist_ok=True)
    model, interrupted = train(s, args)
    run = s["run"]
    print(f"{run['num_timesteps']} steps in {run['train_wall_time_s']:.1f} s of training "
          f"({run['steps_per_s']:.0f} steps/s); saved to {s['out']}")  # fmt: skip
    draw_curve(s["out"])
    if interrupted:
        print(f"resume with: python -m train.ppo --resume {s['out']}")
        return interrupted
    if s["eval_plan"]["episodes"]:
        text = evaluate(s, s["eval_plan"]["episodes"], s["eval_plan"]["seed"])
        if text:
            print(text)
    return 0
