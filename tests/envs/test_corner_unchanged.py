"""The corner envs' episodes are unchanged to the bit by the courses-as-data change
(docs/courses.md): every case of :mod:`tests.envs.corner_trajectories`, recorded before
it, is replayed and compared entry by entry (observations, rewards, terminations and
the recorded state entries), with ``array_equal``: no tolerance.

One deliberate change since the recording (tests/physics/test_clock.py): the clock counts
steps, so ``sim_time`` is step x ``control_dt`` where it was a running sum of
``control_dt`` (7.19999999999999 after 72 steps, now 7.2). :func:`assert_same_episode`
checks ``sim_time`` against the step count instead, and lets the reward differ only
where ``sim_time`` enters it: the ``late`` term, charged on the finishing step alone,
by float noise. Everything else, observations first, is still compared to the bit.
Re-recorded once since, for the physics' side-by-side load sums (docs/physics.md,
"Straight running"): observations moved by 1e-9 at most, except in two gear-driver
episodes where a gear decision flipped (5e-3 m, one step longer)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.envs.corner_trajectories import CASES, FILE, case_key, run_case, run_vector

#: [s] the recording's control_dt (the default); step k's time is k / 10 exactly
STEPS_PER_SECOND = 10
#: [s] how far the recorded running sum may have drifted from k / 10: each of at most
#: 600 additions rounds by half an ulp of at most 60 s (3.6e-15), 1.1e-12 in all
SUM_DRIFT = 1.1e-12
#: the reward's ``late`` term is -3/s x time behind the pace: the drift above moves it
#: by ~3e-12; 1e-9 keeps far below any real change of the reward (0.01 and up)
LATE_TOL = 1e-9


def assert_reward_same(now: np.ndarray, recorded: np.ndarray, terminated: np.ndarray, what):
    """Equal to the bit, except on terminating steps (where the ``late`` term, the
    only one that reads ``sim_time``, is charged), there within :data:`LATE_TOL`."""
    assert np.array_equal(now[~terminated], recorded[~terminated]), f"{what}: reward changed"
    np.testing.assert_allclose(now[terminated], recorded[terminated], rtol=0, atol=LATE_TOL)


@pytest.fixture(scope="module")
def recorded():
    with np.load(FILE) as data:
        return {k: data[k] for k in data.files}


@pytest.mark.parametrize("i", range(len(CASES)), ids=[str(c) for c in CASES])
def test_corner_episode_unchanged(recorded, i):
    now = run_case(*CASES[i])
    prefix = f"{case_key(i)}/"
    keys = [k[len(prefix) :] for k in recorded if k.startswith(prefix)]
    assert sorted(keys) == sorted(now)
    assert now["reward"].size > 10  # a real episode, not a reset alone
    steps = np.arange(now["sim_time"].size)
    assert np.array_equal(now["sim_time"], steps / STEPS_PER_SECOND)
    assert np.abs(recorded[prefix + "sim_time"] - now["sim_time"]).max() <= SUM_DRIFT
    assert_reward_same(now["reward"], recorded[prefix + "reward"], now["terminated"], CASES[i])
    for k in keys:
        if k in ("sim_time", "reward"):
            continue
        assert np.array_equal(now[k], recorded[prefix + k]), f"{CASES[i]}: {k} changed"


def test_corner_vector_run_unchanged(recorded):
    now = run_vector()
    assert now["terminated"].any()  # the run crosses autoresets
    assert_reward_same(now["reward"], recorded["vector/reward"], now["terminated"], "vector run")
    for k, v in now.items():
        if k == "reward":
            continue
        assert np.array_equal(v, recorded[f"vector/{k}"]), f"vector run: {k} changed"
