"""Physics of adcs_plant, checked through fmpy on the packaged target/fmu/adcs_plant.fmu the
way an outside tool would use it (set parameters by name, step, read outputs).

Every expected value is computed here, independently of the plant's Rust code: closed-form
formulas written from MISSION.md / ICD.md and textbook mechanics, or an independent numerical
integration with scipy. Each test states its tolerance and its source of truth.

Constants (MISSION.md): mu = 3.986004418e14 m^3/s^2, R_E = 6378.137 km, field reference radius
6371.2 km, Earth rate 7.2921159e-5 rad/s, IGRF-13 g10, g11, h11 = -29404.8, -1450.9, 4652.5 nT.
"""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from conftest import Unit, principal_angle

MU = 3.986004418e14
R_EARTH = 6378.137e3
R_REF = 6371.2e3
OMEGA_EARTH = 7.2921159e-5
G10, G11, H11 = -29404.8, -1450.9, 4652.5  # nT
B0 = np.sqrt(G10**2 + G11**2 + H11**2) * 1e-9  # T
J_DIAG = np.array([62.46, 81.04, 62.45])
J_DEFAULT = np.diag(J_DIAG)
A_DEFAULT, E_DEFAULT, I_DEFAULT = 6878.0e3, 0.02, np.radians(40.0)
RW_TORQUE_MAX, RW_INERTIA = 26.5e-3, 0.04297
QUIET = dict(gravity_gradient=False, residual_dipole=False)  # disturbances off
# The seed's world (issue 16: the defaults are the real one, IGRF-14 on the IERS Earth with the
# unmodelled field): the dipole tests below are the seed's formulas on the seed's Earth.
SEED_WORLD = dict(earth_orientation=0, field_unmodelled_sigma=0.0)
FMI2_ERROR = 3


# ----------------------------------------------------------------------------- helpers


class Reader:
    """Reads several (array) outputs with one fmi2GetReal per instant."""

    def __init__(self, u, *bases):
        self.u = u
        self.slices = {}
        vrs = []
        for b in bases:
            names = u.names(b)
            self.slices[b] = slice(len(vrs), len(vrs) + len(names))
            vrs += [u.vr[n] for n in names]
        self.vrs = vrs

    def read(self):
        return np.array(self.u.slave.getReal(self.vrs))

    def run(self, h, n):
        """Rows at t = 0, h, ..., n h (row 0 is the current instant)."""
        out = np.empty((n + 1, len(self.vrs)))
        out[0] = self.read()
        slave, vrs, t = self.u.slave, self.vrs, self.u.time
        for k in range(n):
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            out[k + 1] = slave.getReal(vrs)
        self.u.time = t
        return out

    def col(self, rows, base):
        v = rows[..., self.slices[base]]
        if v.shape[-1] == 9:
            return v.reshape(v.shape[:-1] + (3, 3))
        if v.shape[-1] == 1:
            return v[..., 0]
        return v


@pytest.fixture
def plant():
    u = Unit("adcs_plant")
    yield u
    u.free()


def reinit(u, **params):
    """Back to a fresh instance (fmi2Reset: defaults again), then initialise with `params`."""
    u.slave.reset()
    return u.init(**params)


def unit(v):
    return v / np.linalg.norm(v)


def dipole_field(r_n, t, model):
    """MISSION.md: B = (R_ref/|r|)^3 [3 (m.r^) r^ - m] B0, m = (g11, h11, g10)/B0 Earth-fixed,
    the Earth-fixed frame rotating about Z_N at the Earth rate, aligned with N at t = 0
    (model 1); m = -Z_N, not rotating (model 0), with the same B0."""
    r = np.linalg.norm(r_n)
    rh = r_n / r
    if model == 0:
        m = np.array([0.0, 0.0, -1.0])
    else:
        me = np.array([G11, H11, G10]) * 1e-9 / B0
        c, s = np.cos(OMEGA_EARTH * t), np.sin(OMEGA_EARTH * t)
        m = np.array([c * me[0] - s * me[1], s * me[0] + c * me[1], me[2]])
    return (R_REF / r) ** 3 * B0 * (3.0 * np.dot(m, rh) * rh - m)


def perifocal_axes(i, raan, argp):
    """Unit vectors to perigee (P) and 90 deg ahead (Q) in N: columns of Rz(raan) Rx(i) Rz(argp)."""
    rot = Rotation.from_euler("ZXZ", [raan, i, argp]).as_matrix()
    return rot[:, 0], rot[:, 1]


def kepler_state(t, a, e, i, raan, argp, nu0):
    """Two-body position and velocity (Vallado, Alg. 2 / 10): Kepler's equation solved here by
    Newton's method to 1e-15 rad."""
    P, Q = perifocal_axes(i, raan, argp)
    n = np.sqrt(MU / a**3)
    E0 = 2.0 * np.arctan2(np.sqrt(1 - e) * np.sin(nu0 / 2), np.sqrt(1 + e) * np.cos(nu0 / 2))
    M = E0 - e * np.sin(E0) + n * np.asarray(t, dtype=float)
    E = M.copy()
    for _ in range(50):
        dE = (E - e * np.sin(E) - M) / (1 - e * np.cos(E))
        E = E - dE
        if np.max(np.abs(dE)) < 1e-15:
            break
    b = a * np.sqrt(1 - e * e)
    r = np.outer(a * (np.cos(E) - e), P) + np.outer(b * np.sin(E), Q)
    edot = n / (1 - e * np.cos(E))
    v = np.outer(-a * np.sin(E) * edot, P) + np.outer(b * np.cos(E) * edot, Q)
    return r, v


def place(r_mag, lat, lon):
    """Circular-orbit elements that put the satellite at t = 0 at r_mag (lat, lon) in N:
    with i = 90 deg and raan = lon, the argument of latitude u = argp + nu0 is the latitude."""
    return dict(orbit_a=r_mag, orbit_e=0.0, orbit_i=np.pi / 2, orbit_raan=lon, orbit_argp=0.0, orbit_nu0=lat)


def dcm_mapping(r_n, d_b, spin=0.0):
    """A proper rotation A (v_B = A v_N) with A r^_N = d^_B, turned by `spin` about d."""

    def triad(x):
        x = unit(x)
        helper = np.eye(3)[np.argmin(np.abs(x))]
        y = unit(np.cross(x, helper))
        return np.column_stack([x, y, np.cross(x, y)])

    turn = Rotation.from_rotvec(spin * unit(d_b)).as_matrix()
    return turn @ triad(d_b) @ triad(r_n).T


def expect_refused(plant, fragments, **params):
    """The parameters are refused with fmi2Error (at fmi2SetXxx or at
    fmi2ExitInitializationMode) and one logged error names every fragment."""
    with pytest.raises(FMICallException) as exc:
        plant.init(**params)
    assert exc.value.status == FMI2_ERROR, exc.value
    errors = [m for s, _, m in plant.messages if s == FMI2_ERROR]
    assert any(all(f in m for f in fragments) for m in errors), (fragments, plant.log_text())
    return errors


# ----------------------------------------------------------------------------- torque-free motion

TF_OMEGA0 = np.array([0.08, 0.08, 0.08])
TF_A0 = Rotation.from_rotvec([0.3, -1.2, 0.7]).as_matrix().T
TF_H, TF_N = 0.1, 170300  # 3 orbits, 17 030 s
TF_SAMPLE = 1703  # compare with scipy every 170.3 s


def euler_quaternion_rhs(t, y):
    """Torque-free Euler equations (principal axes) and quaternion kinematics
    q' = 1/2 q (x) (0, w), q (scalar first) rotating B into N, i.e. R(q) = A_BN^T."""
    wx, wy, wz, q0, q1, q2, q3 = y
    jx, jy, jz = J_DIAG
    return [
        (jy - jz) / jx * wy * wz,
        (jz - jx) / jy * wz * wx,
        (jx - jy) / jz * wx * wy,
        0.5 * (-q1 * wx - q2 * wy - q3 * wz),
        0.5 * (q0 * wx + q2 * wz - q3 * wy),
        0.5 * (q0 * wy + q3 * wx - q1 * wz),
        0.5 * (q0 * wz + q1 * wy - q2 * wx),
    ]


@pytest.fixture(scope="module")
def torque_free_run():
    u = Unit("adcs_plant", "torque_free")
    try:
        u.init(**QUIET, omega0_BN_B=TF_OMEGA0, A0_BN=TF_A0)
        rd = Reader(u, "A_BN", "omega_BN_B", "H_N", "E_kin")
        rows = rd.run(TF_H, TF_N)
    finally:
        u.free()
    return rd.col(rows, "A_BN"), rd.col(rows, "omega_BN_B"), rd.col(rows, "H_N"), rd.col(rows, "E_kin")


def test_torque_free_conserves_momentum_and_energy(torque_free_run):
    """Truth: with no external torque |H_N| and E_kin are constants of the motion (Euler).
    Tolerance (MISSION.md / issue 2): max relative drift over 3 orbits (17 030 s, 0.1 s steps,
    default h_max_internal) < 1e-9 for |H_N| and E_kin. The whole vector H_N, fixed in inertial
    space, is held to the same 1e-9 relative."""
    _, _, H, E = torque_free_run
    h_mag = np.linalg.norm(H, axis=1)
    drift_h = np.max(np.abs(h_mag / h_mag[0] - 1.0))
    drift_e = np.max(np.abs(E / E[0] - 1.0))
    drift_hvec = np.max(np.linalg.norm(H - H[0], axis=1)) / h_mag[0]
    assert drift_h < 1e-9, drift_h
    assert drift_e < 1e-9, drift_e
    assert drift_hvec < 1e-9, drift_hvec
    # and they are the right constants: H_B = J w, E = 1/2 w.J w at t = 0
    assert abs(h_mag[0] / np.linalg.norm(J_DIAG * TF_OMEGA0) - 1) < 1e-14
    assert abs(E[0] / (0.5 * np.dot(J_DIAG * TF_OMEGA0, TF_OMEGA0)) - 1) < 1e-14


def test_torque_free_dcm_stays_orthonormal(torque_free_run):
    """Truth: a DCM is a proper rotation. Tolerance (MISSION.md): ||A A^T - I||_F < 1e-12 and
    |det A - 1| < 1e-12 at every one of the 170 301 communication points of 3 orbits."""
    A = torque_free_run[0]
    orth = np.linalg.norm(A @ A.transpose(0, 2, 1) - np.eye(3), axis=(1, 2))
    det = np.abs(np.linalg.det(A) - 1.0)
    assert orth.max() < 1e-12, (orth.max(), orth.argmax())
    assert det.max() < 1e-12, (det.max(), det.argmax())


def test_torque_free_motion_matches_independent_integration(torque_free_run):
    """Truth: scipy solve_ivp (DOP853, rtol 1e-13, atol 1e-15) of Euler's equations with
    quaternion kinematics (not the DCM the plant integrates), compared every 170.3 s over
    3 orbits. Repeating the truth at rtol 1e-12 moves it by < 5e-11 rad, so the difference
    measures the plant.
    Tolerance: the a-priori global error of the plant's classical RK4 at h = 0.1 s: a phase
    error of (|w| h)^4/120 per radian of rotation, |w| h = 0.0139 rad per step, over
    |w| t = 2370 rad: 7.4e-7 rad; attitude (principal angle of A_fmu A_truth^T) < 2x that
    budget. Body rate ||w_fmu - w_truth|| < 2e-8 |w| = 2.8e-9 rad/s (the rate equations are
    slow here: J_x ~ J_z). A wrong sign or frame
    convention gives O(1)."""
    A, W, _, _ = torque_free_run
    q = Rotation.from_matrix(TF_A0.T).as_quat()  # scalar last
    idx = np.arange(0, TF_N + 1, TF_SAMPLE)
    sol = solve_ivp(euler_quaternion_rhs, (0.0, TF_N * TF_H), [*TF_OMEGA0, q[3], q[0], q[1], q[2]],
                    method="DOP853", rtol=1e-13, atol=1e-15, t_eval=idx * TF_H)
    assert sol.success, sol.message
    q_truth = sol.y[3:].T
    a_truth = Rotation.from_quat(q_truth[:, [1, 2, 3, 0]]).as_matrix().transpose(0, 2, 1)
    ang = np.array([principal_angle(A[k], a_truth[j]) for j, k in enumerate(idx)])
    dw = np.linalg.norm(W[idx] - sol.y[:3].T, axis=1)
    w_mag = np.linalg.norm(TF_OMEGA0)
    budget = (w_mag * TF_H) ** 4 / 120.0 * w_mag * TF_N * TF_H
    assert ang.max() < 2.0 * budget, f"attitude error {ang.max():.3e} rad at t = {idx[ang.argmax()] * TF_H} s"
    assert dw.max() < 2e-8 * w_mag, f"rate error {dw.max():.3e} rad/s at t = {idx[dw.argmax()] * TF_H} s"
    # the motion is not trivial: the rate vector really moves in the body (polhode)
    assert np.ptp(W[:, 0]) > 0.01


SPIN, PERTURB = 0.2, 1e-4  # rad/s
SPIN_H, SPIN_N = 1.0, 17030  # 1 s communication steps (internal 0.1 s), 3 orbits


def spin_run(axis):
    w0 = np.full(3, PERTURB)
    w0[axis] = SPIN
    u = Unit("adcs_plant", f"spin{axis}")
    try:
        u.init(**QUIET, omega0_BN_B=w0)
        rd = Reader(u, "omega_BN_B")
        W = rd.run(SPIN_H, SPIN_N)
    finally:
        u.free()
    h_b = W * J_DIAG
    # angle between the body axis and the (inertially fixed) angular momentum
    return np.arccos(np.clip(np.abs(h_b[:, axis]) / np.linalg.norm(h_b, axis=1), -1, 1)), w0


def test_spin_about_intermediate_axis_diverges():
    """Truth: linear stability of Euler's equations about the intermediate axis X
    (J_z = 62.45 < J_x = 62.46 < J_y = 81.04; Wertz, Spacecraft Attitude Determination and
    Control, 15.1). With w_x = w_s = 0.2 rad/s the linearised equations
    w_y' = c_y w_z, w_z' = c_z w_y, c_y = w_s (J_z - J_x)/J_y, c_z = w_s (J_x - J_y)/J_z, have
    the solution w_y = w_y0 cosh(lt) + (c_y/l) w_z0 sinh(lt), w_z = w_z0 cosh(lt) +
    (c_z/l) w_y0 sinh(lt), l = sqrt(c_y c_z) = 1.212e-3 s^-1: a growing oscillation.
    Spin 0.2 rad/s about X with 1e-4 rad/s on Y and Z, 3 orbits, 1 s steps:
    (1) while the angle between X and H is below 5 deg it equals the linear solution's
    sqrt((J_y w_y)^2 + (J_z w_z)^2)/(J_x w_s) within 1 % (the neglected terms are
    O(angle^2) = 0.8 % at 5 deg); (2) it then grows past 60 deg: the spin axis leaves X."""
    ang, w0 = spin_run(0)
    jx, jy, jz = J_DIAG
    c_y, c_z = SPIN * (jz - jx) / jy, SPIN * (jx - jy) / jz
    lam = np.sqrt(c_y * c_z)
    t = np.arange(SPIN_N + 1) * SPIN_H
    w_y = w0[1] * np.cosh(lam * t) + c_y / lam * w0[2] * np.sinh(lam * t)
    w_z = w0[2] * np.cosh(lam * t) + c_z / lam * w0[1] * np.sinh(lam * t)
    theta_lin = np.sqrt((jy * w_y) ** 2 + (jz * w_z) ** 2) / (jx * SPIN)
    n_lin = np.argmax(ang > np.radians(5.0))
    assert n_lin > 1000, n_lin  # about 1650 s of linear growth
    err = np.max(np.abs(ang[:n_lin] / theta_lin[:n_lin] - 1))
    assert err < 0.01, err
    assert ang.max() > np.radians(60), np.degrees(ang.max())


@pytest.mark.parametrize("axis", [1, 2], ids=["Y_max", "Z_min"])
def test_spin_about_max_and_min_axes_stays_bounded(axis):
    """Truth: about the max (Y) and min (Z) axes the linearised Euler equations keep
    a w_i^2 + b w_j^2 constant, a = J_i (J_i - J_k), b = J_j (J_j - J_k) (k the spin axis),
    an ellipse, so the nutation angle of H from the spin axis is bounded by
    theta_max = sqrt(c max(J_i^2/a, J_j^2/b)) / (J_k w_s) (0.031 deg for Y, 1.41 deg for Z, from
    the same 1e-4 rad/s perturbation as the X test). Tolerance: the maximum over 3 orbits is
    within 2 % of theta_max (nonlinear corrections O(theta^2) < 1e-3), and the last orbit
    reaches no more than the first orbit + 2 %: no growth."""
    ang, w0 = spin_run(axis)
    i, j = [a for a in range(3) if a != axis]
    jk = J_DIAG[axis]
    a = J_DIAG[i] * (J_DIAG[i] - jk)
    b = J_DIAG[j] * (J_DIAG[j] - jk)
    assert a * b > 0  # both same sign: a stable axis
    c = a * w0[i] ** 2 + b * w0[j] ** 2
    theta_max = np.sqrt(c * max(J_DIAG[i] ** 2 / a, J_DIAG[j] ** 2 / b)) / (jk * SPIN)
    assert abs(ang.max() / theta_max - 1) < 0.02, (np.degrees(ang.max()), np.degrees(theta_max))
    per_orbit = SPIN_N // 3
    assert ang[-per_orbit:].max() <= 1.02 * ang[:per_orbit].max()


# ----------------------------------------------------------------------------- field


@pytest.mark.parametrize("model", [0, 1], ids=["aligned", "tilted"])
def test_field_vertical_at_magnetic_poles_horizontal_at_equator(plant, model):
    """Truth: the dipole formula: on the dipole axis B = -2 B0 (R/r)^3 (r^.m^) ... i.e. B || r,
    |B| = 2 B0 (R/r)^3; on the magnetic equator (r ⟂ m) B = -B0 (R/r)^3 m, i.e. B ⟂ r,
    |B| = B0 (R/r)^3. The magnetic poles are +-Z_N for the aligned model, +-m^ = +-(g11, h11, g10)/B0
    for the tilted one (Earth-fixed = N at t = 0). The field points into the Earth at the
    north magnetic pole (near geographic north) and out of it at the south one.
    Tolerance: |b^ x r^| and |b^ . r^| < 1e-12, magnitudes 1e-12 relative (rounding)."""
    m_hat = np.array([0.0, 0.0, -1.0]) if model == 0 else np.array([G11, H11, G10]) * 1e-9 / B0
    r = 7000e3
    k = B0 * (R_REF / r) ** 3
    for sign in (+1, -1):  # direction -m (north magnetic pole, m points south) and +m
        d = -sign * m_hat
        reinit(plant, field_model=model, **SEED_WORLD, **place(r, np.arcsin(d[2]), np.arctan2(d[1], d[0])))
        b, rn = plant.get("b_N"), plant.get("r_N")
        assert np.linalg.norm(unit(rn) - d) < 1e-12
        assert np.linalg.norm(np.cross(unit(b), unit(rn))) < 1e-12, "vertical at the pole"
        assert abs(np.linalg.norm(b) / (2 * k) - 1) < 1e-12
        assert sign * np.dot(b, rn) < 0, "into the Earth at the north magnetic pole, out at the south"
    # magnetic equator: 8 directions perpendicular to m
    e1 = unit(np.cross(m_hat, [1.0, 0.0, 0.0]))
    e2 = np.cross(m_hat, e1)
    for phi in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        d = np.cos(phi) * e1 + np.sin(phi) * e2
        reinit(plant, field_model=model, **SEED_WORLD, **place(r, np.arcsin(d[2]), np.arctan2(d[1], d[0])))
        b, rn = plant.get("b_N"), plant.get("r_N")
        assert abs(np.dot(unit(b), unit(rn))) < 1e-12, "horizontal at the magnetic equator"
        assert abs(np.linalg.norm(b) / k - 1) < 1e-12
        assert np.linalg.norm(unit(b) + m_hat) < 1e-12, "along -m (northward)"


def test_field_double_frequency_along_polar_orbit(plant):
    """Truth: aligned dipole on a circular polar orbit (i = 90 deg, u = n t):
    r^ = (cos u, 0, sin u), so B_radial = -2 k sin u and B_along-track = k cos u (single
    frequency, in quadrature, amplitude ratio 2), while |B| = k sqrt(1 + 3 sin^2 u) and the
    inertial components k(-1.5 sin 2u, 0, -0.5 + 1.5 cos 2u) run at twice the orbital frequency.
    Checks over one orbit sampled 360 times: B_r, B_t equal the formulas (1e-12 relative to k);
    the FFT of |b| has no odd harmonics (< 1e-12 of the mean) and its largest AC line is the
    2nd; the FFT of b_N[1] and b_N[3] has everything outside lines 0 and 2 below 1e-12 of the
    total; |b| has exactly 2 maxima per orbit, at the poles (u = 90, 270 deg)."""
    a = 7000e3
    reinit(plant, field_model=0, orbit_a=a, orbit_e=0.0, orbit_i=np.pi / 2, orbit_raan=0.0,
           orbit_argp=0.0, orbit_nu0=0.0, **QUIET, **SEED_WORLD)
    n_mean = np.sqrt(MU / a**3)
    period = 2 * np.pi / n_mean
    N = 360
    rd = Reader(plant, "b_N", "r_N", "v_N")
    rows = rd.run(period / N, N - 1)
    b, r, v = rd.col(rows, "b_N"), rd.col(rows, "r_N"), rd.col(rows, "v_N")
    k = B0 * (R_REF / a) ** 3
    u = n_mean * np.arange(N) * period / N
    b_r = np.sum(b * r, axis=1) / np.linalg.norm(r, axis=1)
    b_t = np.sum(b * v, axis=1) / np.linalg.norm(v, axis=1)
    assert np.max(np.abs(b_r - (-2 * k * np.sin(u)))) < 1e-12 * k
    assert np.max(np.abs(b_t - k * np.cos(u))) < 1e-12 * k
    bm = np.linalg.norm(b, axis=1)
    spec = np.abs(np.fft.rfft(bm)) / N
    assert np.max(spec[1::2]) < 1e-12 * spec[0], "no odd harmonics: |b| has period T/2"
    assert np.argmax(spec[1:]) + 1 == 2, spec[:5]
    for comp in (0, 2):
        s = np.abs(np.fft.rfft(b[:, comp])) ** 2
        rest = s.sum() - s[0] - s[2]
        assert rest < 1e-12 * s.sum(), (comp, rest / s.sum())
        assert s[2] > 0.1 * s.sum()
    peaks = [j for j in range(N) if bm[j] > bm[j - 1] and bm[j] > bm[(j + 1) % N]]
    assert len(peaks) == 2, peaks
    assert sorted(np.round(np.degrees(u[peaks]))) == [90.0, 270.0]


@pytest.mark.parametrize("model", [0, 1], ids=["aligned", "tilted"])
def test_field_equals_analytic_dipole_at_random_positions(plant, model):
    """Truth: MISSION.md's dipole formula written in this file (dipole_field), at 200 random
    positions placed with circular-orbit elements (random a in [6400, 45000] km, i in [0, 180]
    deg, raan, and u = argp + nu0 split at random), read at t = 0 (Earth-fixed = N). The position
    is checked against r = a (cos raan cos u - sin raan sin u cos i, sin raan cos u +
    cos raan sin u cos i, sin u sin i) to 1e-12 relative.
    Tolerance: |b_N - B(r)| < 1e-12 |B(r)| (rounding)."""
    rng = np.random.default_rng(20260 + model)
    worst = 0.0
    for _ in range(200):
        a = 10 ** rng.uniform(np.log10(6400e3), np.log10(45000e3))
        i, raan, uu = rng.uniform(0, np.pi), rng.uniform(0, 2 * np.pi), rng.uniform(-np.pi, np.pi)
        argp = rng.uniform(0, 1) * uu
        reinit(plant, field_model=model, orbit_a=a, orbit_e=0.0, orbit_i=i, orbit_raan=raan,
               orbit_argp=argp, orbit_nu0=uu - argp, **SEED_WORLD)
        cO, sO, cu, su, ci = np.cos(raan), np.sin(raan), np.cos(uu), np.sin(uu), np.cos(i)
        r_want = a * np.array([cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * np.sin(i)])
        rn = plant.get("r_N")
        assert np.linalg.norm(rn - r_want) < 1e-12 * a
        want = dipole_field(rn, 0.0, model)
        worst = max(worst, np.linalg.norm(plant.get("b_N") - want) / np.linalg.norm(want))
    assert worst < 1e-12, worst


def test_tilted_field_rotates_with_the_earth(plant):
    """Truth: dipole_field at t = 6000 s with m^ turned about Z_N by 7.2921159e-5 rad/s * t
    (0.4375 rad), at the position the FMU reports (its orbit is checked in the orbit tests).
    10 random starting positions. Tolerance 1e-12 relative. The check discriminates: the
    unrotated axis would be off by > 1e-2 relative."""
    rng = np.random.default_rng(7)
    t_end = 6000.0
    for _ in range(10):
        lat, lon = np.arcsin(rng.uniform(-1, 1)), rng.uniform(0, 2 * np.pi)
        reinit(plant, field_model=1, **SEED_WORLD, **place(rng.uniform(6600e3, 8000e3), lat, lon))
        for _ in range(6):
            plant.step(t_end / 6)
        assert abs(plant.time - t_end) < 1e-9
        rn, b = plant.get("r_N"), plant.get("b_N")
        want = dipole_field(rn, t_end, 1)
        assert np.linalg.norm(b - want) < 1e-12 * np.linalg.norm(want)
        assert np.linalg.norm(b - dipole_field(rn, 0.0, 1)) > 1e-2 * np.linalg.norm(want)
        # b_B is the same field in body axes
        np.testing.assert_allclose(plant.get("b_B"), plant.get("A_BN") @ b, rtol=0, atol=1e-13 * np.linalg.norm(b))


# ----------------------------------------------------------------------------- torques


def test_magnetic_torque_is_zero_for_dipole_parallel_to_field(plant):
    """Truth: tau = m x b vanishes for m || b (MISSION.md). m_cmd is made parallel to b_B of the
    instant at which tau_mtq_B is reported (end of the step) by a fixed-point iteration over
    fmi2GetFMUstate/SetFMUstate (b_B at the end depends on m only through the tiny torque it
    causes, so it converges in a few passes). Parallel and antiparallel, |m| = 20 and 7 A m^2.
    Tolerance: |tau| < 1e-12 |m||b| (rounding), and m_applied x b_B < 1e-12 |m||b| too."""
    plant.init()
    for _ in range(5):
        plant.step(0.1)
    state, t0 = plant.slave.getFMUstate(), plant.time
    try:
        for scale in (20.0, -7.0):
            b_pred = plant.get("b_B")
            for _ in range(4):
                plant.slave.setFMUstate(state)
                plant.time = t0
                plant.set("m_cmd", scale * unit(b_pred))
                plant.step(0.1)
                b_pred = plant.get("b_B")
            m, b, tau = plant.get("m_applied"), plant.get("b_B"), plant.get("tau_mtq_B")
            mb = np.linalg.norm(m) * np.linalg.norm(b)
            assert abs(np.linalg.norm(m) - abs(scale)) < 1e-12
            assert np.linalg.norm(np.cross(m, b)) < 1e-12 * mb
            assert np.linalg.norm(tau) < 1e-12 * mb, np.linalg.norm(tau) / mb
    finally:
        plant.slave.freeFMUstate(state)


def test_magnetic_torque_magnitude_direction_and_right_hand_rule(plant):
    """Truth: |m x b| = |m||b| sin(theta) with theta = arccos(m^.b^) (definition of the cross
    product, computed without it), tau ⟂ b and ⟂ m, and the right-hand rule (m, b, tau)
    positively oriented; explicitly for m = 10 x^_B: tau = 10 (0, -b_z, b_y) (x^ x y^ = z^).
    100 random commands inside +-25 A m^2 (no saturation), each held 0.1 s, with m_applied and
    b_B of the same instant. Tolerances: magnitude 1e-10 |m||b| (arccos rounding near 0 and pi),
    perpendicularity 1e-13 |tau||b|, component form 1e-14 |m||b|."""
    plant.init()
    rng = np.random.default_rng(3)
    rd = Reader(plant, "m_applied", "b_B", "tau_mtq_B")
    for _ in range(100):
        m_cmd = rng.uniform(-25, 25, 3)
        plant.set("m_cmd", m_cmd)
        plant.step(0.1)
        row = rd.read()
        m, b, tau = rd.col(row, "m_applied"), rd.col(row, "b_B"), rd.col(row, "tau_mtq_B")
        assert np.array_equal(m, m_cmd)
        mb = np.linalg.norm(m) * np.linalg.norm(b)
        theta = np.arccos(np.clip(np.dot(m, b) / mb, -1, 1))
        assert abs(np.linalg.norm(tau) - mb * np.sin(theta)) < 1e-10 * mb
        assert abs(np.dot(tau, b)) < 1e-13 * np.linalg.norm(tau) * np.linalg.norm(b)
        assert abs(np.dot(tau, m)) < 1e-13 * np.linalg.norm(tau) * np.linalg.norm(m)
        assert np.linalg.det(np.column_stack([m, b, tau])) > 0
    plant.set("m_cmd", [10.0, 0.0, 0.0])
    plant.step(0.1)
    b, tau = plant.get("b_B"), plant.get("tau_mtq_B")
    np.testing.assert_allclose(tau, 10 * np.array([0.0, -b[2], b[1]]), rtol=0, atol=1e-14 * 10 * np.linalg.norm(b))


@pytest.mark.parametrize("mtq_max, m_cmd, m_want", [
    (30.0, [45.0, -12.0, -31.0], [30.0, -12.0, -30.0]),
    (5.0, [6.0, -7.0, 2.0], [5.0, -5.0, 2.0]),
    (30.0, [-1e6, 29.999, 1e6], [-30.0, 29.999, 30.0]),
])
def test_magnetorquer_saturates_per_axis(plant, mtq_max, m_cmd, m_want):
    """Truth: MISSION.md / ICD: each axis clamped to +-mtq_max (ZARM MT30-2: 30 A m^2), axis by
    axis (not by scaling the vector); the torque uses the saturated dipole. Exact for
    m_applied; tau_mtq_B = m_applied x b_B within 1e-14 |m||b|."""
    plant.init(mtq_max=mtq_max)
    plant.set("m_cmd", m_cmd)
    plant.step(0.1)
    m, b, tau = plant.get("m_applied"), plant.get("b_B"), plant.get("tau_mtq_B")
    assert np.array_equal(m, m_want), m
    want = np.cross(m_want, b)
    assert np.linalg.norm(tau - want) < 1e-14 * np.linalg.norm(m_want) * np.linalg.norm(b)


def gg_setup(plant, d_b, J=J_DEFAULT, spin=0.0):
    """Initialise the plant at t = 0 (default orbit: perigee r = a (1 - e) on X_N) with an
    attitude that puts the nadir-to-satellite direction r^ along d_b in body axes."""
    r_n = np.array([A_DEFAULT * (1 - E_DEFAULT), 0.0, 0.0])
    reinit(plant, J=J, A0_BN=dcm_mapping(r_n, d_b, spin))
    np.testing.assert_allclose(plant.get("r_N"), r_n, rtol=0, atol=1e-6)
    return 3 * MU / np.linalg.norm(r_n) ** 3


def test_gravity_gradient_zero_along_principal_axes(plant):
    """Truth: for r^ along a principal axis J r^ || r^, so 3 mu/r^3 r^ x (J r^) = 0.
    Six directions +-X, +-Y, +-Z, each with two roll angles about r^. Tolerance:
    |tau_gg| < 1e-12 * 3 mu/r^3 * (J_max - J_min) (1.4e-10 of the largest GG torque at this
    radius: rounding of A0 r^_N)."""
    scale = None
    for d in np.vstack([np.eye(3), -np.eye(3)]):
        for spin in (0.0, 1.0):
            k = gg_setup(plant, d, spin=spin)
            scale = k * (J_DIAG.max() - J_DIAG.min())
            tau = plant.get("tau_gg_B")
            assert np.linalg.norm(tau) < 1e-12 * scale, (d, tau)


@pytest.mark.parametrize("d, axis, sign_pair", [
    ([1, 1, 0], 2, (1, 0)),  # about Z: (J_y - J_x)/2
    ([1, 0, 1], 1, (0, 2)),  # about Y: (J_x - J_z)/2
    ([0, 1, 1], 0, (2, 1)),  # about X: (J_z - J_y)/2
])
def test_gravity_gradient_at_diagonal_directions(plant, d, axis, sign_pair):
    """Truth: expanding r x (J r) for J = diag(J_x, J_y, J_z) (Wertz, 17.2):
    tau = 3 mu/r^3 (r_y r_z (J_z - J_y), r_z r_x (J_x - J_z), r_x r_y (J_y - J_x)); at
    r^ = [1,1,0]/sqrt2, [1,0,1]/sqrt2, [0,1,1]/sqrt2 only the third axis survives, with value
    3 mu/r^3 (J_j - J_i)/2 (e.g. 3.4142e-5 N m about Z at 6878 km; here r = perigee 6740.44 km).
    Tolerance: 1e-12 * 3 mu/r^3 * J_max on every component (the components of r^_B = A0 r^_N
    carry rounding of ~1e-16, multiplied by J ~ 62 kg m^2; this is 7e-12 relative for the
    Z case and 1.2e-8 for the Y case, where J_x - J_z = 0.01 kg m^2 only), and the sign."""
    d = unit(np.array(d, dtype=float))
    k = gg_setup(plant, d)
    j_from, j_to = sign_pair
    want = np.zeros(3)
    want[axis] = k * (J_DIAG[j_from] - J_DIAG[j_to]) / 2
    tau = plant.get("tau_gg_B")
    assert np.max(np.abs(tau - want)) < 1e-12 * k * J_DIAG.max(), (tau, want)
    assert np.sign(tau[axis]) == np.sign(want[axis])


def test_gravity_gradient_random_directions_against_formula(plant):
    """Truth: MISSION.md's tau = 3 mu/|r|^3 r^_B x (J r^_B), evaluated here with the r^_B this
    test placed (A0_BN built to map r^_N onto it) and |r| = a (1 - e), for 200 random
    directions, a random roll about r^, and a full inertia with products
    J = R diag(62.46, 81.04, 62.45) R^T. Tolerance (MISSION.md): relative error < 1e-7."""
    rng = np.random.default_rng(11)
    rot = Rotation.from_rotvec([0.3, -0.7, 1.1]).as_matrix()
    J = rot @ J_DEFAULT @ rot.T
    J = 0.5 * (J + J.T)
    worst = 0.0
    for _ in range(200):
        d = unit(rng.normal(size=3))
        k = gg_setup(plant, d, J=J, spin=rng.uniform(0, 2 * np.pi))
        want = k * np.cross(d, J @ d)
        got = plant.get("tau_gg_B")
        worst = max(worst, np.linalg.norm(got - want) / np.linalg.norm(want))
    assert worst < 1e-7, worst


def test_residual_dipole_torque(plant):
    """Truth: tau_res = m_res x b_B (MISSION.md), with b_B of the same instant, at 50 instants
    over 5 s of the default tumbling scenario, for m_res_B = [0.3, -0.2, 0.5] A m^2.
    Tolerance 1e-14 |m_res||b|. Switched off (residual_dipole = False) it is exactly zero,
    as is tau_gg_B with gravity_gradient = False."""
    m_res = np.array([0.3, -0.2, 0.5])
    plant.init(m_res_B=m_res)
    rd = Reader(plant, "b_B", "tau_res_B")
    rows = rd.run(0.1, 50)
    for row in rows:
        b, tau = rd.col(row, "b_B"), rd.col(row, "tau_res_B")
        assert np.linalg.norm(tau - np.cross(m_res, b)) < 1e-14 * np.linalg.norm(m_res) * np.linalg.norm(b)
    reinit(plant, m_res_B=m_res, **QUIET)
    plant.step(0.1)
    assert np.all(plant.get("tau_res_B") == 0.0)
    assert np.all(plant.get("tau_gg_B") == 0.0)


def test_external_torques_change_H_N_by_eulers_law(plant):
    """Truth: Euler's law in inertial axes, dH_N/dt = A_BN^T tau_ext (wheel torque internal),
    with tau_ext = tau_gg_B + tau_res_B + tau_mtq_B as the FMU reports them. Over 60 s of the
    default scenario (gravity gradient, residual dipole, m_cmd = [20, -15, 25] A m^2, wheel
    torque 5 mN m), H_N(60) - H_N(0) equals the Simpson integral of A_BN^T tau_ext sampled
    every 0.1 s. Tolerance 1e-7 |dH| (Simpson error ~ (|w| h)^4 / 180 ~ 2e-10 relative). A
    torque applied with the wrong sign or frame fails by O(1)."""
    plant.init()
    plant.set("m_cmd", [20.0, -15.0, 25.0])
    plant.set("rw_torque_cmd", 5e-3)
    rd = Reader(plant, "A_BN", "H_N", "tau_gg_B", "tau_res_B", "tau_mtq_B")
    plant.step(0.1)  # m_applied is that of the last command: start once it is in effect
    rows = rd.run(0.1, 600)
    A, H = rd.col(rows, "A_BN"), rd.col(rows, "H_N")
    tau = rd.col(rows, "tau_gg_B") + rd.col(rows, "tau_res_B") + rd.col(rows, "tau_mtq_B")
    f = np.einsum("kji,kj->ki", A, tau)
    w = np.ones(len(f))
    w[1:-1:2], w[2:-1:2] = 4, 2
    integral = 0.1 / 3 * (w[:, None] * f).sum(axis=0)
    dh = H[-1] - H[0]
    assert np.linalg.norm(dh - integral) < 1e-7 * np.linalg.norm(dh), (dh, integral)
    assert np.linalg.norm(dh) > 1e-3


# ----------------------------------------------------------------------------- orbit

ORBITS = {
    "default": dict(a=A_DEFAULT, e=E_DEFAULT, i=I_DEFAULT, raan=0.0, argp=0.0, nu0=0.0),
    "general": dict(a=7200e3, e=0.05, i=np.radians(98.0), raan=1.2, argp=2.5, nu0=0.7),
}


@pytest.mark.parametrize("name", ORBITS)
def test_orbit_matches_kepler_and_closes(plant, name):
    """Truth: (1) the Kepler solution written in this file (kepler_state), (2) a scipy
    solve_ivp DOP853 (rtol 1e-13, atol 1e-6 m) integration of r'' = -mu r/|r|^3 from the
    same elements. r_N sampled every 10 s over one period T = 2 pi sqrt(a^3/mu) (the last
    sample at T exactly). Tolerances (MISSION.md): |r_fmu - r_truth| < 1 m for both truths,
    |v_fmu - v_kepler| < 1e-3 m/s, and |r(T) - r(0)| < 1 m. The default elements (e = 0.02) and
    a general orbit (e = 0.05, i = 98 deg, raan, argp, nu0 non-zero)."""
    el = ORBITS[name]
    plant.init(orbit_a=el["a"], orbit_e=el["e"], orbit_i=el["i"], orbit_raan=el["raan"],
               orbit_argp=el["argp"], orbit_nu0=el["nu0"], **QUIET)
    period = 2 * np.pi * np.sqrt(el["a"] ** 3 / MU)
    n = int(period // 10)
    rd = Reader(plant, "r_N", "v_N")
    rows = rd.run(10.0, n)
    rest = period - plant.time
    plant.step(rest)
    rows = np.vstack([rows, rd.read()])
    t = np.append(np.arange(n + 1) * 10.0, period)
    r, v = rd.col(rows, "r_N"), rd.col(rows, "v_N")
    r_k, v_k = kepler_state(t, **el)
    assert np.max(np.linalg.norm(r - r_k, axis=1)) < 1.0
    assert np.max(np.linalg.norm(v - v_k, axis=1)) < 1e-3
    sol = solve_ivp(lambda _, y: np.concatenate([y[3:], -MU * y[:3] / np.linalg.norm(y[:3]) ** 3]),
                    (0, period), np.concatenate([r_k[0], v_k[0]]), method="DOP853",
                    rtol=1e-13, atol=1e-6, t_eval=t)
    assert sol.success
    assert np.max(np.linalg.norm(r - sol.y[:3].T, axis=1)) < 1.0
    assert np.linalg.norm(r[-1] - r[0]) < 1.0
    # perigee radius a (1 - e) and apogee a (1 + e) are reached
    rm = np.linalg.norm(r, axis=1)
    assert rm.min() > el["a"] * (1 - el["e"]) - 1.0 and rm.max() < el["a"] * (1 + el["e"]) + 1.0


def test_a_start_time_is_time_since_epoch(plant):
    """Truth: kepler_state and dipole_field of this file at absolute time. An importer's
    startTime T = 12 345.6 s is time since epoch, as MISSION.md's frames are (the Earth-fixed
    frame is aligned with N at t = 0, orbit_nu0 is the true anomaly at t = 0): at the start,
    r_N and v_N are Kepler's at T and b_N is the tilted dipole turned by omega_E T; after 20
    steps of 1 s, those at T + 20 s. The attitude, rate and wheel momentum of the parameters are
    the state at T. Tolerances as the orbit test (1 m, 1e-3 m/s), b_N 1e-12 relative at the
    reported position. Discriminates: the orbit at t = 0 is thousands of km away."""
    el = ORBITS["general"]
    t0 = 12345.6
    w0 = [0.01, -0.02, 0.005]
    plant.init(start=t0, orbit_a=el["a"], orbit_e=el["e"], orbit_i=el["i"], orbit_raan=el["raan"],
               orbit_argp=el["argp"], orbit_nu0=el["nu0"], field_model=1, omega0_BN_B=w0, **QUIET,
               **SEED_WORLD)
    np.testing.assert_array_equal(plant.get("omega_BN_B"), w0)
    np.testing.assert_array_equal(plant.get("A_BN"), np.eye(3))
    for k in range(2):
        t = t0 + 20.0 * k
        r_k, v_k = kepler_state(np.array([t]), **el)
        r, v, b = plant.get("r_N"), plant.get("v_N"), plant.get("b_N")
        assert np.linalg.norm(r - r_k[0]) < 1.0, (t, r - r_k[0])
        assert np.linalg.norm(v - v_k[0]) < 1e-3
        want = dipole_field(r, t, 1)
        assert np.linalg.norm(b - want) < 1e-12 * np.linalg.norm(want)
        assert np.linalg.norm(r - kepler_state(np.array([t - t0]), **el)[0][0]) > 1e6
        for _ in range(20):
            plant.step(1.0)


# ----------------------------------------------------------------------------- wheel


def test_wheel_exchange_conserves_total_momentum(plant):
    """Truth: the wheel torque is internal: H_N = A_BN^T (J w + h_w z^) stays constant
    (disturbances off, zero m_cmd), while h_w = tau t grows linearly. 300 s at 0.1 s steps,
    rw_torque_cmd = 20 mN m, rw_h_max = 4 N m s (reached at t = 200 s, so the run also crosses
    the limit, where the applied torque drops to 0). Tolerances: |H_N(t) - H_N(0)| < 1e-9 |H_N(0)|
    at every step (the same integrator budget as the torque-free test); h_w = 0.02 t before
    the limit within 1e-12 N m s, = 4 exactly after; the body really exchanged momentum
    (w_z changed by > 0.05 rad/s)."""
    plant.init(**QUIET, rw_h_max=4.0)
    plant.set("rw_torque_cmd", 0.02)
    rd = Reader(plant, "H_N", "h_rw", "omega_BN_B", "rw_torque_applied")
    rows = rd.run(0.1, 3000)
    H, hw, W = rd.col(rows, "H_N"), rd.col(rows, "h_rw"), rd.col(rows, "omega_BN_B")
    tq = rd.col(rows, "rw_torque_applied")
    t = np.arange(3001) * 0.1
    drift = np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0])
    assert drift < 1e-9, drift
    before = t < 200.0 - 1e-9
    assert np.max(np.abs(hw[before] - 0.02 * t[before])) < 1e-12
    assert np.all(hw[t > 200.0 + 1e-9] == 4.0)
    assert np.all(tq[1:][t[1:] < 199.95] == 0.02) and np.all(tq[t > 200.05] == 0.0)
    assert np.ptp(W[:, 2]) > 0.05


@pytest.mark.parametrize("cmd, limit, want", [
    (1.0, None, RW_TORQUE_MAX), (-1.0, None, -RW_TORQUE_MAX),
    (0.01, None, 0.01), (0.02, 0.005, 0.005), (-0.02, 0.005, -0.005),
])
def test_wheel_torque_is_clamped(plant, cmd, limit, want):
    """Truth: MISSION.md: the applied wheel torque is the command clamped to +-rw_torque_max
    (26.5 mN m, Bradford W18, or a set limit). After 1 s from h_w = 0: rw_torque_applied equals
    the clamped value exactly and h_rw = clamped * 1 s within 1e-15 N m s."""
    plant.init(**QUIET, **({} if limit is None else dict(rw_torque_max=limit)))
    plant.set("rw_torque_cmd", cmd)
    for _ in range(10):
        plant.step(0.1)
    assert plant.get("rw_torque_applied") == want
    assert abs(plant.get("h_rw") - want * 1.0) < 1e-15


@pytest.mark.parametrize("params, h_limit", [
    (dict(rw_h_max=0.3), 0.3),  # momentum limit binds
    (dict(rw_speed_max=5.0), RW_INERTIA * 5.0),  # speed limit binds: 0.21485 N m s
    (dict(rw_h_max=0.3, rw_inertia=0.01, rw_speed_max=20.0), 0.2),
])
@pytest.mark.parametrize("direction", [1.0, -1.0])
def test_wheel_momentum_stops_at_its_limit(plant, params, h_limit, direction):
    """Truth: MISSION.md: the wheel torque is zero beyond +-min(rw_h_max, rw_inertia *
    rw_speed_max). Full command (clamped to 26.5 mN m) for 20 s from h_w = 0: h_w follows
    26.5e-3 t until t_hit = limit / 26.5e-3, then stays at +-limit exactly with
    rw_torque_applied = 0 while the command continues; a reversed command then unloads it
    (torque applied again). Tolerance 1e-12 N m s before the hit, exact after."""
    plant.init(**QUIET, **params)
    plant.set("rw_torque_cmd", direction * 1.0)
    rd = Reader(plant, "h_rw", "rw_torque_applied")
    rows = rd.run(0.1, 200)
    hw, tq = rd.col(rows, "h_rw"), rd.col(rows, "rw_torque_applied")
    t = np.arange(201) * 0.1
    t_hit = h_limit / RW_TORQUE_MAX
    before, after = t < t_hit - 1e-9, t > t_hit + 0.1
    assert np.max(np.abs(hw[before] - direction * RW_TORQUE_MAX * t[before])) < 1e-12
    assert np.all(hw[after] == direction * h_limit), hw[after][:3]
    assert np.all(tq[after] == 0.0)
    assert np.max(np.abs(hw)) <= h_limit
    plant.set("rw_torque_cmd", -direction * 1.0)
    plant.step(0.1)
    assert plant.get("rw_torque_applied") == -direction * RW_TORQUE_MAX
    assert abs(plant.get("h_rw") - direction * (h_limit - 0.1 * RW_TORQUE_MAX)) < 1e-12


# ----------------------------------------------------------------------------- refused values

ASYM = J_DEFAULT.copy()
ASYM[0, 1] = 1.5
NOT_SPD = np.array([[62.46, 80.0, 0.0], [80.0, 81.04, 0.0], [0.0, 0.0, 62.45]])  # eigenvalue -8.8
TRIANGLE = np.diag([10.0, 20.0, 35.0])
NOT_ORTHO = np.eye(3)
NOT_ORTHO[0, 0] = 1.01
REFLECTION = np.diag([1.0, 1.0, -1.0])


@pytest.mark.parametrize("params, fragments", [
    (dict(orbit_e=0.2), ["orbit_e = 0.2", "perigee", "below the Earth's surface"]),
    (dict(orbit_e=1.0), ["orbit_e = 1", "[0, 1)"]),
    (dict(orbit_e=-0.1), ["orbit_e", "-0.1"]),
    (dict(J=ASYM), ["J", "not symmetric", "1.5"]),
    (dict(J=NOT_SPD), ["J", "not positive definite", "80"]),
    (dict(J=TRIANGLE), ["J", "triangle inequality", "35"]),
    (dict(A0_BN=NOT_ORTHO), ["A0_BN", "not orthonormal", "1.01"]),
    (dict(A0_BN=REFLECTION), ["A0_BN", "det", "-1"]),
    (dict(mtq_max=-1.5), ["mtq_max", "-1.5"]),
    (dict(field_model=3), ["field_model", "3"]),
    (dict(h_max_internal=0.0), ['"h_max_internal" = 0', "allowed range is [1e-6, 100]"]),
], ids=["e=0.2", "e=1", "e<0", "J_asym", "J_not_spd", "J_triangle", "A0_not_ortho", "A0_reflection",
        "mtq_max<0", "field_model=3", "h_max_internal=0"])
def test_bad_values_are_refused_with_a_message(plant, params, fragments):
    """Truth: ICD.md / issue 2, section 4: each problem is refused with fmi2Error (at the set
    call or at fmi2ExitInitializationMode, where whole matrices are checked) and a logged
    message naming the variable and the value seen. The instance is not crashed: it frees
    cleanly (fixture)."""
    expect_refused(plant, fragments, **params)


# ----------------------------------------------------------------------------- variable steps


def test_variable_communication_steps_agree_with_fixed_steps(plant):
    """Truth: the ODE does not depend on how a master slices time (constant inputs here), so
    10 000 random communication steps (5000 log-uniform in [1e-6, 1] s, 5000 uniform in
    [1e-6, 1] s, shuffled; t_end = 2.8e3 s) and fixed 0.1 s steps to the same t_end (last step
    the remainder) solve the same problem; they differ by the integrator's error only.
    Default scenario (gravity gradient, residual dipole) plus m_cmd = [3, -2, 5] A m^2 and
    rw_torque_cmd = 5 mN m, so every term is exercised.
    Tolerance, the same a-priori RK4 budget as the torque-free test, summed over the fixed
    run where the wheel torque spins the body up: B = sum (|w_k| h)^4/120 |w_k| h (the
    random-step run, with sub-steps <= 0.1 s, has less error); attitude (principal angle)
    < 2 B, rate < 2 B max|w|, H_N < 1e-8 relative; r_N < 1e-6 m (the orbit is a function of time
    only); h_rw, a ramp whose exact value is 5e-3 t_end (14.4 N m s), within one rounding of
    |h_w| per internal step (N eps |h_w|, 1e-10 N m s) in each run."""
    rng = np.random.default_rng(5)
    sizes = np.concatenate([10 ** rng.uniform(-6, 0, 5000), rng.uniform(1e-6, 1, 5000)])
    rng.shuffle(sizes)
    cmd = dict(m_cmd=[3.0, -2.0, 5.0], rw_torque_cmd=5e-3)
    names = ("A_BN", "omega_BN_B", "h_rw", "r_N", "H_N")

    plant.init()
    for k, v in cmd.items():
        plant.set(k, v)
    for h in sizes:
        plant.step(float(h))
    t_end = plant.time
    got = {n: plant.get(n) for n in names}

    ref = Unit("adcs_plant", "fixed_steps").init()
    try:
        for k, v in cmd.items():
            ref.set(k, v)
        budget = 0.0
        w_max = 0.0
        for _ in range(int(t_end // 0.1)):
            w = np.linalg.norm(ref.get("omega_BN_B"))
            budget += (w * 0.1) ** 4 / 120.0 * w * 0.1
            w_max = max(w_max, w)
            ref.step(0.1)
        rest = t_end - ref.time
        if rest > 0:
            ref.step(rest)
        assert abs(ref.time - t_end) < 1e-9
        want = {n: ref.get(n) for n in names}
    finally:
        ref.free()
    w0 = np.linalg.norm([0.08, 0.08, 0.08])
    assert 2500 < t_end < 3200
    ang = principal_angle(got["A_BN"], want["A_BN"])
    assert ang < 2.0 * budget, (ang, budget)
    assert np.linalg.norm(got["omega_BN_B"] - want["omega_BN_B"]) < 2.0 * budget * w_max, budget
    assert np.linalg.norm(got["H_N"] - want["H_N"]) < 1e-8 * np.linalg.norm(want["H_N"])
    # h_rw is a ramp: exact value 5e-3 t_end; bound: one rounding of |h_w| per internal step
    n_random = int(np.sum(np.ceil(sizes / 0.1)))
    n_fixed = int(t_end // 0.1) + 1
    for h_rw, n in ((got["h_rw"], n_random), (want["h_rw"], n_fixed)):
        assert abs(h_rw - 5e-3 * t_end) < n * np.finfo(float).eps * 5e-3 * t_end, (h_rw, n)
    assert np.linalg.norm(got["r_N"] - want["r_N"]) < 1e-6
