"""The GNC unit (adcs_gnc) through fmpy on the packaged target/fmu/adcs_gnc.fmu, driven ALONE
with hand-made measurements: no plant FMU, no sensors FMU (issue 4, "fmpy tests" and "Bad input").

Every expected value is computed here, independently of the GNC's Rust code, from the documents
(MISSION.md "GNC", ICD.md "adcs_gnc", fmus/adcs_gnc/README.md) and textbook mechanics:
- exact star vectors s_k = A v_k of a known A (Wahba's problem has the solution A);
- the QUEST measurement model and its covariance P = (sum a_k (I - s_k s_k^T))^-1 (M&C 5.5);
- a field turning in the body as for a constant body rate, b_B(t) = exp(-[w x] t) b0, so that
  d(b^)/dt = -w x b^ exactly, and the steady-state response of H(s) = s/(tau s + 1) to a vector
  turning at |w| in closed form;
- the B-dot sizing formula k = 4 pi/T_orb (1 + sin xi_m) J_min written from the README;
- a synthetic truth integrated here (RK4 rigid body + wheel, Euler's equations with the torques
  the GNC itself commanded, gravity gradient at the fixed known position), observed by a
  catalogue-like fixed random sky (the 4 brightest stars within the 30 deg half-cone of the
  +Z_B boresight, 10" noise, 5 Hz) and a constant inertial field (the onboard aligned dipole at r_N, 5 nT noise, 10 Hz).

Each test states its tolerance and its source of truth. Conventions (ICD): v_B = A_BN v_N,
dA_BN/dt = -[w x] A_BN, matrices row-major, st_s/st_v row k = star k. Inputs set before
fmi2DoStep(t, h) are the measurements tagged t + h (README, timing of `step`).
"""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2True

from conftest import Unit, principal_angle

ARCSEC = np.pi / (180.0 * 3600.0)
MU = 3.986004418e14  # m^3/s^2 (MISSION.md)
R_REF = 6371.2e3  # m, field reference radius
H = 0.1  # s, the ICD's default communication step
EZ = np.array([0.0, 0.0, 1.0])
FMI2_OK, FMI2_WARNING, FMI2_ERROR = 0, 1, 3

# MISSION.md / README defaults, restated here as the independent source of the expected values
J_DEFAULT = np.diag([62.46, 81.04, 62.45])
MTQ_MAX, RW_TORQUE_MAX = 30.0, 26.5e-3
HANDOVER_RATE, HANDOVER_DWELL = 5e-3, 30.0
CONV_ATT, CONV_RATE = 1e-3, 1e-3  # mekf_converged_att / _rate (3-sigma bounds)
BDOT_TAU = 0.5
G10, G11, H11 = -29404.8, -1450.9, 4652.5  # nT, IGRF-13 (2020) degree 1, the onboard default


# ----------------------------------------------------------------------------- math helpers


def skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def rot(axis, angle):
    """exp(angle [a x]) for the unit vector a (Rodrigues)."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    k = skew(a)
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def random_rotation(rng):
    """Uniform random rotation (from a uniform random unit quaternion, axis q1..3, angle 2 acos q4)."""
    q = unit(rng.normal(size=4))
    return rot(q[:3], 2.0 * np.arccos(np.clip(q[3], -1.0, 1.0)))


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def small_angle(a_true, a_est):
    """dalpha with A_true = (I - [dalpha x]) A_est (README convention), body axes."""
    e = a_true @ a_est.T
    return 0.5 * np.array([e[1, 2] - e[2, 1], e[2, 0] - e[0, 2], e[0, 1] - e[1, 0]])


def angle_between(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


def cone_vectors(rng, n, half_angle):
    """n random unit vectors within half_angle of +Z."""
    out = []
    while len(out) < n:
        v = unit(rng.normal(size=3))
        if v[2] > np.cos(half_angle):
            out.append(v)
    return np.array(out)


def noisy_star(rng, s, sigma):
    """QUEST measurement model: s + noise perpendicular to s with covariance sigma^2 (I - s s^T)."""
    n = rng.normal(size=3) * sigma
    return unit(s + n - np.dot(n, s) * s)


# ----------------------------------------------------------------------------- FMU helpers


def gnc(events=False, start=0.0, **params):
    """A fresh adcs_gnc instance, initialised with `params` (parameters and the inputs at the
    start time `start`)."""
    u = Unit("adcs_gnc")
    if events:
        u.slave.setDebugLogging(True, ["logEvents"])
    return u.init(start=start, **params)


def do_step(u, h=H):
    """fmi2DoStep returning the FMI status (fmpy's doStep hides fmi2Warning)."""
    status = u.slave.fmi2DoStep(u.slave.component, u.time, h, fmi2True)
    u.time += h
    return status


def warnings_of(u, since=0):
    return [(s, c, m) for s, c, m in u.messages[since:] if s == FMI2_WARNING]


def errors_of(u, since=0):
    return [(s, c, m) for s, c, m in u.messages[since:] if s == FMI2_ERROR]


def star_inputs(s, v, seq):
    """st_* inputs for up to 4 stars (rows beyond st_n are zero)."""
    n = len(s)
    S, V = np.zeros((4, 3)), np.zeros((4, 3))
    S[:n], V[:n] = s, v
    return dict(st_n=n, st_s=S, st_v=V, st_seq=seq)


def set_inputs(u, **inputs):
    for k, val in inputs.items():
        u.set(k, val)


def is_rotation(a):
    return np.allclose(a @ a.T, np.eye(3), atol=1e-12) and abs(np.linalg.det(a) - 1.0) < 1e-12


# ----------------------------------------------------------------------------- q-method


def test_qmethod_exact_vectors_give_the_attitude():
    """Truth: for exact vectors s_k = A v_k, Wahba's problem (Davenport's q-method) has the
    minimum 0 at A. Known attitudes: 20 random ones, 180 deg (q4 = 0) and 179.99 deg about
    awkward axes, identity; 4 stars in the 30 deg half-cone of +Z_B, and 2 stars only.
    Tolerance: principal angle of A_BN_qm A^T < 1e-9 rad (issue 4), qm_valid true,
    A_BN_qm orthonormal to 1e-12."""
    rng = np.random.default_rng(11)
    attitudes = [random_rotation(rng) for _ in range(20)]
    attitudes += [rot([1, 2, 3], np.pi), rot([0, 0, 1], np.pi), rot([1, -1, 0.5], np.radians(179.99)), np.eye(3)]
    u = gnc()
    try:
        seq = 1
        for a in attitudes:
            for n in (4, 2):
                s = cone_vectors(rng, n, np.radians(30))
                v = s @ a  # v_k = A^T s_k, i.e. s_k = A v_k
                seq += 1
                set_inputs(u, **star_inputs(s, v, seq))
                do_step(u)
                a_qm = u.get("A_BN_qm")
                assert u.get("qm_valid") == 1.0, (n, a)
                err = principal_angle(a_qm, a)
                assert err < 1e-9, f"{n} stars: error {err:.3e} rad for A = {a}"
                assert is_rotation(a_qm)
    finally:
        u.free()


def test_qmethod_at_initialisation():
    """Truth: the README — at t = 0 every sample counts as new, so the star set given before
    fmi2ExitInitializationMode is solved at once. Tolerance 1e-9 rad, qm_valid and
    mekf_initialised true (the MEKF starts from the q-method at the first valid set)."""
    rng = np.random.default_rng(12)
    a = random_rotation(rng)
    s = cone_vectors(rng, 4, np.radians(30))
    u = gnc(**star_inputs(s, s @ a, 1))
    try:
        assert u.get("qm_valid") == 1.0
        assert u.get("mekf_initialised") == 1.0
        assert principal_angle(u.get("A_BN_qm"), a) < 1e-9
        assert principal_angle(u.get("A_BN_est"), a) < 1e-9
    finally:
        u.free()


@pytest.mark.parametrize(
    "case",
    ["one star", "two identical", "two antiparallel", "two 0.5 mrad apart", "zero stars"],
)
def test_qmethod_degenerate_sets_are_not_valid(case):
    """Truth: issue 4 / README — the q-method needs at least 2 vectors whose pairwise sine
    exceeds 1e-3; otherwise qm_valid = false. A valid set comes first, so qm_valid must fall
    from true to false with the degenerate set (st_seq incremented). Exact (boolean)."""
    rng = np.random.default_rng(13)
    a = random_rotation(rng)
    good = cone_vectors(rng, 4, np.radians(30))
    s1 = good[0]
    if case == "one star":
        s = s1[None]
    elif case == "two identical":
        s = np.array([s1, s1])
    elif case == "two antiparallel":
        s = np.array([s1, -s1])
    elif case == "two 0.5 mrad apart":
        s = np.array([s1, rot(np.cross(s1, [1, 0, 0]), 0.5e-3) @ s1])
    else:
        s = np.zeros((0, 3))
    u = gnc(**star_inputs(good, good @ a, 1))
    try:
        assert u.get("qm_valid") == 1.0
        set_inputs(u, **star_inputs(s, s @ a, 2))
        do_step(u)
        assert u.get("qm_valid") == 0.0, case
        assert np.all(np.isfinite(u.get("A_BN_qm")))
        # 2 stars 2 mrad apart (sine 2e-3 > 1e-3) are enough again
        s2 = np.array([s1, rot(np.cross(s1, [1, 0, 0]), 2e-3) @ s1])
        set_inputs(u, **star_inputs(s2, s2 @ a, 3))
        do_step(u)
        assert u.get("qm_valid") == 1.0
    finally:
        u.free()


def test_qmethod_noisy_stars_error_is_consistent_with_theory():
    """Truth: the QUEST measurement model (s_k = A v_k + noise perpendicular to s_k, sigma = 10"
    per axis, numpy seeded) gives an unbiased error dalpha (A = (I - [dalpha x]) A_qm) with
    covariance P = (sum a_k (I - s_k s_k^T))^-1, a_k = 1/sigma^2 (M&C 5.5, Shuster).
    N = 600 star sets through the FMU (st_seq incremented), fixed geometry of 4 stars in the
    30 deg half-cone (so P is strongly anisotropic: roll about the boresight is the weak axis).
    Tolerances (statistical, about 4 sigma of the sampling error for N = 600):
    mean NEES dalpha^T P^-1 dalpha = 3 +- 4 sqrt(6/N) (chi-square, 3 dof);
    |mean dalpha_i| < 4 sqrt(P_ii/N); sample covariance within 20 % of P (Frobenius, relative);
    fraction of NEES above the chi2(3) 99 % point 11.34 below 3 %."""
    rng = np.random.default_rng(14)
    sigma = 10.0 * ARCSEC
    a = random_rotation(rng)
    s_true = np.array([unit(x) for x in [[0.2, 0.1, 1.0], [-0.25, 0.2, 1.0], [0.05, -0.3, 1.0], [-0.1, -0.05, 1.0]]])
    v = s_true @ a
    p_theory = np.linalg.inv(sum((np.eye(3) - np.outer(s, s)) / sigma**2 for s in s_true))
    p_inv = np.linalg.inv(p_theory)
    n_sets = 600
    errs = np.empty((n_sets, 3))
    u = gnc()
    try:
        for k in range(n_sets):
            s = np.array([noisy_star(rng, x, sigma) for x in s_true])
            set_inputs(u, **star_inputs(s, v, k + 2))
            do_step(u)
            assert u.get("qm_valid") == 1.0
            errs[k] = small_angle(a, u.get("A_BN_qm"))
    finally:
        u.free()
    nees = np.einsum("ki,ij,kj->k", errs, p_inv, errs)
    assert abs(nees.mean() - 3.0) < 4.0 * np.sqrt(6.0 / n_sets), f"mean NEES {nees.mean():.3f}"
    assert np.all(np.abs(errs.mean(axis=0)) < 4.0 * np.sqrt(np.diag(p_theory) / n_sets)), errs.mean(axis=0)
    c = np.cov(errs.T)
    rel = np.linalg.norm(c - p_theory) / np.linalg.norm(p_theory)
    assert rel < 0.2, f"sample covariance {c} vs theory {p_theory} ({rel:.1%})"
    assert np.mean(nees > 11.34) < 0.03


# ----------------------------------------------------------------------------- B-dot


def sizing_gain(a_m, i_rad, j, g10, g11, h11, aligned=False):
    """README: k = 4 pi/T_orb (1 + sin xi_m) J_min, T_orb = 2 pi sqrt(a^3/mu), J_min the smallest
    principal inertia, xi_m = |i_eff - theta_d| with theta_d = acos(|g10|/B0) the dipole tilt
    (0 for the aligned dipole) and i_eff = pi - i for retrograde orbits."""
    t_orb = 2.0 * np.pi * np.sqrt(a_m**3 / MU)
    tilt = 0.0 if aligned else np.arccos(abs(g10) / np.sqrt(g10**2 + g11**2 + h11**2))
    i_eff = np.pi - i_rad if i_rad > np.pi / 2 else i_rad
    xi = abs(i_eff - tilt)
    return 4.0 * np.pi / t_orb * (1.0 + np.sin(xi)) * np.linalg.eigvalsh(j).min()


def igrf14_dipole_at_default_epoch():
    """g10, g11, h11 [nT] of IGRF-14 at the default epoch 2025-12-25 00:00 UTC, decimal year
    2025 + 358/365 (the day of the year over the year's length), from ppigrf's copy of the
    official table (PyPI ppigrf 2.1.0, IGRF14.shc): the 2025 main field plus the 2025-2030
    secular variation, linear in the year (the IGRF convention)."""
    from ppigrf import ppigrf as pp
    g, h = pp.read_shc(pp.shc_fn_igrf14)
    frac = (358.0 / 365.0) / 5.0
    at = lambda df, n, m: df.iloc[-2][(n, m)] + frac * (df.iloc[-1][(n, m)] - df.iloc[-2][(n, m)])
    assert str(g.index[-2])[:4] == "2025" and str(g.index[-1])[:4] == "2030", g.index
    return at(g, 1, 0), at(g, 1, 1), at(h, 1, 1)


@pytest.mark.parametrize(
    "params",
    [
        {},
        dict(field_model=1),
        dict(orbit_a=7000e3, orbit_i=np.radians(97.5), J=[[50, 3, -2], [3, 70, 1], [-2, 1, 40]], field_model=1),
        dict(orbit_a=6800e3, orbit_i=np.radians(60.0), field_model=0),
        dict(field_g10=-20000.0, field_g11=-8000.0, field_h11=6000.0, orbit_i=np.radians(10.0), field_model=1),
        dict(orbit_a=7000e3, orbit_i=np.radians(97.5), J=[[50, 3, -2], [3, 70, 1], [-2, 1, 40]]),
    ],
    ids=["default-igrf", "seed-dipole", "sso-full-J", "aligned", "strong-tilt", "sso-full-J-igrf"],
)
def test_bdot_gain_sizing_formula(params):
    """Truth: the sizing formula of MISSION.md / README, k = 4 pi/T_orb (1 + sin xi_m) J_min,
    computed here from the parameters given to the GNC (bdot_gain = 0); with the default onboard
    IGRF-14 (field_model 2) the dipole is IGRF-14's own degree 1 at the epoch, from ppigrf's
    table. Tolerance 1e-9 relative; for the seed's dipole (IGRF-13 2020) also the README's hand
    value 0.2086 N m s (to its 4 digits, 5e-5)."""
    u = gnc(bdot_gain=0.0, **params)
    try:
        if params.get("field_model", 2) == 2:
            g10, g11, h11 = igrf14_dipole_at_default_epoch()
        else:
            g10 = params.get("field_g10", G10)
            g11 = params.get("field_g11", G11)
            h11 = params.get("field_h11", H11)
        k = sizing_gain(
            params.get("orbit_a", 6878e3),
            params.get("orbit_i", np.radians(40.0)),
            np.asarray(params.get("J", J_DEFAULT), float),
            g10, g11, h11,
            aligned=params.get("field_model", 2) == 0,
        )
        got = u.get("bdot_gain_used")
        assert abs(got - k) < 1e-9 * k, f"bdot_gain_used {got} vs formula {k}"
        if params == dict(field_model=1):
            assert abs(got - 0.2086) < 5e-5, got
    finally:
        u.free()


def test_explicit_bdot_gain_is_used():
    """Truth: ICD — bdot_gain > 0 is the gain k itself. Exact."""
    u = gnc(bdot_gain=0.05)
    try:
        assert u.get("bdot_gain_used") == 0.05
    finally:
        u.free()


def bdot_run(omega, b0, duration, **params):
    """The GNC fed only a magnetometer at 10 Hz (mag_valid, mag_seq incremented, no stars) with
    the field turning in the body as for the constant body rate omega:
    b_B(t) = exp(-[omega x] t) b0. Returns t, b (fed), m_cmd, mode, bdot_gain_used."""
    omega = np.asarray(omega, float)
    b0 = np.asarray(b0, float)
    u = gnc(mag_b=b0, mag_valid=True, mag_seq=1, st_n=0, **params)
    n = int(round(duration / H))
    ts = np.arange(n + 1) * H
    bs = np.array([rot(omega, -np.linalg.norm(omega) * t) @ b0 for t in ts])
    ms = np.empty((n + 1, 3))
    modes = np.empty(n + 1)
    try:
        ms[0], modes[0] = u.get("m_cmd"), u.get("mode")
        mvr = [u.vr[x] for x in u.names("m_cmd")]
        bvr = [u.vr[x] for x in u.names("mag_b")]
        for k in range(1, n + 1):
            u.slave.setReal(bvr, list(bs[k]))
            u.set("mag_seq", k + 1)
            do_step(u)
            ms[k] = u.slave.getReal(mvr)
            modes[k] = u.get("mode")
        k_used = u.get("bdot_gain_used")
    finally:
        u.free()
    return ts, bs, ms, modes, k_used


def bdot_expected(omega, b, k, tau, mtq_max):
    """Expected dipole at a sample where b is the field: with b^ turning at w = |omega| about
    omega^, d = d(b^)/dt = -omega x b^; H(s) = s/(tau s + 1) in steady state on a vector turning
    at w is d delayed in phase by atan(w tau) and scaled by 1/sqrt(1 + (w tau)^2), i.e.
    y = (d + tau omega x d)/(1 + (w tau)^2) (evaluate H at s = -j w on the turning component;
    the constant component along omega has no derivative). m = -(k/|b|) y, then each axis
    clamped to +-mtq_max on its own (fmus/adcs_gnc/README.md, B-dot: bang-bang per axis when
    saturated). Returns (m, d, unsaturated |m|max, unsaturated |m|)."""
    w = np.linalg.norm(omega)
    bh = unit(b)
    d = -np.cross(omega, bh)
    y = (d + tau * np.cross(omega, d)) / (1.0 + (w * tau) ** 2)
    m = -(k / np.linalg.norm(b)) * y
    peak = np.abs(m).max()
    return np.clip(m, -mtq_max, mtq_max), d, peak, np.linalg.norm(m)


def bdot_tolerance(omega, tau):
    """Relative bound on |m - m_expected|/|m_expected| from the sampling: the exact first-order
    hold of the README filters the linear interpolation u_L of the 10 Hz samples of b^, which
    departs from the arc by at most r (w h)^2/8; the L-inf gain of s/(tau s + 1) is at most
    2/tau, so |dy| <= r w^2 h^2/(4 tau) against |y| = r w/sqrt(1 + (w tau)^2). The start
    transient (exp(-t/tau)) is excluded by comparing only after 20 tau (e^-20 = 2e-9)."""
    w = np.linalg.norm(omega)
    return w * H**2 * np.sqrt(1.0 + (w * tau) ** 2) / (4.0 * tau) + 1e-8


B0_BODY = np.array([2.0e-5, -1.0e-5, 3.0e-5])  # T, |b| = 37.4 uT


@pytest.mark.parametrize(
    "omega, params, saturated",
    [
        (np.array([1.0e-3, -2.0e-3, 1.5e-3]), {}, False),  # sizing gain, unsaturated
        (np.array([4e-3, 6e-3, -5e-3]), dict(bdot_gain=0.05), False),  # explicit gain
        (np.array([0.02, 0.01, -0.03]), dict(bdot_gain=0.02, bdot_tau=2.0), False),  # large phase lag
        (np.array([0.05, -0.08, 0.06]), {}, True),  # 0.11 rad/s, sizing gain: saturated
        (np.array([0.05, -0.08, 0.06]), dict(mtq_max=7.5, bdot_tau=0.2), True),
    ],
    ids=["sizing-slow", "gain-0.05", "tau-2", "saturated", "saturated-mtq7.5"],
)
def test_bdot_dipole_opposes_bhat_dot_and_follows_the_law(omega, params, saturated):
    """Truth: MISSION.md / README B-dot law m = -(k/|b|) d(b^)/dt, k = bdot_gain_used, with the
    derivative from H(s) = s/(tau s + 1), each axis clamped to +-mtq_max on its own; fed a
    field turning in the body as for the body rate omega (d(b^)/dt = -omega x b^ exactly).
    Checks, all in DETUMBLE (no stars, so the MEKF never starts) on m_cmd only:
    - m = 0 at t = 0 (the filter starts at rest) and m . d(b^)/dt < 0 at every later sample;
    - after 20 tau: unsaturated, the angle between m and -d(b^)/dt is at most the filter's phase
      lag atan(|omega| tau) + tol (a clamped axis turns m by design); m equals the closed-form
      expectation of bdot_expected within, relative to the unsaturated command,
      tol = bdot_tolerance (twice that when saturated: an axis near the limit may clamp one
      sample earlier or later);
    - unsaturated cases: max|m_i| < mtq_max; saturated ones: the law asks > mtq_max and
      max|m_i| = mtq_max to 1e-12 relative."""
    tau = params.get("bdot_tau", BDOT_TAU)
    mtq_max = params.get("mtq_max", MTQ_MAX)
    ts, bs, ms, modes, k = bdot_run(omega, B0_BODY, max(20 * tau + 10.0, 30.0), **params)
    if "bdot_gain" in params:
        assert k == params["bdot_gain"]
    assert np.all(modes == 1)
    assert np.all(ms[0] == 0.0), ms[0]
    tol = bdot_tolerance(omega, tau) * (2.0 if saturated else 1.0)
    lag = np.arctan(np.linalg.norm(omega) * tau)
    worst_rel = worst_dir = 0.0
    for t, b, m in zip(ts[1:], bs[1:], ms[1:]):
        m_exp, d, peak, raw = bdot_expected(omega, b, k, tau, mtq_max)
        assert np.dot(m, d) < 0.0, f"t = {t}: m {m} does not oppose d(b^)/dt {d}"
        if saturated:
            assert peak > mtq_max
            assert abs(np.abs(m).max() - mtq_max) <= 1e-12 * mtq_max, (t, m)
        else:
            assert peak < mtq_max and np.abs(m).max() < mtq_max, (t, m)
        if t >= 20 * tau:
            if not saturated:
                worst_dir = max(worst_dir, angle_between(m, -d) - lag)
            # the sampling error is relative to the unsaturated law; a clamped axis has none
            worst_rel = max(worst_rel, np.linalg.norm(m - m_exp) / raw)
    assert worst_dir <= tol, f"m is {worst_dir:.3e} rad beyond the phase lag {lag:.3e} rad (tol {tol:.1e})"
    assert worst_rel <= tol, f"|m - m_expected|/|m_expected| = {worst_rel:.3e} > {tol:.1e}"


def test_bdot_magnitude_scales_with_gain_and_inverse_field():
    """Truth: m = -(k/|b|) d(b^)/dt is linear in k and, for the same direction history b^(t),
    inversely proportional to |b|. Same omega, b0 scaled by 2, gain 0.05 vs 0.1: the dipoles
    after the start transient must be in ratio k2/k1 * |b1|/|b2| = 1 (and 2 for the gain alone).
    Tolerance 1e-9 relative (the filter sees the identical b^ samples)."""
    omega = np.array([2e-3, -1e-3, 3e-3])
    _, _, m1, _, _ = bdot_run(omega, B0_BODY, 10.0, bdot_gain=0.05)
    _, _, m2, _, _ = bdot_run(omega, 2 * B0_BODY, 10.0, bdot_gain=0.1)
    _, _, m3, _, _ = bdot_run(omega, B0_BODY, 10.0, bdot_gain=0.1)
    sl = slice(5, None)
    np.testing.assert_allclose(m2[sl], m1[sl], rtol=1e-9, atol=0)
    np.testing.assert_allclose(m3[sl], 2 * m1[sl], rtol=1e-9, atol=0)


# ----------------------------------------------------------------------------- synthetic truth


class Truth:
    """A rigid body with a wheel about +Z_B, integrated here (RK4, 4 sub-steps per 0.1 s),
    with the torques the GNC commanded (held over each step, as the MEKF assumes):
    J w' = m x b_B + tau_gg - w x (J w + h z) - h' z, h' = rw_torque_cmd, dA/dt = -[w x] A,
    tau_gg = 3 mu/r^3 r^_B x J r^_B at the fixed known position r_N, b_B = A b_N with b_N the
    constant aligned dipole field at r_N, B0 (R_ref/r)^3 (3 (m^.r^) r^ - m^), m^ = -Z_N
    (MISSION.md / core field model; the GNC is given field_model = 0, the same dipole).
    Observed by a fixed random sky of 3000 stars with stand-in magnitudes (the 4 brightest in the
    30 deg half-cone of the boresight +Z_B, about 200 inside) and a magnetometer."""

    def __init__(self, a0, w0, r_n, j=J_DEFAULT, h0=0.0, seed=0, sky_size=3000):
        self.a = np.array(a0, float)
        self.w = np.array(w0, float)
        self.h = float(h0)
        self.j = np.asarray(j, float)
        self.j_inv = np.linalg.inv(self.j)
        self.r_n = np.asarray(r_n, float)
        r = np.linalg.norm(self.r_n)
        self.gg = 3.0 * MU / r**3
        self.r_hat = self.r_n / r
        b0 = np.sqrt(G10**2 + G11**2 + H11**2) * 1e-9  # T
        m_hat = -EZ  # aligned dipole
        self.b_n = b0 * (R_REF / r) ** 3 * (3.0 * np.dot(m_hat, self.r_hat) * self.r_hat - m_hat)
        self.rng = np.random.default_rng(seed)
        sky_rng = np.random.default_rng(1000 + seed)
        self.sky = unit(sky_rng.normal(size=(sky_size, 3)))
        self.vmag = sky_rng.uniform(0.0, 6.0, size=sky_size)  # stand-in visual magnitudes

    def _f(self, a, w, h, m, rw):
        rb = a @ self.r_hat
        tau = np.cross(m, a @ self.b_n) + self.gg * np.cross(rb, self.j @ rb) - rw * EZ
        wdot = self.j_inv @ (tau - np.cross(w, self.j @ w + h * EZ))
        return -skew(w) @ a, wdot

    def advance(self, dt, m, rw, n=4):
        d = dt / n
        a, w, h = self.a, self.w, self.h
        for _ in range(n):
            k1a, k1w = self._f(a, w, h, m, rw)
            k2a, k2w = self._f(a + 0.5 * d * k1a, w + 0.5 * d * k1w, h + 0.5 * d * rw, m, rw)
            k3a, k3w = self._f(a + 0.5 * d * k2a, w + 0.5 * d * k2w, h + 0.5 * d * rw, m, rw)
            k4a, k4w = self._f(a + d * k3a, w + d * k3w, h + d * rw, m, rw)
            a = a + d / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a)
            w = w + d / 6.0 * (k1w + 2 * k2w + 2 * k3w + k4w)
            h = h + d * rw
            uu, _, vt = np.linalg.svd(a)
            a = uu @ vt
        self.a, self.w, self.h = a, w, h

    def stars(self, sigma):
        """The 4 brightest stars within the 30 deg half-cone of +Z_B (as the sensors unit's
        tracker), exact catalogue directions v and noisy body directions s."""
        bore_n = self.a.T @ EZ
        inside = np.flatnonzero(self.sky @ bore_n > np.cos(np.radians(30)))
        assert len(inside) >= 4, "sky too sparse"
        v = self.sky[inside[np.argsort(self.vmag[inside])[:4]]]
        s = np.array([noisy_star(self.rng, x, sigma) for x in v @ self.a.T])
        return s, v

    def mag(self, sigma):
        return self.a @ self.b_n + self.rng.normal(size=3) * sigma


R_N_FIXED = 6878e3 * np.array([np.cos(np.radians(30)), 0.0, np.sin(np.radians(30))])
# the onboard field is then the truth's (aligned dipole), and the truth's inertia is the GNC's
# own: no inertia-knowledge noise in the MEKF (mekf_inertia_sigma; its own test is
# tracks_a_tumble_with_a_wrong_inertia in fmus/adcs_gnc/src/mekf.rs)
SYNTH_PARAMS = dict(field_model=0, mekf_inertia_sigma=0.0)


def fly(truth, duration, params=None, st_sigma=10 * ARCSEC, mag_sigma=5e-9, events=True, hook=None, start=0.0):
    """Closed loop GNC FMU <-> Truth, 0.1 s steps, magnetometer every step (mag_seq),
    stars every second step (5 Hz, st_seq). Records the truth and the GNC outputs at each
    instant t_k = k h (the outputs after the step ending at t_k; the command they contain
    is the one held over [t_k, t_k + h]). `hook(k, t, inputs)` may alter the inputs. The FMU's
    clock starts at `start` (its startTime); t_k counts from there."""
    params = dict(SYNTH_PARAMS, **(params or {}))
    s, v = truth.stars(st_sigma)
    inputs = dict(mag_b=truth.mag(mag_sigma), mag_valid=True, mag_seq=1, h_rw=truth.h, r_N=truth.r_n,
                  **star_inputs(s, v, 1))
    if hook:
        hook(0, 0.0, inputs)
    u = gnc(events=events, start=start, **params, **inputs)
    outs = ["m_cmd", "rw_torque_cmd", "A_BN_est", "omega_BN_B_est", "P_diag", "tau_demand_B"]
    names = [n for b in outs for n in u.names(b)]
    vrs = [u.vr[n] for n in names]
    ivr = [u.vr[n] for n in ("mode", "qm_valid", "mekf_initialised")]
    n = int(round(duration / H))
    rec = dict(
        t=np.arange(n + 1) * H, a=np.empty((n + 1, 3, 3)), w=np.empty((n + 1, 3)), h=np.empty(n + 1),
        mag_b=np.empty((n + 1, 3)), status=np.zeros(n + 1, int),
        y=np.empty((n + 1, len(vrs))), flags=np.empty((n + 1, 3)),
    )

    def record(k, inp):
        rec["a"][k], rec["w"][k], rec["h"][k] = truth.a, truth.w, truth.h
        rec["mag_b"][k] = inp["mag_b"]
        rec["y"][k] = u.slave.getReal(vrs)
        rec["flags"][k] = [u.get("mode"), u.get("qm_valid"), u.get("mekf_initialised")]

    try:
        record(0, inputs)
        for k in range(1, n + 1):
            y = rec["y"][k - 1]
            truth.advance(H, y[0:3], y[3])
            inputs = dict(mag_b=truth.mag(mag_sigma), mag_seq=k + 1, h_rw=truth.h)
            if k % 2 == 0:
                s, v = truth.stars(st_sigma)
                inputs.update(star_inputs(s, v, k // 2 + 1))
            if hook:
                hook(k, k * H, inputs)
            set_inputs(u, **inputs)
            rec["status"][k] = do_step(u)
            record(k, inputs)
        rec["messages"] = list(u.messages)
    finally:
        u.free()
    y = rec.pop("y")
    rec["m_cmd"], rec["rw"] = y[:, 0:3], y[:, 3]
    rec["a_est"] = y[:, 4:13].reshape(-1, 3, 3)
    rec["w_est"], rec["p_diag"], rec["tau_demand"] = y[:, 13:16], y[:, 16:22], y[:, 22:25]
    f = rec.pop("flags")
    rec["mode"], rec["qm_valid"], rec["mekf_init"] = f[:, 0], f[:, 1], f[:, 2]
    rec["att_err"] = np.array([principal_angle(x, z) for x, z in zip(rec["a_est"], rec["a"])])
    rec["rate_err"] = np.linalg.norm(rec["w_est"] - rec["w"], axis=1)
    rec["att3"] = 3.0 * np.sqrt(rec["p_diag"][:, 0:3].sum(axis=1))
    rec["rate3"] = 3.0 * np.sqrt(rec["p_diag"][:, 3:6].sum(axis=1))
    return rec


A0_SYNTH = rot([0.3, -0.2, 1.0], np.radians(120.0))  # a large error about Z to the target I


@pytest.fixture(scope="module")
def slow_run():
    """|w0| = 1.1e-3 rad/s (well below handover_rate = 5e-3), 300 s."""
    truth = Truth(A0_SYNTH, [4e-4, -6e-4, 8e-4], R_N_FIXED, seed=1)
    return fly(truth, 300.0)


@pytest.fixture(scope="module")
def fast_run():
    """|w0| = 2.4e-2 rad/s (about 5x handover_rate), 120 s."""
    truth = Truth(A0_SYNTH, [0.012, -0.015, 0.014], R_N_FIXED, seed=2)
    return fly(truth, 120.0)


# ----------------------------------------------------------------------------- mode manager


def handover_conditions(r):
    """The README's handover conditions at each recorded instant, from the FMU's outputs."""
    return (r["mekf_init"] == 1) & (r["att3"] < CONV_ATT) & (r["rate3"] < CONV_RATE) & (
        np.linalg.norm(r["w_est"], axis=1) < HANDOVER_RATE)


def check_single_handover(r, dwell=HANDOVER_DWELL):
    """One switch 1 -> 2, after the conditions held without a break for `dwell` (within one
    step); returns (index of the switch, index where the unbroken run of conditions began)."""
    mode, t = r["mode"], r["t"]
    assert mode[0] == 1
    switches = np.flatnonzero(np.diff(mode) != 0) + 1
    assert len(switches) == 1, f"mode changes at t = {t[switches]}"
    k_sw = switches[0]
    assert np.all(mode[k_sw:] == 2) and np.all(mode[:k_sw] == 1)
    cond = handover_conditions(r)
    assert cond[k_sw], "switched although the conditions do not hold"
    k0 = k_sw
    while k0 > 0 and cond[k0 - 1]:
        k0 -= 1
    held = t[k_sw] - t[k0]
    assert dwell - H - 1e-9 <= held <= dwell + 1e-9, (
        f"conditions true from t = {t[k0]:.1f} s, switch at {t[k_sw]:.1f} s ({held:.2f} s)")
    # the true rate agrees: the handover was legitimate
    assert np.linalg.norm(r["w"][k_sw]) < HANDOVER_RATE
    return k_sw, k0


def test_mode_switches_to_pointing_after_the_dwell_once_converged(slow_run):
    """Truth: README mode manager — starts in DETUMBLE (1); POINTING (2) once the MEKF is
    initialised and converged (3 sqrt(tr P_aa) < mekf_converged_att = 1e-3 rad and
    3 sqrt(tr P_ww) < mekf_converged_rate = 1e-3 rad/s) and |w_est| < handover_rate = 5e-3 rad/s
    without a break for handover_dwell = 30 s; all conditions evaluated here from the FMU's own
    outputs (P_diag, omega_BN_B_est). Tolerance: the switch happens within one step (0.1 s, plus
    1e-9 s rounding) of the instant the conditions have held for 30 s; exactly one switch,
    then POINTING for the rest of the run; mode is 1 before. Here |w_est| = 0 < handover_rate
    from t = 0 but the covariance (P0: 0.2 rad/s) converges only after a few star sets, so the
    switch must come later than 30.0 s."""
    k_sw, k0 = check_single_handover(slow_run)
    assert k0 > 0 and slow_run["t"][k_sw] > HANDOVER_DWELL


def test_handover_waits_for_the_mekf():
    """Truth: README mode manager — no POINTING without an initialised, converged MEKF. No stars
    for the first 20 s (magnetometer only, slow rate): the MEKF cannot start (it starts from
    the q-method), so the dwell cannot start either; the switch comes handover_dwell = 10 s
    (parameter) after the conditions begin, i.e. after 30 s, within one step. Exact (step)."""

    def hook(k, t, inp):
        if t < 20.0 - 1e-9 and "st_n" in inp:
            inp.update(star_inputs(np.zeros((0, 3)), np.zeros((0, 3)), inp["st_seq"]))

    truth = Truth(A0_SYNTH, [4e-4, -6e-4, 8e-4], R_N_FIXED, seed=3)
    r = fly(truth, 45.0, params=dict(handover_dwell=10.0), hook=hook)
    t = r["t"]
    assert np.all(r["mekf_init"][t < 20.0 - 1e-9] == 0) and r["mekf_init"][-1] == 1
    k_sw, k0 = check_single_handover(r, dwell=10.0)
    assert t[k0] >= 20.0 - 1e-9 and t[k_sw] >= 30.0 - 1e-9
    ev = [m for s, c, m in r["messages"] if c == "logEvents"]
    assert any("MEKF initialised" in m and "t = 20.000 s" in m for m in ev), ev
    assert sum("DETUMBLE -> POINTING" in m for m in ev) == 1, ev


def test_a_start_time_changes_nothing_but_the_clock():
    """Truth: the run from t = 0 (same truth, same seed). With startTime = 86 400 s and the
    time-independent aligned field (SYNTH_PARAMS), the detumbling of fast_run's truth gives the
    same commands at the same time since the start: the GNC times the detumbling from its start
    (detumble_assist_t = (20, 40) s here, so the late wheel budget acts within the 60 s; before,
    it was full from the first step). Tolerance 1e-6 relative: the two clocks differ by rounding
    (86 400 + k h), which the magnetometer's sample interval sees."""
    runs = [fly(Truth(A0_SYNTH, [0.012, -0.015, 0.014], R_N_FIXED, seed=2), 60.0,
                params=dict(detumble_assist_t=[20.0, 40.0]), start=t0, events=False) for t0 in (0.0, 86400.0)]
    a, b = runs
    assert (a["mode"] == 1).all()  # DETUMBLE throughout
    t = a["t"]
    assert np.all(a["rw"][t < 19.95] == 0.0) and np.any(a["rw"][t > 20.05] != 0.0)
    for k in ("rw", "m_cmd", "w_est"):
        scale = np.max(np.abs(a[k]))
        np.testing.assert_allclose(b[k], a[k], rtol=0, atol=1e-6 * scale, err_msg=k)


def test_mode_switch_is_logged_with_its_reason(slow_run):
    """Truth: issue 4 / README — the switch and its reason are logged (logEvents, debug logging
    on): one message naming DETUMBLE -> POINTING, handover_rate, handover_dwell and the MEKF
    convergence, at the switch time (t = ... s, to the printed 3 decimals)."""
    r = slow_run
    k_sw = int(np.flatnonzero(np.diff(r["mode"]) != 0)[0] + 1)
    # the mode switches (the slew that may follow has its own "POINTING: slew starts" event)
    ev = [m for s, c, m in r["messages"] if c == "logEvents" and "POINTING" in m and " -> " in m]
    assert len(ev) == 1, ev
    msg = ev[0]
    for word in ("DETUMBLE -> POINTING", "handover_rate", "handover_dwell", "MEKF converged"):
        assert word in msg, msg
    assert f"t = {r['t'][k_sw]:.3f} s" in msg, (msg, r["t"][k_sw])
    assert any("MEKF initialised" in m for s, c, m in r["messages"] if c == "logEvents")


def test_mode_stays_detumble_at_a_large_rate(fast_run):
    """Truth: README mode manager — |w_est| above handover_rate never starts the dwell.
    The MEKF is converged (3-sigma bounds below 1e-3 after 20 s) and estimates the true rate
    (< 1e-5 rad/s), so the rate is the reason it stays; the true rate stays above 5e-3 rad/s.
    Exact: mode 1 at every step, no DETUMBLE -> POINTING message."""
    r = fast_run
    assert np.all(r["mode"] == 1)
    late = r["t"] >= 20.0
    assert np.all(r["att3"][late] < CONV_ATT) and np.all(r["rate3"][late] < CONV_RATE)
    assert np.all(np.linalg.norm(r["w_est"][late], axis=1) > HANDOVER_RATE)
    assert np.all(np.linalg.norm(r["w"], axis=1) > HANDOVER_RATE)
    assert not [m for _, _, m in r["messages"] if "POINTING" in m]


def test_mode_switch_not_before_mekf_starts():
    """Truth: README — POINTING needs an initialised MEKF. Without stars (no q-method, so no
    MEKF) but with a still field (|d(b^)/dt| = 0), 60 s > handover_dwell: mode stays 1,
    mekf_initialised false, attitude and rate outputs identity / zero (README). Exact."""
    u = gnc(mag_b=B0_BODY, mag_valid=True, mag_seq=1, st_n=0, handover_dwell=5.0)
    try:
        for k in range(600):
            u.set("mag_seq", k + 2)
            do_step(u)
            assert u.get("mode") == 1
        assert u.get("mekf_initialised") == 0.0
        assert np.array_equal(u.get("A_BN_est"), np.eye(3))
        assert np.array_equal(u.get("omega_BN_B_est"), np.zeros(3))
    finally:
        u.free()


# ----------------------------------------------------------------------------- MEKF


@pytest.mark.parametrize("which", ["slow_run", "fast_run"])
def test_mekf_converges_to_the_synthetic_truth(which, request):
    """Truth: the synthetic trajectory integrated here (Truth), observed with 10" stars at 5 Hz
    and a 5 nT magnetometer at 10 Hz (numpy, seeded); the MEKF starts from the q-method with
    rate 0. Issue 4 / MISSION.md goals: after convergence (t >= 60 s) the attitude error
    (principal angle of A_BN_est vs the true A) stays < 0.01 deg and the rate error
    |omega_BN_B_est - w| < 1e-5 rad/s at every step (the max, stricter than the p99.73 goal).
    The slow run includes the handover and the POINTING slew (commanded torques, wheel), the
    fast one a saturated B-dot at 0.024 rad/s. Also: mekf_initialised from t = 0, and the
    filter's 3-sigma bound covers the attitude error (3 sqrt(tr P_aa) > error, t >= 60 s)."""
    r = request.getfixturevalue(which)
    assert np.all(r["mekf_init"] == 1)
    late = r["t"] >= 60.0
    att_max = np.degrees(r["att_err"][late].max())
    rate_max = r["rate_err"][late].max()
    assert att_max < 0.01, f"attitude error up to {att_max:.2e} deg"
    assert rate_max < 1e-5, f"rate error up to {rate_max:.2e} rad/s"
    assert np.mean(r["att_err"][late] < r["att3"][late]) > 0.99


# ----------------------------------------------------------------------------- pointing


def test_pointing_allocation_through_the_fmu(slow_run):
    """Truth: README allocation — in POINTING m_cmd = b x tau_m/|b|^2 with the measured field
    (so m . b = 0), scaled keeping the direction; the wheel command rw_torque_cmd is clamped to
    +-rw_torque_max; and unless clamped the wheel takes the Z balance
    rw = (m x b)_z - tau_demand_z (the body feels tau_demand_z about Z).
    Tolerances: |m . b| <= 1e-9 |m||b| (issue brief); |rw| <= rw_torque_max (exactly, plus
    1e-15 N m; the clamp itself is exercised in test_wheel_command_is_clamped_in_pointing);
    max|m_i| <= mtq_max; Z balance 1e-9 relative to max(|tau_z|, |(m x b)_z|)."""
    r = slow_run
    pts = np.flatnonzero(r["mode"] == 2)
    assert len(pts) > 1000
    rw, m, b = r["rw"][pts], r["m_cmd"][pts], r["mag_b"][pts]
    nm = np.linalg.norm(m, axis=1)
    nb = np.linalg.norm(b, axis=1)
    dots = np.abs(np.einsum("ki,ki->k", m, b))
    assert np.all(dots <= 1e-9 * nm * nb), f"worst |m.b|/(|m||b|) = {np.max(dots / (nm * nb + 1e-300)):.2e}"
    assert np.all(np.abs(rw) <= RW_TORQUE_MAX + 1e-15), np.abs(rw).max()
    assert np.all(np.abs(m) <= MTQ_MAX * (1 + 1e-12))
    assert np.all(np.isfinite(r["tau_demand"][pts]))
    mz = np.cross(m, b)[:, 2]
    tz = r["tau_demand"][pts, 2]
    free = np.abs(rw) < RW_TORQUE_MAX * (1 - 1e-9)
    assert free.sum() > 100
    scale = np.maximum(np.abs(tz), np.abs(mz))[free]
    assert np.all(np.abs(mz[free] - rw[free] - tz[free]) <= 1e-9 * scale + 1e-18)


def test_pointing_in_detumble_demands_nothing(slow_run):
    """Truth: README outputs — tau_demand_B is the POINTING demand, zero in DETUMBLE. Exact."""
    r = slow_run
    assert np.all(r["tau_demand"][r["mode"] == 1] == 0.0)


# ----------------------------------------------------------------------------- bad input


def stars_for(a, rng, n=4):
    s = cone_vectors(rng, n, np.radians(30))
    return s, s @ a


def test_too_few_stars_warn_once_and_fall_back_safely():
    """Truth: issue 4 / README "Safe behaviour on bad input" — fewer than 2 valid stars gives
    qm_valid = false and one warning when the problem begins (fmi2DoStep returns fmi2Warning = 1,
    the message has status 1, category logStatusWarning, and names the count), not repeated
    while it lasts, logged again at a new occurrence. The MEKF, once initialised, goes on (its
    outputs stay finite and it stays initialised). Exact."""
    rng = np.random.default_rng(21)
    a = random_rotation(rng)
    s, v = stars_for(a, rng)
    u = gnc(mag_b=B0_BODY, mag_valid=True, mag_seq=1, **star_inputs(s, v, 1))
    try:
        assert do_step(u) == FMI2_OK
        seq = 2
        for n in (1, 0):
            since = len(u.messages)
            statuses = []
            for _ in range(5):
                seq += 1
                set_inputs(u, **star_inputs(s[:n], v[:n], seq))
                statuses.append(do_step(u))
                assert u.get("qm_valid") == 0.0
            assert statuses == [FMI2_WARNING] + [FMI2_OK] * 4, statuses
            w = warnings_of(u, since)
            assert len(w) == 1, w
            status, category, text = w[0]
            assert category == "logStatusWarning"
            assert f"{n} valid star" in text and "qm_valid = false" in text, text
            assert u.get("mekf_initialised") == 1.0
            assert np.all(np.isfinite(u.get("A_BN_est"))) and np.all(np.isfinite(u.get("m_cmd")))
            # back to 4 stars between the two occurrences: no warning
            seq += 1
            set_inputs(u, **star_inputs(s, v, seq))
            assert do_step(u) == FMI2_OK and u.get("qm_valid") == 1.0
    finally:
        u.free()


def exit_init_status(u):
    """fmi2ExitInitializationMode returning the FMI status (fmpy's hides fmi2Warning)."""
    return u.slave.fmi2ExitInitializationMode(u.slave.component)


@pytest.mark.parametrize("n_stars", [0, 1])
def test_attitude_unknown_gives_zero_wheel_torque(n_stars):
    """Truth: README — no MEKF (never 2 stars, so no q-method to start it) means no
    attitude: zero wheel torque, mode DETUMBLE, A_BN_est = I; fewer than 2 stars at the start
    is normal operation (issue #15, OMSimulator fails on any status but fmi2OK there):
    fmi2ExitInitializationMode answers fmi2OK and logs it as an event (status 0, logEvents),
    no warning; never a crash over 60 s of a turning field (B-dot still commands a finite
    dipole within mtq_max). Exact."""
    rng = np.random.default_rng(22)
    a = random_rotation(rng)
    s, v = stars_for(a, rng, 1)
    s, v = s[:n_stars], v[:n_stars]
    omega = np.array([0.01, -0.02, 0.015])
    u = Unit("adcs_gnc")
    u.slave.setDebugLogging(True, ["logEvents"])
    u.slave.setupExperiment(startTime=0.0)
    set_inputs(u, mag_b=B0_BODY, mag_valid=True, mag_seq=1, **star_inputs(s, v, 1))
    u.slave.enterInitializationMode()
    try:
        assert exit_init_status(u) == FMI2_OK
        u.time = 0.0
        assert warnings_of(u) == [], warnings_of(u)
        ev = [(st, c, m) for st, c, m in u.messages if f"{n_stars} valid star" in m]
        assert len(ev) == 1 and ev[0][:2] == (FMI2_OK, "logEvents") and "qm_valid = false" in ev[0][2], ev
        for k in range(1, 601):
            t = k * H
            set_inputs(u, mag_b=rot(omega, -np.linalg.norm(omega) * t) @ B0_BODY, mag_seq=k + 1,
                       **star_inputs(s, v, k // 2 + 1))
            do_step(u)
            assert u.get("rw_torque_cmd") == 0.0
            assert u.get("mode") == 1 and u.get("mekf_initialised") == 0.0
            m = u.get("m_cmd")
            assert np.all(np.isfinite(m)) and np.abs(m).max() <= MTQ_MAX * (1 + 1e-12)
        assert np.abs(u.get("m_cmd")).max() > 0.0  # B-dot works without attitude
        assert np.array_equal(u.get("A_BN_est"), np.eye(3))
    finally:
        u.free()


@pytest.mark.parametrize(
    "bad",
    [
        dict(mag_b=np.zeros(3)),
        dict(mag_b=np.array([5e-8, 0.0, 0.0])),  # below the documented 1e-7 T "no field"
        dict(mag_valid=False),
    ],
    ids=["zero-field", "tiny-field", "mag-invalid"],
)
def test_no_field_gives_zero_dipole_and_one_warning(bad):
    """Truth: issue 4 / README — a zero (< 1e-7 T) or invalid field gives a zero dipole from the
    sample on, one warning when it begins (fmi2DoStep returns fmi2Warning = 1, status 1,
    category logStatusWarning, naming the magnetometer), not repeated while it lasts; when good
    samples return the B-dot filter restarts at rest (first dipole 0, then the law again:
    m . d(b^)/dt < 0). All in DETUMBLE on m_cmd. Exact."""
    omega = np.array([0.01, -0.02, 0.015])
    u = gnc(mag_b=B0_BODY, mag_valid=True, mag_seq=1, st_n=0)
    try:
        seq = 1

        def feed(k, **over):
            nonlocal seq
            seq += 1
            b = rot(omega, -np.linalg.norm(omega) * k * H) @ B0_BODY
            inp = dict(mag_b=b, mag_valid=True, mag_seq=seq)
            inp.update(over)
            set_inputs(u, **inp)
            return do_step(u), b

        for k in range(1, 31):
            feed(k)
        assert np.abs(u.get("m_cmd")).max() > 0.0
        since = len(u.messages)
        statuses = []
        for k in range(31, 51):
            st, _ = feed(k, **bad)
            statuses.append(st)
            assert np.array_equal(u.get("m_cmd"), np.zeros(3)), u.get("m_cmd")
        assert statuses == [FMI2_WARNING] + [FMI2_OK] * 19, statuses
        w = warnings_of(u, since)
        assert len(w) == 1 and w[0][1] == "logStatusWarning" and "magnetometer" in w[0][2], w
        st, _ = feed(51)
        assert st == FMI2_OK
        assert np.array_equal(u.get("m_cmd"), np.zeros(3))  # filter restarted at rest
        for k in range(52, 60):
            feed(k)
            b = rot(omega, -np.linalg.norm(omega) * k * H) @ B0_BODY
            assert np.dot(u.get("m_cmd"), -np.cross(omega, unit(b))) < 0.0
    finally:
        u.free()


def test_stale_field_is_not_used_for_commands():
    """Truth: README — a field older than 1 s is not used for commands. With mag_seq held (no
    new sample; the held values are not new) the dipole is the last B-dot command up to 1 s
    after the last sample and zero after it. Exact (steps of 0.1 s: zero from 1.1 s on,
    allowing one step of rounding)."""
    omega = np.array([0.01, -0.02, 0.015])
    u = gnc(mag_b=B0_BODY, mag_valid=True, mag_seq=1, st_n=0)
    try:
        for k in range(1, 31):
            set_inputs(u, mag_b=rot(omega, -np.linalg.norm(omega) * k * H) @ B0_BODY, mag_seq=k + 1)
            do_step(u)
        m_last = u.get("m_cmd")
        assert np.abs(m_last).max() > 0
        for j in range(1, 16):
            do_step(u)
            m = u.get("m_cmd")
            if j <= 9:
                assert np.array_equal(m, m_last), (j, m)
            elif j >= 11:
                assert np.array_equal(m, np.zeros(3)), (j, m)
    finally:
        u.free()


def pointing_instance_run(hook=None, duration=80.0, params=None, a0=None):
    """A short closed loop that reaches POINTING quickly (handover_dwell = 0) at a slow rate."""
    truth = Truth(rot([1, 1, 0], 0.3) if a0 is None else a0, [3e-4, -2e-4, 4e-4], R_N_FIXED, seed=5)
    return fly(truth, duration, params=dict(dict(handover_dwell=0.0), **(params or {})), hook=hook)


def test_wheel_command_is_clamped_in_pointing():
    """Truth: README allocation — rw_torque_cmd is clamped to +-rw_torque_max. A 150 deg error
    about Z with rw_torque_max = 2e-3 N m (the Z slew asks up to kd_z * 5e-3 = 30 mN m):
    |rw| <= 2e-3 N m at every step (plus 1e-18), and the clamp is reached. Exact."""
    r = pointing_instance_run(duration=40.0, params=dict(rw_torque_max=2e-3), a0=rot([0, 0, 1], np.radians(150)))
    pts = r["mode"] == 2
    assert pts.sum() > 300
    rw = np.abs(r["rw"][pts])
    assert np.all(rw <= 2e-3 + 1e-18), rw.max()
    assert np.any(rw >= 2e-3 * (1 - 1e-12)), rw.max()


def test_bad_measurements_in_pointing_stay_safe():
    """Truth: README safe behaviour, in POINTING: stars drop to 1 then 0 for 10 s each (one
    occurrence of "fewer than 2 stars": the MEKF goes on with single stars, then the
    magnetometer), then the field is zero for 10 s (zero dipole, the wheel still commanded
    within +-rw_torque_max), then all is good again. Each occurrence: one warning (fmi2DoStep
    returns fmi2Warning = 1 once, category logStatusWarning), not repeated. Never a crash,
    every output finite; the attitude estimate stays within 0.05 deg of the truth through the
    gaps (slow rate, known torques). Exact except that bound."""

    def hook(k, t, inp):
        if 40.0 <= t < 50.0 and "st_n" in inp:
            inp.update(star_inputs(inp["st_s"][:1], inp["st_v"][:1], inp["st_seq"]))
        if 50.0 <= t < 60.0 and "st_n" in inp:
            inp.update(star_inputs(np.zeros((0, 3)), np.zeros((0, 3)), inp["st_seq"]))
        if 60.0 <= t < 70.0:
            inp["mag_b"] = np.zeros(3)

    r = pointing_instance_run(hook)
    t = r["t"]
    assert r["mode"][t >= 20.0].min() == 2  # reached POINTING and stayed
    zero_field = (t > 60.0 - 1e-9) & (t < 70.0 - 1e-9)
    assert np.all(r["m_cmd"][zero_field] == 0.0)
    assert np.all(np.abs(r["rw"]) <= RW_TORQUE_MAX + 1e-15)
    for key in ("m_cmd", "rw", "a_est", "w_est", "p_diag", "tau_demand"):
        assert np.all(np.isfinite(r[key])), key
    assert np.degrees(r["att_err"][t >= 20.0].max()) < 0.05, np.degrees(r["att_err"][t >= 20.0].max())
    warn = [(s, c, m) for s, c, m in r["messages"] if s == FMI2_WARNING]
    assert all(c == "logStatusWarning" for _, c, _ in warn)
    texts = [m for _, _, m in warn]
    assert len(texts) == 2, texts
    assert "t = 40.000 s: 1 valid star" in texts[0], texts
    assert "t = 60.000 s: magnetometer" in texts[1], texts
    assert np.array_equal(np.flatnonzero(r["status"] == FMI2_WARNING), [400, 600]), np.flatnonzero(r["status"])


def test_issue15_tachometer_glitch_does_not_poison_the_gnc():
    """Truth: issue #15, "GNC, high", through the packaged FMU — every step k the stars
    x, y, z, (0.6, 0.8, 0) in both frames (attitude I), st_seq = mag_seq = k + 1, mag_valid,
    mag_b = (2e-5, -1e-5, 3e-5) T, h_rw = 1e5 N m s for k = 50..52 (0 otherwise),
    fmi2DoStep(0.1 k, 0.1). Before: A_BN_est, omega_BN_B_est and P_diag NaN after 1000 steps,
    every status fmi2OK, nothing logged. Now: the reading is refused with one warning at
    k = 50 naming h_rw (that step answers fmi2Warning), every output finite at every step, and
    at the end the MEKF is initialised at the identity (< 1e-6 rad) with P_diag > 0. In the
    reproduction's world, the seed's (the tilted dipole onboard on the seed's Earth): the fixed
    mag_b's pull on the estimate is that world's (with the default IGRF onboard, 1.3e-6 rad)."""
    stars = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.6, 0.8, 0]])
    u = gnc(mag_b=B0_BODY, mag_valid=True, mag_seq=0, field_model=1, earth_orientation=0)
    outs = [n for b in ("m_cmd", "rw_torque_cmd", "A_BN_est", "omega_BN_B_est", "P_diag", "tau_demand_B")
            for n in u.names(b)]
    vrs = [u.vr[n] for n in outs]
    try:
        h_rw_warnings = []
        for k in range(1000):
            set_inputs(u, st_n=4, st_s=stars, st_v=stars, st_seq=k + 1, mag_seq=k + 1, mag_valid=True, mag_b=B0_BODY,
                       h_rw=1e5 if 50 <= k <= 52 else 0.0)
            since = len(u.messages)
            u.time = 0.1 * k
            status = do_step(u)
            assert status in (FMI2_OK, FMI2_WARNING), (k, status)
            assert np.all(np.isfinite(u.slave.getReal(vrs))), k
            h_rw_warnings += [(k, status, m) for _, _, m in warnings_of(u, since) if "h_rw" in m]
        assert len(h_rw_warnings) == 1 and h_rw_warnings[0][:2] == (50, FMI2_WARNING), h_rw_warnings
        assert "refused" in h_rw_warnings[0][2], h_rw_warnings
        assert u.get("mekf_initialised") == 1.0 and u.get("qm_valid") == 1.0
        assert principal_angle(u.get("A_BN_est"), np.eye(3)) < 1e-6
        assert np.all(u.get("P_diag") > 0.0)
    finally:
        u.free()


def test_issue15_field_of_minus_one_tesla_is_refused():
    """Truth: issue #15, "the same in the closed loop with mag_b[2] held at -1 T", on this
    file's closed loop in POINTING: mag_b[2] = -1 T from 40 s to 50 s. Before: NaN outputs with
    fmi2OK. Now: every output finite, one warning (fmi2Warning at 40 s only) naming the
    magnetometer and the bound 1e-3 T, zero dipole while it lasts, and the attitude estimate
    within 0.05 deg of the truth throughout (the bound of test_bad_measurements_in_pointing_stay_safe)."""

    def hook(k, t, inp):
        if 40.0 <= t < 50.0:
            inp["mag_b"] = np.array([inp["mag_b"][0], -1.0, inp["mag_b"][2]])

    r = pointing_instance_run(hook)
    t = r["t"]
    for key in ("m_cmd", "rw", "a_est", "w_est", "p_diag", "tau_demand"):
        assert np.all(np.isfinite(r[key])), key
    held = (t > 40.0 - 1e-9) & (t < 50.0 - 1e-9)
    assert np.all(r["m_cmd"][held] == 0.0)
    warn = [m for s, c, m in r["messages"] if s == FMI2_WARNING]
    assert len(warn) == 1 and "t = 40.000 s: magnetometer" in warn[0] and "1e-3 T" in warn[0], warn
    assert np.array_equal(np.flatnonzero(r["status"] == FMI2_WARNING), [400]), np.flatnonzero(r["status"])
    assert np.degrees(r["att_err"][t >= 20.0].max()) < 0.05, np.degrees(r["att_err"][t >= 20.0].max())


@pytest.mark.parametrize(
    "name, value",
    [
        ("mag_b[1]", float("nan")),
        ("mag_b[3]", float("inf")),
        ("st_s[2,3]", float("nan")),
        ("st_v[4,1]", float("-inf")),
        ("h_rw", float("nan")),
        ("r_N[2]", float("nan")),
    ],
)
def test_non_finite_measurement_is_refused_by_the_export_layer(name, value):
    """Truth: the export layer (ICD conventions, brief) refuses a non-finite fmi2SetReal with
    fmi2Error and a log line (status 3, logStatusError) naming the variable and saying it must
    be finite; the value is not stored (the input reads back its previous value), the outputs
    computed before stay readable and unchanged, and the instance does not crash: further
    stepping is refused with an error, fmi2Reset and a new initialisation give the same outputs
    as the first run (bit for bit, same inputs). Exact."""
    rng = np.random.default_rng(31)
    a = random_rotation(rng)
    s, v = stars_for(a, rng)
    inputs0 = dict(mag_b=B0_BODY, mag_valid=True, mag_seq=1, **star_inputs(s, v, 1))
    names = ("m_cmd", "rw_torque_cmd", "A_BN_est", "omega_BN_B_est", "P_diag", "mode")
    u = gnc(**inputs0)
    try:
        do_step(u)
        outs = {n: u.get(n) for n in names}
        assert all(np.all(np.isfinite(x)) for x in outs.values())
        before = u.slave.getReal([u.vr[name]])[0]
        since = len(u.messages)
        with pytest.raises(FMICallException) as exc:
            u.slave.setReal([u.vr[name]], [value])
        assert "status 3" in str(exc.value)
        e = errors_of(u, since)
        assert e and e[0][1] == "logStatusError", u.messages[since:]
        text = e[0][2]
        assert name in text and "finite" in text, text
        assert u.slave.getReal([u.vr[name]])[0] == before
        for n, val in outs.items():
            assert np.array_equal(u.get(n), val), n
        with pytest.raises(FMICallException):
            do_step(u)
        u.slave.reset()
        u.init(**inputs0)
        assert do_step(u) == FMI2_OK
        for n, val in outs.items():
            assert np.array_equal(u.get(n), val), n
    finally:
        u.free()


@pytest.mark.parametrize(
    "params, variable, words",
    [
        (dict(J=np.diag([62.46, -81.04, 62.45])), "J", "positive definite"),
        (dict(J=np.diag([62.46, 81.04, 0.0])), "J", "positive definite"),
        (dict(J=[[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), "J", "positive definite"),  # positive diagonal
        (dict(J=[[60.0, 1.0, 0.0], [0.0, 80.0, 0.0], [0.0, 0.0, 60.0]]), "J", "symmetric"),
        (dict(kp=[0.04, 0.0, 0.16]), "kp[2]", "> 0"),
        (dict(kp=[0.04, 0.04, -0.16]), "kp[3]", "> 0"),
        (dict(kd=[0.0, 3.3, 6.0]), "kd[1]", "> 0"),
        (dict(kd=[3.3, -3.3, 6.0]), "kd[2]", "> 0"),
    ],
    ids=["J-negative", "J-singular", "J-indefinite", "J-asymmetric", "kp2-zero", "kp3-negative",
         "kd1-zero", "kd2-negative"],
)
def test_bad_parameters_are_refused_at_initialisation(params, variable, words):
    """Truth: ICD / README params — the inertia must be symmetric positive definite (the
    indefinite case has a positive diagonal, so only an eigenvalue test refuses it), kp and kd
    finite and > 0. Refused during initialisation with fmi2Error, the log (status 3,
    logStatusError) naming the variable in backquotes as the README's ParamError prints it and
    what is allowed; the refused instance then refuses fmi2DoStep (no crash) and frees cleanly."""
    u = Unit("adcs_gnc")
    try:
        with pytest.raises(FMICallException):
            u.init(**params)
        e = errors_of(u)
        assert e, u.messages
        text = " ".join(m for _, _, m in e)
        assert all(c == "logStatusError" for _, c, _ in e)
        assert f"`{variable}`" in text and words in text, text
        with pytest.raises(FMICallException):
            do_step(u)
    finally:
        u.slave.freeInstance()
