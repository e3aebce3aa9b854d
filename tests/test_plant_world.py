"""The plant's real world through the packaged FMU (issue 16), with fmpy: each new output and
each refused input. The models themselves are tested against their truth in test_igrf.py,
test_sky.py and test_orbits.py; here the truth is the same independent code (astropy with its
built-in ephemerides, ERFA, ppigrf, Vallado's SGP4), applied to what the FMU outputs.

The defaults are the real world (MISSION.md "The real environment": IGRF-14 to degree 13 on the
IERS Earth with the 30 nT unmodelled field, the Kepler orbit); the seed's world (earth_orientation
0, field_model 0 or 1, field_unmodelled_sigma 0, orbit_model 0) gives the plant's outputs of
before issue 16 bit for bit (checked by the default mission of master/systems/seed.toml, not
here); the new outputs sun_N, moon_N and illumination exist in every world.
"""

import datetime
import warnings

import erfa
import numpy as np
import ppigrf
import pytest
from fmpy.fmi1 import FMICallException

from conftest import Unit

EPOCH_JD = 2461034.5  # the default epoch, 2025-12-25 00:00 UTC
ISS = (
    "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
    "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537",
)


@pytest.fixture(scope="module")
def astropy_offline():
    from astropy.utils import iers

    iers.conf.auto_download = False
    iers.conf.iers_degraded_accuracy = "ignore"
    return iers


def angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))


def run(params, steps, h=10.0, names=("r_N", "sun_N", "moon_N", "illumination", "b_N")):
    """The plant from `params`, sampled after each of `steps` steps of h: {name: [values]}."""
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.init(**params)
        out = {n: [u.get(n)] for n in names}
        times = [0.0]
        for _ in range(steps):
            u.step(h)
            times.append(u.time)
            for n in names:
                out[n].append(u.get(n))
        return np.array(times), {n: np.array(v) for n, v in out.items()}, u.log_text()
    finally:
        u.free()


def test_the_defaults_are_the_real_world():
    """The model description's start values of the world are MISSION.md's real environment, and
    an instance left at its defaults flies exactly (bit for bit, 2 h at 60 s) the world those
    values name when they are set explicitly."""
    u = Unit("adcs_plant")
    try:
        want = dict(epoch_jd=2461034.5, earth_orientation=1, field_model=2, field_degree=13, orbit_model=0,
                    field_unmodelled_sigma=30e-9, field_unmodelled_tau=600.0, dut1=0.0, polar_x=0.0, polar_y=0.0,
                    seed=1)
        for name, start in want.items():
            assert float(u.var[name].start) == start, (name, u.var[name].start)
    finally:
        u.free()
    names = ("r_N", "b_N", "sun_N", "illumination")
    _, default, _ = run({}, 120, h=60.0, names=names)
    _, spelled, _ = run(want, 120, h=60.0, names=names)
    for n in names:
        assert np.array_equal(default[n], spelled[n]), n
    _, seed, _ = run(dict(earth_orientation=0, field_model=1, field_unmodelled_sigma=0.0), 120, h=60.0, names=names)
    assert not np.array_equal(seed["b_N"], default["b_N"])


def tt_ut1(jd_utc):
    """Two-part TT and UT1 (dut1 = 0) of a UTC Julian date, by ERFA."""
    u1, u2 = np.floor(jd_utc - 0.5) + 0.5, jd_utc - (np.floor(jd_utc - 0.5) + 0.5)
    tai = erfa.utctai(u1, u2)
    return erfa.taitt(*tai), erfa.utcut1(u1, u2, 0.0)


def test_sun_and_moon_directions_against_astropy(astropy_offline):
    """sun_N and moon_N are unit vectors from the spacecraft (r_N) to astropy's built-in Sun and
    Moon (GCRS, geocentric positions shifted by r_N): < 0.01 deg and < 0.3 deg (issue 16)."""
    import astropy.units as u
    from astropy.coordinates import get_body
    from astropy.time import Time

    times, out, _ = run({}, 60, h=100.0)
    worst_sun = worst_moon = 0.0
    for k in range(0, len(times), 6):
        t = Time(EPOCH_JD + times[k] / 86400.0, format="jd", scale="utc")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sun = get_body("sun", t, ephemeris="builtin").cartesian.xyz.to_value(u.m)
            moon = get_body("moon", t, ephemeris="builtin").cartesian.xyz.to_value(u.m)
        r = out["r_N"][k]
        assert abs(np.linalg.norm(out["sun_N"][k]) - 1) < 1e-12 and abs(np.linalg.norm(out["moon_N"][k]) - 1) < 1e-12
        worst_sun = max(worst_sun, np.degrees(angle(out["sun_N"][k], sun - r)))
        worst_moon = max(worst_moon, np.degrees(angle(out["moon_N"][k], moon - r)))
    print(f"sun_N: {worst_sun:.2e} deg, moon_N: {worst_moon:.2e} deg from astropy")
    assert worst_sun < 0.01 and worst_moon < 0.3


def test_illumination_against_a_shadow_computed_here():
    """Along two orbits: illumination is 1 where the line to the Sun clears the Earth's disc by
    more than the Sun's apparent radius, 0 where the Earth hides the whole Sun, in between
    otherwise; the geometry (apparent radii, separation) is computed in this test from r_N and
    sun_N. The default orbit at the default epoch has an eclipse every orbit."""
    times, out, _ = run({}, 1140, h=10.0)
    r_earth, r_sun, au = 6378.137e3, 695700e3, 1.496e11
    seen = set()
    for r, s, ill in zip(out["r_N"], out["sun_N"], out["illumination"]):
        a_sun = np.arcsin(r_sun / au)  # the Sun's apparent radius (to 2 %, enough at the margins)
        a_earth = np.arcsin(r_earth / np.linalg.norm(r))
        sep = angle(s, -r)
        if sep > a_earth + a_sun * 1.05:
            assert ill == 1.0
            seen.add("sunlit")
        elif sep < a_earth - a_sun * 1.05:
            assert ill == 0.0
            seen.add("umbra")
        else:
            assert 0.0 <= ill <= 1.0
            if 0.0 < ill < 1.0:
                seen.add("penumbra")
    assert seen == {"sunlit", "umbra", "penumbra"}, seen


def test_igrf_field_against_ppigrf_and_erfa():
    """field_model = 2 with the IERS Earth: b_N rotated to the ITRF with ERFA's c2t06a equals
    ppigrf's IGRF-14 at the ITRF position (< 1 nT: the coefficients are held at the epoch's date,
    and ppigrf's calendar interpolation differs by up to 0.24 nT, see test_igrf.py)."""
    # without the field no model has (the default adds 30 nT to IGRF: its own test below)
    times, out, log = run({"field_model": 2, "earth_orientation": 1, "field_unmodelled_sigma": 0.0}, 30, h=60.0)
    worst = 0.0
    for t, r_n, b_n in zip(times, out["r_N"], out["b_N"]):
        tt, ut1 = tt_ut1(EPOCH_JD + t / 86400.0)
        a_en = erfa.c2t06a(tt[0], tt[1], ut1[0], ut1[1], 0.0, 0.0)
        r_e, b_e = a_en @ r_n, a_en @ b_n
        rho = np.linalg.norm(r_e)
        theta = np.degrees(np.arccos(r_e[2] / rho))
        phi = np.degrees(np.arctan2(r_e[1], r_e[0]))
        date = datetime.datetime(2025, 12, 25)  # the coefficients are held at the epoch's date
        br, bt, bp = (np.ravel(x)[0] for x in ppigrf.igrf_gc(rho / 1e3, theta, phi, date))
        st, ct, sp, cp = np.sin(np.radians(theta)), np.cos(np.radians(theta)), np.sin(np.radians(phi)), np.cos(np.radians(phi))
        e_r = np.array([st * cp, st * sp, ct])
        e_t = np.array([ct * cp, ct * sp, -st])
        e_p = np.array([-sp, cp, 0.0])
        ref = (br * e_r + bt * e_t + bp * e_p) * 1e-9
        worst = max(worst, np.linalg.norm(b_e - ref))
    print(f"IGRF b_N vs ppigrf: {worst * 1e9:.3f} nT")
    assert worst < 1e-9


def test_j2_orbit_departs_from_kepler_by_the_nodal_regression():
    """orbit_model = 1: after one orbit the node has regressed by the secular J2 rate
    dOmega/dt = -3/2 n J2 (R/p)^2 cos i (within 5 % over one orbit, short-period terms
    included); orbit_model = 0 keeps its node."""
    mu, r_eq, j2 = 3.986004418e14, 6378.137e3, 1.08262668e-3
    a, e, inc = 6878e3, 0.02, np.radians(40.0)
    n = np.sqrt(mu / a**3)
    period = 2 * np.pi / n
    steps = int(round(period / 10.0))
    rates = {}
    for model in (0, 1):
        times, out, _ = run({"orbit_model": model}, steps, h=period / steps, names=("r_N", "v_N"))
        h_vec = [np.cross(r, v) for r, v in zip(out["r_N"], out["v_N"])]
        node = [np.arctan2(h[0], -h[1]) for h in h_vec]
        rates[model] = (np.unwrap(node)[-1] - node[0]) / times[-1]
    secular = -1.5 * n * j2 * (r_eq / (a * (1 - e * e))) ** 2 * np.cos(inc)
    print(f"node rate: Kepler {rates[0]:.3e}, J2 {rates[1]:.3e}, secular {secular:.3e} rad/s")
    assert abs(rates[0]) < 1e-12
    assert abs(rates[1] / secular - 1) < 0.05


def test_sgp4_orbit_against_vallado_and_astropy(astropy_offline):
    """orbit_model = 2 with the ISS TLE of Vallado's verification set, epoch_jd the next 0h UTC
    after the TLE epoch: r_N against the Python sgp4 package (Vallado's code) rotated TEME ->
    GCRS by astropy: < 1 m over 1000 s."""
    import astropy.units as u
    from astropy.coordinates import GCRS, TEME, CartesianRepresentation
    from astropy.time import Time
    from sgp4.api import Satrec

    sat = Satrec.twoline2rv(*ISS)
    epoch_jd = sat.jdsatepoch + 1.0
    params = {"orbit_model": 2, "epoch_jd": epoch_jd}
    u_ = Unit("adcs_plant", logging_on=True)
    try:
        u_.slave.setupExperiment(startTime=0.0)
        for k, v in params.items():
            u_.set(k, v)
        u_.slave.setString([u_.vr["orbit_tle_line1"], u_.vr["orbit_tle_line2"]], list(ISS))
        u_.slave.enterInitializationMode()
        u_.slave.exitInitializationMode()
        tsince0 = ((epoch_jd - sat.jdsatepoch) - sat.jdsatepochF) * 1440
        worst = 0.0
        for k in range(11):
            if k:
                for _ in range(10):
                    u_.step(10.0)
            t = 100.0 * k
            e, r_km, _ = sat.sgp4_tsince(tsince0 + t / 60)
            assert e == 0
            at = Time(epoch_jd + t / 86400, format="jd", scale="utc")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                rep = CartesianRepresentation(*(1e3 * np.array(r_km)), unit=u.m)
                ref = TEME(rep, obstime=at).transform_to(GCRS(obstime=at)).cartesian.xyz.to_value(u.m)
            worst = max(worst, np.linalg.norm(u_.get("r_N") - ref))
        print(f"SGP4 r_N vs Vallado + astropy: {worst:.3e} m")
        assert worst < 1.0
    finally:
        u_.free()


@pytest.mark.parametrize(
    "name, value, words",
    [
        ("field_degree", 0, ["field_degree", "0"]),
        ("field_degree", 14, ["field_degree", "14"]),
        ("orbit_model", 3, ["orbit_model", "3"]),
        ("earth_orientation", 2, ["earth_orientation", "2"]),
        ("field_model", 3, ["field_model", "3"]),
        ("epoch_jd", 2400000.5, ["epoch_jd", "2400000.5"]),
        ("orbit_j2", -1e-3, ["orbit_j2", "-0.001"]),
        ("dut1", 2.0, ["dut1", "2"]),
    ],
)
def test_out_of_range_values_are_refused_by_name(name, value, words):
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        with pytest.raises(FMICallException):
            u.set(name, value)
        for w in words:
            assert w in u.log_text(), u.log_text()
    finally:
        u.free()


@pytest.mark.parametrize(
    "line, index, words",
    [
        (ISS[0][:-1] + "8", 0, ["orbit_tle_line1", "checksum", "69"]),
        (ISS[0][:40], 0, ["orbit_tle_line1", "40 characters", "69"]),
        (ISS[1].replace("51.6416", "51.6x16"), 1, ["orbit_tle_line2", "column"]),
    ],
)
def test_a_malformed_tle_line_is_refused_with_its_column(line, index, words):
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        vr = u.vr[("orbit_tle_line1", "orbit_tle_line2")[index]]
        with pytest.raises(FMICallException):
            u.slave.setString([vr], [line])
        for w in words:
            assert w in u.log_text(), u.log_text()
    finally:
        u.free()


def _init_fails(params, strings=None):
    u = Unit("adcs_plant", logging_on=True)
    try:
        u.slave.setupExperiment(startTime=0.0)
        for k, v in params.items():
            u.set(k, v)
        if strings:
            u.slave.setString([u.vr[k] for k in strings], list(strings.values()))
        u.slave.enterInitializationMode()
        with pytest.raises(FMICallException):
            u.slave.exitInitializationMode()
        return u.log_text()
    finally:
        u.free()


def test_a_tle_far_from_the_epoch_and_sgp4_without_a_tle_are_refused():
    """The ISS TLE of 2008 at the default epoch (2025): refused, the ages said; orbit_model = 2
    without a TLE: refused, naming orbit_tle_line1."""
    log = _init_fails({"orbit_model": 2}, {"orbit_tle_line1": ISS[0], "orbit_tle_line2": ISS[1]})
    assert "orbit_tle_max_age" in log or "30" in log, log
    log = _init_fails({"orbit_model": 2})
    assert "orbit_tle_line1" in log, log


def test_igrf_dates_warned_after_2030_and_refused_after_2035():
    """IGRF-14 is definitive to 2030 and extrapolated to 2035: an epoch in 2032 warns, one in 2038
    is refused at initialisation naming epoch_jd (1899 is below epoch_jd's declared min)."""
    _, _, log = run({"field_model": 2, "epoch_jd": 2463232.5}, 1)  # 2032-07-01
    assert "beyond IGRF-14's definitive range" in log, log
    log = _init_fails({"field_model": 2, "epoch_jd": 2465240.5})  # 2038-01-01
    assert "epoch_jd" in log and "2035" in log, log


def test_the_unmodelled_field_is_seeded_and_of_its_sigma():
    """field_unmodelled_sigma = 30 nT, tau = 600 s on IGRF: b_N minus the same world's b_N without
    it has a per-axis standard deviation of 30 nT within the statistical spread of 4 h (24
    correlation times: +-30 % at 2 sigma, a loose but failing-able bound) and a zero mean; the
    same seed gives the same bits, another seed other values."""
    world = {"field_model": 2, "earth_orientation": 1}
    extra = {"field_unmodelled_sigma": 30e-9, "field_unmodelled_tau": 600.0}
    _, ref, _ = run({**world, "field_unmodelled_sigma": 0.0}, 480, h=30.0, names=("b_N",))
    _, a, _ = run({**world, **extra, "seed": 7}, 480, h=30.0, names=("b_N",))
    _, b, _ = run({**world, **extra, "seed": 7}, 480, h=30.0, names=("b_N",))
    _, c, _ = run({**world, **extra, "seed": 8}, 480, h=30.0, names=("b_N",))
    d = a["b_N"] - ref["b_N"]
    assert np.array_equal(a["b_N"], b["b_N"])
    assert not np.array_equal(a["b_N"], c["b_N"])
    sd = d.std(axis=0)
    print(f"unmodelled field: sd {sd * 1e9} nT, mean {d.mean(axis=0) * 1e9} nT")
    assert np.all(np.abs(sd / 30e-9 - 1) < 0.5)
    assert np.all(np.abs(d.mean(axis=0)) < 30e-9)
