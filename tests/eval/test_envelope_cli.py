"""``python -m eval.envelope`` end to end on CVRT-Corner-v0 with few episodes: the
files, verdicts computed from the counts written, the random driver below the range
and the path driver's bracket at low friction, "at least HIGH" where it never fails,
eval.loc's seeds, resume and reuse of the paces already run, and bad input."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math

import pytest

import eval.loc.sweep as sweep_module
from eval.envelope.bracket import bracket
from eval.envelope.cli import main
from eval.envelope.results import COLUMNS
from eval.loc.conditions import Condition, episode_seed
from eval.loc.sweep import Block

from .conftest import assert_refused, interrupting_run_jobs

#: one xdist worker for the module: the reference search (a module fixture) is made once
pytestmark = pytest.mark.xdist_group("test_envelope_cli")

#: 10 episodes a pace, a threshold of 0.3 (10 episodes can show a rate below 0.3: 0 of
#: 10 has an upper bound of 0.28), and a 20 s limit
BASE = ["--grid", "friction=0.3,0.84", "radius=15", "--speeds", "4:12", "--episodes", "10"]
BASE += ["--threshold", "0.3", "--env-kwargs", "max_episode_steps=200", "--no-progress"]
DRIVERS = ["--driver", "path", "--driver", "random"]


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    """One search of both drivers: its directory and what it printed."""
    out = tmp_path_factory.mktemp("envelope") / "ref"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main([*DRIVERS, *BASE, "--out", str(out)]) == 0
    return out, printed.getvalue()


@pytest.fixture(scope="module")
def reference(reference_run):
    return reference_run[0]


def rows_of(out) -> list[dict]:
    return json.loads((out / "envelope.json").read_text())["rows"]


def test_the_envelope_files_and_verdicts_follow_from_the_counts(reference, capsys):
    out = reference
    for name in ("envelope.csv", "envelope.json", "envelope.png", "search.json"):
        assert (out / name).is_file(), name
    with open(out / "envelope.csv") as f:
        table = list(csv.DictReader(f))
    assert list(table[0]) == list(COLUMNS)
    doc = json.loads((out / "envelope.json").read_text())
    header = doc["header"]
    for key in ("drivers", "env_kwargs", "seed", "episodes", "versions", "run", "env_id"):
        assert key in header, key  # eval.loc's header
    assert header["speeds"] == [4.0, 12.0] and header["threshold"] == 0.3
    assert len(doc["rows"]) == len(table) == 2 * 2
    for r, line in zip(doc["rows"], table, strict=True):
        counts = {p["speed"]: (p["failures"], p["episodes"]) for p in r["paces"]}
        assert all(n == 10 for _, n in counts.values())
        assert {4.0, 6.0, 8.0, 10.0, 12.0} <= set(counts)  # the coarse grid, then refined
        b = bracket(counts, 0.3, 4.0, 12.0)
        assert (r["safe_speed"], r["unsafe_speed"], r["verdict"]) == (b.safe, b.unsafe, b.verdict)
        assert line["verdict"] == b.verdict and int(line["episodes"]) == 10 * len(counts)
        assert r["failures"] == sum(f for f, _ in counts.values())
        # the limit speed sqrt(mu g R) of the condition's corner
        assert r["limit_speed"] == pytest.approx(math.sqrt(r["friction"] * 9.81 * 15.0))
    by = {(r["driver"], r["friction"]): r for r in doc["rows"]}
    assert by[("random", 0.3)]["verdict"] == "below 4 m/s"  # fails nearly everything
    icy = by[("path", 0.3)]
    assert icy["safe_speed"] is not None and icy["unsafe_speed"] is not None
    assert icy["safe_speed"] < icy["unsafe_speed"]  # a real crossing, bracketed
    tested = sorted(p["speed"] for p in icy["paces"])
    gap = tested[tested.index(icy["safe_speed"]) + 1] - icy["safe_speed"]
    assert gap <= 0.5 and icy["settled"]  # refined to the default resolution


def test_the_printed_table_is_the_run_s(reference_run):
    out, printed = reference_run
    for r in rows_of(out):
        assert f"| `{r['driver']}` | {r['friction']:g} | 15 |" in printed
        assert f"| {r['verdict']} |" in printed
    assert "episodes run in" in printed and "wrote envelope.csv" in printed


def test_the_paces_are_eval_loc_conditions_with_its_seeds(reference):
    c = Condition(friction=0.3, radius=15.0, speed=8.0)
    block = json.loads(Block("path", c, 0, 10).path(reference).read_text())
    assert block["condition"] == c.key
    assert [o["seed"] for o in block["outcomes"]] == [episode_seed(0, c, k) for k in range(10)]
    assert all(o["target_speed"] == 8.0 for o in block["outcomes"])


def test_a_driver_that_never_fails_is_at_least_high(tmp_path):
    out = tmp_path / "open"
    argv = ["--driver", "path", "--grid", "friction=0.84", "radius=60", "--speeds", "4:10"]
    argv += ["--episodes", "6", "--threshold", "0.5", "--env-kwargs", "max_episode_steps=200"]
    assert main([*argv, "--no-progress", "--out", str(out)]) == 0
    (r,) = rows_of(out)
    assert all(p["failures"] == 0 for p in r["paces"])
    assert (r["safe_speed"], r["unsafe_speed"], r["verdict"]) == (10.0, None, "at least 10 m/s")


def test_a_rerun_resumes_and_a_new_threshold_reuses_the_paces_run(tmp_path, reference, counted):
    out = tmp_path / "again"
    with pytest.MonkeyPatch.context() as m:
        m.setattr(sweep_module, "run_jobs", interrupting_run_jobs(75, slots=1))
        assert main([*DRIVERS, *BASE, "--out", str(out)]) == 130
    assert not (out / "envelope.csv").exists()
    done = len(list(out.rglob("blocks/*/*/*.json")))
    assert 0 < done < 10  # some paces were saved
    counted["episodes"] = 0
    assert main([*DRIVERS, *BASE, "--out", str(out)]) == 0
    total = sum(r["episodes"] for r in rows_of(reference))
    assert counted["episodes"] == total - 10 * done  # only the rest
    for name in ("envelope.csv", "search.json"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name
    assert rows_of(out) == rows_of(reference)

    counted["episodes"] = 0
    assert main([*DRIVERS, *BASE, "--out", str(out)]) == 0
    assert counted["episodes"] == 0  # nothing left to run
    # a stricter threshold: the paces run before are reused, only new ones run, and the
    # envelope equals a fresh search's
    strict = [*DRIVERS, *BASE, "--threshold", "0.2"]
    counted["episodes"] = 0
    assert main([*strict, "--out", str(out)]) == 0
    reused_run = counted["episodes"]
    counted["episodes"] = 0
    assert main([*strict, "--out", str(tmp_path / "fresh")]) == 0
    assert reused_run < counted["episodes"]
    assert rows_of(out) == rows_of(tmp_path / "fresh")


@pytest.mark.parametrize(
    "change,word",
    [
        (["--speeds", "4-12"], "LOW:HIGH"),
        (["--speeds", "12:4"], "below HIGH"),
        (["--speeds", "0.1:8"], "0.1:8"),  # below the eval.loc bound of 0.5 m/s
        (["--threshold", "0"], "--threshold 0.0"),
        (["--threshold", "1"], "(0, 1)"),
        (["--threshold", "1.5"], "1.5"),
        (["--resolution", "0"], "--resolution"),
        (["--coarse", "1"], "--coarse"),
        (["--grid", "speed=6,8"], "--speeds LOW:HIGH"),  # the pace is searched
        (["--grid", "mu=0.3"], "mu"),  # unknown axis
        (["--grid", "layout=iso3888-1"], "layout"),  # not on the corner env
        (["--driver", "pid"], "pid"),
        (["--episodes", "0"], "--episodes"),
        (["--env-kwargs", "grip=1"], "grip"),
    ],
)
def test_bad_input_exits_2_naming_it_and_writes_nothing(tmp_path, capsys, change, word):
    defaults = {"--driver": "random", "--episodes": "2", "--speeds": "4:8"}
    assert_refused(main, defaults, change, word, tmp_path / "e", capsys)


def test_another_search_or_a_loc_sweep_is_refused_naming_it(reference, tmp_path, capsys):
    before = {p: p.read_bytes() for p in reference.rglob("*") if p.is_file()}
    assert main([*DRIVERS, *BASE, "--seed", "1", "--out", str(reference)]) == 2
    assert "seed 0 there, 1 here" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in reference.rglob("*") if p.is_file()} == before
    loc = tmp_path / "loc"
    loc.mkdir()
    (loc / "sweep.json").write_text("{}\n")
    assert main([*DRIVERS, *BASE, "--out", str(loc)]) == 2
    assert "holds no search.json" in capsys.readouterr().err
