"""The Ray backends against the serial ones, on one small local cluster (2 CPUs) for the
whole module: a sweep's files equal the serial sweep's byte for byte, also after a
worker is killed mid-task and after an interruption resumed on either backend; a seed
trained on Ray is the model the serial run of that seed makes; the local cluster
listens on loopback only, with usage statistics off. Marked ``ray`` (in the default
run: the cluster starts in about 5 s); skipped when Ray is not installed."""

from __future__ import annotations

import io
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
import zipfile
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

import torch  # noqa: E402

from eval.loc import cli as loc_cli  # noqa: E402
from eval.loc import sweep as loc_sweep  # noqa: E402
from tracked_env.runtime import ray_cluster as cluster  # noqa: E402
from train import ppo as train_ppo  # noqa: E402
from train.config_io import read_yaml  # noqa: E402

#: integration, except the two checks without a cluster or a subprocess (unmarked)
pytestmark = [pytest.mark.ray, pytest.mark.xdist_group("ray")]
integration = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
# 2 conditions x 100 episodes = 4 blocks; tasks of 50 episodes: 4 tasks of one block
SWEEP = ["--driver", "path", "--grid", "friction=0.3,0.84", "radius=15", "speed=8",
         "--episodes", "100", "--seed", "7", "--paths", "0", "--no-progress"]  # fmt: skip
RAY = ["--backend", "ray", "--task-episodes", "50"]


@pytest.fixture(scope="module")
def local_cluster(ray_cluster):
    """The session's cluster (tests/conftest.py), shared with eval's Ray tests."""
    return ray_cluster


@pytest.fixture(scope="module")
def serial_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial") / "loc"
    assert loc_cli.main([*SWEEP, "--out", str(out)]) == 0
    return out


def _files(out: Path) -> dict[str, bytes]:
    """What must not depend on the backend: the rows and every block's outcomes."""
    got = {"results.csv": (out / "results.csv").read_bytes()}
    got["rows"] = json.dumps(json.loads((out / "results.json").read_text())["rows"]).encode()
    return {**got, **_block_files(out)}


def _block_files(out: Path) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("blocks/**/*.json"))}


def _header(out: Path) -> dict:
    return json.loads((out / "results.json").read_text())["header"]


# ---------------------------------------------------------------- sweeps


@integration
def test_sweep_on_ray_equals_the_serial_sweep(local_cluster, serial_sweep, tmp_path):
    out = tmp_path / "loc"
    assert loc_cli.main([*SWEEP, *RAY, "--out", str(out)]) == 0
    assert _files(out) == _files(serial_sweep)
    assert len(_files(out)) == 2 + 4  # csv, rows and the 4 blocks
    run = _header(out)["run"]
    assert run["backend"] == "ray" and run["tasks"] == 4 and run["workers"] == 2
    assert run["worker_numba_threads"] == [1]  # one numba thread per worker
    assert run["worker_kernel_compiles"] == 0  # the kernels came from numba's cache
    assert _header(serial_sweep)["run"]["backend"] == "serial"


def _ray_workers_running(name: str) -> list[int]:
    """Our cluster's workers (descendants of this process) running a task ``name``."""
    pids = []
    for pid in _descendants(os.getpid()):
        try:
            title = (Path("/proc") / str(pid) / "cmdline").read_bytes().split(b"\0")[0].decode()
        except OSError:
            continue
        if title.startswith(f"ray::{name}"):  # a Ray worker's title while it runs the task
            pids.append(pid)
    return pids


@integration
def test_a_worker_killed_mid_sweep_is_retried_with_the_same_results(
    local_cluster, serial_sweep, tmp_path
):
    import gymnasium as gym

    from eval.loc.conditions import conditions_of, parse_grid
    from eval.loc.distributed import RayBackend

    out = tmp_path / "loc"
    cfg = gym.make("CVRT-Corner-v0").unwrapped.cfg
    conditions = conditions_of(parse_grid(["friction=0.3,0.84", "radius=15", "speed=8"]))
    blocks = loc_sweep.blocks_of(["path"], conditions, 100)
    backend = RayBackend(task_episodes=50)
    sweep = threading.Thread(
        target=lambda: loc_sweep.run_sweep(
            "CVRT-Corner-v0", {}, lambda c: c.options(cfg), blocks, 7, out, progress=False,
            backend=backend,
        )
    )  # fmt: skip
    sweep.start()
    killed = None
    deadline = time.monotonic() + 60
    while killed is None and sweep.is_alive() and time.monotonic() < deadline:
        busy = _ray_workers_running("run_task")
        if busy:
            killed = busy[0]
            os.kill(killed, signal.SIGKILL)
        time.sleep(0.005)
    sweep.join(120)
    assert killed is not None, "no worker was seen running a task"
    assert len(backend.task_stats) == 4  # every task came back ...
    assert killed not in {t["pid"] for t in backend.task_stats}  # ... the killed one's retried
    assert _block_files(out) == _block_files(serial_sweep)
    assert len(_block_files(out)) == 4


@integration
def test_a_ppo_sweep_on_ray_equals_the_serial_sweep(local_cluster, tmp_path):
    """The PPO driver too: torch on one thread and 128 episodes at once in a worker,
    two threads and 256 at once here, the same outcomes."""
    ppo = ["--driver", "ppo:agents/pretrained/corner", "--grid", "friction=0.5", "radius=30",
           "--episodes", "100", "--paths", "0", "--no-progress"]  # fmt: skip
    serial, on_ray = tmp_path / "serial", tmp_path / "ray"
    threads = torch.get_num_threads()
    torch.set_num_threads(2)  # whatever this process was given (one a worker under xdist)
    try:
        assert loc_cli.main([*ppo, "--out", str(serial)]) == 0
    finally:
        torch.set_num_threads(threads)
    assert loc_cli.main([*ppo, *RAY, "--out", str(on_ray)]) == 0
    assert _files(on_ray) == _files(serial)
    assert _header(on_ray)["run"]["tasks"] == 2


@integration
@pytest.mark.parametrize("resume", ["ray", "serial"])
def test_an_interrupted_ray_sweep_resumes_without_redoing_work(
    local_cluster, serial_sweep, tmp_path, monkeypatch, resume
):
    out = tmp_path / "loc"
    save = loc_sweep.save_block
    saved = []

    def save_then_interrupt(block, root, outcomes):
        if len(saved) == 2:
            raise KeyboardInterrupt
        save(block, root, outcomes)
        saved.append(block)

    with monkeypatch.context() as m:
        m.setattr(loc_sweep, "save_block", save_then_interrupt)
        assert loc_cli.main([*SWEEP, *RAY, "--out", str(out)]) == 130
    assert len(list((out / "blocks").rglob("*.json"))) == 2
    again = [*SWEEP, "--out", str(out)] + (RAY if resume == "ray" else [])
    assert loc_cli.main(again) == 0
    assert _header(out)["run"]["episodes_run"] == 200 - 2 * 50  # only the missing blocks
    assert _files(out) == _files(serial_sweep)


# ---------------------------------------------------------------- training


def _policy(run: Path) -> dict:
    with zipfile.ZipFile(run / "model.zip") as z:
        return torch.load(io.BytesIO(z.read("policy.pth")), weights_only=True)


def _same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.fixture(scope="module")
def small_hyperparams(tmp_path_factory) -> Path:
    from tests.train.conftest import write_small_config

    return write_small_config(tmp_path_factory.mktemp("hp") / "small.yml")


@integration
def test_each_seed_on_ray_is_the_serial_run_of_that_seed(
    local_cluster, small_hyperparams, tmp_path
):
    common = ["--config", str(small_hyperparams), "--timesteps", "1024", "--verbose", "0",
              "--eval-episodes", "10", "--no-progress-bar"]  # fmt: skip
    serial = tmp_path / "serial0"
    assert train_ppo.main([*common, "--seed", "0", "--out", str(serial)]) == 0
    many = tmp_path / "seeds"
    assert train_ppo.main([*common, "--seeds", "0,1", "--backend", "ray", "--out", str(many)]) == 0
    assert _same(_policy(many / "seed0"), _policy(serial))
    assert not _same(_policy(many / "seed1"), _policy(serial))  # another seed, another model
    for n in (0, 1):
        run = many / f"seed{n}"
        names = {p.name for p in run.iterdir()}
        assert {"model.zip", "vecnormalize.pkl", "config.yml", "tb"} <= names
        assert list(run.glob("train_*.monitor.csv"))
        command = read_yaml(run / "config.yml")["run"]["command"]
        assert command.endswith(f"--seed {n} --out {run}")  # the serial run that makes it
    summary = json.loads((many / "seeds.json").read_text())
    rates = [summary["per_seed"][str(n)]["eval"]["results"]["ppo"]["success_rate"] for n in (0, 1)]
    assert summary["ppo_over_seeds"]["success_rate"]["mean"] == pytest.approx(sum(rates) / 2)
    assert "Over 2 seeds" in (many / "seeds.md").read_text()


# ---------------------------------------------------------------- the local cluster


def _descendants(pid: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(d.name))
    out, todo = set(), [pid]
    while todo:
        p = todo.pop()
        for c in children.get(p, []):
            if c not in out:
                out.add(c)
                todo.append(c)
    return out


def _socket_inodes(pid: int) -> set[int]:
    inodes = set()
    try:
        for fd in (Path("/proc") / str(pid) / "fd").iterdir():
            try:
                target = os.readlink(fd)
            except OSError:
                continue
            if target.startswith("socket:["):
                inodes.add(int(target[8:-1]))
    except OSError:
        pass
    return inodes


def _bound_sockets() -> dict[int, tuple[str, str]]:
    """inode -> (protocol, local address) of every listening TCP and bound UDP socket."""
    out = {}
    for proto in ("tcp", "tcp6", "udp", "udp6"):
        lines = (Path("/proc/net") / proto).read_text().splitlines()[1:]
        for line in lines:
            f = line.split()
            local, state, inode = f[1], f[3], int(f[9])
            if proto.startswith("tcp") and state != "0A":  # 0A: LISTEN
                continue
            out[inode] = (proto, local.split(":")[0])
    return out


LOOPBACK_HEX = {
    "0100007F",  # 127.0.0.1
    "00000000000000000000000001000000",  # ::1
    "0000000000000000FFFF00000100007F",  # ::ffff:127.0.0.1
}


@integration
def test_local_cluster_listens_on_loopback_only(local_cluster):
    local_cluster.get(local_cluster.remote(lambda: 1).remote())  # a worker is up
    mine = _descendants(os.getpid()) | {os.getpid()}
    inodes = set().union(*(_socket_inodes(p) for p in mine))
    bound = {i: s for i, s in _bound_sockets().items() if i in inodes}
    assert len(bound) >= 3  # GCS, raylet, workers: the check is not vacuous
    exposed = {s for s in bound.values() if s[1] not in LOOPBACK_HEX}
    assert not exposed, f"listening beyond loopback: {exposed}"


def _worker_env(name: str) -> str | None:
    return os.environ.get(name)


@integration
def test_local_cluster_has_usage_statistics_off(local_cluster):
    assert os.environ["RAY_USAGE_STATS_ENABLED"] == "0"
    remote = local_cluster.remote(_worker_env)
    assert local_cluster.get(remote.remote("RAY_USAGE_STATS_ENABLED")) == "0"  # the workers too
    from ray._common.usage import usage_lib  # private; the env setting above is the contract

    assert not usage_lib.usage_stats_enabled()


# ---------------------------------------------------------------- no Ray unless asked


@integration
def test_nothing_imports_ray_unless_a_ray_backend_is_asked_for():
    code = (
        "import sys, tracked_env, agents, eval.loc.cli, train.ppo, train.seeds; "
        "import gymnasium; gymnasium.make('CVRT-Corner-v0').reset(seed=0); "
        "print('ray' in sys.modules)"
    )
    got = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert got.returncode == 0, got.stderr
    assert got.stdout.strip() == "False"


def test_the_ray_extra_pins_the_tested_version():
    extra = re.search(r"^ray = \[(.*)\]$", (ROOT / "pyproject.toml").read_text(), re.M)
    assert extra and extra.group(1) == f'"ray=={cluster.RAY_VERSION}"'
    assert ray.__version__ == cluster.RAY_VERSION


def test_missing_ray_is_named_before_any_work(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    out = tmp_path / "loc"
    assert loc_cli.main([*SWEEP, *RAY, "--out", str(out)]) == 2
    assert "pip install 'tracked-env[ray]'" in capsys.readouterr().err
    assert not out.exists()


@integration
def test_bench_ray_quick_compares_the_backends_on_the_same_work(local_cluster, tmp_path, capsys):
    from eval import bench

    out = tmp_path / "ray.json"
    assert bench.main(["ray", "--quick", "--no-progress", "--out", str(out)]) == 0
    r = json.loads(out.read_text())
    assert r["identical"] is True
    assert r["episodes"] == 2 * 100 and r["workers"] == 2
    assert r["ray"]["tasks"] == 2 and r["ray"]["worker_numba_threads"] == [1]
    assert r["serial"]["wall_s"] > 0 and r["ray"]["per_task_cost_ms"] > 0
    t = r["targets"]["ray_overhead"]
    assert t["met"] == (t["value"] <= 0.15)
    assert "results identical block for block: yes" in capsys.readouterr().out


@integration
def test_interrupted_seeds_on_ray_save_and_resume(local_cluster, small_hyperparams, tmp_path):
    """Ctrl-C while seeds train on Ray: each run in flight stops after its rollout and
    comes back saved ("interrupted"); ``--resume DIR/seed<N>`` continues it."""
    import _thread
    import glob
    import tempfile

    from train import seeds as train_seeds

    common = ["--config", str(small_hyperparams), "--timesteps", "2000000", "--verbose", "0",
              "--eval-episodes", "0", "--no-progress-bar"]  # fmt: skip
    before = set(glob.glob(f"{tempfile.gettempdir()}/train-seed-*/run/config.yml"))

    def interrupt_once_training():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            now = set(glob.glob(f"{tempfile.gettempdir()}/train-seed-*/run/config.yml"))
            if len(now - before) >= 2:  # both runs have started training
                time.sleep(1.0)
                break
            time.sleep(0.05)
        _thread.interrupt_main()  # Ctrl-C in the main thread

    threading.Thread(target=interrupt_once_training, daemon=True).start()
    many = tmp_path / "seeds"
    rc = train_ppo.main([*common, "--seeds", "0,1", "--backend", "ray", "--out", str(many)])
    assert rc == train_seeds.INTERRUPTED
    for n in (0, 1):
        run = read_yaml(many / f"seed{n}" / "config.yml")["run"]
        assert run["status"] == "interrupted"
        assert 0 < run["num_timesteps"] < 2_000_000
    done = read_yaml(many / "seed0" / "config.yml")["run"]["num_timesteps"]
    more = str(done + 512)
    resumed = ["--resume", str(many / "seed0"), "--timesteps", more, "--verbose", "0",
               "--eval-episodes", "0", "--no-progress-bar"]  # fmt: skip
    assert train_ppo.main(resumed) == 0
    assert read_yaml(many / "seed0" / "config.yml")["run"]["num_timesteps"] == int(more)
