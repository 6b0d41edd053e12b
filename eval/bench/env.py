"""``python -m eval.bench env``: env steps per second as a user's loop sees them, and
the physics step alone beside the vector env."""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable, Sequence

import numba
import numpy as np

from tracked_env.physics import VehicleParams

from .physics import through_batch
from .timing import CONTROL_DT, OtherLoad, busy_warning, table, time_round_robin, verdict

ENV_IDS = ("CVRT-Corner-v0", "CVRT-CornerGear-v0")
VECTOR_SIZES = (1, 16, 64, 256)
SB3_N = 64
REFERENCE_IDS = ("Pendulum-v1", "HalfCheetah-v5")
#: Targets printed beside the figures (control_dt 0.1 s).
TARGET_SINGLE_SPS = 5000.0
TARGET_VECTOR_N = 64
TARGET_VECTOR_SPS = 50000.0
#: [-] a native vector step at most this many times the physics step alone, same N
#: (resets, maps and the task's Python within a fifth of the physics; docs/performance.md)
TARGET_VECTOR_OVER_PHYSICS = 1.2
#: [-] the single env's steps per second at least this fraction of Pendulum-v1's, both
#: through gymnasium.make in the same run (docs/performance.md, "Env")
TARGET_SINGLE_OVER_PENDULUM = 0.09
ENV_FULL = {"steps": 2000, "repeats": 5}
ENV_QUICK = {"steps": 20, "repeats": 1}


def _single_env_timer(env_id: str) -> Callable[[int], float] | None:
    """A timer of ``steps`` env steps of ``gymnasium.make(env_id)``, resetting when an
    episode ends; None if the env cannot be made here (e.g. MuJoCo not installed)."""
    import gymnasium as gym

    import tracked_env  # noqa: F401  (registers the ids)

    try:
        env = gym.make(env_id)
    except Exception:  # noqa: BLE001  (a missing optional dependency, whatever its kind)
        return None
    env.reset(seed=0)
    env.action_space.seed(0)

    def run(steps: int) -> float:
        actions = [env.action_space.sample() for _ in range(steps)]
        t0 = time.perf_counter()
        for a in actions:
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        return time.perf_counter() - t0

    return run


def _vector_env_timer(env_id: str, n: int, sb3: bool = False) -> Callable[[int], float]:
    """A timer of ``steps`` steps of the native vector env (or its SB3 adapter) of ``n``."""
    import gymnasium as gym

    import tracked_env  # noqa: F401

    if sb3:
        from tracked_env.adapters.sb3 import make_vec_env

        venv = make_vec_env(env_id, n, seed=0, monitor=False)
        venv.reset()
        space = venv.action_space
        space.seed(0)

        def sample() -> np.ndarray:
            return np.stack([space.sample() for _ in range(n)])

    else:
        venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point")
        venv.reset(seed=0)
        venv.action_space.seed(0)
        sample = venv.action_space.sample

    def run(steps: int) -> float:
        actions = [sample() for _ in range(steps)]
        t0 = time.perf_counter()
        for a in actions:
            venv.step(a)
        return time.perf_counter() - t0

    return run


def _env_timers(
    sizes: Sequence[int],
) -> tuple[dict[str, Callable[[int], float]], dict[str, dict], list[str]]:
    """The timers by row name, each row's kind, env id and N, and the references that
    are not installed here."""
    timers: dict[str, Callable[[int], float]] = {}
    info: dict[str, dict] = {}

    def add(name: str, timer: Callable[[int], float], kind: str, env_id: str | None, n: int):
        timers[name] = timer
        info[name] = {"kind": kind, "env_id": env_id, "n": n}

    for env_id in ENV_IDS:
        add(f"single {env_id}", _single_env_timer(env_id), "single", env_id, 1)
    for n in sizes:
        add(f"vector N={n}", _vector_env_timer(ENV_IDS[0], n), "vector", ENV_IDS[0], n)
    add(f"sb3 N={SB3_N}", _vector_env_timer(ENV_IDS[0], SB3_N, sb3=True), "sb3", ENV_IDS[0], SB3_N)
    big = max(sizes)  # the physics alone, beside the largest vector env
    add(
        f"physics N={big}",
        through_batch(big, VehicleParams(), random=True).run,
        "physics",
        None,
        big,
    )
    missing = []
    for env_id in REFERENCE_IDS:
        t = _single_env_timer(env_id)
        if t is None:
            missing.append(env_id)
        else:
            add(f"reference {env_id}", t, "reference", env_id, 1)
    return timers, info, missing


def bench_env(
    sizes: Sequence[int] = VECTOR_SIZES,
    steps: int = ENV_FULL["steps"],
    repeats: int = ENV_FULL["repeats"],
    progress: bool = True,
) -> dict:
    """Env steps per second: single envs, vector env per size, SB3 adapter, the physics
    alone at the largest size, references."""
    timers, info, missing = _env_timers(sizes)
    big = max(sizes)
    with OtherLoad() as other:
        walls = time_round_robin(timers, steps * CONTROL_DT, repeats, progress)
    rows = []
    for name, w in walls.items():
        best = min(w)
        n = info[name]["n"]
        rows.append(
            {
                "name": name,
                **info[name],
                "steps": steps,
                "wall_s_best": best,
                "wall_s_median": statistics.median(w),
                "env_steps_per_s": n * steps / best,
                "us_per_step_call": 1e6 * best / steps,
            }
        )
    by_name = {r["name"]: r for r in rows}
    single = by_name[f"single {ENV_IDS[0]}"]["env_steps_per_s"]
    vec = by_name.get(f"vector N={TARGET_VECTOR_N}")
    over = by_name[f"vector N={big}"]["wall_s_best"] / by_name[f"physics N={big}"]["wall_s_best"]
    pendulum = by_name.get("reference Pendulum-v1")
    vs_pendulum = single / pendulum["env_steps_per_s"] if pendulum else None
    return {
        "benchmark": "env",
        "control_dt_s": CONTROL_DT,
        "steps_per_repeat": steps,
        "repeats": repeats,
        "statistic": "best of repeats (median also given)",
        "actions": "sampled from the seeded action space before timing",
        "cpu_count": os.cpu_count(),
        "numba_threads": numba.get_num_threads(),
        "other_processes_cores": other.cores,
        "rows": rows,
        "references_missing": missing,
        "vector_over_physics": {
            "n": big,
            "ratio": over,
            "target": TARGET_VECTOR_OVER_PHYSICS,
            "met": over <= TARGET_VECTOR_OVER_PHYSICS,
        },
        "single_over_pendulum": {
            "ratio": vs_pendulum,
            "target": TARGET_SINGLE_OVER_PENDULUM,
            "met": None if vs_pendulum is None else vs_pendulum >= TARGET_SINGLE_OVER_PENDULUM,
        },
        "targets": {
            "single_env_steps_per_s": {
                "target": TARGET_SINGLE_SPS,
                "value": single,
                "met": single >= TARGET_SINGLE_SPS,
            },
            f"vector{TARGET_VECTOR_N}_env_steps_per_s": {
                "target": TARGET_VECTOR_SPS,
                "value": vec["env_steps_per_s"] if vec else None,
                "met": vec["env_steps_per_s"] >= TARGET_VECTOR_SPS if vec else None,
            },
        },
    }


def render_env(r: dict) -> str:
    """The env benchmark as a plain-text table."""
    head = ("env", "N", "env steps / s", "us / step call", "median/best")
    rows = [
        (
            x["name"],
            str(x["n"]),
            f"{x['env_steps_per_s']:,.0f}",
            f"{x['us_per_step_call']:,.1f}",
            f"{x['wall_s_median'] / x['wall_s_best']:.2f}",
        )
        for x in r["rows"]
    ]
    t1 = r["targets"]["single_env_steps_per_s"]
    t2 = r["targets"][f"vector{TARGET_VECTOR_N}_env_steps_per_s"]
    vp = r["vector_over_physics"]
    sp = r["single_over_pendulum"]
    lines = [
        f"env steps per second: control_dt {r['control_dt_s']} s, {r['steps_per_repeat']} "
        f"step calls per repeat, best of {r['repeats']}; random actions; resets included",
        *busy_warning(r),
        "",
        *table(head, rows, left=1),
        "",
        f"target: single env >= {t1['target']:,.0f} steps/s: {t1['value']:,.0f}  {verdict(t1)}",
        f"target: single env >= {sp['target']:g}x Pendulum-v1's steps/s: "
        + ("not run" if sp["ratio"] is None else f"{sp['ratio']:.3f}x  {verdict(sp)}"),
        f"target: vector env N = {TARGET_VECTOR_N} >= {t2['target']:,.0f} env steps/s: "
        + ("not run" if t2["value"] is None else f"{t2['value']:,.0f}  {verdict(t2)}"),
        f"target: vector env step <= {vp['target']:g}x the physics step alone, N = {vp['n']}: "
        f"{vp['ratio']:.2f}x  {verdict(vp)}",
    ]
    if r["references_missing"]:
        lines.append(f"references not installed: {', '.join(r['references_missing'])}")
    return "\n".join(lines)
