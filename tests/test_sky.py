"""Time scales, Earth orientation and Sun/Moon ephemerides of adcs_core (fmus/core/src/time.rs,
earth.rs, ephemeris.rs, eclipse.rs) against independent truth, through
fmus/core/examples/sky_points.rs (run with cargo from the repository root).

Truth: ERFA (pyerfa, the C IAU SOFA library) for the time scales and the GCRS -> ITRS matrix
(`erfa.c2t06a`), astropy 8 with its built-in ephemerides (`ephemeris='builtin'`: ERFA's epv00
for the Earth, moon98 for the Moon) for the Sun and the Moon, and no downloads at all (IERS
auto-download off, degraded accuracy accepted: nothing here needs IERS tables, UT1 - UTC is an
input). 300 random dates over 2000-2050 with a fixed seed. Each test states its tolerance and
prints the maximum found (pytest -s).

Conventions: the epoch is a UTC Julian date, t seconds (SI) after it; TT(t) = TT(epoch) + t and
UT1(t) = UTC(epoch) + dut1 + t (the epoch's TAI - UTC for the whole run, see time.rs).
"""

import warnings

import erfa
import numpy as np
import pytest

from rust_examples import run_example

N_DATES = 300
JD_2000 = 2451544.5  # 2000-01-01 00:00 UTC
JD_2050 = 2469807.5  # 2050-01-01 00:00 UTC
AS = np.pi / 180 / 3600  # one arcsecond [rad]
DAY = 86400.0


def split(jd):
    """The two-part UTC date the Rust side uses: the midnight before, and the day fraction."""
    j1 = np.floor(jd - 0.5) + 0.5
    return j1, jd - j1


def rng_dates():
    rng = np.random.default_rng(20251225)
    jd = rng.uniform(JD_2000, JD_2050, N_DATES)
    t = rng.uniform(0.0, 3 * DAY, N_DATES)  # between interpolation nodes, across days
    dut1 = rng.uniform(-0.9, 0.9, N_DATES)
    xp = rng.uniform(-0.6, 0.6, N_DATES) * AS
    yp = rng.uniform(-0.6, 0.6, N_DATES) * AS
    return jd, t, dut1, xp, yp


@pytest.fixture(scope="module")
def sky():
    """Runs the example once with every query; returns {kind: array of results}."""
    jd, t, dut1, xp, yp = rng_dates()
    lines = []
    for i in range(N_DATES):
        lines.append(f"time {float(jd[i])!r} {float(t[i])!r} {float(dut1[i])!r}")
        lines.append(f"c2t {float(jd[i])!r} {float(t[i])!r} {float(dut1[i])!r} {float(xp[i])!r} {float(yp[i])!r}")
        lines.append(f"c2t_full {float(jd[i])!r} {float(t[i])!r} {float(dut1[i])!r} {float(xp[i])!r} {float(yp[i])!r}")
        lines.append(f"sun {float(jd[i])!r}")
        lines.append(f"moon {float(jd[i])!r}")
    p = run_example("adcs_core", "sky_points", "\n".join(lines) + "\n", timeout=900)
    assert p.returncode == 0, p.stderr
    out = p.stdout.strip().splitlines()
    assert len(out) == len(lines), p.stdout[-2000:]
    res = {}
    for q, a in zip(lines, out):
        assert not a.startswith("error"), f"{q}: {a}"
        res.setdefault(q.split()[0], []).append([float(x) for x in a.split()])
    return {k: np.array(v) for k, v in res.items()}


def rotation_angle(a, b):
    """Angle of the rotation a^T b [rad], robust for tiny angles."""
    d = a.T @ b
    v = np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]])
    return np.arcsin(min(1.0, 0.5 * np.linalg.norm(v)))


def angle(u, v):
    return np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v))


def erfa_tt_ut1(jd, t, dut1):
    """TT and UT1 (two-part) at t after the UTC epoch jd, by ERFA."""
    u1, u2 = split(jd)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", erfa.ErfaWarning)  # "dubious year" after ERFA's release + 5
        tai1, tai2 = erfa.utctai(u1, u2)
        tt1, tt2 = erfa.taitt(tai1, tai2)
        ut11, ut12 = erfa.utcut1(u1, u2, dut1)
    return (tt1, tt2 + t / DAY), (ut11, ut12 + t / DAY)


def test_time_scales_against_erfa_and_astropy(sky):
    """TT, UT1 (within 1 us), TAI - UTC (exact) and the decimal year (within 1e-9 year,
    i.e. 0.03 s; truth: astropy's Time.decimalyear of UTC epoch + t, runs without a leap
    second inside only)."""
    from astropy.time import Time

    jd, t, dut1, _, _ = rng_dates()
    got = sky["time"]
    max_tt = max_ut1 = max_dy = 0.0
    n_dy = 0
    for i in range(N_DATES):
        (tt1, tt2), (ut11, ut12) = erfa_tt_ut1(jd[i], t[i], dut1[i])
        g = got[i]
        d_tt = abs((g[0] - tt1) + (g[1] - tt2)) * DAY
        d_ut1 = abs((g[2] - ut11) + (g[3] - ut12)) * DAY
        max_tt, max_ut1 = max(max_tt, d_tt), max(max_ut1, d_ut1)
        u1, u2 = split(jd[i])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", erfa.ErfaWarning)
            iy, im, iday, fd = erfa.jd2cal(u1, u2)
            assert g[4] == erfa.dat(iy, im, iday, fd)
            iy2, im2, id2, fd2 = erfa.jd2cal(u1, u2 + t[i] / DAY)
            leap_inside = erfa.dat(iy2, im2, id2, fd2) != g[4]
        if not leap_inside:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                dy = Time(u1, u2 + t[i] / DAY, format="jd", scale="utc").decimalyear
            max_dy = max(max_dy, abs(g[5] - dy))
            n_dy += 1
    print(f"\ntime: max |dTT| {max_tt:.2e} s, |dUT1| {max_ut1:.2e} s, |d decimal year| {max_dy:.1e} ({n_dy} dates)")
    assert max_tt < 1e-6 and max_ut1 < 1e-6
    assert n_dy > 250 and max_dy < 1e-9


def test_a_en_against_erfa_c2t06a(sky):
    """A_EN (GCRF -> ITRF) against erfa.c2t06a(TT, UT1, xp, yp): required < 0.1 arcsec (the
    brief), found ~microarcseconds for the interpolated fast path; the full model is the same
    algorithm, so it must agree to rounding (< 1 uas)."""
    jd, t, dut1, xp, yp = rng_dates()
    max_interp = max_full = 0.0
    for i in range(N_DATES):
        (tt1, tt2), (ut11, ut12) = erfa_tt_ut1(jd[i], t[i], dut1[i])
        truth = erfa.c2t06a(tt1, tt2, ut11, ut12, xp[i], yp[i])
        interp = sky["c2t"][i].reshape(3, 3)
        full = sky["c2t_full"][i].reshape(3, 3)
        max_interp = max(max_interp, rotation_angle(truth, interp) / AS)
        max_full = max(max_full, rotation_angle(truth, full) / AS)
        assert np.allclose(interp @ interp.T, np.eye(3), atol=1e-14)
    print(f"\nA_EN vs erfa.c2t06a: interpolated max {max_interp * 1e6:.3f} uas, full max {max_full * 1e6:.4f} uas")
    assert max_interp < 0.1
    assert max_interp < 20e-6  # the documented interpolation bound (earth.rs), with margin
    assert max_full < 1e-6


@pytest.fixture(scope="module")
def astropy_bodies():
    """astropy's built-in Sun and Moon at the dates: apparent GCRS (get_body) and geometric
    geocentric (barycentric body - barycentric Earth), unit vectors and distances [m]."""
    from astropy.utils import iers

    iers.conf.auto_download = False
    iers.conf.iers_degraded_accuracy = "ignore"
    from astropy.coordinates import get_body, get_body_barycentric
    from astropy.time import Time

    jd, _, _, _, _ = rng_dates()
    u1, u2 = split(jd)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # expired leap-second file, ERFA "dubious year"
        tm = Time(u1, u2, format="jd", scale="utc")
        out = {}
        for body in ("sun", "moon"):
            app = get_body(body, tm, ephemeris="builtin").cartesian.xyz.to_value("m").T
            geo = (
                (get_body_barycentric(body, tm, ephemeris="builtin") - get_body_barycentric("earth", tm, ephemeris="builtin"))
                .xyz.to_value("m")
                .T
            )
            out[body] = (app, geo)
    return out


def test_sun_against_astropy(sky, astropy_bodies):
    """Sun direction: < 0.01 deg against astropy's apparent GCRS position (which includes the
    ~20.5 arcsec annual aberration that ours, geometric, has not), < 20 arcsec against the
    geometric one; distance within 4000 km."""
    app, geo = astropy_bodies["sun"]
    ours = sky["sun"]
    d_app = [angle(ours[i, :3], app[i]) for i in range(N_DATES)]
    d_geo = [angle(ours[i, :3], geo[i]) for i in range(N_DATES)]
    d_r = np.abs(ours[:, 3] - np.linalg.norm(geo, axis=1))
    print(
        f"\nSun: vs apparent GCRS max {np.degrees(max(d_app)):.4f} deg; vs geometric max {max(d_geo) / AS:.2f} arcsec"
        f" (mean {np.mean(d_geo) / AS:.2f}); distance max {d_r.max() / 1e3:.0f} km"
    )
    assert np.degrees(max(d_app)) < 0.01
    assert max(d_geo) / AS < 20.0
    assert d_r.max() < 4000e3


def test_moon_against_astropy(sky, astropy_bodies):
    """Moon direction: < 0.3 deg against astropy's apparent GCRS (the brief); the series is
    documented at 0.08 deg, required here < 0.12 deg against the geometric position; distance
    within 800 km (documented 500 km)."""
    app, geo = astropy_bodies["moon"]
    ours = sky["moon"]
    d_app = [angle(ours[i, :3], app[i]) for i in range(N_DATES)]
    d_geo = [angle(ours[i, :3], geo[i]) for i in range(N_DATES)]
    d_r = np.abs(ours[:, 3] - np.linalg.norm(geo, axis=1))
    print(
        f"\nMoon: vs apparent GCRS max {np.degrees(max(d_app)):.4f} deg; vs geometric max {np.degrees(max(d_geo)):.4f} deg"
        f" (mean {np.degrees(np.mean(d_geo)):.4f}); distance max {d_r.max() / 1e3:.0f} km"
    )
    assert np.degrees(max(d_app)) < 0.3
    assert np.degrees(max(d_geo)) < 0.12
    assert d_r.max() < 800e3


def test_illumination_points():
    """Sunlit, umbra and the penumbra mid-point of the example's `illum` (the fraction at the
    centre of a LEO penumbra is 0.5 to within the Earth limb's curvature, < 2e-3)."""
    au, r = 1.495978707e11, 7000e3
    b = np.arcsin(6378.137e3 / r)
    # the Sun seen from (-r, 0, 0) at exactly b from the Earth's centre: its centre on the limb
    sun_mid = np.array([-r, 0.0, 0.0]) + au * np.array([np.cos(b), np.sin(b), 0.0])
    lines = [
        f"illum {r} 0 0 {au} 0 0",
        f"illum {-r} 0 0 {au} 0 0",
        f"illum {-r} 0 0 {float(sun_mid[0])!r} {float(sun_mid[1])!r} 0",
    ]
    p = run_example("adcs_core", "sky_points", "\n".join(lines) + "\n", timeout=900)
    assert p.returncode == 0, p.stderr
    nu = [float(x) for x in p.stdout.split()]
    assert nu[0] == 1.0 and nu[1] == 0.0
    assert abs(nu[2] - 0.5) < 2e-3
