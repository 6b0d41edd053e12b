"""The run's settings: the command line checked and completed, and ``config.yml``.

:func:`resolve` turns ``python -m train.ppo``'s arguments (with ``DIR/config.yml`` on
``--resume``) into one dict: env id and kwargs, seed, n_envs, the zoo-format
hyperparameters, the planned timesteps (rounded up to whole rollouts), the final
evaluation planned (``eval_plan``: episodes and first seed; a resumed run keeps its
own unless given again) and the run's record so far. Every bad value raises
:class:`UsageError` naming it, before an env is stepped or a file written.
:func:`config_record` is what ``config.yml`` holds.
"""

from __future__ import annotations

import argparse
import math
import platform
import re
from importlib import metadata
from pathlib import Path
from typing import Any

from agents.ppo import CONFIG_FILE, MODEL_FILE, NORMALISATION_FILE

from . import config_io

DEFAULT_CONFIG = Path(__file__).with_name("hyperparams") / "ppo.yml"
DEFAULT_ENV = "CVRT-Corner-v0"
DEFAULT_EVAL_EPISODES = 200
DEFAULT_EVAL_SEED = 1_000_003  # far from the training seeds (seed + env index)
PACKAGES = ("numpy", "numba", "gymnasium", "stable-baselines3", "torch", "tracked-env")
# the run directory's files, named where the ppo: driver reads them
CONFIG, MODEL, VECNORM = CONFIG_FILE, MODEL_FILE, NORMALISATION_FILE


def _positive(name: str, value: int | None) -> None:
    if value is not None and value <= 0:
        raise ValueError(f"{name} must be a positive integer, got {value}")


def _check_env_id(env_id: str) -> None:
    import gymnasium as gym

    import tracked_env

    if env_id not in gym.registry:
        raise ValueError(f"unknown env id {env_id!r}; choose from {sorted(tracked_env.ENV_IDS)}")


def _check_env_kwargs(env_id: str, env_kwargs: dict[str, Any]) -> None:
    """Build one env to let its own checks name a bad kwarg before anything is written."""
    import gymnasium as gym

    try:
        gym.make(env_id, **env_kwargs).close()
    except (TypeError, ValueError) as e:
        raise ValueError(f"--env-kwargs {env_kwargs}: {e}") from e


class UsageError(ValueError):
    """A bad command line or run directory, found before anything is trained."""


def resolve(args: argparse.Namespace) -> dict[str, Any]:
    """The run's settings from the command line (and ``DIR/config.yml`` on resume), the
    planned timesteps rounded up to whole rollouts. Every bad value raises
    :class:`UsageError` naming it, before any env is stepped or file written."""
    try:
        s = _resolve(args)
    except (ValueError, OSError) as e:
        raise UsageError(str(e)) from e
    rollout = s["hyperparams"]["n_steps"] * s["n_envs"]
    s["timesteps"] = planned_total(s["timesteps_requested"], rollout)
    s["start"] = trained_steps(s["start"], rollout)
    if s["resume"] and s["timesteps"] <= s["start"]:
        raise UsageError(
            f"--resume {s['out']}: the run is at {s['start']} steps, at or past its "
            f"planned {s['timesteps']}; give a larger --timesteps to continue it"
        )
    return s


def _resolve(args: argparse.Namespace) -> dict[str, Any]:
    for name in ("timesteps", "n_envs", "checkpoint_freq", "threads", "log_every"):
        _positive("--" + name.replace("_", "-"), getattr(args, name))
    if args.eval_episodes is not None and args.eval_episodes < 0:
        raise ValueError(f"--eval-episodes must be >= 0, got {args.eval_episodes}")
    env_kwargs = config_io.parse_env_kwargs(args.env_kwargs)
    if args.resume is not None:
        s = _resolve_resume(args, env_kwargs)
        saved = s.pop("saved_eval_plan")
    else:
        s = _resolve_new(args, env_kwargs)
        saved = {}
    # the final evaluation asked for: given now, else the run's own (on resume), else the default
    s["eval_plan"] = {
        "episodes": _first(args.eval_episodes, saved.get("episodes"), DEFAULT_EVAL_EPISODES),
        "seed": _first(args.eval_seed, saved.get("seed"), DEFAULT_EVAL_SEED),
    }
    return s


def _first(*values):
    return next(v for v in values if v is not None)


def _resolve_new(args: argparse.Namespace, env_kwargs: dict) -> dict[str, Any]:
    env_id = args.env or DEFAULT_ENV
    _check_env_id(env_id)
    hp = config_io.load_hyperparams(args.config or DEFAULT_CONFIG, env_id)
    if args.n_envs is not None:
        hp["n_envs"] = args.n_envs
    timesteps = args.timesteps or hp["n_timesteps"]
    if timesteps is None:
        raise ValueError(f"no --timesteps given and no n_timesteps for {env_id!r} in the config")
    seed = 0 if args.seed is None else args.seed
    _check_env_kwargs(env_id, env_kwargs)
    out = args.out or Path("runs") / f"{env_id}-seed{seed}"
    if (out / MODEL).exists():
        raise FileExistsError(f"{out / MODEL} exists: continue it with --resume {out}")
    return {
        "env_id": env_id, "env_kwargs": env_kwargs, "seed": seed, "n_envs": hp["n_envs"],
        "timesteps_requested": int(timesteps), "hyperparams": hp, "out": out, "resume": False,
        "start": 0,
        "run": {"status": "new", "num_timesteps": 0, "train_wall_time_s": 0.0, "segments": []},
    }  # fmt: skip


def _resolve_resume(args: argparse.Namespace, env_kwargs: dict) -> dict[str, Any]:
    d = args.resume
    if not (d / CONFIG).is_file():
        raise FileNotFoundError(f"--resume {str(d)!r}: no {CONFIG} there (not a run directory)")
    saved = config_io.read_yaml(d / CONFIG)
    given = {"--env": args.env, "--seed": args.seed, "--n-envs": args.n_envs}
    for flag, key in zip(given, ("env_id", "seed", "n_envs"), strict=True):
        if given[flag] is not None and given[flag] != saved[key]:
            raise ValueError(f"--resume {d}: the run has {key}={saved[key]!r}, not {given[flag]!r}")
    for flag, value in (("--config", args.config), ("--env-kwargs", env_kwargs or None)):
        if value is not None:
            raise ValueError(f"--resume {d}: {flag} cannot change a run (its {CONFIG} holds them)")
    if args.out is not None and args.out.resolve() != d.resolve():
        raise ValueError(f"--resume {d} writes back to {d}; --out {args.out} differs")
    hp = config_io.load_hyperparams(d / CONFIG, saved["env_id"])
    model_path, start = latest_model(d, saved)
    if model_path is None:
        raise FileNotFoundError(f"--resume {str(d)!r}: no {MODEL} and no checkpoint to resume")
    timesteps = args.timesteps or saved["timesteps"]
    return {
        "env_id": saved["env_id"], "env_kwargs": dict(saved.get("env_kwargs") or {}),
        "seed": saved["seed"], "n_envs": saved["n_envs"], "timesteps_requested": int(timesteps),
        "hyperparams": hp, "out": d, "resume": True, "run": dict(saved.get("run") or {}),
        "model_path": model_path, "start": start,
        "saved_eval_plan": dict(saved.get("eval_plan") or {}),
    }  # fmt: skip


def latest_model(d: Path, saved: dict) -> tuple[Path | None, int]:
    """The newest of ``DIR/model.zip`` and the checkpoints, with its step count (a run
    killed without warning has only checkpoints newer than its last model.zip)."""
    best: tuple[Path | None, int] = (None, -1)
    if (d / MODEL).exists():
        best = (d / MODEL, int((saved.get("run") or {}).get("num_timesteps", 0)))
    for p in (d / "checkpoints").glob("model_*_steps.zip"):
        m = re.fullmatch(r"model_(\d+)_steps\.zip", p.name)
        if m and int(m.group(1)) > best[1]:
            best = (p, int(m.group(1)))
    return best


def vecnormalize_for(model_path: Path) -> Path:
    if model_path.name == MODEL:
        return model_path.with_name(VECNORM)
    steps = re.fullmatch(r"model_(\d+)_steps\.zip", model_path.name).group(1)
    return model_path.with_name(f"model_vecnormalize_{steps}_steps.pkl")


def planned_total(timesteps: int, rollout: int) -> int:
    """Whole rollouts: SB3 only stops between rollouts, and a linear schedule ends at 0
    only if the last rollout ends on the plan."""
    return math.ceil(timesteps / rollout) * rollout


def trained_steps(num_timesteps: int, rollout: int) -> int:
    """The steps of the whole rollouts in ``num_timesteps``: a run stopped mid-rollout
    (Ctrl-C, a checkpoint between two updates) has trained on no step of the rollout it
    was collecting, so it resumes from that rollout's start, and a resumed run still
    ends on its plan (and its progress bar on its total)."""
    return num_timesteps // rollout * rollout


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def config_record(s: dict[str, Any]) -> dict[str, Any]:
    """What ``config.yml`` holds (the hyperparameters in zoo form, as loaded)."""
    hp = dict(s["hyperparams"])
    hp["n_envs"], hp["n_timesteps"] = s["n_envs"], s["timesteps"]
    return {
        "env_id": s["env_id"], "env_kwargs": s["env_kwargs"], "seed": s["seed"],
        "n_envs": s["n_envs"], "timesteps": s["timesteps"],
        "timesteps_requested": s["timesteps_requested"], "hyperparams": hp,
        "eval_plan": s["eval_plan"], "eval": s.get("eval"), "run": s["run"],
    }  # fmt: skip
