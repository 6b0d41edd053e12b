"""Shared fixtures of the evaluation tests, and stand-ins for ``run_jobs`` as the sweep
calls it (``monkeypatch.setattr(eval.loc.sweep, "run_jobs", ...)``)."""

from __future__ import annotations

import pytest

import eval.loc.sweep as sweep_module
from agents.evaluate import run_jobs as real_run_jobs


def counting_run_jobs(count: dict):
    """``run_jobs`` adding the number of episodes it runs to ``count["episodes"]``."""

    def counting(driver, env_id, jobs, env_kwargs, slots, on_outcome=None):
        count["episodes"] += len(jobs)
        return real_run_jobs(driver, env_id, jobs, env_kwargs, slots, on_outcome=on_outcome)

    return counting


def interrupting_run_jobs(after: int, slots: int | None = None):
    """``run_jobs`` raising ``KeyboardInterrupt`` (a Ctrl-C inside it) as the ``after``-th
    episode ends; ``slots``: episodes at once instead of the caller's."""
    seen = {"n": 0}

    def interrupting(driver, env_id, jobs, env_kwargs, given_slots, on_outcome=None):
        def on(j, o):
            on_outcome(j, o)
            seen["n"] += 1
            if seen["n"] == after:
                raise KeyboardInterrupt

        n = given_slots if slots is None else slots
        return real_run_jobs(driver, env_id, jobs, env_kwargs, n, on_outcome=on)

    return interrupting


def assert_refused(main, defaults: dict, change: list[str], word: str, out, capsys) -> None:
    """``main`` (a CLI's, taking ``--out`` and ``--no-progress``) run with the ``defaults``
    flags, each flag of ``change``'s (flag, value) pairs given that value instead,
    exits 2 naming ``word`` in an error and writes nothing to ``out``."""
    argv = {**defaults, **dict(zip(change[::2], change[1::2], strict=True))}
    args = [x for flag_value in argv.items() for x in flag_value]
    assert main([*args, "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "error" in err and word in err, err
    assert not out.exists()


@pytest.fixture
def counted(monkeypatch):
    """The number of episodes ``run_jobs`` runs, as the sweep calls it."""
    count = {"episodes": 0}
    monkeypatch.setattr(sweep_module, "run_jobs", counting_run_jobs(count))
    return count
