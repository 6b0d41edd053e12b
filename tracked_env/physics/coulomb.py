"""Coulomb friction at a sliding point, eqs. (3)-(4), regularised at zero slip, and its
Jacobian with respect to the sliding velocity (for the ROS2 matrix, :mod:`.ros2`)."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def coulomb_friction(us, vs, mu_normal, eps2):
    """Eqs. (3)-(4), regularised: the friction (F_x, F_y) [N] on a point sliding at
    (us, vs) [m/s] under ``mu_normal`` = mu F_z [N], opposing the total sliding
    velocity, ``-mu F_z s / rho`` with ``rho = sqrt(|s|^2 + eps^2)``; also returns
    ``g = mu F_z / rho`` and ``rho`` for :func:`coulomb_jacobian`."""
    rho = math.sqrt(us * us + vs * vs + eps2)
    g = mu_normal / rho
    return -g * us, -g * vs, g, rho


@njit(cache=True)
def coulomb_jacobian(us, vs, g, rho):
    """dF/ds of :func:`coulomb_friction`: ``-(mu F_z / rho)(I - s s^T / rho^2)``, as
    its entries (D_xx, D_xy, D_yy)."""
    inv2 = 1.0 / (rho * rho)
    return -g * (1.0 - us * us * inv2), g * us * vs * inv2, -g * (1.0 - vs * vs * inv2)
