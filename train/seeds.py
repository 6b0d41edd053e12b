"""Several seeds of one training run: ``python -m train.ppo ... --seeds 0,1,2,3
[--backend ray [--address ADDR]] --out DIR``.

Seed ``N`` is the run ``python -m train.ppo ... --seed N --out DIR/seed<N>`` would make
(the same files, the same model: ``config.yml`` records that command). With ``--backend
serial`` the seeds train one after another here; with ``--backend ray`` each is a Ray
task reserving ``--threads`` CPUs (default one: one torch and one numba thread), as
many at once as the cluster has CPUs. A worker trains into a directory of its own and
sends the finished run back, so the cluster's nodes need no shared file system; a
worker that dies is retried from scratch (:data:`MAX_RETRIES`). Ctrl-C interrupts every
run in flight before its next rollout: each saves its model, as a single run does, and
comes back to ``DIR/seed<N>`` to be continued with ``--resume DIR/seed<N>``.

The seeds' final evaluations (the same seeded episodes for every seed) are summarised
in ``DIR/seeds.md`` and ``DIR/seeds.json``: each seed's rates with their Wilson 95%
intervals, then the mean, standard deviation and range over seeds.
"""

from __future__ import annotations

import argparse
import copy
import io
import json
import shlex
import signal
import statistics
import sys
import tarfile
import tempfile
import traceback
from pathlib import Path

from . import config_io
from .report import rate_ci, strike_cell, timeout_cell
from .run import INTERRUPTED, raise_on_sigterm, run_one
from .settings import CONFIG, DEFAULT_ENV, UsageError, resolve

#: Ray retries of a seed whose worker died (each retry trains from scratch)
MAX_RETRIES = 2

#: options that say how the seeds are run, not what a seed's run is
_MANY = ("--seeds", "--backend", "--address", "--out", "--seed")


def parse_seeds(text: str) -> list[int]:
    try:
        seeds = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        msg = f"--seeds {text!r}: give integers separated by commas, e.g. 0,1,2"
        raise UsageError(msg) from None
    if not seeds:
        raise UsageError(f"--seeds {text!r}: no seed given")
    if len(set(seeds)) != len(seeds):
        raise UsageError(f"--seeds {text!r}: a seed is repeated")
    if min(seeds) < 0:
        raise UsageError(f"--seeds {text!r}: seeds must be >= 0")
    return seeds


def single_run_argv(argv: list[str]) -> list[str]:
    """``argv`` without the options of :data:`_MANY` (``--x v`` and ``--x=v``)."""
    out, skip = [], False
    for a in argv:
        if skip:
            skip = False
            continue
        name = a.split("=", 1)[0]
        if name in _MANY:
            skip = "=" not in a
            continue
        out.append(a)
    return out


def seed_args(args: argparse.Namespace, seed: int, root: Path) -> argparse.Namespace:
    one = copy.copy(args)
    one.seeds, one.backend, one.address = None, "serial", None
    one.seed, one.out = seed, root / f"seed{seed}"
    if one.config is not None:  # a worker's working directory is not ours
        one.config = Path(one.config).resolve()
    one.no_progress_bar = True  # several runs at once: one bar each would interleave
    return one


def command_of(argv: list[str], seed: int, out: Path) -> str:
    rest = single_run_argv(argv)
    return shlex.join(["python", "-m", "train.ppo", *rest, "--seed", str(seed), "--out", str(out)])


def run_seeds(args: argparse.Namespace, argv: list[str]) -> int:
    if args.seed is not None:
        raise UsageError("give --seeds or --seed, not both")
    if args.resume is not None:
        raise UsageError("--resume continues one run: --resume DIR/seed<N>")
    seeds = parse_seeds(args.seeds)
    root = args.out or Path("runs") / f"{args.env or DEFAULT_ENV}-seeds"
    if args.backend == "serial" and args.address:
        raise UsageError(f"--address {args.address} needs --backend ray")
    if args.backend == "ray":
        from tracked_env.runtime.ray_cluster import RayUnavailable, import_ray

        try:
            import_ray()
        except RayUnavailable as e:
            raise UsageError(str(e)) from None
    runs = {n: seed_args(args, n, root) for n in seeds}
    for one in runs.values():
        resolve(one)  # every seed's settings checked before anything trains
    commands = {n: command_of(argv, n, runs[n].out) for n in seeds}
    if args.backend == "ray":
        status = _on_ray(runs, commands, args.address)
    else:
        status = {}
        for n in seeds:
            print(f"---- seed {n}: {commands[n]}")
            status[n] = run_one(runs[n], commands[n])
            if status[n] >= 128:  # interrupted: the later seeds are not started
                break
    text = summarise(root, seeds, status)
    print(text)
    failed = [n for n in seeds if status.get(n) != 0]
    if failed:
        print(f"seeds {failed} did not finish; see above", file=sys.stderr)
        return max((status.get(n) or 1) for n in failed)
    return 0


# ---------------------------------------------------------------- Ray


def train_seed(args: argparse.Namespace, command: str, flag=None) -> tuple[int, bytes, str]:
    """What a Ray worker runs: one seed trained in a fresh directory of its own, sent
    back as a tar archive (with its exit status and printed output). ``flag`` (a
    :class:`StopFlag` actor) set stops the run before its next rollout, saved."""
    from contextlib import redirect_stderr, redirect_stdout

    stop = None
    if flag is not None:
        import ray

        def stop() -> bool:
            return ray.get(flag.get.remote())

        if stop():  # stopped while this seed waited for a CPU
            return INTERRUPTED, b"", "not started: interrupted before a CPU was free"

    with tempfile.TemporaryDirectory(prefix="train-seed-") as tmp:
        one = copy.copy(args)
        one.out = Path(tmp) / "run"
        log = io.StringIO()
        try:
            with redirect_stdout(log), redirect_stderr(log):
                status = run_one(one, command, stop)
        except KeyboardInterrupt:  # stopped before training started
            status = INTERRUPTED
        except Exception:  # what the run saved (train() always saves) comes back too
            log.write(traceback.format_exc())
            status = 1
        buf = io.BytesIO()
        with tarfile.open(fileobj=buf, mode="w:gz") as tar:
            if one.out.exists():
                tar.add(one.out, arcname=".")
        return status, buf.getvalue(), log.getvalue().replace(str(one.out), str(args.out))


class StopFlag:
    """A flag the driver sets and every run polls (a Ray actor, no CPU): Ray's own
    ``cancel`` does not reach a task inside torch or numba code."""

    def __init__(self):
        self.stop = False

    def set(self) -> None:
        self.stop = True

    def get(self) -> bool:
        return self.stop


def _unpack(data: bytes, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        tar.extractall(out, filter="data")


def _on_ray(runs: dict, commands: dict, address: str | None) -> dict[int, int]:
    from tracked_env.runtime.ray_cluster import cluster_cpus, connect

    ray = connect(address)
    threads = next(iter(runs.values())).threads  # torch and numba threads of every run
    remote = ray.remote(num_cpus=threads, max_retries=MAX_RETRIES)(train_seed)
    flag = ray.remote(num_cpus=0)(StopFlag).remote()
    print(f"{len(runs)} seeds on a Ray cluster of {cluster_cpus(ray)} CPUs, {threads} each")
    refs = {remote.remote(one, commands[n], flag): n for n, one in runs.items()}
    status: dict[int, int] = {}

    def collect(ref) -> None:
        n = refs.pop(ref)
        try:
            code, data, log = ray.get(ref)
        except ray.exceptions.RayError as e:  # the worker died past its retries, or its node
            print(f"---- seed {n}: {type(e).__name__}: {e}", file=sys.stderr)
            status[n] = INTERRUPTED if isinstance(e, ray.exceptions.TaskCancelledError) else 1
            return
        if data:
            _unpack(data, runs[n].out)
        status[n] = code
        print(f"---- seed {n}: {commands[n]}\n{log.rstrip()}")

    previous = signal.signal(signal.SIGTERM, raise_on_sigterm)
    try:
        while refs:
            # a timeout, so that Ctrl-C and SIGTERM are handled while the runs go on
            ready, _ = ray.wait(list(refs), num_returns=1, timeout=0.5)
            if ready:
                collect(ready[0])
    except KeyboardInterrupt as e:
        signum = e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
        print("\ninterrupted: stopping the runs in flight (each saves its model); wait",
              file=sys.stderr)  # fmt: skip
        # Each run in flight stops before its next rollout, saves what it learned and
        # returns; the runs not started yet see the flag and return at once. A second
        # Ctrl-C must not abandon them: the signals are ignored until they are back.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        try:
            flag.set.remote()
            for ref in list(refs):
                collect(ref)
        finally:
            signal.signal(signal.SIGINT, signal.default_int_handler)
        status = {n: (128 + signum if c == INTERRUPTED else c) for n, c in status.items()}
    finally:
        signal.signal(signal.SIGTERM, previous)
    return status


# ---------------------------------------------------------------- summary


def _spread(values: list[float]) -> dict:
    return {
        "mean": statistics.fmean(values),
        "sd": statistics.stdev(values) if len(values) > 1 else 0.0,
        "min": min(values),
        "max": max(values),
    }


def summarise(root: Path, seeds: list[int], status: dict[int, int]) -> str:
    """``seeds.md`` and ``seeds.json`` under ``root``; returns the markdown."""
    per_seed, lines = {}, []
    for n in seeds:
        f = root / f"seed{n}" / CONFIG
        rec = config_io.read_yaml(f) if f.is_file() else {}
        per_seed[n] = {"status": status.get(n), "run": rec.get("run"), "eval": rec.get("eval")}
    evals = {n: r["eval"] for n, r in per_seed.items() if r["eval"]}
    summary: dict = {"seeds": seeds, "per_seed": per_seed}
    lines.append(f"Seeds {', '.join(map(str, seeds))} under {root}")
    lines.append("")
    lines.append("| seed | status | steps | steps/s | success rate | loss-of-control rate "
                 "| cone-strike rate | time-out rate | mean speed |")  # fmt: skip
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for n, r in per_seed.items():
        run = r["run"] or {}
        ppo = (r["eval"] or {}).get("results", {}).get("ppo")
        rates = (
            f"{rate_ci(ppo['success_rate'], ppo['success_ci'])} "
            f"| {rate_ci(ppo['loc_rate'], ppo['loc_ci'])} | {strike_cell(ppo)} "
            f"| {timeout_cell(ppo)} | {ppo['mean_speed']:.2f} m/s"
            if ppo
            else "- | - | - | - | -"
        )
        lines.append(
            f"| {n} | {run.get('status', 'missing')} | {run.get('num_timesteps', '-')} "
            f"| {run.get('steps_per_s', '-')} | {rates} |"
        )
    if evals:
        ppo = [e["results"]["ppo"] for e in evals.values()]
        agg = {k: _spread([p[k] for p in ppo]) for k in ("success_rate", "loc_rate", "mean_speed")}
        summary["ppo_over_seeds"] = agg
        first = next(iter(evals.values()))
        lines += [
            "",
            f"Over {len(ppo)} seeds ({first['episodes']} episodes each, seed {first['seed']}): "
            f"success rate {_agg(agg['success_rate'])}; loss-of-control rate "
            f"{_agg(agg['loc_rate'])}; mean speed {agg['mean_speed']['mean']:.2f} m/s "
            f"(sd {agg['mean_speed']['sd']:.2f}).",
        ]
        classical = {k: v for k, v in first["results"].items() if k != "ppo"}
        for name, c in classical.items():
            summary[name] = c
            lines.append(
                f"The {name} driver on the same episodes: success rate "
                f"{rate_ci(c['success_rate'], c['success_ci'])}, loss-of-control rate "
                f"{rate_ci(c['loc_rate'], c['loc_ci'])}, mean speed {c['mean_speed']:.2f} m/s."
            )
    text = "\n".join(lines)
    root.mkdir(parents=True, exist_ok=True)
    (root / "seeds.md").write_text(text + "\n")
    (root / "seeds.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    return text


def _agg(a: dict) -> str:
    return f"{a['mean']:.3f} (sd {a['sd']:.3f}, range {a['min']:.3f}-{a['max']:.3f})"
