"""Reproduce the responses of Purdy's paper, Figs 6-10, from the model.

    python -m eval.paper --out DIR

writes ``fig6.png`` ... ``fig10.png`` and ``paper.json`` into DIR and prints each
figure's key number beside the paper's, with a verdict computed from this run's
numbers. Every simulation goes through :class:`tracked_env.physics.VehicleBatch`;
loss of control is judged by the env's rule
(:func:`tracked_env.task.loss_of_control.loss_of_control`).

- :mod:`.reference`: the paper's values in one table (value, unit, its words, figure);
- :mod:`.analysis`: the measurements (circle fit, oversteer onset, high-pass, log
  decrement), pure NumPy;
- :mod:`.runs`: steer steps through ``VehicleBatch``, judged step by step for loss
  of control;
- :mod:`.experiments`: the runs of Figs 6, 7-9 and 10 and their measurements;
- :mod:`.verdicts`: every conclusion, as a rule on the numbers;
- :mod:`.plots`, :mod:`.report`, :mod:`.cli`: the figures, the table, the command line.

Sign convention: the model uses ISO 8855 (x forward, y left, z up). In a left turn
(positive yaw rate) the side slip is negative, the roll positive (right side lowered:
the hull rolls out of the turn) and a positive pitch lowers the nose. The paper's
Figs 8 and 9 show negative side slip *and* negative roll: side slip maps one to one,
roll maps to minus ours, so roll is compared by magnitude. Plots show our signed values.
"""

from .cli import main, reproduce
from .report import render_table

__all__ = ["main", "render_table", "reproduce"]
