"""Benchmarks, one subcommand each:

    python -m eval.bench physics [--quick] [--out PATH]
    python -m eval.bench env [--quick] [--out PATH]

``physics``: the kernel's speed through :meth:`VehicleBatch.step` (control interval
0.1 s, the validated default substep) over a realistic manoeuvre: steer steps into
third-gear turns on uniform mu 0.84, the vehicles of a batch spread over 1-6 m/s.
It reports milliseconds per simulated second and the real-time factor for one vehicle
and for batches, vehicle-seconds per wall second, and the serial against the parallel
batch kernel at N = 64 (called directly). The JIT is warmed up first; the cases take
turns repeat by repeat and each figure is the best of its repeats (the median is
reported beside it). Other processes' CPU use during the run is measured and warned of.

``env``: env steps per second as a user's loop sees them (actions from the seeded
action space, drawn beforehand; autoreset/reset included) for the single envs
through ``gymnasium.make``, the native vector env at N = 1, 16, 64, 256, and the SB3
adapter at N = 64; Gymnasium's ``Pendulum-v1`` (and MuJoCo's ``HalfCheetah-v5`` when
installed) are timed in the same run as reference points.

A new benchmark is a function ``run(args) -> dict``, a ``render(dict) -> str`` and an
entry in :data:`SUBCOMMANDS`; ``--out`` and ``--quick`` come with every subcommand.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NamedTuple

import numba
import numpy as np
from tqdm import tqdm

from tracked_env.physics import (
    FrictionMap,
    VehicleBatch,
    VehicleParams,
    differential_speeds,
    gear_table,
    settled_state,
)
from tracked_env.physics.kernel import advance_batch_parallel, advance_batch_serial
from tracked_env.physics.simulator import PARALLEL_MIN_BATCH

CONTROL_DT = 0.1  # [s] the envs' control interval
MU = 0.84  # [-] uniform friction
SPEED_RANGE = (1.0, 6.0)  # [m/s] commanded mean speeds across a batch (third gear)
SINGLE_SPEED = 3.61  # [m/s] the one-vehicle case: third gear flat out, [P] Figs 7-9
BATCH_SIZES = (16, 64, 256)
SERIAL_PARALLEL_N = 64
#: Targets printed beside the figures.
TARGET_SINGLE_RTF = 3000.0  # one vehicle, times real time
TARGET_BATCH_N = 256
TARGET_BATCH_VPS = 8000.0  # vehicle-seconds per wall second, batch of TARGET_BATCH_N
# [s] simulated per repeat, and repeats. Short repeats, many of them: on a shared or
# virtual machine a slow spell then spoils a few repeats instead of every one.
FULL = {"duration": 10.0, "repeats": 10}
QUICK = {"duration": 0.5, "repeats": 1}  # --quick: a smoke run, not a measurement
#: [cores] other processes busier than this during the run earn a warning.
BUSY_CORES = 0.2


def _turning_batch(n: int, params: VehicleParams) -> tuple[VehicleBatch, np.ndarray, np.ndarray]:
    """A batch of ``n`` vehicles, their straight-running start states (n, NX) and the
    third-gear left-turn belt commands (n, 2) [m/s] that the benchmark holds."""
    speeds = np.array([SINGLE_SPEED]) if n == 1 else np.linspace(*SPEED_RANGE, n)
    ratio = gear_table()[2].steer_ratio
    batch = VehicleBatch(n, params, FrictionMap.uniform(MU), control_dt=CONTROL_DT)
    starts = np.array([settled_state(float(v), params=params) for v in speeds])
    commands = np.array([differential_speeds(float(v), ratio, +1) for v in speeds])
    return batch, starts, commands


def _restart(batch: VehicleBatch, starts: np.ndarray) -> None:
    for i, s in enumerate(starts):
        batch.reset(i, s)


def _through_batch(n: int, params: VehicleParams) -> Callable[[int], float]:
    """A timer: ``steps`` control steps of ``n`` vehicles via VehicleBatch.step -> wall [s]."""
    batch, starts, commands = _turning_batch(n, params)

    def run(steps: int) -> float:
        _restart(batch, starts)
        t0 = time.perf_counter()
        for _ in range(steps):
            batch.step(commands)
        return time.perf_counter() - t0

    return run


def _direct_kernel(n: int, params: VehicleParams, kernel: Callable) -> Callable[[int], float]:
    """A timer: ``steps`` calls of a batch ``kernel`` itself on ``n`` vehicles -> wall [s]."""
    batch, starts, commands = _turning_batch(n, params)

    def run(steps: int) -> float:
        states = starts.copy()
        outputs = np.zeros_like(batch.outputs)
        t0 = time.perf_counter()
        for _ in range(steps):
            kernel(
                states, commands, batch.n_sub, *batch.params,
                batch.grids, batch.metas, batch.map_index, outputs,
            )  # fmt: skip
        return time.perf_counter() - t0

    return run


def time_round_robin(
    timers: dict[str, Callable[[int], float]],
    duration: float,
    repeats: int,
    progress: bool = False,
) -> dict[str, list[float]]:
    """Wall times [s] of ``repeats`` runs of ``duration`` simulated seconds per timer.

    One warm-up run each first (JIT compile or cache load stays out of the timings);
    then the timers take turns, repeat by repeat, so a slow spell of the machine
    (other load, a descheduled virtual CPU) spreads over all of them instead of
    spoiling every repeat of one.
    """
    steps = max(1, int(round(duration / CONTROL_DT)))
    for run in timers.values():
        run(3)
    walls = {name: [] for name in timers}
    for _ in tqdm(
        range(repeats), desc="benchmark", unit="round", disable=not progress, file=sys.stderr
    ):
        for name, run in timers.items():
            walls[name].append(run(steps))
    return walls


def _entry(n: int, sim: float, walls: list[float]) -> dict:
    best = min(walls)
    return {
        "n": n,
        "kernel": "parallel" if n >= PARALLEL_MIN_BATCH else "serial",
        "simulated_s": sim,
        "wall_s_best": best,
        "wall_s_median": statistics.median(walls),
        "ms_per_sim_s": 1e3 * best / sim,
        "real_time_factor": sim / best,
        "vehicle_s_per_wall_s": n * sim / best,
    }


def _busy_cpu_s() -> float | None:
    """Busy CPU-seconds of the whole machine since boot (Linux ``/proc/stat``; steal
    counts as busy), or None where that is not available."""
    try:
        with open("/proc/stat") as fh:
            jiffies = [int(v) for v in fh.readline().split()[1:9]]
        tick = os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, AttributeError):
        return None
    user, nice, system, idle, iowait, irq, softirq, steal = jiffies
    return (user + nice + system + irq + softirq + steal) / tick


class _OtherLoad:
    """Measures how many cores other processes kept busy while the block ran."""

    def __enter__(self) -> _OtherLoad:
        self.busy0, self.own0, self.wall0 = _busy_cpu_s(), time.process_time(), time.perf_counter()
        self.cores = None
        return self

    def __exit__(self, *exc) -> None:
        busy1 = _busy_cpu_s()
        if self.busy0 is None or busy1 is None:
            return
        own = time.process_time() - self.own0
        wall = time.perf_counter() - self.wall0
        self.cores = max(0.0, (busy1 - self.busy0 - own) / wall)


def bench_physics(
    batch_sizes: Sequence[int] = BATCH_SIZES,
    duration: float = FULL["duration"],
    repeats: int = FULL["repeats"],
    params: VehicleParams = VehicleParams(),
    progress: bool = True,
) -> dict:
    """Kernel speed for one vehicle and each of ``batch_sizes``; see the module docstring."""
    sizes = [1, *batch_sizes]
    timers = {f"N={n}": _through_batch(n, params) for n in sizes}
    timers["serial"] = _direct_kernel(SERIAL_PARALLEL_N, params, advance_batch_serial)
    timers["parallel"] = _direct_kernel(SERIAL_PARALLEL_N, params, advance_batch_parallel)
    with _OtherLoad() as other:
        walls = time_round_robin(timers, duration, repeats, progress)
    sim = max(1, int(round(duration / CONTROL_DT))) * CONTROL_DT
    runs = {n: _entry(n, sim, walls[f"N={n}"]) for n in sizes}
    ser, par = walls["serial"], walls["parallel"]
    sp = {
        "n": SERIAL_PARALLEL_N,
        "simulated_s": sim,
        "serial_wall_s": min(ser),
        "parallel_wall_s": min(par),
        "speedup": min(ser) / min(par),
        "speedup_median": statistics.median(ser) / statistics.median(par),
    }
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel kernel has run yet
        layer = None
    single = runs[1]
    big = runs.get(TARGET_BATCH_N)
    return {
        "benchmark": "physics",
        "manoeuvre": (
            f"third-gear left steer steps from straight running, uniform mu {MU}, "
            f"commanded mean speeds {SPEED_RANGE[0]}-{SPEED_RANGE[1]} m/s across a batch "
            f"({SINGLE_SPEED} m/s for one vehicle)"
        ),
        "substep_s": params.solver.substep,
        "control_dt_s": CONTROL_DT,
        "duration_s": single["simulated_s"],
        "repeats": repeats,
        "statistic": "best of repeats (median also given)",
        "numba_threads": numba.get_num_threads(),
        "numba_threading_layer": layer,
        "cpu_count": os.cpu_count(),
        "other_processes_cores": other.cores,
        "parallel_min_batch": PARALLEL_MIN_BATCH,
        "single": single,
        "batches": {str(n): runs[n] for n in batch_sizes},
        "serial_vs_parallel": sp,
        "targets": {
            "single_real_time_factor": {
                "target": TARGET_SINGLE_RTF,
                "value": single["real_time_factor"],
                "met": single["real_time_factor"] >= TARGET_SINGLE_RTF,
            },
            f"batch{TARGET_BATCH_N}_vehicle_s_per_wall_s": {
                "target": TARGET_BATCH_VPS,
                "value": big["vehicle_s_per_wall_s"] if big else None,
                "met": big["vehicle_s_per_wall_s"] >= TARGET_BATCH_VPS if big else None,
            },
        },
    }


def _busy_warning(r: dict) -> list[str]:
    """A warning line if other processes were busy during the run: a parallel kernel
    call waits for its slowest thread, so one contended core slows batches many-fold."""
    cores = r.get("other_processes_cores")
    if cores is None or cores < BUSY_CORES:
        return []
    return [
        f"WARNING: other processes kept {cores:.1f} of {r['cpu_count']} CPUs busy during the "
        "run, so these timings (the parallel ones most) are low; rerun on a quiet machine"
    ]


def render_physics(r: dict) -> str:
    """The physics benchmark as a plain-text table."""
    head = ("vehicles", "kernel", "ms / sim-s", "real-time x", "vehicle-s / wall-s", "median/best")
    rows = [
        (
            str(x["n"]),
            x["kernel"],
            f"{x['ms_per_sim_s']:.3f}",
            f"{x['real_time_factor']:,.0f}",
            f"{x['vehicle_s_per_wall_s']:,.0f}",
            f"{x['wall_s_median'] / x['wall_s_best']:.2f}",
        )
        for x in [r["single"], *r["batches"].values()]
    ]
    widths = [max(len(row[c]) for row in [head, *rows]) for c in range(len(head))]
    fmt = "  ".join(f"{{:>{w}}}" for w in widths)
    sp = r["serial_vs_parallel"]
    t1 = r["targets"]["single_real_time_factor"]
    t2 = r["targets"][f"batch{TARGET_BATCH_N}_vehicle_s_per_wall_s"]

    def verdict(t: dict) -> str:
        return "n/a" if t["met"] is None else ("met" if t["met"] else "MISSED")

    lines = [
        f"physics kernel: substep {r['substep_s']} s, control_dt {r['control_dt_s']} s, "
        f"{r['duration_s']:g} s simulated per repeat, best of {r['repeats']}",
        f"manoeuvre: {r['manoeuvre']}",
        f"numba threads {r['numba_threads']} (layer {r['numba_threading_layer']}), "
        f"{r['cpu_count']} CPUs; VehicleBatch uses the parallel kernel from "
        f"N = {r['parallel_min_batch']}",
        *_busy_warning(r),
        "",
        fmt.format(*head),
        fmt.format(*("-" * w for w in widths)),
        *(fmt.format(*row) for row in rows),
        "",
        f"serial vs parallel batch kernel, N = {sp['n']}: serial {sp['serial_wall_s']:.3f} s, "
        f"parallel {sp['parallel_wall_s']:.3f} s for {sp['simulated_s']:g} sim-s: "
        f"speed-up {sp['speedup']:.2f}x on {r['numba_threads']} threads "
        f"(median of repeats {sp['speedup_median']:.2f}x)",
        f"target: one vehicle >= {t1['target']:,.0f}x real time: "
        f"{t1['value']:,.0f}x  {verdict(t1)}",
        f"target: batch of {TARGET_BATCH_N} >= {t2['target']:,.0f} vehicle-s per wall s: "
        + ("not run" if t2["value"] is None else f"{t2['value']:,.0f}  {verdict(t2)}"),
    ]
    return "\n".join(lines)


# ---------------------------------------------------------------- env steps per second

ENV_IDS = ("CVRT-Corner-v0", "CVRT-CornerGear-v0")
VECTOR_SIZES = (1, 16, 64, 256)
SB3_N = 64
REFERENCE_IDS = ("Pendulum-v1", "HalfCheetah-v5")
#: Targets printed beside the figures (control_dt 0.1 s).
TARGET_SINGLE_SPS = 5000.0
TARGET_VECTOR_N = 64
TARGET_VECTOR_SPS = 50000.0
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
        from tracked_env.sb3 import make_vec_env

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


def bench_env(
    sizes: Sequence[int] = VECTOR_SIZES,
    steps: int = ENV_FULL["steps"],
    repeats: int = ENV_FULL["repeats"],
    progress: bool = True,
) -> dict:
    """Env steps per second: single envs, vector env per size, SB3 adapter, references."""
    timers: dict[str, Callable[[int], float]] = {}
    info: dict[str, dict] = {}
    for env_id in ENV_IDS:
        timers[f"single {env_id}"] = _single_env_timer(env_id)
        info[f"single {env_id}"] = {"kind": "single", "env_id": env_id, "n": 1}
    for n in sizes:
        timers[f"vector N={n}"] = _vector_env_timer(ENV_IDS[0], n)
        info[f"vector N={n}"] = {"kind": "vector", "env_id": ENV_IDS[0], "n": n}
    timers[f"sb3 N={SB3_N}"] = _vector_env_timer(ENV_IDS[0], SB3_N, sb3=True)
    info[f"sb3 N={SB3_N}"] = {"kind": "sb3", "env_id": ENV_IDS[0], "n": SB3_N}
    missing = []
    for env_id in REFERENCE_IDS:
        t = _single_env_timer(env_id)
        if t is None:
            missing.append(env_id)
            continue
        timers[f"reference {env_id}"] = t
        info[f"reference {env_id}"] = {"kind": "reference", "env_id": env_id, "n": 1}
    with _OtherLoad() as other:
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
    widths = [max(len(row[c]) for row in [head, *rows]) for c in range(len(head))]
    fmt = f"{{:<{widths[0]}}}  " + "  ".join(f"{{:>{w}}}" for w in widths[1:])
    t1 = r["targets"]["single_env_steps_per_s"]
    t2 = r["targets"][f"vector{TARGET_VECTOR_N}_env_steps_per_s"]

    def verdict(t: dict) -> str:
        return "n/a" if t["met"] is None else ("met" if t["met"] else "MISSED")

    lines = [
        f"env steps per second: control_dt {r['control_dt_s']} s, {r['steps_per_repeat']} "
        f"step calls per repeat, best of {r['repeats']}; random actions; resets included",
        *_busy_warning(r),
        "",
        fmt.format(*head),
        fmt.format(*("-" * w for w in widths)),
        *(fmt.format(*row) for row in rows),
        "",
        f"target: single env >= {t1['target']:,.0f} steps/s: {t1['value']:,.0f}  {verdict(t1)}",
        f"target: vector env N = {TARGET_VECTOR_N} >= {t2['target']:,.0f} env steps/s: "
        + ("not run" if t2["value"] is None else f"{t2['value']:,.0f}  {verdict(t2)}"),
    ]
    if r["references_missing"]:
        lines.append(f"references not installed: {', '.join(r['references_missing'])}")
    return "\n".join(lines)


# ---------------------------------------------------------------- command line


class Subcommand(NamedTuple):
    """One ``python -m eval.bench NAME``: its options, its run and its table."""

    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], dict]  # -> JSON-able result
    render: Callable[[dict], str]  # result -> printed table


def _physics_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--sizes",
        type=int,
        nargs="+",
        default=list(BATCH_SIZES),
        help="batch sizes besides the single vehicle (default: %(default)s)",
    )
    p.add_argument("--duration", type=float, help="simulated seconds per repeat")
    p.add_argument("--repeats", type=int, help="timed repeats (the best is reported)")


def _physics_run(args: argparse.Namespace) -> dict:
    base = QUICK if args.quick else FULL
    return bench_physics(
        batch_sizes=args.sizes,
        duration=args.duration or base["duration"],
        repeats=args.repeats or base["repeats"],
        progress=not args.no_progress,
    )


def _env_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--sizes",
        type=int,
        nargs="+",
        default=list(VECTOR_SIZES),
        help="vector env sizes (default: %(default)s)",
    )
    p.add_argument("--steps", type=int, help="step calls per repeat")
    p.add_argument("--repeats", type=int, help="timed repeats (the best is reported)")


def _env_run(args: argparse.Namespace) -> dict:
    base = ENV_QUICK if args.quick else ENV_FULL
    return bench_env(
        sizes=args.sizes,
        steps=args.steps or base["steps"],
        repeats=args.repeats or base["repeats"],
        progress=not args.no_progress,
    )


SUBCOMMANDS: dict[str, Subcommand] = {
    "physics": Subcommand(
        "physics kernel real-time factor and batch throughput",
        _physics_arguments,
        _physics_run,
        render_physics,
    ),
    "env": Subcommand(
        "env steps per second: single, vector, SB3 adapter, Gymnasium references",
        _env_arguments,
        _env_run,
        render_env,
    ),
}


def main(argv: Sequence[str] | None = None) -> int:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--out", type=Path, help="also write the results as JSON to this path")
    common.add_argument("--quick", action="store_true", help="a short smoke run")
    common.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser = argparse.ArgumentParser(
        prog="python -m eval.bench", description=__doc__.split("\n")[0]
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, cmd in SUBCOMMANDS.items():
        cmd.add_arguments(sub.add_parser(name, help=cmd.help, parents=[common]))
    args = parser.parse_args(argv)
    cmd = SUBCOMMANDS[args.command]
    result = cmd.run(args)
    print(cmd.render(result))
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(result, indent=2))
        print(f"\nwrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
