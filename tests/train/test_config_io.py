"""The zoo conventions the hyperparameter file uses, and their errors."""

from __future__ import annotations

import pytest
from torch import nn

from train.config_io import (
    Linear,
    load_hyperparams,
    normalize_kwargs,
    parse_env_kwargs,
    ppo_kwargs,
    safe_eval,
)
from train.settings import DEFAULT_CONFIG


@pytest.mark.parametrize("env_id", ["CVRT-Corner-v0", "CVRT-CornerGear-v0"])
def test_shipped_file_parses_for_both_envs(env_id):
    hp = load_hyperparams(DEFAULT_CONFIG, env_id)
    kw = ppo_kwargs(hp)
    assert kw["policy"] == "MlpPolicy"
    assert kw["learning_rate"] == Linear(3e-4)
    assert isinstance(kw["policy_kwargs"], dict)
    assert kw["policy_kwargs"]["activation_fn"] is nn.Tanh
    assert normalize_kwargs(hp) == {}
    assert hp["n_envs"] == 64 and hp["n_timesteps"] > 0
    assert hp["vf_coef"] == 0.5  # a default filled in when absent, present here too


def test_linear_schedule_is_the_zoos_and_never_negative():
    lr = Linear(3e-4)
    assert lr(1.0) == 3e-4 and lr(0.5) == 1.5e-4 and lr(0.0) == 0.0
    assert lr(-0.1) == 0.0  # an overshoot after a mid-rollout resume


def test_safe_eval_allows_dicts_and_nn_only():
    assert safe_eval("dict(net_arch=dict(pi=[64], vf=[64]), ortho_init=False)", "x") == {
        "net_arch": {"pi": [64], "vf": [64]},
        "ortho_init": False,
    }
    assert safe_eval("dict(activation_fn=nn.ReLU, log_std_init=-1)", "x")["log_std_init"] == -1
    assert safe_eval("{'norm_obs': True, 'norm_reward': False}", "x") == {
        "norm_obs": True,
        "norm_reward": False,
    }
    for bad in ("__import__('os')", "dict(a=open('f'))", "nn.functional", "os.system", "1 +"):
        with pytest.raises(ValueError, match="policy_kwargs"):
            safe_eval(bad, "policy_kwargs")


def test_normalize_dict_string():
    assert normalize_kwargs({"normalize": "dict(norm_obs=True, norm_reward=False)"}) == {
        "norm_obs": True,
        "norm_reward": False,
    }
    assert normalize_kwargs({"normalize": False}) is None
    with pytest.raises(ValueError, match="normalize"):
        normalize_kwargs({"normalize": 3})


def test_bad_files_name_the_key(tmp_path):
    path = tmp_path / "h.yml"
    path.write_text("CVRT-Corner-v0:\n  n_steps: 64\n  frame_stack: 4\n")
    with pytest.raises(ValueError, match="frame_stack"):
        load_hyperparams(path, "CVRT-Corner-v0")
    with pytest.raises(ValueError, match="no settings for 'CVRT-CornerGear-v0'"):
        load_hyperparams(path, "CVRT-CornerGear-v0")
    path.write_text("CVRT-Corner-v0:\n  learning_rate: exp_3e-4\n")
    with pytest.raises(ValueError, match="learning_rate"):
        load_hyperparams(path, "CVRT-Corner-v0")
    with pytest.raises(FileNotFoundError, match="missing.yml"):
        load_hyperparams(tmp_path / "missing.yml", "CVRT-Corner-v0")


def test_env_kwargs_are_yaml_values():
    assert parse_env_kwargs(["mu=0.3", "target_speed=[3, 6]", "corner_direction=left"]) == {
        "mu": 0.3,
        "target_speed": [3, 6],
        "corner_direction": "left",
    }
    with pytest.raises(ValueError, match="'oops' is not key=value"):
        parse_env_kwargs(["oops"])


def test_env_kwargs_dotted_keys_reach_the_vehicle_parameters():
    """Item 13: ``vehicle.hull.cg_height=1.3`` on the command line, as eval.loc's."""
    from eval.loc.cli import parse_env_kwargs as loc_parse

    items = ["vehicle.hull.cg_height=1.3", "vehicle.hull.mass=8000", "friction=0.5"]
    want = {"vehicle_params": {"hull": {"cg_height": 1.3, "mass": 8000}}, "friction": 0.5}
    assert parse_env_kwargs(items) == want
    assert loc_parse(items) == want
