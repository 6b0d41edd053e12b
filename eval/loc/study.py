"""What a study of drivers over conditions shares between ``eval.loc`` and
``eval.envelope``: the env each driver runs on, the study's definition (what its blocks
depend on) and the check of ``--out`` against it, running the blocks driver by driver,
and the run header.

A block's outcomes depend on its driver (spec, env id and kwargs, a PPO model's
content), the sweep seed, the condition's values and the episode indices: nothing
else. So a study in the same ``--out`` may **grow** (more drivers, conditions or
episodes) and keep every finished block, but a changed seed, env kwarg, driver env or
model would mix two studies' episodes, and is refused naming the difference.
"""

from __future__ import annotations

import hashlib
import json
import platform
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import gymnasium as gym

import tracked_env  # noqa: F401  (registers the ids)
from agents import DRIVERS, load_driver, parse_spec
from agents.ppo import model_files, run_config
from tracked_env.config import EnvConfig, parse_kwarg_items

from .sweep import Block, run_sweep

#: the env a driver of each action mode runs on when no ``--env`` is given
DEFAULT_ENV = {"tracks": "CVRT-Corner-v0", "gear": "CVRT-CornerGear-v0"}


def parse_env_kwargs(items: list[str]) -> dict:
    """``--env-kwargs k=v ...``: :func:`tracked_env.config.parse_kwarg_items`."""
    return parse_kwarg_items(items)


def make_env(env_id: str, env_kwargs: dict):
    """``gymnasium.make(env_id, **env_kwargs)``; kwargs the env does not take raise
    ``ValueError`` naming them (an env may reject one with a ``TypeError``)."""
    try:
        return gym.make(env_id, **env_kwargs)
    except TypeError as e:
        raise ValueError(f"{env_id} does not take env kwargs {env_kwargs}: {e}") from None


def driver_env(spec: str, env: str | None, env_kwargs: dict) -> tuple[str, dict]:
    """The env id a driver runs on, and the kwargs it is made with.

    - ``ppo:DIR``: the env it was trained on (``DIR/config.yml``) unless ``--env`` names
      another, which it then drives in its own action mode (a transfer study: the shipped
      corner policy on the lane change; the model checks the observation's shape).
    - ``path`` (tracks) and ``gear`` (gear controls): ``--env`` in the driver's action
      mode, by default ``CVRT-Corner-v0`` and ``CVRT-CornerGear-v0``. An env in tracks
      mode is made in gear mode for the gear driver (``action_mode="gear"`` added to its
      kwargs, which every env id takes, so gear-only kwargs such as ``steering`` are
      taken); a path driver on a gear env is refused.
    - ``random`` (either mode): ``--env``, by default ``CVRT-Corner-v0``.
    """
    s = parse_spec(spec)
    if s.kind == "ppo":
        run = run_config(s.path)
        trained = run.get("env_id")
        if trained is None or env is None or env == trained:
            return trained or env or DEFAULT_ENV["tracks"], dict(env_kwargs)
        made = make_env(trained, run.get("env_kwargs") or {})
        want, env_id = made.unwrapped.cfg.action_mode, env
        made.close()
    else:
        want = DRIVERS[s.kind].action_mode
        env_id = env or DEFAULT_ENV[want or "tracks"]
    if want is None:
        return env_id, dict(env_kwargs)
    mode = env_action_mode(env_id, env_kwargs)
    if mode == want:
        return env_id, dict(env_kwargs)
    if want == "gear" and "action_mode" not in env_kwargs:
        return env_id, {**env_kwargs, "action_mode": "gear"}
    raise ValueError(
        f"driver {spec!r} drives an env in action mode {want!r}; {env_id} with env kwargs "
        f"{env_kwargs} is in {mode!r} mode (the gear driver runs on any env in gear mode, "
        f"the path driver on any in tracks mode)"
    )


def env_action_mode(env_id: str, env_kwargs: dict) -> str:
    """The action mode ``env_id`` made with ``env_kwargs`` has: the ``action_mode`` kwarg's,
    else the id's own, probed without the kwargs (no other kwarg changes the mode, and a
    gear-only one such as ``steering`` is refused by the id's tracks mode)."""
    if "action_mode" in env_kwargs:
        return env_kwargs["action_mode"]
    e = make_env(env_id, {})
    mode = e.unwrapped.cfg.action_mode
    e.close()
    return mode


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


@dataclass(frozen=True)
class DriverEnv:
    """A driver and the env it runs on, checked."""

    spec: str
    env_id: str
    env_kwargs: dict  # the kwargs it is made with (the study's, and action_mode for gear)
    cfg: EnvConfig

    def entry(self, study_kwargs: dict) -> dict:
        """The driver's entry in the study definition (its kwargs only where they differ
        from the study's)."""
        extra = {} if self.env_kwargs == study_kwargs else {"env_kwargs": self.env_kwargs}
        return {"spec": self.spec, "env_id": self.env_id, **extra, **model_digest(self.spec)}


def prepare_drivers(specs: list[str], env: str | None, env_kwargs: dict) -> list[DriverEnv]:
    """Each driver (repeats dropped) on its env, built once to check the kwargs and the
    driver; raises ``ValueError`` (or a gymnasium error) naming the problem."""
    out = []
    for d in dict.fromkeys(specs):
        env_id, kwargs = driver_env(d, env, env_kwargs)
        e = make_env(env_id, kwargs)
        load_driver(d, e.unwrapped)
        out.append(DriverEnv(d, env_id, kwargs, e.unwrapped.cfg))
        e.close()
    return out


# ---------------------------------------------------------------- definitions


def _differences(what: str, before: dict, now: dict) -> list[str]:
    """``what key: A there, B here`` for each key whose value differs."""
    out = []
    for k in dict.fromkeys([*before, *now]):
        if before.get(k, "unset") != now.get(k, "unset"):
            out.append(f"{what}{k} {before.get(k, 'unset')!r} there, {now.get(k, 'unset')!r} here")
    return out


def identity_changes(before: dict, now: dict) -> list[str]:
    """What differs between two definitions that their blocks depend on: the seed, the
    env kwargs, and the env or model of a driver both hold."""
    out = []
    if before.get("seed") != now.get("seed"):
        out.append(f"seed {before.get('seed')} there, {now.get('seed')} here")
    out += _differences("env kwarg ", before.get("env_kwargs", {}), now.get("env_kwargs", {}))
    was = {d["spec"]: d for d in before.get("drivers", [])}
    for d in now.get("drivers", []):
        if d["spec"] in was and was[d["spec"]] != d:
            out += _differences(f"driver {d['spec']!r}: ", was[d["spec"]], d)
    return out


def shrinkage(before: dict, now: dict, conditions) -> list[str]:
    """What ``now`` drops from ``before`` (drivers, conditions, episodes), and any other
    setting it changes; ``conditions(definition)`` gives a definition's condition keys."""
    out = []
    specs = [d["spec"] for d in now["drivers"]]
    out += [
        f"driver {d['spec']!r} is in the sweep there, not here"
        for d in before["drivers"]
        if d["spec"] not in specs
    ]
    if now["episodes"] < before["episodes"]:
        out.append(f"episodes {before['episodes']} there, {now['episodes']} here")
    gone = [k for k in conditions(before) if k not in set(conditions(now))]
    if gone:
        out.append(f"{len(gone)} condition(s) there are not here, e.g. {gone[0]}")
    settled = {"drivers", "env_kwargs", "seed", "episodes", "set", "set_version", "grid"}
    rest = [{k: v for k, v in d.items() if k not in settled} for d in (before, now)]
    out += _differences("", *rest)
    return out


def growth(before: dict, now: dict, conditions) -> list[str]:
    """What ``now`` adds to ``before``: drivers, conditions, episodes."""
    out = []
    specs = {d["spec"] for d in before["drivers"]}
    out += [f"driver {d['spec']!r}" for d in now["drivers"] if d["spec"] not in specs]
    new = [k for k in conditions(now) if k not in set(conditions(before))]
    if new:
        out.append(f"{len(new)} condition(s)")
    if now["episodes"] > before["episodes"]:
        out.append(f"episodes {before['episodes']} -> {now['episodes']}")
    return out


def check_out(out: Path, name: str, definition: dict, changes, hint: str) -> list[str]:
    """Check ``--out`` for a study of ``definition`` (JSON-able): empty, or holding a
    definition file ``name`` that ``changes(before, now) -> (refused, grown)`` accepts.
    Returns what the study grows by (empty: new, or the same study); raises
    ``ValueError`` naming every refused difference, then ``hint`` (what may change)."""
    file = out / name
    now = json.loads(json.dumps(definition))
    if file.is_file():
        before = json.loads(file.read_text())
        refused, grown = changes(before, now)
        if refused:
            raise ValueError(
                f"{out} holds another sweep ({file}): {'; '.join(refused)}. {hint[0].upper()}"
                f"{hint[1:]}: use a new --out or delete it"
            )
        return grown
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ValueError(f"--out {out} exists and holds no {name}; use a new --out")
    return []


# ---------------------------------------------------------------- running


def add_stats(total: dict, st: dict) -> None:
    """Add one ``run_sweep``'s statistics to the study's ``total``."""
    total["episodes_run"] = total.get("episodes_run", 0) + st["episodes_run"]
    total["wall_s"] = total.get("wall_s", 0.0) + st["wall_s"]
    if "tasks" in st:  # the Ray backend's: tasks, cluster CPUs, numba threads per worker
        total["tasks"] = total.get("tasks", 0) + st["tasks"]
        total["workers"] = st["workers"]
        threads = set(total.get("worker_numba_threads", [])) | set(st["worker_numba_threads"])
        total["worker_numba_threads"] = sorted(threads)
        compiles = max(total.get("worker_kernel_compiles", 0), st["worker_kernel_compiles"])
        total["worker_kernel_compiles"] = compiles


def run_driver(
    d: DriverEnv,
    blocks: list[Block],
    seed: int,
    out: Path,
    slots: int,
    progress: bool,
    backend,
    total: dict,
    label: str = "",
) -> dict[Block, list]:
    """Run (or load) one driver's blocks, print a line of what was done (after
    ``label``), add its statistics to ``total``; each block's outcomes."""
    got, st = run_sweep(
        d.env_id, d.env_kwargs, lambda c: c.options(d.cfg), blocks, seed, out, slots,
        progress=progress, backend=backend,
    )  # fmt: skip
    add_stats(total, st)
    on = f" as {st['tasks']} Ray tasks on {st['workers']} CPUs" if "tasks" in st else ""
    notes = ""
    if st["blocks_extended"]:
        notes += f"; {st['blocks_extended']} shorter blocks extended"
    if st["blocks_rerun"]:
        notes += f"; {st['blocks_rerun']} blocks saved by an older version without the pace "
        notes += "fields were run again"
    print(
        f"{label}{d.spec} on {d.env_id}: {st['episodes_run']} episodes run{on} in "
        f"{st['wall_s']:.1f} s "
        f"({st['episodes_per_s']:.0f} episodes/s); {st['blocks_loaded']} of {len(blocks)} "
        f"blocks were done before{notes}"
    )
    return got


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


def run_header(definition: dict, drivers: list[DriverEnv], stats: dict, backend: str) -> dict:
    """The header of a study's JSON: its definition, envs, package versions and run."""
    wall = stats.get("wall_s", 0.0)
    return {
        **definition,
        "env_id": ", ".join(dict.fromkeys(d.env_id for d in drivers)),
        "versions": versions(),
        "run": {
            "episodes_run": 0,
            "wall_s": 0.0,
            **stats,
            "episodes_per_s": stats.get("episodes_run", 0) / wall if wall else None,
            "numba_threading_layer": threading_layer(),
            "backend": backend,
        },
    }
