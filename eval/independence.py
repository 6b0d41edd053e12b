"""Are a condition's episodes independent draws? A Wilson interval over n episodes assumes
n independent trials; episodes that are one run n times (no start spread, no scatter,
a driver that converges to one path) make it claim n times the evidence there is.

:func:`near_identical` says why one condition's outcomes look like one run repeated
(computed from the outcomes alone), :func:`warning` the line ``eval.loc`` and
``eval.envelope`` print when any condition's do. The rule: n >= 2 episodes, and either
all end at the same time and progress (to :data:`SAME_TOL`), or the spread of their peak
side slip is below :data:`SLIP_SPREAD_TOL`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from agents import EpisodeOutcome

#: [s] and [m] episodes whose end time and progress agree within this end alike: time is
#: counted in whole control steps, so only runs that are one and the same agree this well
SAME_TOL = 1e-9
#: [rad] a spread (max - min) of peak side slip below this is none. Assumed: 1e-6 rad,
#: a thousandth of the 1e-3..1e-2 rad the lane change's start spread alone gives
SLIP_SPREAD_TOL = 1e-6


def near_identical(outcomes: Sequence[EpisodeOutcome]) -> str | None:
    """Why ``outcomes`` (one condition's) look like one episode repeated, or None."""
    n = len(outcomes)
    if n < 2:
        return None
    time = np.array([o.time_s for o in outcomes], dtype=np.float64)
    progress = np.array([o.progress_m for o in outcomes], dtype=np.float64)
    slip = np.array([o.peak_side_slip for o in outcomes], dtype=np.float64)
    if np.ptp(time) <= SAME_TOL and np.ptp(progress) <= SAME_TOL:
        return f"all {n} episodes end at {time[0]:g} s and {progress[0]:.6g} m"
    if np.ptp(slip) < SLIP_SPREAD_TOL:
        return f"the {n} episodes' peak side slip spans {np.ptp(slip):.2g} rad"
    return None


def warning(groups: Mapping[str, Sequence[EpisodeOutcome]], shown: int = 3) -> str | None:
    """The warning over ``groups`` (label -> one condition's outcomes), naming up to
    ``shown`` of the near-identical ones; None when no group is."""
    found = [(label, why) for label, os in groups.items() if (why := near_identical(os))]
    if not found:
        return None
    named = "; ".join(f"{label}: {why}" for label, why in found[:shown])
    more = f"; and {len(found) - shown} more" if len(found) > shown else ""
    return (
        f"warning: the intervals assume independent draws, but the episodes of "
        f"{len(found)} of {len(groups)} conditions are near-identical ({named}{more}); "
        f"give the env run-to-run scatter (initial_offset, entry_speed_scatter, "
        f"friction_scatter) or the driver noise (path:noise=...)"
    )
