"""Shared fixtures of the evaluation tests."""

from __future__ import annotations

import pytest

import eval.loc.sweep as sweep_module
from agents.evaluate import run_jobs as real_run_jobs


@pytest.fixture
def counted(monkeypatch):
    """The number of episodes ``run_jobs`` runs, as the sweep calls it."""
    count = {"episodes": 0}

    def counting(driver, env_id, jobs, env_kwargs, slots, on_outcome=None):
        count["episodes"] += len(jobs)
        return real_run_jobs(driver, env_id, jobs, env_kwargs, slots, on_outcome=on_outcome)

    monkeypatch.setattr(sweep_module, "run_jobs", counting)
    return count
