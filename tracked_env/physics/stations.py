"""The wheel stations' vertical forces: the spring-damper of eq. (1) and the bump stop
(an extension, off in :func:`.parameters.paper_model`)."""

from __future__ import annotations

from numba import njit


@njit(cache=True)
def station_force(comp, comp_rate, stiffness, damping):
    """Eq. (1): one wheel station's force [N] at compression ``comp`` [m] and its rate
    [m/s]: ``k z + c dz/dt`` in contact, never negative (the track never pulls)."""
    if comp <= 0.0:
        return 0.0
    f = stiffness * comp + damping * comp_rate
    return f if f > 0.0 else 0.0


@njit(cache=True)
def bump_stop_force(comp, comp_rate, bs):
    """Extension: a station's progressive bump-stop force [N] at station compression
    ``comp`` [m]: ``k_b d^2 + c_b min(d / d_r, 1) dz/dt`` for ``d = comp - z_b > 0``,
    never negative; zero when ``bs.enabled`` is False (the paper's model)."""
    d = comp - bs.clearance
    if not bs.enabled or d <= 0.0:
        return 0.0
    f = bs.stiffness * d * d + bs.damping * min(d / bs.damping_ramp, 1.0) * comp_rate
    return f if f > 0.0 else 0.0
