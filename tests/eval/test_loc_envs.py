"""eval.loc on any env: the path driver on any env in tracks mode, the gear driver on
any in gear mode (an env in tracks mode made with ``action_mode="gear"``), the random
driver on either; tested on a stand-in env id that takes ``action_mode`` as every env
id will, and on the corner envs."""

from __future__ import annotations

import json

import gymnasium as gym
import pytest

import tracked_env  # noqa: F401  (registers the ids)
from eval.loc.cli import main
from eval.loc.study import driver_env, prepare_drivers
from tracked_env.envs import CornerEnv, CornerGearEnv, CornerGearVectorEnv, CornerVectorEnv

ANY_MODE = "TestAnyMode-v0"


def _single(action_mode: str = "tracks", **kwargs):
    return (CornerGearEnv if action_mode == "gear" else CornerEnv)(**kwargs)


def _vector(num_envs: int = 1, action_mode: str = "tracks", **kwargs):
    cls = CornerGearVectorEnv if action_mode == "gear" else CornerVectorEnv
    return cls(num_envs=num_envs, **kwargs)


@pytest.fixture(scope="module")
def any_mode_env():
    """An env id that takes ``action_mode`` (tracks by default), as the lead's will."""
    gym.register(ANY_MODE, entry_point=_single, vector_entry_point=_vector, max_episode_steps=600)
    yield ANY_MODE
    del gym.registry[ANY_MODE]


def test_each_driver_gets_an_env_of_its_action_mode(any_mode_env):
    assert driver_env("path", None, {}) == ("CVRT-Corner-v0", {})
    assert driver_env("gear", None, {}) == ("CVRT-CornerGear-v0", {})
    assert driver_env("random", "CVRT-CornerGear-v0", {}) == ("CVRT-CornerGear-v0", {})
    kw = {"road_width": 8.0}
    assert driver_env("path", any_mode_env, kw) == (any_mode_env, kw)
    assert driver_env("gear", any_mode_env, kw) == (any_mode_env, {**kw, "action_mode": "gear"})
    gear_kw = {"action_mode": "gear"}
    assert driver_env("gear", any_mode_env, gear_kw) == (any_mode_env, gear_kw)  # already
    with pytest.raises(ValueError, match="'tracks'.*'gear' mode"):
        driver_env("path", any_mode_env, gear_kw)
    with pytest.raises(ValueError, match="'gear'.*'tracks' mode"):
        driver_env("gear", any_mode_env, {"action_mode": "tracks"})  # asked for, not added


def test_the_gear_driver_runs_on_a_tracks_env_in_gear_mode(tmp_path, any_mode_env):
    out = tmp_path / "loc"
    argv = ["--driver", "gear", "--driver", "path", "--env", any_mode_env, "--grid"]
    argv += ["friction=0.8", "radius=30", "speed=6", "--episodes", "2", "--paths", "0"]
    argv += ["--no-progress", "--env-kwargs", "max_episode_steps=100", "--out", str(out)]
    assert main(argv) == 0
    header = json.loads((out / "results.json").read_text())["header"]
    assert header["drivers"] == [
        {
            "spec": "gear",
            "env_id": any_mode_env,
            "env_kwargs": {"max_episode_steps": 100, "action_mode": "gear"},
        },
        {"spec": "path", "env_id": any_mode_env},
    ]
    rows = json.loads((out / "results.json").read_text())["rows"]
    assert [r["episodes"] for r in rows] == [2, 2]
    # the same episodes as the gear driver on CVRT-CornerGear-v0
    ref = tmp_path / "ref"
    argv = [a if a != any_mode_env else "CVRT-CornerGear-v0" for a in argv[:-1]] + [str(ref)]
    argv = argv[:2] + argv[4:]  # the gear driver alone
    assert main(argv) == 0
    gear_ref = json.loads((ref / "results.json").read_text())["rows"][0]
    assert {k: v for k, v in rows[0].items() if k != "env_id"} == {
        k: v for k, v in gear_ref.items() if k != "env_id"
    }


def test_a_shipped_policy_drives_another_env_in_its_own_action_mode():
    """A transfer study: ppo:corner on the lane change as trained (tracks), ppo:gear in
    gear mode; with no --env each runs on the env it was trained on."""
    from eval.loc.study import driver_env

    assert driver_env("ppo:corner", "CVRT-LaneChange-v0", {}) == ("CVRT-LaneChange-v0", {})
    assert driver_env("ppo:gear", "CVRT-LaneChange-v0", {}) == (
        "CVRT-LaneChange-v0",
        {"action_mode": "gear"},
    )
    assert driver_env("ppo:gear", None, {}) == ("CVRT-CornerGear-v0", {})


@pytest.mark.parametrize("tool", ["eval.loc", "eval.envelope"])
def test_a_gear_only_kwarg_on_a_tracks_env_is_taken_in_gear_mode(tool, tmp_path):
    """``--driver gear --env CVRT-LaneChange-v0 --env-kwargs steering=variable``: the env is
    made in gear mode by the tool itself, so the gear-only ``steering`` is taken, in
    eval.loc and eval.envelope alike (they share the driver's env)."""
    import importlib

    cli = importlib.import_module(f"{tool}.cli")
    kw = {"steering": "variable"}
    assert driver_env("gear", "CVRT-LaneChange-v0", kw) == (
        "CVRT-LaneChange-v0",
        {**kw, "action_mode": "gear"},
    )
    argv = ["--driver", "gear", "--env", "CVRT-LaneChange-v0", "--env-kwargs", "steering=variable"]
    argv += ["--grid", "friction=0.8"] if tool == "eval.loc" else ["--speeds", "4:8"]
    plan = cli.check(cli.build_parser().parse_args([*argv, "--out", str(tmp_path / "out")]))
    (d,) = plan.drivers
    assert (d.env_id, d.env_kwargs) == ("CVRT-LaneChange-v0", {**kw, "action_mode": "gear"})
    assert (d.cfg.action_mode, d.cfg.steering) == ("gear", "variable")
    with pytest.raises(ValueError, match="gear actions only"):  # the path driver: refused
        prepare_drivers(["path"], "CVRT-LaneChange-v0", kw)
