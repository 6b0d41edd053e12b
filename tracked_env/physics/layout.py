"""Named indices into the state, command and output arrays (never a bare number).

Axes: ISO 8855. World frame x, y horizontal, z up; body frame x forward, y left, z up.
Orientation: ZYX Euler angles (yaw ``PSI``, then pitch ``THETA``, then roll ``PHI``).
Left track first everywhere.

Shapes: a state array is ``(N, NX)``, commands ``(N, NU)``, outputs ``(N, NOUT)``.
"""

# ---- state (N, NX), SI units
X = 0  # world x of the CoM [m]
Y = 1  # world y of the CoM [m]
Z = 2  # CoM height above the ground [m]
PHI = 3  # roll [rad], positive lowers the right side
THETA = 4  # pitch [rad], positive lowers the nose
PSI = 5  # yaw [rad], positive anticlockwise seen from above
U = 6  # body-x velocity [m/s]
V = 7  # body-y velocity [m/s]
W = 8  # body-z velocity [m/s]
P = 9  # body roll rate [rad/s]
Q = 10  # body pitch rate [rad/s]
R = 11  # body yaw rate [rad/s]
BELT_L = 12  # left belt speed R_s*w_s, transmission output [m/s]
BELT_R = 13  # right belt speed [m/s]
NX = 14

POSITION = slice(X, Z + 1)
ANGLES = slice(PHI, PSI + 1)
VELOCITY = slice(U, R + 1)  # the six body velocities, the implicit block
N_VELOCITY = R + 1 - U  # their count: the size of the ROS2 matrix
BELTS = slice(BELT_L, BELT_R + 1)

# ---- command (N, NU)
CMD_L = 0  # commanded left belt speed [m/s]
CMD_R = 1  # commanded right belt speed [m/s]
NU = 2

# ---- outputs (N, NOUT), written by the kernel at the end of each control step
SIDE_SLIP = 0  # beta = atan2(v_h, u_h) of the CoM velocity in the heading frame [rad]
LAT_ACCEL = 1  # horizontal track force / m, heading-left component [m/s^2]
LON_ACCEL = 2  # horizontal track force / m, heading-forward component [m/s^2]
SLIP_L = 3  # left track longitudinal slip (V_belt - u_track)/max(|V_belt|, |u_track|) [-]
SLIP_R = 4  # right track slip [-]
MU_L = 5  # mean friction coefficient under the left track's links [-]
MU_R = 6  # mean friction coefficient under the right track [-]
STATION_F0 = 7  # ten station forces [N]: left front..rear, then right front..rear
N_STATIONS = 10
PEAK_SIDE_SLIP = STATION_F0 + N_STATIONS  # max |beta| over the step's substeps [rad]
PEAK_ROLL = PEAK_SIDE_SLIP + 1  # max |roll| over the substeps [rad]
PEAK_PITCH = PEAK_ROLL + 1  # max |pitch| over the substeps [rad]
MIN_SIDE_LOAD = PEAK_PITCH + 1  # min over substeps of the lesser side's total load [N]
STATUS = MIN_SIDE_LOAD + 1  # one of the STATUS_* codes below (stored as float)
# Extensions beyond the paper (zero in the paper's manoeuvres and with paper_model()):
RUN_F0 = STATUS + 1  # four run-contact forces [N]: left front, left rear, right front, rear
N_RUN_CONTACTS = 4
RUN_FORCES = slice(RUN_F0, RUN_F0 + N_RUN_CONTACTS)
PEAK_RUN_FORCE = RUN_F0 + N_RUN_CONTACTS  # max over substeps of the largest run force [N]
PEAK_BUMP_FORCE = PEAK_RUN_FORCE + 1  # max over substeps of the largest bump-stop force [N]
NOUT = PEAK_BUMP_FORCE + 1
STATION_FORCES = slice(STATION_F0, STATION_F0 + N_STATIONS)
TRACK_SLIP = slice(SLIP_L, SLIP_R + 1)
TRACK_MU = slice(MU_L, MU_R + 1)

# ---- the kernel's work arrays (not returned): rhs's auxiliary outputs (N_AUX,)
AUX_BETA = 0  # side slip beta of the CoM velocity in the heading frame [rad]
AUX_FH_X = 1  # total horizontal track force, heading-forward component [N]
AUX_FH_Y = 2  # heading-left component [N]
AUX_UT_L = 3  # mean heading-forward velocity of the left track's links [m/s]
AUX_UT_R = 4
AUX_MU_L = 5  # mean friction coefficient under the left track
AUX_MU_R = 6
AUX_F0 = 7  # ten station forces (spring, damper and bump stop)
AUX_BUMP0 = AUX_F0 + N_STATIONS  # ten bump-stop forces, the same order
AUX_RUN0 = AUX_BUMP0 + N_STATIONS  # four run-contact forces, the order of RUN_F0
N_AUX = AUX_RUN0 + N_RUN_CONTACTS
# Index of the front (sprocket-end) and rear (idler-end) run contact of a track.
RUN_FRONT = 0
RUN_REAR = 1
# Sums for the friction Jacobian (2, N_JSUM), per side: over the links, sum x^n D_xx,
# x^n D_xy, x^n D_yy for n = 0, 1, 2 (entries 0-8, n major); then D_xx, D_xy, D_yy of
# the front and of the rear run contact (9-11, 12-14). D = dF/ds of one point, heading
# axes.
N_JSUM = 15
JSUM_RUN = 9

# ---- status codes
STATUS_OK = 0
STATUS_NONFINITE = 1  # a state became NaN or inf
STATUS_RUNAWAY = 2  # a velocity or rate beyond SolverParams guards
STATUS_PITCH_CHART = 3  # |pitch| beyond SolverParams.max_pitch (Euler singularity)
STATUS_BAD_COMMAND = 4  # a non-finite command: the vehicle was not advanced
STATUS_MESSAGES = {
    STATUS_OK: "ok",
    STATUS_NONFINITE: "state became non-finite",
    STATUS_RUNAWAY: "velocity or angular rate beyond the blow-up guard",
    STATUS_PITCH_CHART: "pitch beyond the Euler-angle chart (vehicle on end)",
    STATUS_BAD_COMMAND: "non-finite command",
}

# ---- friction-map metadata (N, NMETA)
MAP_X0 = 0  # world x of the grid's first cell edge [m]
MAP_Y0 = 1  # world y of the grid's first cell edge [m]
MAP_CELL = 2  # cell size [m]
MAP_NX = 3  # cells along x (a whole number, exact in float64)
MAP_NY = 4  # cells along y
MAP_NTX = 5  # tiles along x, ceil(nx / MAP_TILE): the tile table's row length
NMETA = 6
#: [cells] side of a map tile. A map is stored as T x T tiles: a table of tile numbers
#: over its cells' bounding box and a pool of tiles, where every tile whose cells hold
#: one value is a shared constant tile, so the memory grows with the field's
#: boundaries, not its area. Measured on the widest default corner (R 40 m, 180 deg)
#: at 0.05 m cells, patch / split / step maps: T = 8 0.42 / 0.48 / 0.32 MB, T = 16
#: 0.50 / 0.62 / 0.27 MB, T = 32 0.95 / 1.18 / 0.46 MB (the dense grid: 26.6 MB); 16
#: keeps the table 4x smaller than 8 for about the same total.
MAP_TILE = 16
# Off the grid a point takes the value of the nearest edge cell (clamped), so a
# 2-cell grid represents a split or a step over the whole plane exactly.
