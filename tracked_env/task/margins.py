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

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numba import njit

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
    n = m.steps.shape[0]
    e = np.empty
    out = Margins(e(n), e(m.gate_clearance.shape), e(n), e(n), e(n, dtype=np.int64), e(n))
    gated = cone is not None
    cone_clear = cone.clearance if gated else m.cone_clearance
    cone_gates = cone.per_gate if gated else m.gate_clearance
    margins_kernel(
        *m, lateral_error, states, outputs, gated, cone_clear, cone_gates,
        events.spin_out_min_speed, *out,
    )  # fmt: skip
    return out


@njit(cache=True)
def _nan_min(a, b):
    """``np.minimum``: NaN if either is."""
    if a != a or b != b:
        return math.nan
    return a if a <= b else b


@njit(cache=True)
def _fmax(a, b):
    """``np.fmax``: the other where one is NaN."""
    if b != b:
        return a
    if a != a:
        return b
    return a if a >= b else b


@njit(cache=True)
def margins_kernel(
    clearance, per_gate, peak_e, e_sq, steps, peak_slip,
    lateral_error, states, outputs, gated, cone_clear, cone_gates, min_speed,
    clearance_out, per_gate_out, peak_e_out, e_sq_out, steps_out, peak_slip_out,
):  # fmt: skip
    """:func:`step_margins`' arithmetic, vehicle by vehicle, into the ``*_out`` arrays."""
    for b in range(clearance.shape[0]):
        ok = outputs[b, L.STATUS] == L.STATUS_OK
        fast = np.hypot(states[b, L.U], states[b, L.V]) > min_speed
        slip = outputs[b, L.PEAK_SIDE_SLIP] if ok and fast else 0.0
        e = abs(lateral_error[b]) if ok else math.nan
        if gated:
            clearance_out[b] = _nan_min(clearance[b], cone_clear[b])
            for g in range(per_gate.shape[1]):
                per_gate_out[b, g] = _nan_min(per_gate[b, g], cone_gates[b, g])
        else:
            clearance_out[b] = clearance[b]
            per_gate_out[b, :] = per_gate[b, :]
        peak_e_out[b] = _fmax(peak_e[b], e)
        e_sq_out[b] = e_sq[b] + (e if ok else 0.0) ** 2
        steps_out[b] = steps[b] + ok
        peak_slip_out[b] = _fmax(peak_slip[b], slip)


def rms_lateral_error(m: Margins) -> np.ndarray:
    """(N,) [m] the RMS lateral error over the steps taken (0 before the first)."""
    return np.sqrt(m.lateral_error_sq / np.maximum(m.steps, 1))
