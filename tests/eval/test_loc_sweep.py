"""eval.loc end to end: the files and their columns, rates consistent with their counts,
determinism, independence of ``--slots``, resumption after an interruption, and
atomic writes."""

from __future__ import annotations

import csv
import json
import os

import pytest

import eval.loc.sweep as sweep_module
from agents import wilson_interval
from eval.loc.cli import main
from eval.loc.results import COLUMNS, atomic_write
from tracked_env.task.loss_of_control import LOC_KINDS

from .conftest import counting_run_jobs, interrupting_run_jobs

#: one xdist worker for the module: the reference sweep (a module fixture) is made once
pytestmark = pytest.mark.xdist_group("test_loc_sweep")

#: 4 conditions, a tight corner at a brisk pace, so both outcomes occur
GRID = ["--grid", "friction=0.2,0.8", "radius=15", "speed=8", "patch=none,corner"]
EPISODES = 12
#: a 12 s time limit (the registered 60 s would let a few random-driver episodes
#: wander on for 600 steps, the whole test's run time); through both make and make_vec
TIME_LIMIT = ["--env-kwargs", "max_episode_steps=120"]


def sweep_args(out, *extra) -> list[str]:
    return [
        "--driver",
        "path",
        "--driver",
        "random",
        *GRID,
        "--episodes",
        str(EPISODES),
        "--out",
        str(out),
        "--no-progress",
        "--paths",
        "0",
        *TIME_LIMIT,
        *extra,
    ]


@pytest.fixture
def small_blocks(monkeypatch):
    """Blocks of 5 episodes, so 12 episodes make blocks of 5, 5 and 2."""
    monkeypatch.setattr(sweep_module, "BLOCK", 5)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted sweep with the default slots, which the others must equal."""
    out = tmp_path_factory.mktemp("loc") / "reference"
    assert main(sweep_args(out)) == 0
    return out


def read_rows(out) -> list[dict]:
    with open(out / "results.csv") as f:
        return list(csv.DictReader(f))


def test_small_sweep_writes_consistent_files(reference):
    out = reference
    for name in ("results.csv", "results.json", "summary.md", "loc_vs_friction.png"):
        assert (out / name).is_file(), name
    assert (out / "loc_heatmap.png").is_file()
    rows = read_rows(out)
    assert list(rows[0]) == list(COLUMNS)
    for col in (
        "driver",
        "friction",
        "radius",
        "speed",
        "patch",
        "episodes",
        "losses_of_control",
        "loc_rate",
        "wilson_low",
        "wilson_high",
        "spin_out",
        "rollover",
        "road_departure",
        "numerical",
        "success_rate",
        "mean_time_s",
        "mean_speed",
        "peak_side_slip_deg",
        "peak_roll_deg",
    ):  # the columns docs/eval-loc.md lists
        assert col in rows[0], col
    assert len(rows) == 2 * 4
    assert {r["driver"] for r in rows} == {"path", "random"}
    losses_seen = 0
    for r in rows:
        n, loc, succ = int(r["episodes"]), int(r["losses_of_control"]), int(r["successes"])
        assert n == EPISODES
        assert sum(int(r[k]) for k in LOC_KINDS) == loc  # every loss has one kind
        assert loc + succ <= n
        assert float(r["loc_rate"]) == pytest.approx(loc / n, abs=1e-6)  # CSV keeps 6 digits
        assert float(r["success_rate"]) == pytest.approx(succ / n, abs=1e-6)
        lo, hi = float(r["wilson_low"]), float(r["wilson_high"])
        assert (lo, hi) == pytest.approx(wilson_interval(loc, n), abs=1e-6)
        assert lo <= loc / n <= hi and lo < hi
        losses_seen += loc
    assert 0 < losses_seen < 2 * 4 * EPISODES  # both outcomes occur: not vacuous

    doc = json.loads((out / "results.json").read_text())
    h = doc["header"]
    assert [d["spec"] for d in h["drivers"]] == ["path", "random"]
    assert {d["env_id"] for d in h["drivers"]} == {"CVRT-Corner-v0"}
    assert h["env_kwargs"] == {"max_episode_steps": 120}
    assert h["seed"] == 0 and h["episodes"] == EPISODES
    assert h["grid"]["friction"] == [0.2, 0.8] and h["grid"]["patch"] == ["none", "corner"]
    assert h["versions"]["numpy"] and h["versions"]["gymnasium"]
    assert len(doc["rows"]) == len(rows)
    summary = (out / "summary.md").read_text()
    assert "| `path` |" in summary and "| `random` |" in summary
    assert not list(out.rglob("*.tmp"))  # no temporary file left behind


def test_same_command_twice_gives_identical_results(tmp_path, reference):
    again = tmp_path / "again"
    assert main(sweep_args(again)) == 0
    assert (again / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()
    assert (again / "summary.md").read_text() == (reference / "summary.md").read_text()


@pytest.mark.parametrize("slots", [1, 3])
def test_results_do_not_depend_on_slots(tmp_path, reference, slots):
    # 1 and 3 run serially, the reference's 48 in parallel; 3 does not divide 12, so
    # slots are refilled mid-condition (7 would do as well, but costs ~10 ms per
    # step in the OpenMP layer on a shared machine)
    out = tmp_path / f"s{slots}"
    assert main(sweep_args(out, "--slots", str(slots))) == 0
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()


def test_interrupted_sweep_resumes_without_redoing_finished_blocks(
    tmp_path, monkeypatch, small_blocks, counted, reference
):
    whole = 2 * 4 * EPISODES

    # interrupt after 30 episodes of the first driver (a Ctrl-C inside run_jobs)
    out = tmp_path / "resumed"
    monkeypatch.setattr(sweep_module, "run_jobs", interrupting_run_jobs(30))
    assert main(sweep_args(out, "--slots", "3")) == 130
    assert not (out / "results.csv").exists()
    saved = sorted(out.rglob("blocks/*/*/*.json"))
    assert saved  # some blocks were finished and kept
    done = sum(len(json.loads(p.read_text())["outcomes"]) for p in saved)
    assert 0 < done <= 30

    # the same command again: only the rest is run, and the results are the same
    counted["episodes"] = 0
    monkeypatch.setattr(sweep_module, "run_jobs", counting_run_jobs(counted))
    assert main(sweep_args(out, "--slots", "3")) == 0
    assert counted["episodes"] == whole - done
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()

    # and once more: nothing left to run
    counted["episodes"] = 0
    assert main(sweep_args(out)) == 0
    assert counted["episodes"] == 0
    assert (out / "results.csv").read_bytes() == (reference / "results.csv").read_bytes()


@pytest.mark.parametrize(
    "change,named",
    [
        (["--seed", "1"], "seed 0 there, 1 here"),
        (["--env-kwargs", "max_episode_steps=121"], "max_episode_steps 120 there, 121 here"),
        (["--episodes", "11"], "episodes 12 there, 11 here"),  # a sweep grows, not shrinks
        (["--grid", "friction=0.2", "radius=15", "speed=8", "patch=none,corner"], "condition"),
    ],
)
def test_a_directory_of_another_sweep_is_refused_naming_the_difference(
    reference, capsys, change, named
):
    out = reference
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    capsys.readouterr()
    assert main(sweep_args(out, *change)) == 2
    err = capsys.readouterr().err
    assert "another sweep" in err and named in err, err
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def block_files(out) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("blocks/**/*.json"))}


def test_a_sweep_grown_by_a_driver_and_by_episodes_runs_only_the_rest(
    tmp_path, small_blocks, counted, capsys
):
    """Blocks of 5: 12 episodes are blocks of 5, 5 and 2; grown to 17, the block of 2
    is extended to 5 (3 episodes run) and a block of 2 added."""

    def args(out, drivers, episodes):
        argv = [x for d in drivers for x in ("--driver", d)] + GRID + TIME_LIMIT
        return argv + ["--episodes", str(episodes), "--out", str(out), "--no-progress"]

    grown = tmp_path / "grown"
    assert main(args(grown, ["path"], 12)) == 0
    assert counted["episodes"] == 4 * 12
    counted["episodes"] = 0
    capsys.readouterr()
    assert main(args(grown, ["path", "random"], 12)) == 0  # a driver more
    assert counted["episodes"] == 4 * 12  # the random driver's only
    assert "growing the sweep" in capsys.readouterr().out
    counted["episodes"] = 0
    assert main(args(grown, ["path", "random"], 17)) == 0  # episodes more
    assert counted["episodes"] == 2 * 4 * 5  # episodes 12..16 of each driver and condition
    assert "4 shorter blocks extended" in capsys.readouterr().out

    fresh = tmp_path / "fresh"
    counted["episodes"] = 0
    assert main(args(fresh, ["path", "random"], 17)) == 0
    assert counted["episodes"] == 2 * 4 * 17
    for name in ("results.csv", "summary.md", "sweep.json"):
        assert (grown / name).read_bytes() == (fresh / name).read_bytes(), name
    assert block_files(grown) == block_files(fresh)
    assert len(block_files(fresh)) == 2 * 4 * 4  # blocks of 5, 5, 5 and 2


def test_blocks_saved_without_the_pace_fields_are_run_again(tmp_path, counted, capsys):
    """A block written before cone_strike, target_speed and limit_speed were recorded
    (an older version's) is run again; the rest are reused."""
    out = tmp_path / "old"
    argv = sweep_args(out)
    assert main(argv) == 0
    block = sorted(out.rglob("blocks/*/*/*.json"))[0]
    data = json.loads(block.read_text())
    new = data["outcomes"]
    data["outcomes"] = [
        {k: v for k, v in o.items() if k not in ("cone_strike", "target_speed", "limit_speed")}
        for o in new
    ]
    block.write_text(json.dumps(data) + "\n")
    results = (out / "results.csv").read_bytes()
    counted["episodes"] = 0
    capsys.readouterr()
    assert main(argv) == 0
    assert counted["episodes"] == EPISODES  # that block alone
    assert "1 blocks saved by an older version" in capsys.readouterr().out
    assert json.loads(block.read_text())["outcomes"] == new
    assert (out / "results.csv").read_bytes() == results


def test_atomic_write_leaves_the_old_file_on_a_crash(tmp_path, monkeypatch):
    path = tmp_path / "results.csv"
    atomic_write(path, "old\n")

    def crash(fd):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", crash)
    with pytest.raises(OSError, match="disk full"):
        atomic_write(path, "new, half written\n")
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["results.csv"]  # no temporary file


def test_a_sweep_is_refused_once_its_ppo_model_changed(tmp_path, capsys):
    """Blocks of two different models under one ppo:DIR spec must not mix."""
    import shutil
    from pathlib import Path

    model = tmp_path / "model"
    shutil.copytree(Path(__file__).resolve().parents[2] / "agents/pretrained/corner", model)
    argv = ["--driver", f"ppo:{model}", "--grid", "friction=0.5", "--episodes", "2",
            "--paths", "0", "--no-progress", *TIME_LIMIT]  # fmt: skip
    argv += ["--out", str(tmp_path / "loc")]
    assert main(argv) == 0
    import torch
    from stable_baselines3 import PPO

    ppo = PPO.load(model / "model.zip", device="cpu")
    with torch.no_grad():  # another model under the same path
        next(ppo.policy.parameters()).add_(1e-6)
    ppo.save(model / "model.zip")
    capsys.readouterr()
    assert main(argv) == 2
    assert "another sweep" in capsys.readouterr().err


def test_a_vehicle_parameter_study_through_dotted_env_kwargs(tmp_path):
    """Item 13, the README's parameter study in small: ``--env-kwargs
    vehicle.hull.cg_height=1.3`` reaches the physics (recorded nested in the run
    header) and the path driver, 100% successful on the dry 15 m corner at 10 m/s
    with Table 2's 0.9 m, rolls the raised vehicle over (README: 2% success, 78
    rollovers in 100 episodes; here 20, seed 0, with bounds far from the measured)."""

    def run(out, *kwargs):
        argv = ["--driver", "path", "--grid", "friction=0.84", "radius=15", "speed=10"]
        argv += ["--episodes", "20", "--out", str(out), "--no-progress", "--paths", "0"]
        assert main([*argv, *kwargs]) == 0
        return json.loads((out / "results.json").read_text())

    default = run(tmp_path / "a")
    high = run(tmp_path / "b", "--env-kwargs", "vehicle.hull.cg_height=1.3")
    assert high["header"]["env_kwargs"] == {"vehicle_params": {"hull": {"cg_height": 1.3}}}
    (a,), (b,) = default["rows"], high["rows"]
    assert a["success_rate"] >= 0.9 and a["rollover"] == 0
    assert b["success_rate"] <= 0.3 and b["rollover"] >= 10


def test_atomic_writes_keep_the_umask_mode(tmp_path):
    """Written files get 0666 less the umask, as open() gives, not mkstemp's 0600."""
    old = os.umask(0o022)
    try:
        atomic_write(tmp_path / "a" / "results.csv", "x\n")
        os.umask(0o027)
        atomic_write(tmp_path / "b.json", "y\n")
    finally:
        os.umask(old)
    assert (tmp_path / "a" / "results.csv").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "b.json").stat().st_mode & 0o777 == 0o640


def test_every_file_of_a_sweep_is_readable_under_umask_022(tmp_path):
    old = os.umask(0o022)
    try:
        out = tmp_path / "loc"
        argv = ["--driver", "path", "--grid", "friction=0.8", "radius=30", "speed=6"]
        argv += ["--episodes", "2", "--paths", "0", "--no-progress", *TIME_LIMIT]
        assert main([*argv, "--out", str(out)]) == 0
    finally:
        os.umask(old)
    files = [p for p in out.rglob("*") if p.is_file()]
    names = {p.name for p in files}
    assert {"results.csv", "results.json", "summary.md", "sweep.json", "000000.json"} <= names
    assert {p.name: p.stat().st_mode & 0o777 for p in files} == {p.name: 0o644 for p in files}
