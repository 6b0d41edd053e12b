"""A slow, obvious NumPy twin of the CVR(T) equations of motion, for tests only.

Written from the paper's equations (1)-(6) as ``../shared/DESIGN.md`` section 2 writes
them out, the state layout of :mod:`tracked_env.physics.layout` and the contracts in
the docstrings of :func:`tracked_env.physics.kernel.rhs` and ``geometry``; not from the
kernel's arithmetic. Where the kernel expands products by hand, this file uses
rotation matrices, ``np.cross`` and ``np.linalg.solve``, so a transcription slip in
either would show up as a disagreement.

The model it implements:

- ten stations, five a side at ``y = +-B/2`` (left first), at the centres of five equal
  segments of the ground length, front first; each station's unloaded contact point is
  hull-fixed at ``(x_i, y_s, -d)`` with ``d = h + m g / (10 k)`` (so that at rest the
  CoM is ``h`` above the ground);
- eq. (1): the compression is the depth of that point below the ground (world z = 0),
  the force ``k z + c dz/dt`` if the point is below ground and that force is >= 0,
  else 0; it acts vertically;
- eq. (5): each station's force is shared equally by its ``n_s`` links, which sit at
  the centres of ``5 n_s`` equal pieces of the ground length, hull-fixed at
  ``(x_l, y_s, -d)`` and projected vertically onto the ground;
- eqs. (2)-(4): a link slides with the velocity of the hull point at its ground
  contact, in the heading frame (yaw only), less the belt speed along the heading;
  friction ``-mu F_zl s / sqrt(|s|^2 + eps^2)`` (regularised Coulomb);
- eq. (6): forces and moments about the CoM summed in world axes, then Newton-Euler in
  body axes, ZYX Euler angles, gravity; belts follow their commands with a first-order
  lag.
"""

from __future__ import annotations

import numpy as np

from tracked_env.physics import layout as L
from tracked_env.physics.parameters import VehicleParams

N_SIDE = 5  # stations a side, [P] Table 2 (ten stations)


def rotation(phi: float, theta: float, psi: float) -> np.ndarray:
    """Body-to-world rotation (3, 3) for ZYX Euler angles [rad]: Rz(psi) Ry(theta) Rx(phi)."""
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    return rz @ ry @ rx


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """E (3, 3) with body rates (p, q, r) = E (dphi, dtheta, dpsi) for ZYX angles.

    Body rates are the sum of each Euler rate's axis seen in body axes:
    dphi about body x; dtheta about Rx(phi)^T y; dpsi about (Ry(theta) Rx(phi))^T z.
    """
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    ez = np.array([0.0, 0.0, 1.0])
    cols = [np.array([1.0, 0.0, 0.0]), rx.T @ np.array([0.0, 1.0, 0.0]), (ry @ rx).T @ ez]
    return np.column_stack(cols)


def station_layout(params: VehicleParams):
    """Station x (5,) [m] front first, damping (2, 5) [N s/m], link x (5 n_s,) [m],
    link -> station index (5 n_s,), unloaded depth d [m]."""
    hull, susp, track, _ = params
    length = susp.ground_length
    i = np.arange(N_SIDE)
    xs = length / 2 - (i + 0.5) * length / N_SIDE
    c_side = np.where((i == 0) | (i == N_SIDE - 1), susp.damping_end, susp.damping_mid)
    n_links = N_SIDE * track.links_per_station
    k = np.arange(n_links)
    xl = length / 2 - (k + 0.5) * length / n_links
    owner = k // track.links_per_station
    depth = hull.cg_height + hull.mass * hull.gravity / (2 * N_SIDE * susp.stiffness)
    return xs, np.vstack([c_side, c_side]), xl, owner, depth


def twin_derivative(
    state: np.ndarray, command: np.ndarray, params: VehicleParams, mu_links: np.ndarray
) -> dict:
    """Derivative of ``state`` (NX,) under belt ``command`` (2,) [m/s].

    ``mu_links`` (2, 5 n_s): friction under each link, left track first.
    Returns a dict: ``dstate`` (NX,), ``station_forces`` (10,) [N] (left front..rear,
    then right), ``compressions`` (10,) [m], ``horizontal_force`` (2,) [N] (heading
    forward, left), ``side_slip`` [rad].
    """
    hull, susp, track, _ = params
    m, g = hull.mass, hull.gravity
    inertia = np.diag([hull.inertia_roll, hull.inertia_pitch, hull.inertia_yaw])
    xs, damping, xl, owner, depth = station_layout(params)

    rot = rotation(state[L.PHI], state[L.THETA], state[L.PSI])
    v_body = state[L.U : L.W + 1]
    w_body = state[L.P : L.R + 1]
    v_world = rot @ v_body
    w_world = rot @ w_body
    z_com = state[L.Z]
    psi = state[L.PSI]
    e_fwd = np.array([np.cos(psi), np.sin(psi), 0.0])  # heading frame, yaw only
    e_left = np.array([-np.sin(psi), np.cos(psi), 0.0])

    force = np.array([0.0, 0.0, -m * g])  # world axes, about the CoM
    moment = np.zeros(3)
    station_forces = np.zeros((2, N_SIDE))
    compressions = np.zeros((2, N_SIDE))
    horizontal = np.zeros(2)
    for side, y_side in enumerate((susp.track_width / 2, -susp.track_width / 2)):
        for i in range(N_SIDE):
            arm = rot @ np.array([xs[i], y_side, -depth])  # unloaded point, from the CoM
            point_velocity = v_world + np.cross(w_world, arm)
            compression = -(z_com + arm[2])  # its depth below the ground, eq. (1)
            compression_rate = -point_velocity[2]
            compressions[side, i] = compression
            f = 0.0
            if compression > 0:
                f = max(susp.stiffness * compression + damping[side, i] * compression_rate, 0.0)
            station_forces[side, i] = f
            f_vec = np.array([0.0, 0.0, f])
            force += f_vec
            moment += np.cross(arm, f_vec)
        belt = state[L.BELT_L + side]
        for k in range(xl.size):
            above = rot @ np.array([xl[k], y_side, -depth])
            contact = np.array([above[0], above[1], -z_com])  # on the ground, eq. (6)
            hull_velocity = v_world + np.cross(w_world, contact)
            u_s = hull_velocity @ e_fwd - belt  # eq. (2)
            v_s = hull_velocity @ e_left
            normal = station_forces[side, owner[k]] / track.links_per_station  # eq. (5)
            speed = np.sqrt(u_s**2 + v_s**2 + track.friction_eps**2)  # eq. (3), regularised
            f_fwd = -mu_links[side, k] * normal * u_s / speed  # eq. (4)
            f_left = -mu_links[side, k] * normal * v_s / speed
            f_vec = f_fwd * e_fwd + f_left * e_left
            force += f_vec
            moment += np.cross(contact, f_vec)
            horizontal += (f_fwd, f_left)

    # Newton-Euler in body axes: m (dv/dt + w x v) = F_b, I dw/dt + w x I w = M_b
    mass_matrix = np.zeros((6, 6))
    mass_matrix[:3, :3] = m * np.eye(3)
    mass_matrix[3:, 3:] = inertia
    rhs = np.concatenate(
        [
            rot.T @ force - m * np.cross(w_body, v_body),
            rot.T @ moment - np.cross(w_body, inertia @ w_body),
        ]
    )
    accel = np.linalg.solve(mass_matrix, rhs)

    dstate = np.zeros(L.NX)
    dstate[L.POSITION] = v_world
    dstate[L.ANGLES] = np.linalg.solve(euler_rate_matrix(state[L.PHI], state[L.THETA]), w_body)
    dstate[L.VELOCITY] = accel
    dstate[L.BELTS] = (np.asarray(command) - state[L.BELTS]) / track.transmission_lag
    side_slip = np.arctan2(v_world @ e_left, v_world @ e_fwd)
    return {
        "dstate": dstate,
        "station_forces": station_forces.ravel(),
        "compressions": compressions.ravel(),
        "horizontal_force": horizontal,
        "side_slip": side_slip,
    }


# ---------------------------------------------------------------- random test states

N_STATES = 300


def random_state(rng: np.random.Generator, params: VehicleParams) -> np.ndarray:
    """A state far from rest: the CoM between 0.15 m low and 0.15 m high (static
    sinkage is 0.11 m, so some draws lift stations clear), attitudes to 0.3 rad,
    speeds to 12 m/s, rates to 2 rad/s, belts to 12 m/s."""
    s = np.zeros(L.NX)
    s[L.X], s[L.Y] = rng.uniform(-50, 50, 2)
    s[L.Z] = params.hull.cg_height + rng.uniform(-0.15, 0.15)
    s[L.PHI], s[L.THETA] = rng.uniform(-0.3, 0.3, 2)
    s[L.PSI] = rng.uniform(-np.pi, np.pi)
    s[L.U] = rng.uniform(-12, 12)
    s[L.V], s[L.W] = rng.uniform(-3, 3, 2)
    s[L.P : L.R + 1] = rng.uniform(-2, 2, 3)
    s[L.BELTS] = rng.uniform(-12, 12, 2)
    return s


def draws(params: VehicleParams, seed: int):
    """(state, command, mu_links) triples; mu per link uniform in [0, 1.2]."""
    rng = np.random.default_rng(seed)
    n_links = 5 * params.track.links_per_station
    for _ in range(N_STATES):
        yield random_state(rng, params), rng.uniform(-12, 12, 2), rng.uniform(0, 1.2, (2, n_links))
