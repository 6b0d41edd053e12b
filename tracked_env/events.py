"""Loss of control: the one rule that decides it, for the envs, the paper reproduction
and the evaluation tools alike.

A vehicle has lost control in a control step when any of these held (kinds by
priority, highest first, when several hold in one step):

- ``"numerical"``: the integrator diverged (the kernel's status is not OK);
- ``"rollover"``: every station of one side unloaded at some substep, or the step's
  peak |roll| beyond ``rollover_roll``, or its peak |pitch| beyond ``rollover_pitch``
  (tipping over the vehicle's end);
- ``"spin_out"``: the step's peak |side slip| beyond ``spin_out_side_slip`` while the
  speed exceeds ``spin_out_min_speed`` (side slip is the angle of the velocity from
  the heading, so reversing counts too);
- ``"road_departure"``: the centre of mass beyond the road edge at the end of the step.

The peaks come from the kernel's substeps, so nothing between two control steps is
missed. Vectorised over a batch: every argument has a leading axis N.
"""

from __future__ import annotations

import numpy as np

from .config import EventConfig
from .physics import layout as L

#: Loss-of-control kinds, by priority when several happen in one step.
LOC_KINDS = ("numerical", "rollover", "spin_out", "road_departure")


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
            (its edges vary along it: :func:`tracked_env.course.departed`); then
            ``lateral_error`` and ``road_half_width`` are not used.

    Returns:
        (N,) object array: a kind from :data:`LOC_KINDS`, or None.
    """
    speed = np.hypot(states[:, L.U], states[:, L.V])
    n = states.shape[0]
    if departed is not None:
        pass
    elif road_half_width is None or lateral_error is None:
        departed = np.zeros(n, dtype=bool)
    else:
        departed = np.abs(lateral_error) > road_half_width
    flags = {
        "numerical": outputs[:, L.STATUS] != L.STATUS_OK,
        "rollover": (outputs[:, L.MIN_SIDE_LOAD] <= 0.0)
        | (outputs[:, L.PEAK_ROLL] > events.rollover_roll)
        | (outputs[:, L.PEAK_PITCH] > events.rollover_pitch),
        "spin_out": (outputs[:, L.PEAK_SIDE_SLIP] > events.spin_out_side_slip)
        & (speed > events.spin_out_min_speed),
        "road_departure": departed,
    }
    kind = np.full(n, None, dtype=object)
    for k in reversed(LOC_KINDS):  # highest priority written last
        kind[flags[k]] = k
    return kind
