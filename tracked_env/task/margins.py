"""How close each episode comes to failing: running extremes over its control steps.

- ``cone_clearance`` [m]: the footprint's least signed clearance to a gated section's
  cone lines (:func:`tracked_env.task.gates.cone_margins`; negative: a strike's depth),
  ``gate_clearance`` (N, MAX_GATES) [m] each gate's; +inf where no gate is reached yet
  (nothing to clear: a course without gates is +inf throughout);
- ``peak_lateral_error`` [m]: the largest |lateral error| at a step's end, and
  ``lateral_error_sq`` [m^2] the sum of their squares over ``steps`` steps (the RMS:
  :func:`rms_lateral_error`);
- ``peak_side_slip`` [rad]: the largest of the steps' substep peaks of |side slip| at
  steps whose end speed exceeds ``spin_out_min_speed`` (what the spin-out rule judges
  against ``spin_out_side_slip``). A step that failed numerically counts for nothing.

Every field is (N,) but ``gate_clearance``; the start of an episode is
:func:`fresh_margins`, each step :func:`step_margins` (pure, new arrays).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .. import ground as C
from ..physics import layout as L
from .gates import ConeMargins

if TYPE_CHECKING:  # annotations only
    from ..config import EventConfig


class Margins(NamedTuple):
    """The running margins of N episodes (the module docstring's fields)."""

    cone_clearance: np.ndarray  # (N,) [m] least signed clearance so far; +inf: no gate yet
    gate_clearance: np.ndarray  # (N, MAX_GATES) [m] each gate's least; +inf: not reached
    peak_lateral_error: np.ndarray  # (N,) [m] max |lateral error| over the steps
    lateral_error_sq: np.ndarray  # (N,) [m^2] sum of the steps' squared lateral errors
    steps: np.ndarray  # (N,) int control steps taken
    peak_side_slip: np.ndarray  # (N,) [rad] max substep |side slip| above the minimum speed


def fresh_margins(k: int) -> Margins:
    """The margins of k episodes before their first step."""
    return Margins(
        np.full(k, np.inf),
        np.full((k, C.MAX_GATES), np.inf),
        np.zeros(k),
        np.zeros(k),
        np.zeros(k, dtype=np.int64),
        np.zeros(k),
    )


def step_margins(
    m: Margins,
    lateral_error: np.ndarray,
    states: np.ndarray,
    outputs: np.ndarray,
    cone: ConeMargins | None,
    events: EventConfig,
) -> Margins:
    """The margins after a step ending at ``states`` (N, NX) with kernel ``outputs``
    (N, NOUT) and ``lateral_error`` (N,) [m]; ``cone``: the step's footprint against the
    cone lines (None: a course without gates)."""
    ok = outputs[:, L.STATUS] == L.STATUS_OK
    fast = np.hypot(states[:, L.U], states[:, L.V]) > events.spin_out_min_speed
    slip = np.where(ok & fast, outputs[:, L.PEAK_SIDE_SLIP], 0.0)
    e = np.where(ok, np.abs(lateral_error), np.nan)
    clearance, per_gate = m.cone_clearance, m.gate_clearance
    if cone is not None:
        clearance = np.minimum(clearance, cone.clearance)
        per_gate = np.minimum(per_gate, cone.per_gate)
    return Margins(
        clearance,
        per_gate,
        np.fmax(m.peak_lateral_error, e),
        m.lateral_error_sq + np.where(ok, e, 0.0) ** 2,
        m.steps + ok,
        np.fmax(m.peak_side_slip, slip),
    )


def rms_lateral_error(m: Margins) -> np.ndarray:
    """(N,) [m] the RMS lateral error over the steps taken (0 before the first)."""
    return np.sqrt(m.lateral_error_sq / np.maximum(m.steps, 1))
