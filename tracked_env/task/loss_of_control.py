"""Loss of control: the one rule that decides it, for the envs, the paper reproduction
and the evaluation tools alike.

A vehicle has lost control in a control step when any of these held (kinds by
priority, highest first, when several hold in one step):

- ``"numerical"``: the integrator diverged (the kernel's status is not OK);
- ``"rollover"``: every station of one side unloaded at some substep, or the step's
  peak |roll| beyond ``rollover_roll``, or its peak |pitch| beyond ``rollover_pitch``;
- ``"spin_out"``: the step's peak |side slip| beyond ``spin_out_side_slip`` while the
  speed exceeds ``spin_out_min_speed`` (reversing counts too);
- ``"road_departure"``: the centre of mass beyond the road edge at the end of the step.

The peaks come from the kernel's substeps, so nothing between two control steps is
missed. Vectorised over a batch: every argument has a leading axis N."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numba import njit

from ..physics import layout as L

if TYPE_CHECKING:  # annotations only: kernels never see the config
    from ..config import EventConfig

#: Loss-of-control kinds, by priority when several happen in one step.
LOC_KINDS = ("numerical", "rollover", "spin_out", "road_departure")
#: Code -> kind: 0 in control (None), ``1 + i`` kind ``LOC_KINDS[i]`` (the kernel's ints).
KIND_OF_CODE = np.array([None, *LOC_KINDS], dtype=object)
NUMERICAL, ROLLOVER, SPIN_OUT, ROAD_DEPARTURE = (
    1 + LOC_KINDS.index(k) for k in ("numerical", "rollover", "spin_out", "road_departure")
)
#: What :func:`loss_codes` reads: the outputs' status, least side load, peak roll, pitch
#: and side slip, the states' u and v, and the status code of a good step. Passed as an
#: argument, not read as globals: numba's cache would keep the values of another file.
LOSS_COLUMNS = np.array(
    [L.STATUS, L.MIN_SIDE_LOAD, L.PEAK_ROLL, L.PEAK_PITCH, L.PEAK_SIDE_SLIP, L.U, L.V, L.STATUS_OK]
)


def loss_of_control(
    states: np.ndarray,
    outputs: np.ndarray,
    lateral_error: np.ndarray | None,
    events: EventConfig,
    road_half_width: float | None,
    departed: np.ndarray | None = None,
) -> np.ndarray:
    """Loss-of-control kind of each vehicle after a control step.

    Args:
        states: (N, L.NX) vehicle states at the end of the step (SI, rad).
        outputs: (N, L.NOUT) the step's kernel outputs (peaks, status).
        lateral_error: (N,) [m] distance of the centre of mass from the centreline,
            or None when there is no road.
        events: the thresholds.
        road_half_width: [m] half the road width, or None on open ground (no road
            departure).
        departed: (N,) bool, the road departures when the course judges them itself
            (its edges vary along it: :func:`tracked_env.ground.departed`); then
            ``lateral_error`` and ``road_half_width`` are not used.

    Returns:
        (N,) object array: a kind from :data:`LOC_KINDS`, or None.
    """
    n = states.shape[0]
    if departed is None:
        if road_half_width is None or lateral_error is None:
            departed = np.zeros(n, dtype=bool)
        else:
            departed = np.abs(lateral_error) > road_half_width
    codes = np.empty(n, dtype=np.int64)
    loss_codes(
        states, outputs, np.asarray(departed, dtype=bool), LOSS_COLUMNS, events.rollover_roll,
        events.rollover_pitch, events.spin_out_side_slip, events.spin_out_min_speed, codes,
    )  # fmt: skip
    return KIND_OF_CODE[codes]


@njit(cache=True)
def loss_codes(
    states, outputs, departed, columns, max_roll, max_pitch, max_side_slip, min_speed, out
):  # fmt: skip
    """The loss-of-control kind of each vehicle b as a code into :data:`KIND_OF_CODE`
    (0: in control); the rules of :func:`loss_of_control`, the highest-priority kind
    that holds. ``columns``: :data:`LOSS_COLUMNS`; ``max_roll``, ``max_pitch``,
    ``max_side_slip`` [rad] and ``min_speed`` [m/s]: the
    :class:`~tracked_env.config.EventConfig` thresholds."""
    status, side_load, roll, pitch, slip, u, v, ok = columns
    for b in range(states.shape[0]):
        o = outputs[b]
        if o[status] != ok:
            out[b] = NUMERICAL
        elif o[side_load] <= 0.0 or o[roll] > max_roll or o[pitch] > max_pitch:
            out[b] = ROLLOVER
        elif o[slip] > max_side_slip and np.hypot(states[b, u], states[b, v]) > min_speed:
            out[b] = SPIN_OUT
        elif departed[b]:
            out[b] = ROAD_DEPARTURE
        else:
            out[b] = 0
