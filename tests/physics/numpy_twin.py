"""A slow, obvious NumPy twin of the CVR(T) equations of motion, for tests only.

Written from the paper's equations (1)-(6) as docs/physics.md ("The model") writes
them out, the state layout of :mod:`tracked_env.physics.layout` and the contracts in
the docstrings of :func:`tracked_env.physics.rhs.rhs` and ``geometry``; not from the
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

And the extensions beyond the paper (``tracked_env.physics.parameters``, docstrings of
``RunContactParams``, ``BumpStopParams``, ``DriveParams``), each skipped when its group
is not ``enabled``:

- bump stops: beyond the station compression ``z_b``, ``k_b d^2 + c_b min(d/d_r, 1)
  dz/dt`` (never negative) is added to the station's force;
- run contacts: per track, a front point ``front_offset`` ahead of the front station
  and a rear point ``rear_offset`` behind the rear one, hull-fixed at their clearance
  above the ground at rest; below the ground they push up with ``k_r d + c_r min(d/d_r,
  1) dd/dt`` (never negative), vertically at the point, and carry friction like a link
  (at the ground below the point, sliding at the hull's velocity there less the belt),
  with the friction ``mu_links[side, n_links + (0 front, 1 rear)]``;
- drive limits: the mean command is clipped to +-V_max; the mean of the two lag rates
  is clipped to the brake capacity when it slows the mean belt speed, else to
  ``min(a_t, eta P / (m |V_mean|))``; the difference of the rates is the lag's.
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
    hull, susp, track, *_ = params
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


def ramped_force(depth, rate, spring_force, damping, ramp):
    """A one-sided contact's force: spring plus ramped damping, never negative."""
    if depth <= 0:
        return 0.0
    return max(spring_force + damping * min(depth / ramp, 1.0) * rate, 0.0)


def belt_rates(state: np.ndarray, command: np.ndarray, params: VehicleParams) -> np.ndarray:
    """(2,) belt accelerations [m/s^2]: the lag, then (if enabled) the drive limits."""
    hull, _, track, _, _, _, drive = params
    belts = state[L.BELTS]
    command = np.asarray(command, dtype=float)
    if not drive.enabled:
        return (command - belts) / track.transmission_lag
    mean_cmd = command.mean()
    command = command - (mean_cmd - np.clip(mean_cmd, -drive.max_speed, drive.max_speed))
    rates = (command - belts) / track.transmission_lag
    v_mean, a_mean = belts.mean(), rates.mean()
    if a_mean * v_mean < 0:  # slowing the mean belt speed: the brakes
        limit = drive.brake_accel
    elif v_mean == 0:
        limit = drive.traction_accel
    else:
        limit = min(
            drive.traction_accel, drive.efficiency * drive.engine_power / (hull.mass * abs(v_mean))
        )
    return rates + (np.clip(a_mean, -limit, limit) - a_mean)


def twin_derivative(
    state: np.ndarray, command: np.ndarray, params: VehicleParams, mu_links: np.ndarray
) -> dict:
    """Derivative of ``state`` (NX,) under belt ``command`` (2,) [m/s].

    ``mu_links`` (2, 5 n_s): friction under each link, left track first.
    Returns a dict: ``dstate`` (NX,), ``station_forces`` (10,) [N] (left front..rear,
    then right), ``compressions`` (10,) [m], ``horizontal_force`` (2,) [N] (heading
    forward, left), ``side_slip`` [rad].
    """
    hull, susp, track, _, run, bump, _ = params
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
    bump_forces = np.zeros((2, N_SIDE))
    run_forces = np.zeros((2, 2))
    run_depths = np.zeros((2, 2))
    run_points = [  # (x, depth below the CoM): front then rear
        (xs[0] + run.front_offset, hull.cg_height - run.front_clearance),
        (xs[-1] - run.rear_offset, hull.cg_height - run.rear_clearance),
    ]
    n_links = xl.size

    def friction_at(arm, normal, mu, belt):
        """Force (world) and moment of eqs. (2)-(4) at the ground below hull point ``arm``."""
        contact = np.array([arm[0], arm[1], -z_com])
        hull_velocity = v_world + np.cross(w_world, contact)
        u_s = hull_velocity @ e_fwd - belt  # eq. (2)
        v_s = hull_velocity @ e_left
        speed = np.sqrt(u_s**2 + v_s**2 + track.friction_eps**2)  # eq. (3), regularised
        f_fwd = -mu * normal * u_s / speed  # eq. (4)
        f_left = -mu * normal * v_s / speed
        f_vec = f_fwd * e_fwd + f_left * e_left
        return f_vec, np.cross(contact, f_vec), np.array([f_fwd, f_left])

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
            if bump.enabled:
                d = compression - bump.clearance
                bump_forces[side, i] = ramped_force(
                    d, compression_rate, bump.stiffness * d**2, bump.damping, bump.damping_ramp
                )
                f += bump_forces[side, i]
            station_forces[side, i] = f
            f_vec = np.array([0.0, 0.0, f])
            force += f_vec
            moment += np.cross(arm, f_vec)
        belt = state[L.BELT_L + side]
        for k in range(xl.size):
            above = rot @ np.array([xl[k], y_side, -depth])  # on the ground below it, eq. (6)
            normal = station_forces[side, owner[k]] / track.links_per_station  # eq. (5)
            f_vec, m_vec, f_heading = friction_at(above, normal, mu_links[side, k], belt)
            force += f_vec
            moment += m_vec
            horizontal += f_heading
        for c, (x_run, d_run) in enumerate(run_points):
            arm = rot @ np.array([x_run, y_side, -d_run])
            run_depths[side, c] = -(z_com + arm[2])
            rate = -(v_world + np.cross(w_world, arm))[2]
            if not run.enabled:
                continue
            f = ramped_force(
                run_depths[side, c], rate, run.stiffness * run_depths[side, c],
                run.damping, run.damping_ramp,
            )  # fmt: skip
            run_forces[side, c] = f
            f_vec = np.array([0.0, 0.0, f])
            force += f_vec
            moment += np.cross(arm, f_vec)
            f_vec, m_vec, f_heading = friction_at(arm, f, mu_links[side, n_links + c], belt)
            force += f_vec
            moment += m_vec
            horizontal += f_heading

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
    dstate[L.BELTS] = belt_rates(state, command, params)
    side_slip = np.arctan2(v_world @ e_left, v_world @ e_fwd)
    return {
        "dstate": dstate,
        "station_forces": station_forces.ravel(),
        "compressions": compressions.ravel(),
        "bump_forces": bump_forces.ravel(),
        "run_forces": run_forces.ravel(),  # left front, left rear, right front, right rear
        "run_depths": run_depths.ravel(),
        "horizontal_force": horizontal,
        "side_slip": side_slip,
    }


# ---------------------------------------------------------------- random test states

N_STATES = 300


def random_state(rng: np.random.Generator, params: VehicleParams) -> np.ndarray:
    """A state far from rest: the CoM between 0.15 m low and 0.15 m high (static
    sinkage is 0.11 m, so some draws lift stations clear), attitudes to 0.3 rad,
    speeds to 12 m/s, rates to 2 rad/s, belts to 12 m/s (which, with commands to 25
    m/s, drive, brake and exceed the top speed: every drive-limit branch)."""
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
    """(state, command, mu_links) triples; commands to +-25 m/s, beyond the top speed;
    mu per link and per run contact uniform in [0, 1.2], (2, 5 n_s + 2)."""
    rng = np.random.default_rng(seed)
    n_points = 5 * params.track.links_per_station + 2
    for _ in range(N_STATES):
        yield random_state(rng, params), rng.uniform(-25, 25, 2), rng.uniform(0, 1.2, (2, n_points))
