"""The real star tracker of adcs_sensors (issue 17), checked through fmpy on the packaged
target/fmu/adcs_sensors.fmu the way an outside tool uses it.

Truth that is not the unit's code:

- occultation and exclusion: a numpy brute force over the catalogue file of the FMU's own
  resources/ (parsed by test_sensors.Catalogue from the README's format table), with the geometry
  written again from the README's equations (ray-sphere test, limb angle, cones, rate across the
  boresight, the status priority);
- aberration: astropy (ICRS -> GCRS with the observer's geocentric position and velocity, ERFA's
  Earth ephemeris epv00);
- the status timeline over one orbit: the plant FMU's recorded r_N, sun_N, moon_N, and numpy;
- the smear noise: the README's model, statistics over >= 10 000 star samples;
- the quaternion: Davenport's q-method written here (numpy eigh of K) and the first-order
  covariance (sum (I - s s^T))^-1 sigma^2 of Shuster (Markley & Crassidis sec. 5.5);
- st_ideal: the digest of the outputs of the FMU built from main before issue 17.

Each test states its tolerance and its source of truth in its docstring. All random draws are
seeded: a run is reproducible.
"""

import hashlib
import math
import pathlib

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from scipy.spatial.transform import Rotation

from conftest import Unit, unzipped
from test_sensors import CATALOGUE_FILE, UNIT, Catalogue, Port, random_dcms

ARCSEC = math.pi / (180.0 * 3600.0)
R_E = 6378.137e3
FMI2_ERROR = 3
DEG = math.pi / 180.0

# README defaults (issue 17; ICD "Additions: the real star tracker")
SUN_EXCL, EARTH_EXCL, MOON_EXCL = 40 * DEG, 25 * DEG, 10 * DEG
ATMOSPHERE = 100e3
RATE_MAX = 2 * DEG
EXPOSURE = 0.1
PSF = 60 * ARCSEC
SIGMA = 10 * ARCSEC
HALF_FOV = 30 * DEG
VLIM = 6.0
PERIOD = 0.2

GEOMETRY = ["A_BN", "r_N", "v_N", "omega_BN_B", "sun_N", "moon_N"]

# The geometry in which the default head tracks at A_BN = I (boresight +Z_N): over the north
# pole (the Earth behind the head), the Sun and the Moon on the equator.
CLEAR = dict(r_N=[0.0, 0.0, 7000e3], v_N=[7500.0, 0.0, 0.0], omega_BN_B=[0.0, 0.0, 0.0],
             sun_N=[1.0, 0.0, 0.0], moon_N=[0.0, 1.0, 0.0])


@pytest.fixture(scope="module")
def catalogue():
    path = pathlib.Path(unzipped(UNIT)) / "resources" / CATALOGUE_FILE
    return Catalogue(path.read_bytes())


def errors_of(u):
    return [m for s, _, m in u.messages if s == FMI2_ERROR]


def step(u, h):
    u.slave.fmi2DoStep(u.slave.component, u.time, h, 1)
    u.time += h


# ----------------------------------------------------------------- the geometry, written again


def blocked(r, u, radius):
    """README: the ray from r along u passes within `radius` of the centre: |r|^2 <= R^2, or
    r.u < 0 and |r|^2 - (r.u)^2 < R^2. r (3,), u (..., 3)."""
    r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
    ru = u[..., 0] * r[0] + u[..., 1] * r[1] + u[..., 2] * r[2]
    return (r2 <= radius * radius) | ((ru < 0.0) & (r2 - ru * ru < radius * radius))


def limb_angle(b, r, radius):
    """README: angle(b, -r/|r|) - asin(R/|r|) (atan2 form)."""
    rn = np.linalg.norm(r)
    if rn <= radius:
        return -math.pi
    nad = -r / rn
    return math.atan2(np.linalg.norm(np.cross(b, nad)), float(b @ nad)) - math.asin(radius / rn)


def conditions(a_bn, r, w, sun, moon, sun_excl=SUN_EXCL, earth_excl=EARTH_EXCL, moon_excl=MOON_EXCL,
               rate_max=RATE_MAX, atm=ATMOSPHERE):
    """Status from the exclusions and the rate, README priority: Sun 1, Earth 2, Moon 3, rate 4;
    also the margin of each decision to its threshold (to flag ties rounding could decide)."""
    b = a_bn[2]
    margins = []
    ds, dm = float(b @ sun), float(b @ moon)
    cs, cm = math.cos(sun_excl), math.cos(moon_excl)
    la = limb_angle(b, r, R_E + atm)
    rate = math.hypot(w[0], w[1])
    margins += [abs(ds - cs), abs(la - earth_excl), abs(dm - cm), abs(rate - rate_max)]
    if ds > cs and not blocked(r, sun, R_E):
        return 1, margins
    if la < earth_excl:
        return 2, margins
    if dm > cm and not blocked(r, moon, R_E):
        return 3, margins
    if rate > rate_max:
        return 4, margins
    return 0, margins


def visible_brightest(cat, b, r, atm=ATMOSPHERE, k=4, half_fov=HALF_FOV, vlim=VLIM):
    """The k brightest (V, HIP) stars with V <= vlim in the cone whose line of sight misses the
    sphere R_E + atm; and the smallest margin of a cone star to the FOV edge or the limb."""
    d = cat.vec @ b
    cosr = math.cos(half_fov)
    ok = cat.v <= vlim
    inside = np.nonzero(ok & (d >= cosr))[0]
    hidden = blocked(r, cat.vec[inside], R_E + atm)
    seen = inside[~hidden]
    order = seen[np.lexsort((cat.hip[seen], cat.v[seen]))]
    rr = R_E + atm
    r2 = float(r @ r)
    ru = cat.vec[ok] @ r
    occ_margin = np.abs(r2 - ru * ru - rr * rr) / (rr * rr)
    margin = min(np.min(np.abs(d[ok] - cosr)), np.min(np.where(ru < 0, occ_margin, np.inf)))
    return order[:k], len(inside) - len(seen), margin


# ----------------------------------------------------------------------------------- tests


def random_geometries(n, seed):
    """Positions from 300 km to 2000 km and at GEO (1 in 10), Haar attitudes, rates up to 3 deg/s
    (about half above 2 deg/s across the boresight), isotropic Sun and Moon, each put within 45
    (15) deg of the boresight in 1 case in 8 so that every status occurs often."""
    rng = np.random.default_rng(seed)
    a = random_dcms(n, seed + 1)
    out = []
    for k in range(n):
        d = rng.standard_normal(3)
        d /= np.linalg.norm(d)
        h = 42164e3 if rng.random() < 0.1 else R_E + rng.uniform(300e3, 2000e3)
        r = d * h
        v = rng.standard_normal(3)
        v *= 7500.0 / np.linalg.norm(v)
        w = rng.standard_normal(3)
        w *= rng.uniform(0.0, 3.0) * DEG / np.linalg.norm(w)
        b = a[k][2]

        def near(cone):
            x = b + math.tan(cone) * rng.uniform(0, 1) * np.cross(b, rng.standard_normal(3))
            return x / np.linalg.norm(x)

        sun = rng.standard_normal(3)
        sun = near(45 * DEG) if rng.random() < 0.125 else sun / np.linalg.norm(sun)
        moon = rng.standard_normal(3)
        moon = near(15 * DEG) if rng.random() < 0.125 else moon / np.linalg.norm(moon)
        out.append((a[k], r, v, w, sun, moon))
    return out


@pytest.mark.parametrize("case", ["defaults", "no exclusion (occultation only)", "12 deg FOV, V <= 3"])
def test_occultation_and_exclusion_against_brute_force(catalogue, case):
    """Truth: the numpy brute force above over every star of the resource file. 6000 random
    geometries in each of the first two cases (12 000), 4000 in the third, one update each (st_acquisition_time = 0, so that each
    update stands alone; acquisition has its own test): st_status equal, exactly, and when 0 the
    stars st_id[1..st_n] equal to the brute force's, in order, exactly; st_n = 0 otherwise.
    Geometries where a decision lies within 1e-9 (relative) of its threshold, where float rounding
    of a different order of operations could decide, are counted and left out (expected: none or
    a handful). The second case switches the three exclusions off, so that the Earth stands in
    the field of view in half the geometries and the occultation test decides the stars; the
    third narrows the view (st_fov = 12 deg, st_vmag_limit = 3) so that fewer than 2 stars
    (status 6) occurs often."""
    params = dict(st_acquisition_time=0.0)
    excl = dict(sun_excl=SUN_EXCL, earth_excl=EARTH_EXCL, moon_excl=MOON_EXCL)
    half_fov, vlim = HALF_FOV, VLIM
    if case.startswith("12"):
        half_fov, vlim = 6 * DEG, 3.0
        params.update(st_fov=2 * half_fov, st_vmag_limit=vlim)
    elif case != "defaults":
        params.update(st_sun_exclusion=0.0, st_earth_exclusion=0.0, st_moon_exclusion=0.0)
        excl = dict(sun_excl=0.0, earth_excl=0.0, moon_excl=0.0)
    u = Unit(UNIT).init(**params)
    try:
        inp = Port(u, GEOMETRY)
        ints = Port(u, ["st_status", "st_n", "st_id"], "Integer")
        statuses = np.zeros(7, int)
        ties, changed_by_occultation = 0, 0
        geoms = random_geometries(4000 if case.startswith("12") else 6000, {"d": 17, "n": 29, "1": 41}[case[0]])
        for a, r, v, w, sun, moon in geoms:
            inp.write(np.concatenate([a.ravel(), r, v, w, sun, moon]))
            step(u, PERIOD)
            got = ints.read()
            status, n, ids = got[0], got[1], got[2:6]
            want, margins = conditions(a, r, w, sun, moon, **excl)
            best = []
            if want == 0:
                best, n_hidden, m = visible_brightest(catalogue, a[2], r, half_fov=half_fov, vlim=vlim)
                margins.append(m)
                if len(best) < 2:
                    want = 6
                elif n_hidden:
                    top4 = catalogue.brightest_in_cone(a[2], half_fov, vlim)[0]  # without the Earth
                    changed_by_occultation += not np.array_equal(top4, best)
            if min(margins) < 1e-9:
                ties += 1
                continue
            assert status == want, (status, want, a, r, w, sun, moon)
            statuses[want] += 1
            if want == 0:
                assert n == len(best)
                np.testing.assert_array_equal(ids[:n], catalogue.hip[best])
                np.testing.assert_array_equal(ids[n:], 0)
            else:
                assert n == 0 and np.all(ids == 0)
    finally:
        u.free()
    assert ties <= 5, ties
    print(f"{case}: statuses {statuses.tolist()}, occultation changed the stars {changed_by_occultation} times, "
          f"{ties} ties")
    if case == "defaults":
        assert all(statuses[s] >= 100 for s in (0, 1, 2, 4)) and statuses[3] >= 30, statuses
    elif case.startswith("12"):
        assert statuses[6] >= 300 and statuses[0] >= 100, statuses
    else:
        assert statuses[0] >= 2000 and changed_by_occultation >= 300, (statuses, changed_by_occultation)


def test_aberration_against_astropy(catalogue):
    """Truth: astropy 8 (ICRS -> GCRS with obsgeoloc/obsgeovel: the aberration of the Earth's
    barycentric velocity, ERFA epv00, plus the spacecraft's geocentric one, and the Sun's light
    deflection). 12 cases: epochs 2000-2050, LEO positions and velocities, attitudes that keep the
    Sun out of the exclusion cone; st_sigma = 0 so that st_s = A_BN u', u' the apparent
    direction. Every output star's A_BN^T st_s within 0.1" of astropy's apparent direction (stars
    more than 20 deg from the Sun: astropy's deflection term, absent here, stays below 0.025"
    there), while the aberration itself reaches 10" to 35"; and with st_aberration = false, st_s =
    A_BN st_v (1e-15)."""
    from astropy import units as au
    from astropy.coordinates import GCRS, CartesianRepresentation, SkyCoord
    from astropy.time import Time
    from astropy.utils import iers

    iers.conf.auto_download = False
    rng = np.random.default_rng(5)
    worst, shifts, n_stars = 0.0, [], 0
    for case in range(12):
        epoch = 2451545.0 + rng.uniform(0, 50 * 365.25)
        t0 = float(rng.uniform(0, 86400.0))
        d = rng.standard_normal(3)
        r = d / np.linalg.norm(d) * (R_E + 600e3)
        v = np.cross(r, rng.standard_normal(3))
        v *= 7560.0 / np.linalg.norm(v)
        # the Sun from astropy, to keep it out of the cone; attitude with the boresight away from it
        t = Time(epoch, format="jd", scale="utc") + t0 * au.s
        from astropy.coordinates import get_body
        sun = get_body("sun", t).cartesian.xyz.value
        sun /= np.linalg.norm(sun)
        while True:
            a = Rotation.random(random_state=int(rng.integers(1 << 30))).as_matrix()
            nadir_angle = math.acos(np.clip(-a[2] @ r / np.linalg.norm(r), -1, 1))
            if a[2] @ sun < math.cos(75 * DEG) and nadir_angle > math.asin(R_E / np.linalg.norm(r)) + 35 * DEG:
                break
        params = dict(st_sigma=0.0, st_acquisition_time=0.0, st_earth_exclusion=0.0, st_moon_exclusion=0.0,
                      st_earth_atmosphere=0.0, epoch_jd=epoch, A_BN=a, r_N=r, v_N=v, sun_N=sun)
        outs = {}
        for ab in (True, False):
            u = Unit(UNIT).init(start=t0, st_aberration=ab, **params)
            try:
                outs[ab] = (int(u.get("st_status")), int(u.get("st_n")), u.get("st_s"), u.get("st_v"),
                            u.get("st_id").astype(int))
            finally:
                u.free()
        status, n, s, sv, ids = outs[True]
        assert status == 0 and n == 4, (status, n)
        _, n0, s0, sv0, ids0 = outs[False]
        np.testing.assert_array_equal(ids0, ids)
        assert np.max(np.abs(s0[:n] - sv0[:n] @ a.T)) < 1e-15
        k = np.array([catalogue.by_hip[i] for i in ids[:n]])
        c = SkyCoord(ra=catalogue.ra[k] * au.rad, dec=catalogue.dec[k] * au.rad, frame="icrs")
        g = c.transform_to(GCRS(obstime=t, obsgeoloc=CartesianRepresentation(r * au.m),
                                obsgeovel=CartesianRepresentation(v * au.m / au.s)))
        app = np.array(g.cartesian.xyz.value).T
        app /= np.linalg.norm(app, axis=1, keepdims=True)
        mine = s[:n] @ a  # A_BN^T st_s, rows
        for j in range(n):
            if math.acos(np.clip(app[j] @ sun, -1, 1)) < 20 * DEG:
                continue
            err = math.atan2(np.linalg.norm(np.cross(mine[j], app[j])), mine[j] @ app[j]) / ARCSEC
            shift = math.atan2(np.linalg.norm(np.cross(sv[j], app[j])), sv[j] @ app[j]) / ARCSEC
            worst = max(worst, err)
            shifts.append(shift)
            n_stars += 1
    print(f"aberration vs astropy: worst {worst:.4f}\" over {n_stars} stars, shifts {min(shifts):.1f}-{max(shifts):.1f}\"")
    assert n_stars >= 30
    assert worst < 0.1, worst
    assert max(shifts) > 10.0 and max(shifts) < 35.0


def plant_orbit_record(h=PERIOD):
    """The plant FMU (defaults: the default orbit, epoch, ephemerides) at rest at A_BN = I (omega0
    = 0, no disturbance torque, no command: A_BN stays I), one orbit, with the sensors FMU fed its
    outputs at every step; returns the plant's outputs at each communication point and the
    sensors' st_status after each step."""
    mu, a = 3.986004418e14, 6878e3
    t_orb = 2 * math.pi * math.sqrt(a**3 / mu)
    n = int(math.ceil(t_orb / h))
    p = Unit("adcs_plant").init(omega0_BN_B=[0.0, 0.0, 0.0], gravity_gradient=False, residual_dipole=False)
    s = Unit(UNIT)
    try:
        out_p = Port(p, GEOMETRY)
        first = out_p.read()
        s.slave.setupExperiment(startTime=0.0)
        in_s = Port(s, GEOMETRY)
        in_s.write(first)
        s.slave.enterInitializationMode()
        s.slave.exitInitializationMode()
        st = Port(s, ["st_status", "st_n"], "Integer")
        rec = np.empty((n + 1, first.size))
        status = np.empty(n + 1, int)
        rec[0] = first
        status[0] = st.read()[0]
        for k in range(n):
            step(p, h)
            step(s, h)  # the update at (k+1) h, with the plant's outputs of k h
            x = out_p.read()
            in_s.write(x)
            rec[k + 1] = x
            status[k + 1] = st.read()[0]
    finally:
        p.free()
        s.free()
    return rec, status, t_orb


def test_status_timeline_over_one_orbit_at_the_seed_target(catalogue):
    """Truth: the plant FMU's recorded r_N, sun_N, moon_N (A_BN = I: the seed's target, the
    boresight +Z_N toward the celestial pole) and numpy: for each update k (at k 0.2 s, with the
    plant's outputs of the previous communication point) the README's conditions, the visible
    stars of the cone, and the acquisition count (10 good updates before the first output, again
    after each outage). The whole status sequence over one orbit (28 385 updates) equal exactly
    (updates within 1e-9 of a threshold excepted, none expected); the minutes the Earth blinds
    the head per orbit printed (the README quotes them) and within (0, 100) min."""
    rec, status, t_orb = plant_orbit_record()
    a = rec[:, :9].reshape(-1, 3, 3)
    assert np.max(np.abs(a - np.eye(3))) < 1e-12
    r, w, sun, moon = rec[:, 9:12], rec[:, 15:18], rec[:, 18:21], rec[:, 21:24]
    want = np.empty_like(status)
    good = 0
    ties = 0
    for k in range(len(status)):
        x = max(k - 1, 0)  # the inputs this update saw
        c, margins = conditions(a[x], r[x], w[x], sun[x], moon[x])
        if c == 0:
            best, _, m = visible_brightest(catalogue, a[x][2], r[x])
            margins.append(m)
            if len(best) < 2:
                c = 6
        ties += min(margins) < 1e-9
        if c == 0:
            good += 1
            c = 5 if good <= 10 else 0
        else:
            good = 0
        want[k] = c
    assert ties == 0, ties
    np.testing.assert_array_equal(status, want)
    share = {c: np.mean(status == c) * 100 for c in range(7)}
    earth_min = np.count_nonzero(status == 2) * PERIOD / 60
    print(f"one orbit ({t_orb:.1f} s) at A_BN = I: Earth blinds {earth_min:.1f} min; "
          + ", ".join(f"status {c}: {share[c]:.2f} %" for c in range(7)))
    assert 0 < earth_min < 100


def test_rate_stops_the_output_and_acquisition_resumes_it():
    """Truth: the issue's rule, counted in updates (README): at A_BN = I in a clear sky, the
    first output is update 10 (t = 2.0 s: 10 updates of status 5 before it); 2.01 deg/s across
    the boresight gives status 4 and st_n = 0 from the next update; back to rest, 10 updates of
    status 5 and the output resumes at the 11th; 1.99 deg/s across it, or 10 deg/s about the
    boresight, does not stop the output. Stepping at 0.2 s, 1.0 s (the outputs then hold the
    last update of each step) or 0.05 s gives the same updates (st_seq, st_status), exactly."""
    def run(h):
        u = Unit(UNIT).init(A_BN=np.eye(3), **CLEAR)
        try:
            seen = {int(u.get("st_seq")): int(u.get("st_status"))}
            t_end = 14.0
            while u.time < t_end - 1e-9:
                t = u.time
                w = [0.0, 2.01 * DEG, 0.0] if 6.0 - 1e-9 <= t < 7.0 - 1e-9 else (
                    [1.99 * DEG, 0.0, 10 * DEG] if t >= 12.0 - 1e-9 else [0.0, 0.0, 0.0])
                u.set("omega_BN_B", w)
                step(u, h)
                seen[int(u.get("st_seq"))] = int(u.get("st_status"))
                if seen[int(u.get("st_seq"))] != 0:
                    assert u.get("st_n") == 0
            return seen
        finally:
            u.free()

    fine = run(0.2)
    # updates k = seq - 1 at k 0.2 s; those of (6.0, 7.0] saw the rate (inputs held from the step start)
    want = {}
    for seq in range(1, 72):
        k = seq - 1
        if k < 10:
            want[seq] = 5
        elif 31 <= k <= 35:
            want[seq] = 4
        elif 36 <= k <= 45:
            want[seq] = 5
        else:
            want[seq] = 0
    assert fine == want
    tenth = run(0.05)
    assert all(tenth[s] == fine[s] for s in fine)
    coarse = run(1.0)
    assert all(coarse[s] == fine[s] for s in coarse), (coarse, fine)


def test_noise_grows_with_the_smear_as_documented():
    """Truth: the README's smear model, sigma_along = st_sigma g^(3/4), sigma_across =
    st_sigma g^(1/4), g = 1 + L^2/(12 w^2), L = |omega x s| st_exposure, w = st_psf_width (60"),
    along the unit smear direction omega x s / |omega x s|. At A_BN = I in a clear sky,
    omega = (1.5, 0.5, 3) deg/s (1.58 deg/s across the boresight), st_aberration = false (so the
    truth is A_BN st_v), 3000 updates of 4 stars: 12 000 samples of each component, normalised by
    the model's sigma of its star: standard deviations 1 within 3 % (standard error 0.65 %),
    means 0 within 4 standard errors. The along sigma is 3-8 x the at-rest 10"."""
    w = np.array([1.5, 0.5, 3.0]) * DEG
    geom = dict(CLEAR, omega_BN_B=w)
    u = Unit(UNIT).init(A_BN=np.eye(3), st_aberration=False, st_acquisition_time=0.0, **geom)
    try:
        reals = Port(u, ["st_s", "st_v"])
        za, zc, ratios = [], [], []
        for _ in range(3000):
            step(u, PERIOD)
            x = reals.read()
            s = reals.part(x, "st_s").reshape(4, 3)
            v = reals.part(x, "st_v").reshape(4, 3)
            assert u.get("st_status") == 0
            for j in range(4):
                smear = np.cross(w, v[j])
                rate = np.linalg.norm(smear)
                e_a = smear / rate
                e_c = np.cross(v[j], e_a)
                g = 1 + (rate * EXPOSURE / PSF) ** 2 / 12
                sa, sc = SIGMA * g**0.75, SIGMA * g**0.25
                err = s[j] - v[j]
                za.append(err @ e_a / sa)
                zc.append(err @ e_c / sc)
                ratios.append(sa / SIGMA)
    finally:
        u.free()
    za, zc = np.array(za), np.array(zc)
    n = len(za)
    print(f"smear: sigma_along {np.mean(ratios):.2f} x at rest; sd along {za.std(ddof=1):.4f}, across {zc.std(ddof=1):.4f}")
    for z in (za, zc):
        assert abs(z.std(ddof=1) - 1) < 0.03
        assert abs(z.mean()) < 4 / math.sqrt(n)
    assert 3 < np.mean(ratios) < 8


def qmethod_numpy(s, v):
    """Davenport's q-method with equal weights: B = sum s v^T, K = [[S - tr B I, z], [z^T, tr B]],
    z = sum s x v; the eigenvector of the largest eigenvalue (numpy eigh), scalar last, q4 >= 0."""
    b = sum(np.outer(si, vi) for si, vi in zip(s, v))
    z = sum(np.cross(si, vi) for si, vi in zip(s, v))
    sigma = np.trace(b)
    k = np.zeros((4, 4))
    k[:3, :3] = b + b.T - sigma * np.eye(3)
    k[:3, 3] = z
    k[3, :3] = z
    k[3, 3] = sigma
    vals, vecs = np.linalg.eigh(k)
    q = vecs[:, np.argmax(vals)]
    return q if q[3] >= 0 else -q


def a_of_q(q):
    """The model description's A(q) = (q4^2 - |q13|^2) I - 2 q4 [q13 x] + 2 q13 q13^T."""
    e, q4 = q[:3], q[3]
    ex = np.array([[0, -e[2], e[1]], [e[2], 0, -e[0]], [-e[1], e[0], 0]])
    return (q4 * q4 - e @ e) * np.eye(3) - 2 * q4 * ex + 2 * np.outer(e, e)


def test_quaternion_is_the_qmethod_of_the_output_stars():
    """Truth: Davenport's q-method written here (numpy eigh) and Shuster's first-order covariance
    P = sigma^2 (sum (I - s s^T))^-1 (M&C sec. 5.5). 3000 updates at rest in a clear sky, the
    boresight tilted up to 20 deg from +Z_N and turned about it at random (st_aberration = false:
    the truth is A_BN): st_q equals the q-method of the output (st_s, st_v) to 1e-10; st_q_valid;
    the error vector of A(st_q) against A_BN, normalised by sqrt(P_ii) per axis, has standard
    deviation 1 within 5 % on each axis (standard error 1.3 %); the cross-axis 1 sigma is 3"-10"
    and the roll about the boresight is measured worse (printed; the README quotes the ratio)."""
    rng = np.random.default_rng(9)
    u = Unit(UNIT).init(A_BN=np.eye(3), st_aberration=False, st_acquisition_time=0.0, **CLEAR)
    try:
        inp = Port(u, ["A_BN"])
        reals = Port(u, ["st_s", "st_v", "st_q"])
        z, sd_axes = [], []
        for _ in range(3000):
            tilt = rng.standard_normal(2)
            tilt *= rng.uniform(0, 20 * DEG) / np.linalg.norm(tilt)
            a = Rotation.from_rotvec([tilt[0], tilt[1], rng.uniform(-math.pi, math.pi)]).as_matrix().T
            inp.write(a.ravel())
            step(u, PERIOD)
            assert u.get("st_status") == 0 and u.get("st_q_valid") == 1
            x = reals.read()
            s = reals.part(x, "st_s").reshape(4, 3)
            v = reals.part(x, "st_v").reshape(4, 3)
            q = reals.part(x, "st_q")
            qn = qmethod_numpy(s, v)
            assert min(np.max(np.abs(q - qn)), np.max(np.abs(q + qn))) < 1e-10, (q, qn)
            # A_true = (I - [da x]) A(q): da from the skew part of A_true A(q)^T
            e = a @ a_of_q(q).T
            da = 0.5 * np.array([e[1, 2] - e[2, 1], e[2, 0] - e[0, 2], e[0, 1] - e[1, 0]])
            p = SIGMA**2 * np.linalg.inv(sum(np.eye(3) - np.outer(si, si) for si in s))
            z.append(da / np.sqrt(np.diag(p)))
            sd_axes.append(np.sqrt(np.diag(p)))
    finally:
        u.free()
    z = np.array(z)
    sd = z.std(axis=0, ddof=1)
    theory = np.sqrt(np.mean(np.array(sd_axes) ** 2, axis=0)) / ARCSEC
    print(f"quaternion: normalised sd {sd}, 1 sigma theory (x, y, roll) = {theory} arcsec, "
          f"roll / cross = {theory[2] / theory[:2].mean():.2f}")
    assert np.all(np.abs(sd - 1) < 0.05), sd
    assert 3 < theory[0] < 10 and 3 < theory[1] < 10
    assert theory[2] > 1.5 * theory[:2].mean()


def test_invalid_quaternion_is_the_identity():
    """Truth: README / model description: without a solution (status not 0) st_q = [0, 0, 0, 1],
    st_q_valid false; while acquiring at the start (status 5) in particular."""
    u = Unit(UNIT).init(A_BN=np.eye(3), **CLEAR)
    try:
        assert u.get("st_status") == 5
        assert u.get("st_q_valid") == 0
        np.testing.assert_array_equal(u.get("st_q"), [0, 0, 0, 1])
    finally:
        u.free()


GOLDEN_IDEAL_DIGEST = "7f3de99f50d4868413876e9068d899ee2aa402ec0045469762bf2bbc968dd720"


def _matmul3(a, b):
    """3x3 product in Python floats (no BLAS: the same bits on any CPU)."""
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _dcm_of_quaternion(q):
    """A(q) of a unit quaternion, scalar last (M&C eq. 2.125), in Python floats."""
    x, y, z, w = q
    return [
        [w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y)],
        [2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x)],
        [2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z],
    ]


def ideal_tracker_digest(unit, set_ideal=True):
    """SHA-256 of the sensors' outputs along 3000 steps of 0.1 s: six random attitudes (Python's
    Mersenne Twister, seed 3: the same on any platform), each followed by 500 steps of a 0.3 deg
    turn about a fixed axis, computed in Python floats (no BLAS, whose kernels differ in the
    last bit between CPUs). `set_ideal` False for a build before issue 17 (no st_ideal)."""
    import math
    import random

    gen = random.Random(3)
    half = math.radians(0.3) / 2
    ax = [0.6, -0.5, 0.62]
    n_ax = math.sqrt(sum(x * x for x in ax))
    step = _dcm_of_quaternion([math.sin(half) * x / n_ax for x in ax] + [math.cos(half)])
    u = Unit(unit)
    try:
        u.slave.setupExperiment(startTime=0.0)
        if set_ideal:
            u.set("st_ideal", True)
        u.set("seed", 7)
        u.slave.enterInitializationMode()
        u.slave.exitInitializationMode()
        names_r = [n for n in u.vr if n.startswith(("st_s[", "st_v[", "st_vmag[", "mag_b["))]
        names_i = [n for n in u.vr if n.startswith("st_id[") or n in ("st_n", "st_seq", "mag_seq")]
        vr_r = [u.vr[n] for n in names_r]
        vr_i = [u.vr[n] for n in names_i]
        vr_a = [u.vr[f"A_BN[{i},{j}]"] for i in range(1, 4) for j in range(1, 4)]
        h = hashlib.sha256()
        statuses = []
        t = 0.0
        for k in range(3000):
            if k % 500 == 0:
                q = [gen.gauss(0.0, 1.0) for _ in range(4)]
                nq = math.sqrt(sum(x * x for x in q))
                a = _dcm_of_quaternion([x / nq for x in q])
            a = _matmul3(step, a)
            u.slave.setReal(vr_a, [x for row in a for x in row])
            u.slave.doStep(currentCommunicationPoint=t, communicationStepSize=0.1)
            t += 0.1
            h.update(np.array(u.slave.getReal(vr_r)).tobytes())
            h.update(np.array(u.slave.getInteger(vr_i), dtype=np.int64).tobytes())
            if set_ideal:
                statuses.append((int(u.get("st_n")), int(u.get("st_status"))))
        return h.hexdigest(), (len(names_r), len(names_i)), statuses
    finally:
        u.free()


def test_ideal_tracker_is_bit_for_bit_the_seeds():
    """Truth: the FMU built from main before issue 17 (commit 04182e6): the same run there
    (`ideal_tracker_digest(.., set_ideal=False)` with ADCS_FMU_DIR at that build) and here with
    st_ideal = true (seed 7; 3000 steps of 0.1 s along 0.3 deg/step slews from six random
    attitudes): the SHA-256 of every st_s, st_v, st_vmag, mag_b (bits) and st_id, st_n, st_seq,
    mag_seq after each step equals the digest recorded from that FMU. The ideal head's
    st_status is 0 with a star and 6 without."""
    digest, counts, statuses = ideal_tracker_digest(UNIT)
    assert counts == (31, 7)
    assert all(status == (0 if n >= 1 else 6) for n, status in statuses)
    assert digest == GOLDEN_IDEAL_DIGEST


# ------------------------------------------------------------------ the interface, through fmpy


ICD_ADDITIONS = {
    # name: (causality, type, unit)
    "r_N[1]": ("input", "Real", "m"), "v_N[2]": ("input", "Real", "m/s"),
    "omega_BN_B[3]": ("input", "Real", "rad/s"), "sun_N[1]": ("input", "Real", "1"),
    "moon_N[3]": ("input", "Real", "1"), "epoch_jd": ("parameter", "Real", "d"),
    "st_ideal": ("parameter", "Boolean", None), "st_boresight_B[3]": ("parameter", "Real", "1"),
    "st_sun_exclusion": ("parameter", "Real", "rad"), "st_earth_exclusion": ("parameter", "Real", "rad"),
    "st_moon_exclusion": ("parameter", "Real", "rad"), "st_earth_atmosphere": ("parameter", "Real", "m"),
    "st_rate_max": ("parameter", "Real", "rad/s"), "st_exposure": ("parameter", "Real", "s"),
    "st_acquisition_time": ("parameter", "Real", "s"), "st_aberration": ("parameter", "Boolean", None),
    "st_status": ("output", "Integer", None), "st_q[4]": ("output", "Real", "1"),
    "st_q_valid": ("output", "Boolean", None),
}


def test_model_description_has_the_icd_additions():
    """Truth: ICD.md, "Additions: the real star tracker": each name with its causality, type and
    unit; the defaults of the issue as start values; the quaternion convention in st_q's
    description (scalar last, A(q) = A_BN)."""
    u = Unit(UNIT)
    try:
        for name, (caus, typ, unit) in ICD_ADDITIONS.items():
            v = u.var[name]
            assert (v.causality, v.type) == (caus, typ), name
            if unit:
                assert v.unit == unit, (name, v.unit)
        start = {n: u.var[n].start for n in u.var}
        assert float(start["epoch_jd"]) == 2461034.5
        assert start["st_ideal"] in ("false", False) and start["st_aberration"] in ("true", True)
        assert math.isclose(float(start["st_sun_exclusion"]), SUN_EXCL)
        assert math.isclose(float(start["st_earth_exclusion"]), EARTH_EXCL)
        assert math.isclose(float(start["st_moon_exclusion"]), MOON_EXCL)
        assert float(start["st_earth_atmosphere"]) == 100e3
        assert math.isclose(float(start["st_rate_max"]), RATE_MAX)
        assert float(start["st_exposure"]) == 0.1 and float(start["st_acquisition_time"]) == 2.0
        assert [float(start[f"st_boresight_B[{i}]"]) for i in (1, 2, 3)] == [0.0, 0.0, 1.0]
        d = u.var["st_q[1]"].description
        assert "scalar last" in d and "A(q)" in d and "A_BN" in d
    finally:
        u.free()


@pytest.mark.parametrize("settings, name, words", [
    (dict(st_boresight_B=[0.5, 0.0, 0.5]), "st_boresight_B", ["norm 0.7071", "unit vector"]),
    (dict(st_boresight_B=[0.0, 0.0, 1.5]), "st_boresight_B[3]", ["1.5"]),
    (dict(st_rate_max=0.0), "st_rate_max", ["= 0", "0 < rate"]),
    (dict(st_psf_width=0.0), "st_psf_width", ["= 0", "0 < width"]),
    (dict(epoch_jd=2488069.5), "epoch_jd", ["2488069.5", "2100"]),
    (dict(st_earth_exclusion=4.0), "st_earth_exclusion", ["4"]),
    (dict(st_acquisition_time=-1.0), "st_acquisition_time", ["-1"]),
    (dict(st_earth_atmosphere=2e6), "st_earth_atmosphere", ["2000000"]),
    (dict(st_exposure=-0.1), "st_exposure", ["-0.1"]),
    (dict(st_sun_exclusion=-0.1), "st_sun_exclusion", ["-0.1"]),
    (dict(st_moon_exclusion=3.5), "st_moon_exclusion", ["3.5"]),
    (dict(st_boresight_B=[float("nan"), 0.0, 1.0]), "st_boresight_B[1]", ["NaN"]),
])
def test_refused_parameters_name_the_variable_and_the_value(settings, name, words):
    """Truth: ICD / README limits. Each bad value is refused (at fmi2SetReal when outside the
    declared min/max, at fmi2ExitInitializationMode by the model's validation otherwise) with
    fmi2Error and a logged message naming the variable and the value; no crash."""
    u = Unit(UNIT)
    try:
        with pytest.raises(FMICallException) as exc:
            u.init(**settings)
        assert exc.value.status == FMI2_ERROR
        errs = errors_of(u)
        assert any(name in m and all(w in m for w in words) for m in errs), u.log_text()
    finally:
        u.slave.freeInstance()


@pytest.mark.parametrize("name, value, words", [
    ("r_N", [6000e3, 0.0, 0.0], ["r_N", "6000000", "surface"]),
    ("sun_N", [1.0, 0.1, 0.0], ["sun_N", "unit vector", "1.00498"]),
    ("moon_N", [0.0, 0.0, 0.5], ["moon_N", "0.5"]),
    ("v_N", [1e5, 6e4, 0.0], ["v_N", "116619", "112000"]),
])
def test_refused_inputs_name_the_input_and_the_value(name, value, words):
    """Truth: README input checks. A position below the surface, a Sun or Moon direction that is
    not a unit vector (beyond 1e-6), a speed of 1.12e5 m/s or more: fmi2DoStep answers fmi2Error
    with a message naming the input and the value; at initialisation too."""
    u = Unit(UNIT).init()
    try:
        step(u, 0.1)
        u.set(name, value)
        with pytest.raises(FMICallException) as exc:
            u.slave.doStep(currentCommunicationPoint=u.time, communicationStepSize=0.1)
        assert exc.value.status == FMI2_ERROR
        assert any(all(w in m for w in words) for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()
    u = Unit(UNIT)
    try:
        with pytest.raises(FMICallException):
            u.init(**{name: value})
        assert any(all(w in m for w in words) for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()


@pytest.mark.parametrize("name", ["r_N[2]", "omega_BN_B[1]", "sun_N[3]"])
def test_non_finite_geometry_is_refused_at_set_real(name):
    """Truth: the FMI layer's rule (ICD): a NaN for an input is refused at fmi2SetReal with
    fmi2Error and a message naming it."""
    u = Unit(UNIT).init()
    try:
        with pytest.raises(FMICallException) as exc:
            u.slave.setReal([u.vr[name]], [float("nan")])
        assert exc.value.status == FMI2_ERROR
        assert any(name in m for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()


def test_boresight_moves_the_field_of_view(catalogue):
    """Truth: the brute force of test_sensors' Catalogue. st_boresight_B = +X_B, st_ideal (the
    mount is not an effect of the issue), st_sigma = 0, at A_BN = I: the 4 brightest stars around
    +X_N, and st_s = st_v (body = inertial at A_BN = I) to 1e-15."""
    u = Unit(UNIT).init(st_ideal=True, st_sigma=0.0, st_boresight_B=[1.0, 0.0, 0.0], A_BN=np.eye(3))
    try:
        best, _, _ = catalogue.brightest_in_cone(np.array([1.0, 0.0, 0.0]), HALF_FOV, VLIM)
        np.testing.assert_array_equal(u.get("st_id").astype(int), catalogue.hip[best])
        assert np.max(np.abs(u.get("st_s") - u.get("st_v"))) < 1e-15
    finally:
        u.free()
