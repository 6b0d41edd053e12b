"""Simulations shared between the physics test modules (each run once per session)."""

from __future__ import annotations

import pytest

from .cases import run_paper_cases


@pytest.fixture(scope="session")
def paper_runs():
    """[P] Figs 7-9 steer steps, left (+1) and right (-1), mu 0.84 and 0.17, 40 s;
    a dict keyed by (mu, steer) of single-case results."""
    return run_paper_cases(steers=(+1, -1))
