"""Training with Stable-Baselines3 PPO through the native-batch adapter.

The smoke test is real training (a few PPO updates, seconds on 2 cores); the second
checks that PPO learns: after 60k steps (about 15 s on 2 cores) with the pace-relative
action the shipped models use (agents.pace_action), its mean return on the same
seeded episodes beats both a random driver's and its own untrained policy's by a wide
margin (measured: +31.9 against -15.5 untrained; random driving nearly always loses
control, -20 and a few seconds of progress; a finish is worth 60 less lateness).
"""

from __future__ import annotations

import numpy as np
import pytest
from stable_baselines3 import PPO

from tests.env_helpers import ENV_IDS, TRACKS_ID
from tracked_env.adapters.sb3 import make_vec_env

pytestmark = pytest.mark.integration  # PPO training


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_ppo_trains_saves_and_predicts(env_id, tmp_path):
    venv = make_vec_env(env_id, n_envs=8, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=128, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=1024)
    assert model.num_timesteps >= 1024
    # VecMonitor saw whole episodes, with our success and loss-of-control keys
    assert len(model.ep_info_buffer) > 0
    assert {"r", "l", "is_success", "loss_of_control"} <= set(model.ep_info_buffer[0])
    path = tmp_path / "ppo.zip"
    model.save(path)
    loaded = PPO.load(path, env=venv, device="cpu")
    obs = venv.reset()
    action, _ = loaded.predict(obs, deterministic=True)
    assert action.shape == (8, *venv.action_space.shape)
    assert np.array_equal(action, model.predict(obs, deterministic=True)[0])
    _, reward, _, _ = venv.step(action)
    assert reward.shape == (8,) and np.all(np.isfinite(reward))


def _mean_return(venv, policy, episodes: int) -> float:
    """Mean return over the first ``episodes`` episodes to finish."""
    obs = venv.reset()
    returns, running = [], np.zeros(venv.num_envs)
    while len(returns) < episodes:
        obs, reward, done, _ = venv.step(policy(obs))
        running += reward
        returns.extend(running[done].tolist())
        running[done] = 0.0
    return float(np.mean(returns[:episodes]))


def test_ppo_learns_to_beat_random_and_its_untrained_self():
    from tracked_env.adapters.sb3 import VecPaceRelativeAction

    venv = VecPaceRelativeAction(make_vec_env(TRACKS_ID, n_envs=16, seed=1, monitor=False))
    kwargs = {"log_std_init": -2.0}  # as train/hyperparams/ppo.yml
    model = PPO(
        "MlpPolicy", venv, n_steps=128, batch_size=512, seed=1, device="cpu", policy_kwargs=kwargs
    )
    venv.seed(123)
    untrained = _mean_return(venv, lambda o: model.predict(o, deterministic=True)[0], 64)
    model.learn(total_timesteps=60_000)
    rng = np.random.default_rng(0)
    venv.seed(123)
    random_return = _mean_return(venv, lambda o: rng.uniform(-1, 1, (16, 2)), 64)
    venv.seed(123)
    ppo_return = _mean_return(venv, lambda o: model.predict(o, deterministic=True)[0], 64)
    assert ppo_return > random_return + 20.0, (ppo_return, random_return)
    assert ppo_return > untrained + 20.0, (ppo_return, untrained)
