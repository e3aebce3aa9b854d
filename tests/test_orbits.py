"""Cross-checks of the plant's J2 and SGP4 orbit models (fmus/adcs_plant/src/orbit_j2.rs and
orbit_sgp4.rs) against independent truth, through the `orbit_points` example program:

* J2: scipy's DOP853 (rtol 1e-12, atol 1e-6) of the J2 force written here, < 1 m after one
  orbit; the nodal regression rate over 10 orbits against the secular
  dOmega/dt = -3/2 n J2 (R/p)^2 cos i, < 1 %.
* SGP4: Vallado's reference code (the `sgp4` package, C++, WGS72) on the TLEs of its
  verification file SGP4-VER.TLE at the file's tsince lists: TEME positions < 1 m. Cases the
  Rust `sgp4` crate (or our TLE checks) refuse are skipped with the reason.
* TEME -> GCRF: astropy's TEME -> GCRS (built-in models, no downloads) < 1e-6 rad, for
  2000-2050; and end to end (Rust SGP4 + frame vs Vallado's SGP4 + astropy), velocity included.

Run from the workspace root: `.venv/bin/python -m pytest -q tests/test_orbits.py`.
"""

import os
import pathlib
import warnings

import numpy as np
import pytest

from rust_examples import run_example

MU = 3.986004418e14  # m^3/s^2, fmus/core/src/constants.rs
R_EARTH = 6378.137e3  # m
J2 = 1.08262668e-3
EPOCH_JD = 2461034.5  # the FMU's default epoch_jd (UTC)


def run_points(commands):
    """Runs the example on `commands` (one a line); returns one list of output lines each."""
    proc = run_example("adcs_plant", "orbit_points", "\n".join(commands) + "\n", timeout=1200)
    assert proc.returncode == 0, proc.stderr
    blocks, current = [], []
    for line in proc.stdout.splitlines():
        if line == "end":
            blocks.append(current)
            current = []
        else:
            current.append(line)
    assert len(blocks) == len(commands), proc.stdout[-2000:]
    return blocks


def rows(block):
    """The numeric rows of a block (no error lines) as an array."""
    assert block and not block[0].startswith("error"), block
    return np.array([[float(x) for x in line.split()] for line in block])


# ---------------------------------------------------------------------------------------------
# J2


def elements_to_rv(a, e, i, raan, argp, nu):
    """Osculating elements -> r, v (inertial), written here from the perifocal formulas."""
    p = a * (1 - e * e)
    r_pf = p / (1 + e * np.cos(nu)) * np.array([np.cos(nu), np.sin(nu), 0.0])
    v_pf = np.sqrt(MU / p) * np.array([-np.sin(nu), e + np.cos(nu), 0.0])

    def r3(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])

    def r1(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])

    q = r3(raan) @ r1(i) @ r3(argp)
    return q @ r_pf, q @ v_pf


def j2_rhs(_t, y, j2=J2):
    """Two-body + J2 (pole along Z), the classic component form of the textbooks."""
    x, yy, z = y[:3]
    r2 = x * x + yy * yy + z * z
    r = np.sqrt(r2)
    k = 1.5 * j2 * (R_EARTH / r) ** 2
    zz = 5 * z * z / r2
    f = -MU / r**3
    acc = [f * x * (1 + k * (1 - zz)), f * yy * (1 + k * (1 - zz)), f * z * (1 + k * (3 - zz))]
    return np.concatenate([y[3:], acc])


J2_CASES = {
    "default LEO 6878 km e 0.02 i 40": (6878.0e3, 0.02, np.radians(40.0), 0.0, 0.0, 0.0),
    "7200 km e 0.1 i 63": (7.2e6, 0.1, 1.1, 0.4, 2.0, 0.7),
    "sun-synchronous 7078 km i 98": (7078.0e3, 0.001, np.radians(98.2), 2.0, 1.0, 3.0),
    "HEO 26000 km e 0.7": (2.6e7, 0.7, np.radians(63.4), 1.0, 4.7, 0.3),
}


@pytest.mark.parametrize("name", list(J2_CASES))
def test_j2_against_dop853(name):
    from scipy.integrate import solve_ivp

    el = J2_CASES[name]
    a = el[0]
    period = 2 * np.pi * np.sqrt(a**3 / MU)
    times = [0.0, period / 3, 0.5 * period + 0.123, period, 10 * period]
    [block] = run_points(["j2 " + " ".join(repr(float(x)) for x in (*el, J2, *times))])
    got = rows(block)
    r0, v0 = elements_to_rv(*el)
    # the same initial state from the elements
    assert np.linalg.norm(got[0, 1:4] - r0) < 1e-6 and np.linalg.norm(got[0, 4:7] - v0) < 1e-9
    y0 = np.concatenate([r0, v0])
    sol = solve_ivp(j2_rhs, (0, times[-1]), y0, method="DOP853", rtol=1e-12, atol=1e-6, t_eval=times)
    assert sol.success
    err = np.linalg.norm(got[:, 1:4] - sol.y[:3].T, axis=1)
    err_v = np.linalg.norm(got[:, 4:7] - sol.y[3:].T, axis=1)
    print(f"{name}: |dr| after 1/3, 1/2, 1, 10 orbits = {err[1:]} m, |dv| = {err_v[1:]} m/s")
    assert err[3] < 1.0, f"after one orbit {err[3]} m"
    assert err[4] < 10.0, f"after ten orbits {err[4]} m"
    # J2 does move the orbit: the reference is not the two-body orbit
    sol0 = solve_ivp(lambda t, y: j2_rhs(t, y, 0.0), (0, period), y0, method="DOP853", rtol=1e-12, atol=1e-6)
    assert np.linalg.norm(sol0.y[:3, -1] - sol.y[:3, 3]) > 100.0


@pytest.mark.parametrize("name", [n for n in J2_CASES if "HEO" not in n])
def test_j2_nodal_regression_rate(name):
    el = J2_CASES[name]
    a, e, inc = el[:3]
    period = 2 * np.pi * np.sqrt(a**3 / MU)
    t = np.linspace(0.0, 10 * period, 2001)
    [block] = run_points(["j2 " + " ".join(repr(float(x)) for x in (*el, J2, *t))])
    got = rows(block)
    h = np.cross(got[:, 1:4], got[:, 4:7])
    raan = np.unwrap(np.arctan2(h[:, 0], -h[:, 1]))
    rate = np.polyfit(t, raan, 1)[0]
    n = np.sqrt(MU / a**3)
    p = a * (1 - e * e)
    secular = -1.5 * n * J2 * (R_EARTH / p) ** 2 * np.cos(inc)
    rel = abs(rate / secular - 1)
    deg_day = np.degrees(86400.0)
    print(f"{name}: dOmega/dt = {rate * deg_day:.6f} deg/day, secular {secular * deg_day:.6f}, rel {rel:.2e}")
    assert rel < 0.01


# ---------------------------------------------------------------------------------------------
# SGP4 against Vallado's code


def verification_cases():
    """(label, line1, line2, tsince list [min]) of SGP4-VER.TLE."""
    import sgp4

    path = pathlib.Path(os.path.dirname(sgp4.__file__)) / "SGP4-VER.TLE"
    lines = [ln.rstrip("\n") for ln in path.read_text().splitlines() if ln[:2] in ("1 ", "2 ")]
    cases = []
    for k in range(0, len(lines), 2):
        l1, l2 = lines[k], lines[k + 1]
        start, stop, step = (float(x) for x in l2[69:].split())
        ts = [float(t) for t in np.arange(start, stop, step)]
        if not ts or abs(ts[-1] - stop) > 1e-9:
            ts.append(stop)
        cases.append((f"{k // 2:02d}-{l1[2:7].strip()}", l1[:69], l2[:69], ts))
    return cases


CASES = verification_cases()


@pytest.fixture(scope="module")
def rust_teme():
    cmds = [f"sgp4_teme {l1} | {l2} | " + " ".join(repr(t) for t in ts) for _, l1, l2, ts in CASES]
    return dict(zip([c[0] for c in CASES], run_points(cmds)))


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_sgp4_teme_against_vallado(case, rust_teme):
    from sgp4.api import Satrec

    label, l1, l2, ts = case
    block = rust_teme[label]
    if block and block[0].startswith("error"):
        pytest.skip(f"refused by the Rust side: {block[0][6:]}")
    sat = Satrec.twoline2rv(l1, l2)  # WGS72, opsmode 'i'
    worst_r = worst_v = 0.0
    compared = 0
    for t, line in zip(ts, block):
        words = line.split()
        assert abs(float(words[0]) - t) < 1e-9
        e, r_km, v_km_s = sat.sgp4_tsince(t)
        rust_error = words[1] == "error"
        if e != 0 or rust_error:
            # both sides must agree that the orbit has failed (Vallado's error codes: 1 mean
            # elements, 3 perturbed eccentricity, 4 semi-latus rectum, 6 decayed)
            assert e != 0 and rust_error, f"{label} t = {t} min: Vallado error {e}, Rust: {line}"
            continue
        x = np.array([float(w) for w in words[1:]])
        worst_r = max(worst_r, np.linalg.norm(x[:3] - 1e3 * np.array(r_km)))
        worst_v = max(worst_v, np.linalg.norm(x[3:] - 1e3 * np.array(v_km_s)))
        compared += 1
    print(f"{label}: {compared} times, worst |dr| = {worst_r:.3e} m, |dv| = {worst_v:.3e} m/s")
    assert compared > 0
    assert worst_r < 1.0 and worst_v < 1e-3


# ---------------------------------------------------------------------------------------------
# TEME -> GCRF against astropy


@pytest.fixture(scope="module")
def astropy_offline():
    from astropy.utils import iers

    iers.conf.auto_download = False
    iers.conf.iers_degraded_accuracy = "ignore"
    return iers


def astropy_teme_to_gcrs(jd_utc, r_m, v_m_s):
    import astropy.units as u
    from astropy.coordinates import GCRS, TEME, CartesianDifferential, CartesianRepresentation
    from astropy.time import Time

    t = Time(jd_utc, format="jd", scale="utc")
    rep = CartesianRepresentation(*r_m, unit=u.m, differentials=CartesianDifferential(*v_m_s, unit=u.m / u.s))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # dates beyond the bundled IERS tables
        c = TEME(rep, obstime=t).transform_to(GCRS(obstime=t))
        return c.cartesian.xyz.to_value(u.m), c.velocity.d_xyz.to_value(u.m / u.s)


def angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


DATES_JD = [2451545.0, 2454730.25, EPOCH_JD, 2463000.7, 2466154.5, 2469807.5]  # 2000 .. 2050


def test_teme_to_gcrf_against_astropy(astropy_offline):
    vectors = [np.array([7000e3, 1000e3, 500e3]), np.array([-2.0e7, 3.5e7, 1.0e6]), np.array([1e3, -2e3, 6.9e6])]
    cmds = [f"teme2gcrf {jd!r} 0.0 " + " ".join(repr(float(x)) for x in r) for jd in DATES_JD for r in vectors]
    blocks = iter(run_points(cmds))
    worst = 0.0
    for jd in DATES_JD:
        for r in vectors:
            got = rows(next(blocks))[0, 1:4]
            ref, _ = astropy_teme_to_gcrs(jd, r, np.zeros(3))
            worst = max(worst, angle(got, ref))
            assert abs(np.linalg.norm(got) - np.linalg.norm(r)) < 1e-6
    print(f"TEME -> GCRF vs astropy: worst {worst:.3e} rad")
    assert worst < 1e-6


ISS = (
    "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
    "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537",
)
GEO = (
    "1 24208U 96044A   06177.04061740 -.00000094  00000-0  10000-3 0  1600",
    "2 24208   3.8536  80.0121 0026640 311.0977  48.3000  1.00778054 36119",
)


MOLNIYA = (
    "1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
    "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656",
)


@pytest.mark.parametrize(
    "tle", [ISS, GEO, MOLNIYA], ids=["ISS", "ITALSAT 2 (GEO, 24 h resonant)", "MOLNIYA 2-14 (12 h resonant)"]
)
def test_sgp4_gcrf_end_to_end(tle, astropy_offline):
    """Rust SGP4 + TEME -> GCRF (interpolated frame, with its rate) against Vallado's SGP4 and
    astropy, with t = 0 at the first 0h UTC after the TLE epoch."""
    from sgp4.api import Satrec

    sat = Satrec.twoline2rv(*tle)
    epoch_jd = sat.jdsatepoch + 1.0  # x.5: t = 0 is the TLE epoch's next 0h UTC
    # two-part arithmetic, as on the Rust side (a JD near 2.45e6 has a 40 us rounding)
    tsince0 = ((epoch_jd - sat.jdsatepoch) - sat.jdsatepochF) * 1440
    ts = [0.0, 1234.5, 20000.0, 86400.0, 50000.0, 5 * 86400.0]  # (one call behind: a restart)
    [block] = run_points([f"sgp4_gcrf {epoch_jd!r} 30 | {tle[0]} | {tle[1]} | " + " ".join(map(repr, ts))])
    got = rows(block)
    for k, t in enumerate(ts):
        e, r_km, v_km_s = sat.sgp4_tsince(tsince0 + t / 60)
        assert e == 0
        ref_r, ref_v = astropy_teme_to_gcrs(epoch_jd + t / 86400, 1e3 * np.array(r_km), 1e3 * np.array(v_km_s))
        dr = np.linalg.norm(got[k, 1:4] - ref_r)
        dv = np.linalg.norm(got[k, 4:7] - ref_v)
        print(f"t = {t}: |dr| = {dr:.3e} m ({angle(got[k, 1:4], ref_r):.2e} rad), |dv| = {dv:.3e} m/s")
        # 1e-6 rad of the radius plus Vallado-vs-crate (< 1e-3 m)
        assert dr < 1e-6 * np.linalg.norm(ref_r) + 1e-3
        # the frame's rate term M' r (6e-5 m/s in LEO, 3e-4 m/s at GEO) is needed for this
        assert dv < 1e-5
