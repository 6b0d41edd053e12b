"""Reproduce the responses of Purdy's paper, Figs 6-10, from the model.

    python -m eval.paper --out DIR

writes ``fig6.png`` ... ``fig10.png`` and ``paper.json`` into DIR and prints each
figure's key number beside the paper's, with a verdict computed from this run's
numbers. Every simulation goes through :class:`tracked_env.physics.VehicleBatch`; loss
of control is the env's rule (:func:`tracked_env.task.loss_of_control.loss_of_control`).
Modules: :mod:`.reference` (the paper's values), :mod:`.analysis` (circle fit,
oversteer onset, high-pass, log decrement; pure NumPy), :mod:`.runs` (steer steps),
:mod:`.experiments` (Figs 6, 7-9 and 10), :mod:`.verdicts` (every conclusion as a rule
on the numbers), :mod:`.plots`, :mod:`.report`, :mod:`.cli`.

Signs are ISO 8855 (x forward, y left, z up); the paper's roll is minus ours, so roll
is compared by magnitude: docs/validation.md, "Figs 6-10"."""

from .cli import main, reproduce
from .report import render_table

__all__ = ["main", "render_table", "reproduce"]
