"""``python -m eval.bench``: quick smoke runs of ``physics`` and ``env``, and the registry."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from eval import bench
from eval.bench import env as bench_env
from eval.bench import physics as P
from tracked_env.physics import FrictionMap, VehicleBatch, VehicleParams, settled_state

ENTRY_KEYS = {
    "n",
    "kernel",
    "simulated_s",
    "wall_s_best",
    "wall_s_median",
    "ms_per_sim_s",
    "real_time_factor",
    "vehicle_s_per_wall_s",
}


def test_physics_quick_writes_the_json(tmp_path, capsys):
    out = tmp_path / "bench" / "physics.json"
    assert bench.main(["physics", "--quick", "--no-progress", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "real-time x" in printed and "speed-up" in printed

    r = json.loads(out.read_text())
    assert r["benchmark"] == "physics"
    assert r["substep_s"] > 0 and r["control_dt_s"] == 0.1
    assert isinstance(r["numba_threads"], int) and r["numba_threads"] >= 1
    assert set(r["single"]) >= ENTRY_KEYS and r["single"]["n"] == 1
    assert set(r["batches"]) == {"16", "64", "256"}
    for size, entry in r["batches"].items():
        assert set(entry) >= ENTRY_KEYS and entry["n"] == int(size)
        assert entry["vehicle_s_per_wall_s"] > 0
    sp = r["serial_vs_parallel"]
    assert sp["n"] == 64 and sp["serial_wall_s"] > 0 and sp["parallel_wall_s"] > 0
    assert sp["speedup"] > 0
    for target in r["targets"].values():
        assert {"target", "value", "met"} <= set(target)


def test_a_new_subcommand_is_one_registry_entry(monkeypatch, capsys):
    """A benchmark is added by an entry in SUBCOMMANDS, nothing else."""
    seen = {}

    def run(args: argparse.Namespace) -> dict:
        seen["quick"] = args.quick
        return {"benchmark": "fake", "steps": args.steps}

    fake = bench.Subcommand(
        "a fake benchmark",
        lambda p: p.add_argument("--steps", type=int, default=3),
        run,
        lambda r: f"fake: {r['steps']} steps",
    )
    monkeypatch.setitem(bench.SUBCOMMANDS, "fake", fake)
    assert bench.main(["fake", "--quick", "--steps", "7"]) == 0
    assert seen == {"quick": True}
    assert "fake: 7 steps" in capsys.readouterr().out


def test_env_quick_writes_the_json(tmp_path, capsys):
    out = tmp_path / "env.json"
    args = ["env", "--quick", "--no-progress", "--sizes", "1", "4", "--out", str(out)]
    assert bench.main(args) == 0
    printed = capsys.readouterr().out
    assert "env steps / s" in printed and "Pendulum-v1" in printed

    r = json.loads(out.read_text())
    assert r["benchmark"] == "env" and r["control_dt_s"] == 0.1
    names = {row["name"] for row in r["rows"]}
    assert {"single CVRT-Corner-v0", "single CVRT-CornerGear-v0"} <= names
    assert {"vector N=1", "vector N=4", "sb3 N=64", "reference Pendulum-v1"} <= names
    for row in r["rows"]:
        assert row["env_steps_per_s"] > 0 and row["steps"] == bench.ENV_QUICK["steps"]
        # a vector step call advances n envs: env steps = n x calls
        assert row["env_steps_per_s"] == pytest.approx(row["n"] * row["steps"] / row["wall_s_best"])
    # MuJoCo is optional: either timed or listed as missing, never silently absent
    assert ("reference HalfCheetah-v5" in names) != ("HalfCheetah-v5" in r["references_missing"])
    assert {"single_env_steps_per_s", "vector64_env_steps_per_s"} == set(r["targets"])
    # the physics alone beside the largest vector env, and the vector env's cost over it
    physics = next(row for row in r["rows"] if row["kind"] == "physics")
    assert physics["name"] == "physics N=4" and physics["n"] == 4
    vp = r["vector_over_physics"]
    vector = next(row for row in r["rows"] if row["name"] == "vector N=4")
    assert vp["n"] == 4 and vp["target"] == bench_env.TARGET_VECTOR_OVER_PHYSICS
    assert vp["ratio"] == pytest.approx(vector["wall_s_best"] / physics["wall_s_best"])
    assert vp["met"] == (vp["ratio"] <= vp["target"])
    assert "the physics step alone" in printed
    # the single env beside Pendulum-v1, from the same run's rows
    sp = r["single_over_pendulum"]
    single, pendulum = (
        next(row for row in r["rows"] if row["name"] == n)
        for n in ("single CVRT-Corner-v0", "reference Pendulum-v1")
    )
    assert sp["target"] == bench_env.TARGET_SINGLE_OVER_PENDULUM
    assert sp["ratio"] == pytest.approx(single["env_steps_per_s"] / pendulum["env_steps_per_s"])
    assert sp["met"] == (sp["ratio"] >= sp["target"])
    assert "Pendulum-v1's steps/s" in printed


def test_serial_and_parallel_batches_step_alike():
    """The physics benchmark's serial-vs-parallel pair is one VehicleBatch keyword: the
    two kernels loop over the same scalar path, so they agree to the last bit."""
    timers = [P.through_batch(8, VehicleParams(), parallel=p) for p in (False, True)]
    assert [t.parallel for t in timers] == [False, True]
    assert P.through_batch(8, VehicleParams()).parallel is True  # by size
    batches = [
        VehicleBatch(8, VehicleParams(), FrictionMap.uniform(P.MU),
                           parallel=p)
        for p in (False, True)
    ]  # fmt: skip
    starts = np.array([settled_state(1.0 + i, params=VehicleParams()) for i in range(8)])
    for b in batches:
        for i, s in enumerate(starts):
            b.reset(i, s)
        for _ in range(3):
            b.step(np.column_stack([np.full(8, 2.0), np.full(8, 3.0)]))
    np.testing.assert_array_equal(batches[0].states, batches[1].states)
