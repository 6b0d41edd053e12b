"""Extension beyond the paper: the one-sided contacts at the sprocket and idler ends of
each track run (off in :func:`.parameters.paper_model`). They carry belt-driven friction
like a link (:mod:`.coulomb`)."""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def run_contact_force(depth, depth_rate, rc):
    """Extension: a track-run end contact's force [N] at depth ``depth`` [m] of its
    point below the ground: ``k_r d + c_r min(d / d_r, 1) dd/dt``, never negative;
    zero when ``rc.enabled`` is False (the paper's model)."""
    if not rc.enabled or depth <= 0.0:
        return 0.0
    f = rc.stiffness * depth + rc.damping * min(depth / rc.damping_ramp, 1.0) * depth_rate
    return f if f > 0.0 else 0.0
