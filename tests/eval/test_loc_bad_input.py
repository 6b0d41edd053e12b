"""Bad input to ``python -m eval.loc`` is refused before any work: exit code 2, a
message naming the bad value, and nothing written."""

from __future__ import annotations

import pytest

from eval.loc.cli import main

from .conftest import assert_refused


@pytest.mark.parametrize(
    "change,word",
    [
        (["--driver", "pid"], "pid"),  # unknown driver
        (["--driver", "path:grip=2"], "grip"),  # unknown driver parameter
        (["--driver", "path:assumed_friction=0"], "assumed_friction"),  # out of range
        (["--driver", "ppo:/no/such/model"], "/no/such/model"),
        (["--grid", "mu=0.3"], "mu"),  # unknown grid axis
        (["--grid", "friction=0.3,2.5"], "2.5"),  # out of range
        (["--grid", "radius=15,wide"], "wide"),
        (["--grid", "speed=40"], "40"),
        (["--grid", "patch=oil"], "oil"),
        (["--grid", "layout=iso3888-9"], "iso3888-9"),
        (["--grid", "layout=iso3888-1"], "layout"),  # no lane change: the env refuses it
        (["--driver", "path", "--env", "CVRT-CornerGear-v0"], "'tracks'"),  # a gear env
        (["--driver", "gear", "--env-kwargs", "action_mode=tracks"], "action_mode"),
        (["--env", "CVRT-Nope-v0"], "Nope"),
        (["--env-kwargs", "grip=1"], "grip"),  # unknown env kwarg
        (["--env-kwargs", "road_width=1"], "road_width"),  # out of range
        (["--env-kwargs", "vehicle.hull.cg_heigth=1.3"], "did you mean 'cg_height'"),
        (["--episodes", "0"], "--episodes"),
        (["--slots", "0"], "--slots"),
    ],
)
def test_bad_input_exits_2_naming_it_and_writes_nothing(tmp_path, capsys, change, word):
    defaults = {"--driver": "random", "--grid": "friction=0.3", "--episodes": "2"}
    assert_refused(main, defaults, change, word, tmp_path / "loc", capsys)


def test_unknown_set_is_refused_by_the_parser(tmp_path, capsys):
    out = tmp_path / "loc"
    with pytest.raises(SystemExit) as e:
        main(["--driver", "path", "--set", "nope", "--out", str(out)])
    assert e.value.code == 2 and "nope" in capsys.readouterr().err
    assert not out.exists()


def test_a_foreign_directory_is_refused(tmp_path, capsys):
    out = tmp_path / "loc"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n")
    args = ["--driver", "path", "--grid", "friction=0.3", "--episodes", "2"]
    assert main([*args, "--out", str(out)]) == 2
    assert "sweep.json" in capsys.readouterr().err
    assert [p.name for p in out.iterdir()] == ["notes.txt"]
