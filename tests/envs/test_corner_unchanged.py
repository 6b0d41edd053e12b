"""The corner envs' episodes are unchanged to the bit by the courses-as-data change
(issue 14): every case of :mod:`tests.envs.corner_trajectories`, recorded on main before
it, is replayed and compared entry by entry (observations, rewards, terminations and
the recorded state entries), with ``array_equal``: no tolerance."""

from __future__ import annotations

import numpy as np
import pytest

from .corner_trajectories import CASES, FILE, case_key, run_case, run_vector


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
    for k in keys:
        assert np.array_equal(now[k], recorded[prefix + k]), f"{CASES[i]}: {k} changed"


def test_corner_vector_run_unchanged(recorded):
    now = run_vector()
    assert now["terminated"].any()  # the run crosses autoresets
    for k, v in now.items():
        assert np.array_equal(v, recorded[f"vector/{k}"]), f"vector run: {k} changed"
