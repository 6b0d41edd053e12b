"""``python -m eval.bench physics``: the kernel's speed through :class:`VehicleBatch`."""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numba
import numpy as np

from tracked_env.physics import (
    FrictionMap,
    VehicleBatch,
    VehicleParams,
    settled_state,
)
from tracked_env.physics.simulator import PARALLEL_MIN_BATCH
from tracked_env.task.actions import differential_speeds

from ..gears import gear
from .timing import CONTROL_DT, OtherLoad, busy_warning, table, time_round_robin, verdict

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


class Timer(NamedTuple):
    """``run(steps) -> wall [s]`` of ``steps`` control steps, and the batch kernel used."""

    run: Callable[[int], float]
    parallel: bool | None  # None: not a VehicleBatch of its own


def through_batch(
    n: int, params: VehicleParams, parallel: bool | None = None, random: bool = False
) -> Timer:
    """``n`` vehicles stepped by :meth:`VehicleBatch.step` from straight running at
    speeds over :data:`SPEED_RANGE` (:data:`SINGLE_SPEED` for one), holding third-gear
    left turns, or with ``random`` a fresh random third-gear command each step (mean
    speed over the range, steer left, none or right; drawn before the clock starts).
    ``parallel`` as :class:`VehicleBatch`: None lets the batch choose by size."""
    speeds = np.array([SINGLE_SPEED]) if n == 1 else np.linspace(*SPEED_RANGE, n)
    ratio = gear(3).steer_ratio
    batch = VehicleBatch(n, params, FrictionMap.uniform(MU), CONTROL_DT, parallel=parallel)
    starts = np.array([settled_state(float(v), params=params) for v in speeds])
    turn = np.column_stack(differential_speeds(speeds, ratio, np.ones(n)))

    def commands(steps: int) -> np.ndarray:
        if not random:
            return np.broadcast_to(turn, (steps, n, 2))
        rng = np.random.default_rng(0)
        mean = rng.uniform(*SPEED_RANGE, (steps, n))
        return np.stack(differential_speeds(mean, ratio, rng.integers(-1, 2, (steps, n))), -1)

    def run(steps: int) -> float:
        for i, s in enumerate(starts):
            batch.reset(i, s)
        cmds = commands(steps)
        t0 = time.perf_counter()
        for c in cmds:
            batch.step(c)
        return time.perf_counter() - t0

    return Timer(run, batch.parallel)


def _entry(n: int, sim: float, walls: list[float], parallel: bool) -> dict:
    best = min(walls)
    return {
        "n": n,
        "kernel": "parallel" if parallel else "serial",
        "simulated_s": sim,
        "wall_s_best": best,
        "wall_s_median": statistics.median(walls),
        "ms_per_sim_s": 1e3 * best / sim,
        "real_time_factor": sim / best,
        "vehicle_s_per_wall_s": n * sim / best,
    }


def bench_physics(
    batch_sizes: Sequence[int] = BATCH_SIZES,
    duration: float = FULL["duration"],
    repeats: int = FULL["repeats"],
    params: VehicleParams = VehicleParams(),
    progress: bool = True,
) -> dict:
    """Kernel speed for one vehicle and each of ``batch_sizes``; see the module docstring."""
    sizes = [1, *batch_sizes]
    timers = {f"N={n}": through_batch(n, params) for n in sizes}
    timers["serial"] = through_batch(SERIAL_PARALLEL_N, params, parallel=False)
    timers["parallel"] = through_batch(SERIAL_PARALLEL_N, params, parallel=True)
    with OtherLoad() as other:
        walls = time_round_robin({k: t.run for k, t in timers.items()}, duration, repeats, progress)
    sim = max(1, int(round(duration / CONTROL_DT))) * CONTROL_DT
    runs = {n: _entry(n, sim, walls[f"N={n}"], timers[f"N={n}"].parallel) for n in sizes}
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
    sp = r["serial_vs_parallel"]
    t1 = r["targets"]["single_real_time_factor"]
    t2 = r["targets"][f"batch{TARGET_BATCH_N}_vehicle_s_per_wall_s"]
    lines = [
        f"physics kernel: substep {r['substep_s']} s, control_dt {r['control_dt_s']} s, "
        f"{r['duration_s']:g} s simulated per repeat, best of {r['repeats']}",
        f"manoeuvre: {r['manoeuvre']}",
        f"numba threads {r['numba_threads']} (layer {r['numba_threading_layer']}), "
        f"{r['cpu_count']} CPUs; VehicleBatch uses the parallel kernel from "
        f"N = {r['parallel_min_batch']}",
        *busy_warning(r),
        "",
        *table(head, rows, left=0),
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
