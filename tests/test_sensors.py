"""Sensor models of adcs_sensors, checked through fmpy on the packaged
target/fmu/adcs_sensors.fmu the way an outside tool uses it (parameters and inputs set by name,
fmi2DoStep, outputs read back).

Every expected value is computed here, independently of the unit's Rust code:

- the star catalogue is parsed from the FMU's own resources/ file with a Python reader written
  from the format table of fmus/adcs_sensors/README.md (magic, header, 28-byte records, FNV-1a
  checksum), and cross-checked against literature positions and magnitudes (Sirius, Vega,
  Polaris; SIMBAD / Yale Bright Star Catalogue values, J2000);
- the star selection is checked against a brute-force scan of that parsed catalogue in numpy;
- the magnetometer against the README equations written out again in numpy, against closed-form
  noise statistics (white sigma = D sqrt(fs/2), random-walk variance q^2 t, 1/f PSD h^2/f), and an
  overlapping Allan deviation implemented here from its definition (IEEE Std 1139 / NIST SP 1065,
  in the average-difference form, not the phase form of analysis.rs);
- the bad-input cases against the contract of ICD.md / issue 3 (refused, with a message, no crash).

Each test states its tolerance and its source of truth in its docstring. Statistical tolerances
are several standard errors wide; all random draws (numpy and the FMU's `seed`) are fixed, so a
run is reproducible.
"""

import ctypes
import math
import pathlib
import shutil
import struct
from functools import lru_cache

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CoSimulation,
    fmi2Integer,
    fmi2Real,
    fmi2ValueReference,
)
from scipy import signal, stats
from scipy.spatial.transform import Rotation

from conftest import ROOT, _calloc, _free, unzipped
from conftest import Unit as _Unit


class Unit(_Unit):
    """These tests check the seed's ideal tracker of MISSION.md ("Sensors"): st_ideal = true unless
    a test sets it (issue 17; the real head is tested in tests/test_star_tracker_real.py)."""

    def init(self, start=0.0, stop=None, **params):
        if self.unit == UNIT:
            params.setdefault("st_ideal", True)
        return super().init(start, stop, **params)


UNIT = "adcs_sensors"
NT = 1e-9
ARCSEC = np.pi / (180.0 * 3600.0)
FMI2_ERROR = 3
CATALOGUE_FILE = "star_catalogue_hip_v6p5.bin"

# MISSION.md ("Scenario") / README defaults
ST_SIGMA = 10.0 * ARCSEC  # 1 sigma per cross axis
ST_FOV = np.radians(60.0)  # full cone
ST_VLIM = 6.0
MAG_RANGE = 60_000 * NT
MAG_RES = 7.324 * NT
MAG_D = 500e-12  # T/sqrt(Hz), one-sided
MAG_Q = 0.02 * NT  # T/sqrt(s)
MAG_H = 0.1 * NT  # T, S(f) = h^2/f
MAG_T = 0.1
DEFAULT_MAG = dict(
    mag_misalignment=np.radians([0.1, -0.1, 0.1]),
    mag_nonorthogonality=np.radians([0.5, -0.5, 0.5]),
    mag_scale=[5e-3, -3e-3, 2e-3],
    mag_scale_asymmetry=[1e-3, -1e-3, 1e-3],
    mag_scale_nonlinearity=[1.5e-4] * 3,
    mag_bias0=np.array([50.0, -30.0, 20.0]) * NT,
)
# every magnetometer error off (the brief's "all others zero")
IDEAL = dict(
    mag_noise_density=0.0,
    mag_resolution=0.0,
    mag_bias_random_walk=0.0,
    mag_pink_noise=0.0,
    mag_misalignment=[0.0] * 3,
    mag_nonorthogonality=[0.0] * 3,
    mag_scale=[0.0] * 3,
    mag_scale_asymmetry=[0.0] * 3,
    mag_scale_nonlinearity=[0.0] * 3,
    mag_bias0=[0.0] * 3,
)
B_TYPICAL = np.array([21_000.0, -14_000.0, 35_000.0]) * NT

# Literature (J2000 ICRS, SIMBAD; V from the Yale Bright Star Catalogue 5th ed.)
FAMOUS = {
    "Sirius": (32349, 101.287, -16.716, -1.46),
    "Vega": (91262, 279.235, 38.784, 0.03),
    "Polaris": (11767, 37.95, 89.264, 1.98),
}


# ----------------------------------------------------------------------------- helpers


def unit_vec(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def radec_vec(ra, dec):
    """Unit vector of (RA, Dec) [rad] in N (ICRS): (cos d cos a, cos d sin a, sin d)."""
    return np.stack([np.cos(dec) * np.cos(ra), np.cos(dec) * np.sin(ra), np.sin(dec)], axis=-1)


def angle(a, b):
    """Angle between vectors (rows), robust for small angles (atan2 of |a x b| and a.b)."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.sum(a * b, axis=-1))


def dcm_with_boresight(v):
    """A rotation A_BN whose third row (the boresight +Z_B in N) is v."""
    e3 = unit_vec(v)
    helper = np.eye(3)[np.argmin(np.abs(e3))]
    e1 = unit_vec(np.cross(helper, e3))
    e2 = np.cross(e3, e1)
    return np.array([e1, e2, e3])


def random_dcms(n, seed):
    """n attitudes uniform over SO(3) (Haar): normalised 4-D Gaussian quaternions (Shoemake)."""
    q = np.random.default_rng(seed).standard_normal((n, 4))
    return Rotation.from_quat(q).as_matrix()


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for byte in data:
        h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


class Catalogue:
    """The resource file parsed from the README's "Resource format" (version 1, little-endian):
    magic ADCSSTAR, u32 version, u32 count, f64 V limit, f64 epoch, u32 L + source text, count x
    (i32 HIP, f64 RA rad, f64 Dec rad, f64 V), u64 FNV-1a of everything before it."""

    RECORD = np.dtype([("hip", "<i4"), ("ra", "<f8"), ("dec", "<f8"), ("v", "<f8")])

    def __init__(self, data):
        assert data[:8] == b"ADCSSTAR", data[:8]
        self.version, self.count = struct.unpack_from("<II", data, 8)
        self.vmag_limit, self.epoch = struct.unpack_from("<dd", data, 16)
        (n_src,) = struct.unpack_from("<I", data, 32)
        self.source = data[36 : 36 + n_src].decode("utf-8")
        off = 36 + n_src
        assert self.RECORD.itemsize == 28
        assert len(data) == off + 28 * self.count + 8, (len(data), off, self.count)
        (self.checksum,) = struct.unpack_from("<Q", data, len(data) - 8)
        self.checksum_ok = self.checksum == fnv1a64(data[:-8])
        rec = np.frombuffer(data, dtype=self.RECORD, count=self.count, offset=off)
        self.hip = rec["hip"].astype(np.int64)
        self.ra = rec["ra"].copy()
        self.dec = rec["dec"].copy()
        self.v = rec["v"].copy()
        self.vec = radec_vec(self.ra, self.dec)
        self.by_hip = {int(h): k for k, h in enumerate(self.hip)}

    def brightest_in_cone(self, c, half_angle, vlim, k=4):
        """Brute force over every star: V <= vlim and v.c >= cos(half_angle); the k smallest
        (V, HIP). Also returns all in-cone indices and the smallest distance of any star's v.c
        to the edge (to flag attitudes where rounding could decide)."""
        d = self.vec @ c
        cosr = math.cos(half_angle)
        ok = self.v <= vlim
        inside = np.nonzero(ok & (d >= cosr))[0]
        order = inside[np.lexsort((self.hip[inside], self.v[inside]))]
        edge = np.min(np.abs(d[ok] - cosr)) if ok.any() else np.inf
        return order[:k], inside, edge


@pytest.fixture(scope="module")
def catalogue():
    path = pathlib.Path(unzipped(UNIT)) / "resources" / CATALOGUE_FILE
    return Catalogue(path.read_bytes())


class Port:
    """Fast raw access to a fixed list of variables (one fmi2Get/SetReal or Integer call)."""

    def __init__(self, u, bases, kind="Real"):
        names = [n for b in bases for n in u.names(b)]
        self.slices, k = {}, 0
        for b in bases:
            m = len(u.names(b))
            self.slices[b] = slice(k, k + m)
            k += m
        self.n = len(names)
        self.vr = (fmi2ValueReference * self.n)(*[u.vr[x] for x in names])
        ctype = fmi2Real if kind == "Real" else fmi2Integer
        self.buf = (ctype * self.n)()
        self.view = np.ctypeslib.as_array(self.buf)
        self.get_fn = u.slave.fmi2GetReal if kind == "Real" else u.slave.fmi2GetInteger
        self.set_fn = u.slave.fmi2SetReal if kind == "Real" else u.slave.fmi2SetInteger
        self.u = u

    def read(self):
        self.get_fn(self.u.slave.component, self.vr, self.n, self.buf)
        return self.view.copy()

    def write(self, values):
        self.view[:] = np.asarray(values).ravel()
        self.set_fn(self.u.slave.component, self.vr, self.n, self.buf)

    def part(self, row, base):
        return row[..., self.slices[base]]


def step(u, h):
    u.slave.fmi2DoStep(u.slave.component, u.time, h, 1)
    u.time += h


def mag_unit(seed=1, **params):
    p = dict(IDEAL)
    p.update(params)
    return Unit(UNIT).init(seed=seed, **p)


def mag_record(u, n, fields=None, h=MAG_T):
    """mag_b after each of n steps of h (row k: the sample at the end of step k). If `fields`
    (n, 3) is given, row k is set as b_B at the start of step k (zero-order hold: the sample
    at the step's end uses it)."""
    out_p = Port(u, ["mag_b"])
    in_p = Port(u, ["b_B"]) if fields is not None else None
    out = np.empty((n, 3))
    comp, ds, t = u.slave.component, u.slave.fmi2DoStep, u.time
    for k in range(n):
        if in_p is not None:
            in_p.write(fields[k])
        ds(comp, t, h, 1)
        t += h
        out[k] = out_p.read()
    u.time = t
    return out


def mag_samples(fields, seed=1, **params):
    """One noiseless-setup sample per field (rows of `fields`, T)."""
    u = mag_unit(seed=seed, **params)
    try:
        return mag_record(u, len(fields), fields=np.asarray(fields, dtype=float))
    finally:
        u.free()


def mag_model(b, p):
    """The README's deterministic pipeline, equations 1-6, 9, 10 (noise off), written again:
    x = M_orth exp(-[phi x]) b; y = (1+s) x; z = (1 + a/2) y if y >= 0 else (1 - a/2) y;
    w = z (1 + k (z/R)^2); + bias0; clamp to +-R; r round(./r), half away from zero."""
    q = dict(IDEAL)
    q.update(p)
    b = np.atleast_2d(b)
    m_mis = Rotation.from_rotvec(q["mag_misalignment"]).as_matrix().T  # exp(-[phi x])
    axy, ayz, azx = q["mag_nonorthogonality"]
    zx, zy = math.sin(azx), (math.sin(ayz) - math.sin(axy) * math.sin(azx)) / math.cos(axy)
    m_orth = np.array([[1, 0, 0], [math.sin(axy), math.cos(axy), 0], [zx, zy, math.sqrt(1 - zx**2 - zy**2)]])
    x = b @ (m_orth @ m_mis).T
    y = (1 + np.asarray(q["mag_scale"])) * x
    a = np.asarray(q["mag_scale_asymmetry"])
    z = np.where(y >= 0, (1 + a / 2) * y, (1 - a / 2) * y)
    rng = q.get("mag_range", MAG_RANGE)
    w = z * (1 + np.asarray(q["mag_scale_nonlinearity"]) * (z / rng) ** 2)
    w = np.clip(w + np.asarray(q["mag_bias0"]), -rng, rng)
    r = q["mag_resolution"]
    if r:
        w = r * np.sign(w) * np.floor(np.abs(w / r) + 0.5)
    return w


def allan_deviation(y, tau0, factors):
    """Overlapping Allan deviation from its definition in averages (IEEE Std 1139, NIST SP 1065
    eq. 13): sigma^2(m tau0) = < (ybar_{k+m} - ybar_k)^2 > / 2 over every k, ybar_k the mean of
    y[k : k+m]. Returns (tau, adev)."""
    y = np.asarray(y, dtype=float) - np.mean(y)
    c = np.concatenate([[0.0], np.cumsum(y)])
    taus, adevs = [], []
    for m in factors:
        if 2 * m > len(y):
            continue
        ybar = (c[m:] - c[:-m]) / m  # ybar[k] = mean(y[k:k+m]), k = 0..N-m
        d = ybar[m:] - ybar[:-m]
        taus.append(m * tau0)
        adevs.append(math.sqrt(0.5 * np.mean(d * d)))
    return np.array(taus), np.array(adevs)


def loglog_slope(x, y):
    return np.polyfit(np.log10(x), np.log10(y), 1)[0]


class LoggedSlave:
    """fmpy FMU2Slave on any unzipped directory with the log captured; instantiation failures
    are kept, not raised (so the test can read what the logger got)."""

    def __init__(self, unzip_dir, resource_uri=None):
        from fmpy import read_model_description
        from fmpy.logging import addLoggerProxy

        self.md = read_model_description(str(pathlib.Path(unzip_dir) / "modelDescription.xml"))
        self.messages = []
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=str(unzip_dir), modelIdentifier=UNIT,
                               instanceName="probe")
        self._cb = fmi2CallbackFunctions()
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._cb.logger = self._logger
        self._cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(_calloc)
        self._cb.freeMemory = fmi2CallbackFreeMemoryTYPE(_free)
        addLoggerProxy(ctypes.byref(self._cb))
        self.error = None
        try:
            if resource_uri is None:
                self.slave.instantiate(callbacks=self._cb)
            else:  # what another importer would pass
                self.slave.callbacks = self._cb
                self.slave.component = self.slave.fmi2Instantiate(
                    b"probe", fmi2CoSimulation, self.md.guid.encode(), resource_uri.encode("utf-8"),
                    ctypes.byref(self._cb), 0, 0)
                if self.slave.component is None:
                    raise Exception("Failed to instantiate model")
        except Exception as e:  # noqa: BLE001 - kept for the assertion
            self.error = e

    def _log(self, env, name, status, category, message):
        self.messages.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self.messages)

    def close(self):
        if self.error is None:
            try:
                self.slave.terminate()
            except Exception:  # noqa: BLE001
                pass
            self.slave.freeInstance()
        else:
            self.slave.freeLibrary()


def run_probe(ls, n=5):
    """Initialise an instance with default parameters, n steps of 0.2 s; returns (st_n, st_id)."""
    s = ls.slave
    s.setupExperiment(startTime=0.0)
    vr = {v.name: v.valueReference for v in ls.md.modelVariables}
    s.setBoolean([vr["st_ideal"]], [True])  # the seed's ideal tracker (issue 17)
    s.enterInitializationMode()
    s.exitInitializationMode()
    for k in range(n):
        s.doStep(currentCommunicationPoint=0.2 * k, communicationStepSize=0.2)
    return s.getInteger([vr["st_n"]])[0], s.getInteger([vr[f"st_id[{i}]"] for i in range(1, 5)])


def copy_fmu(dest):
    shutil.copytree(unzipped(UNIT), dest)
    return dest


# ----------------------------------------------------------------------------- catalogue


def test_catalogue_resource_holds_thousands_of_real_stars(catalogue):
    """The resource file the FMU ships, parsed here from the README format table.

    Truth: the README format (magic, version 1, sizes, FNV-1a 64 checksum, recomputed here);
    astronomy: the sky holds about 5000 stars to V = 6.0 and about 9000 to V = 6.5 (Yale BSC:
    9110 objects to V ~ 6.5; MISSION.md: "about 4-5 thousand" to 6.0), the brightest being
    Sirius (V = -1.46). Bounds: 4000 <= N(V <= 6.0) <= 5500, 8000 <= N(V <= 6.5) <= 9500,
    brightest = HIP 32349 within 0.05 mag of -1.46; every RA in [0, 2 pi), Dec in [-pi/2, pi/2],
    V <= the header limit 6.5; HIP numbers positive and unique. Packaging fidelity: every star
    equals the committed extract data/hipparcos_v6p5.csv to 1e-12 rad / exactly in V (2 decimals).
    """
    c = catalogue
    assert c.version == 1
    assert c.checksum_ok, "FNV-1a 64 checksum of the resource does not match"
    assert c.vmag_limit == 6.5 and c.epoch == 1991.25
    assert "Hipparcos" in c.source, c.source
    assert 8000 <= c.count <= 9500, c.count
    n6 = int(np.sum(c.v <= 6.0))
    assert 4000 <= n6 <= 5500, n6
    assert np.all((c.ra >= 0) & (c.ra < 2 * np.pi)) and np.all(np.abs(c.dec) <= np.pi / 2)
    assert np.all(np.isfinite(c.v)) and c.v.max() <= c.vmag_limit
    assert np.all(c.hip > 0) and len(np.unique(c.hip)) == c.count
    k = int(np.argmin(c.v))
    assert c.hip[k] == 32349 and abs(c.v[k] + 1.46) <= 0.05, (c.hip[k], c.v[k])

    rows = [l.split(",") for l in (ROOT / "fmus/adcs_sensors/data/hipparcos_v6p5.csv").read_text().splitlines()
            if l and not l.startswith("#") and not l.startswith("hip")]
    csv = {int(r[0]): (math.radians(float(r[1])), math.radians(float(r[2])), float(r[3])) for r in rows}
    assert len(csv) == c.count
    for h, ra, dec, v in zip(c.hip, c.ra, c.dec, c.v):
        ra0, dec0, v0 = csv[int(h)]
        assert abs(ra - ra0) <= 1e-12 and abs(dec - dec0) <= 1e-12 and v == v0, (h, ra, dec, v)


@pytest.mark.parametrize("name", list(FAMOUS))
def test_famous_stars_are_where_the_literature_puts_them(name, catalogue):
    """Boresight pointed at the literature position, st_sigma = 0, through the FMU.

    Truth: SIMBAD J2000 RA/Dec and BSC V (module constant FAMOUS). The catalogue is at epoch
    J1991.25 without proper motion (README), so Sirius (1.34"/yr) may be 12" off; tolerance
    0.01 deg (36") on the direction, 0.05 mag on V. With a 2 deg FOV the star must be slot 1
    with its HIP number; st_s = A_BN st_v to 1e-15 (sigma = 0) and st_s[1] within 0.01 deg of
    +Z_B. With the default 60 deg FOV Sirius and Vega are still the brightest star reported
    (no brighter star within 30 deg of either: Canopus is 36 deg from Sirius, Arcturus 59 deg
    from Vega); Polaris is not (Dubhe, V 1.8, is 28 deg away), which is checked too.
    """
    hip, ra, dec, v = FAMOUS[name]
    v_lit = radec_vec(np.radians(ra), np.radians(dec))
    a = dcm_with_boresight(v_lit)
    for fov in (np.radians(2.0), ST_FOV):
        u = Unit(UNIT).init(A_BN=a, st_sigma=0.0, st_fov=fov)
        try:
            u.step(0.2)
            n, ids = int(u.get("st_n")), u.get("st_id").astype(int)
            s, sv, vm = u.get("st_s"), u.get("st_v"), u.get("st_vmag")
        finally:
            u.free()
        assert n >= 1
        np.testing.assert_allclose(s[:n], sv[:n] @ a.T, rtol=0, atol=1e-15)
        if fov < 0.1 or name != "Polaris":
            assert ids[0] == hip, (name, np.degrees(fov), ids)
            assert np.degrees(angle(sv[0], v_lit)) <= 0.01
            assert np.degrees(angle(s[0], np.array([0, 0, 1.0]))) <= 0.01
            assert abs(vm[0] - v) <= 0.05, vm[0]
            assert vm[0] == catalogue.v[catalogue.by_hip[hip]]
        else:
            assert hip in ids and ids[0] != hip and vm[0] < v, (ids, vm)


# ----------------------------------------------------------------------------- selection


@pytest.mark.parametrize(
    "cfg, n_att",
    [(dict(), 3000), (dict(st_fov=np.radians(12.0), st_vmag_limit=4.0), 1500)],
    ids=["default_60deg_V6", "narrow_12deg_V4"],
)
def test_selection_and_noise_over_random_attitudes(catalogue, cfg, n_att):
    """For many attitudes uniform over SO(3) (seeded numpy), one tracker update each.

    Truth: a brute-force scan of the catalogue parsed from the FMU's resources/ file
    (V <= st_vmag_limit and v.c >= cos(st_fov/2), c = A_BN^T z = boresight in N; 4 smallest
    (V, HIP)). Exact checks: st_n = min(4, stars in FOV); st_id in the brute-force order;
    st_vmag equal to the file's V; st_v = (cos d cos a, cos d sin a, sin d) of the file's RA/Dec
    to 1e-15; each angle(st_v, c) <= st_fov/2 + 1e-12; unused slots zero; |st_s| = 1 to 1e-15;
    st_seq +1 per update. Noise (sigma = 10", 1 sigma per cross axis, MISSION.md): with N
    stars, the two cross-axis components of st_s - A_BN st_v (on any orthonormal pair
    perpendicular to A_BN st_v: the perturbation is isotropic) each have a standard deviation
    within 3 % of sigma (relative standard error 1/sqrt(2N) <= 0.65 % for the default case),
    a mean within 4 standard errors of 0, and pass a Kolmogorov-Smirnov test against N(0, sigma)
    at p > 1e-3; the error angle is Rayleigh: mean sigma sqrt(pi/2) within 3 %, none beyond 6
    sigma (probability e^-18 per star). The narrow case (12 deg, V <= 4) covers n < 4; with
    its fewer stars the 3 % bounds widen to 5 standard errors (5/sqrt(2N) on the sd,
    5 x 0.523/sqrt(N) on the mean angle, 0.523 = the Rayleigh coefficient of variation).
    """
    sigma, fov, vlim = ST_SIGMA, cfg.get("st_fov", ST_FOV), cfg.get("st_vmag_limit", ST_VLIM)
    dcms = random_dcms(n_att, seed=20240 + n_att)
    u = Unit(UNIT).init(**cfg)
    try:
        a_in = Port(u, ["A_BN"])
        reals = Port(u, ["st_s", "st_v", "st_vmag"])
        ints = Port(u, ["st_n", "st_id", "st_seq"], "Integer")
        seq0 = ints.part(ints.read(), "st_seq")[0]
        rec_r, rec_i = [], []
        for a in dcms:
            a_in.write(a)
            step(u, 0.2)
            rec_r.append(reals.read())
            rec_i.append(ints.read())
    finally:
        u.free()
    rec_r, rec_i = np.array(rec_r), np.array(rec_i)
    np.testing.assert_array_equal(ints.part(rec_i, "st_seq")[:, 0], seq0 + 1 + np.arange(n_att))

    errs, ambiguous, n_hist = [], 0, np.zeros(5, int)
    for k, a in enumerate(dcms):
        c = a[2]
        n = int(ints.part(rec_i[k], "st_n")[0])
        ids = ints.part(rec_i[k], "st_id")
        s = reals.part(rec_r[k], "st_s").reshape(4, 3)
        v = reals.part(rec_r[k], "st_v").reshape(4, 3)
        vm = reals.part(rec_r[k], "st_vmag")
        best, inside, edge = catalogue.brightest_in_cone(c, fov / 2, vlim)
        n_hist[n] += 1
        if edge < 1e-12:  # a star within rounding of the FOV edge: skip the exact comparison
            ambiguous += 1
            continue
        assert n == min(4, len(inside)), (k, n, len(inside))
        np.testing.assert_array_equal(ids[:n], catalogue.hip[best], err_msg=f"attitude {k}")
        np.testing.assert_array_equal(vm[:n], catalogue.v[best])
        np.testing.assert_allclose(v[:n], catalogue.vec[best], rtol=0, atol=1e-15)
        assert np.all(angle(v[:n], c) <= fov / 2 + 1e-12)
        assert np.all(ids[n:] == 0) and np.all(vm[n:] == 0) and np.all(s[n:] == 0) and np.all(v[n:] == 0)
        np.testing.assert_allclose(np.linalg.norm(s[:n], axis=1), 1.0, rtol=0, atol=1e-15)
        if n:
            s_true = v[:n] @ a.T  # A_BN v_N, rows
            helper = np.eye(3)[np.argmin(np.abs(s_true), axis=1)]
            e1 = unit_vec(np.cross(helper, s_true))
            e2 = np.cross(s_true, e1)
            d = s[:n] - s_true
            errs.append(np.column_stack([np.sum(d * e1, 1), np.sum(d * e2, 1), angle(s[:n], s_true)]))
    assert ambiguous <= n_att // 500, ambiguous
    if "st_fov" in cfg:
        assert n_hist[0] > 0 and n_hist[1] > 0 and n_hist[2] > 0, n_hist
    e = np.concatenate(errs)
    n_stars = len(e)
    assert n_stars >= (10_000 if not cfg else 800), n_stars
    tol_sd = max(0.03, 5 / math.sqrt(2 * n_stars))  # >= 5 standard errors
    tol_mean_angle = max(0.03, 5 * math.sqrt(4 / math.pi - 1) / math.sqrt(n_stars))
    for j in (0, 1):
        sd = np.std(e[:, j])
        assert abs(sd / sigma - 1) <= tol_sd, (j, sd / ARCSEC, n_stars)
        assert abs(np.mean(e[:, j])) <= 4 * sigma / math.sqrt(n_stars), (j, np.mean(e[:, j]) / ARCSEC)
    p = stats.kstest(e[:, :2].ravel() / sigma, "norm").pvalue
    assert p > 1e-3, p
    mean_angle = np.mean(e[:, 2])
    assert abs(mean_angle / (sigma * math.sqrt(math.pi / 2)) - 1) <= tol_mean_angle, mean_angle / ARCSEC
    assert e[:, 2].max() < 6 * sigma, e[:, 2].max() / ARCSEC


# ----------------------------------------------------------------------------- timing


PIECES = 4  # inputs piecewise constant on [j, j+1) s, j = 0..3
PIECE_A = [Rotation.from_rotvec(np.radians(12.0 * j) * unit_vec([1, 2, 3])).as_matrix()
           @ dcm_with_boresight([0.3, -0.5, 0.8]) for j in range(PIECES)]
PIECE_B = [np.array([20_000 + 6_000 * j, -10_000 + 4_000 * j, 30_000 - 5_000 * j]) * NT for j in range(PIECES)]


def step_pattern(name):
    if name == "0.1 s":
        return [0.1] * (10 * PIECES)
    if name == "0.05 s":
        return [0.05] * (20 * PIECES)
    # variable: random points (kept 1e-4 s away from sample instants) plus exact sample
    # instants and 1e-16 s slivers, landing on every whole second; the last second is one
    # short and one 0.946 s step: steps from 1e-16 s to 0.946 s
    rng = np.random.default_rng(7)
    hs = []
    for j in range(PIECES):
        if j == PIECES - 1:  # one long step over 9 magnetometer and 4 tracker instants
            hs += [0.0537, 1e-16, 1.0 - 0.0537]
            continue
        pts = set()
        while len(pts) < 6:
            x = float(rng.uniform(0, 1))
            if abs(x * 10 - round(x * 10)) > 1e-3:
                pts.add(x)
        pts |= {0.3, 0.4 + 0.0}  # exact sample instants inside the second
        pts = sorted(pts | {0.0, 1.0})
        local = list(np.diff(pts))
        local.insert(3, 1e-16)
        local.insert(1, 1e-16)
        hs += local
    return hs


@lru_cache(maxsize=None)
def timing_run(name):
    """Default parameters (all noise on), inputs of piece floor(t) set at every communication
    point; returns rows (t, mag_seq, st_seq, mag_b..., st_s..., st_v..., st_id..., st_n)."""
    u = Unit(UNIT).init(seed=11, A_BN=PIECE_A[0], b_B=PIECE_B[0])
    try:
        a_in, b_in = Port(u, ["A_BN"]), Port(u, ["b_B"])
        reals = Port(u, ["mag_b", "st_s", "st_v", "st_vmag"])
        ints = Port(u, ["mag_seq", "st_seq", "st_n", "st_id"], "Integer")
        rows = [(0.0, reals.read(), ints.read())]
        for h in step_pattern(name):
            j = min(int(math.floor(u.time + 1e-9)), PIECES - 1)
            a_in.write(PIECE_A[j])
            b_in.write(PIECE_B[j])
            step(u, h)
            rows.append((u.time, reals.read(), ints.read()))
    finally:
        u.free()
    return rows, reals, ints


PATTERNS = ["0.1 s", "0.05 s", "variable"]


@pytest.mark.parametrize("name", PATTERNS)
def test_sample_instants_and_hold_are_exact(name):
    """Counters and hold at every communication point.

    Truth: MISSION.md / ICD (5 Hz tracker, 10 Hz magnetometer, hold in between) and the README
    rule "sample k at t_start + k T": after any step ending at t, st_seq = floor(t/0.2) + 1 and
    mag_seq = floor(t/0.1) + 1 exactly (t within 1e-7 s of an instant counts as on it: the
    FMU's tolerance is 1e-10 of the period). Where a counter did not move, its outputs are
    bit-identical to the previous point (hold). Each mag sample is the measurement of the input
    held over the step that contains its instant: the nearest of the four input fields is the
    expected piece with a margin (errors < 1000 nT vs >= 4000 nT between pieces), and st_s
    matches A_BN(piece) st_v within 1e-3 rad (pieces differ by 12 deg).
    """
    rows, reals, ints = timing_run(name)
    prev = None
    for t, r, i in rows:
        mag_seq, st_seq = ints.part(i, "mag_seq")[0], ints.part(i, "st_seq")[0]
        assert mag_seq == math.floor(t / 0.1 + 1e-6) + 1, (name, t, mag_seq)
        assert st_seq == math.floor(t / 0.2 + 1e-6) + 1, (name, t, st_seq)
        if prev is not None:
            pr, pi = prev
            if mag_seq == ints.part(pi, "mag_seq")[0]:
                assert np.array_equal(reals.part(r, "mag_b"), reals.part(pr, "mag_b")), (name, t)
            if st_seq == ints.part(pi, "st_seq")[0]:
                for b in ("st_s", "st_v", "st_vmag"):
                    assert np.array_equal(reals.part(r, b), reals.part(pr, b)), (name, t, b)
                assert np.array_equal(i[2:], pi[2:]), (name, t)
        prev = (r, i)
        # which input piece the latest samples used: the step containing the instant
        for seq, period, check in ((mag_seq, 0.1, "mag"), (st_seq, 0.2, "st")):
            t_k = (seq - 1) * period
            j = 0 if seq == 1 else min(max(math.ceil(t_k - 1e-7) - 1, 0), PIECES - 1)
            if check == "mag":
                dist = [np.linalg.norm(reals.part(r, "mag_b") - b) for b in PIECE_B]
                assert int(np.argmin(dist)) == j and dist[j] < 1000 * NT, (name, t, j, np.array(dist) / NT)
            else:
                n = ints.part(i, "st_n")[0]
                s = reals.part(r, "st_s").reshape(4, 3)[:n]
                v = reals.part(r, "st_v").reshape(4, 3)[:n]
                assert n == 4 and np.all(angle(s, v @ PIECE_A[j].T) < 1e-3), (name, t, j)


def test_same_samples_whatever_the_step_pattern():
    """Samples keyed by their counter are bit-identical across 0.1 s, 0.05 s and variable steps.

    Truth: the README timing rule (samples at t_start + k T with the inputs held over the step
    containing t_k, noise drawn per sample, not per step) and MISSION.md (bit-identical for the
    same seed): for the same piecewise-constant inputs every sample number seen under two step
    patterns carries the same mag_b / st_* bit for bit. The 0.05 s run sees every sample; the
    others must agree on every sample they see (tolerance: none).
    """
    ref_rows, reals, ints = timing_run("0.05 s")

    def samples(rows):
        mag, st = {}, {}
        for _, r, i in rows:
            mag[ints.part(i, "mag_seq")[0]] = reals.part(r, "mag_b")
            st[ints.part(i, "st_seq")[0]] = np.concatenate([reals.part(r, "st_s"), reals.part(r, "st_v"),
                                                            ints.part(i, "st_id").astype(float)])
        return mag, st

    ref_mag, ref_st = samples(ref_rows)
    assert sorted(ref_mag) == list(range(1, 10 * PIECES + 2)) and sorted(ref_st) == list(range(1, 5 * PIECES + 2))
    for name in ("0.1 s", "variable"):
        mag, st = samples(timing_run(name)[0])
        assert len(mag) >= 2 * PIECES and len(st) >= 2 * PIECES
        for k, v in mag.items():
            assert np.array_equal(v, ref_mag[k]), (name, "mag", k, (v - ref_mag[k]) / NT)
        for k, v in st.items():
            assert np.array_equal(v, ref_st[k]), (name, "st", k)


def test_no_drift_late_in_a_long_run():
    """Start time 17 000 s (the 3-orbit scenario's end), 60 steps of 0.1 s summed in floating
    point. Truth: README ("sample k at t_start + k T, one multiplication, never a sum"):
    mag_seq = floor((t - t0)/0.1) + 1 and st_seq = floor((t - t0)/0.2) + 1 at every point, exact."""
    t0 = 17_000.0
    u = Unit(UNIT).init(start=t0)
    try:
        for _ in range(60):
            u.step(0.1)
            assert u.get("mag_seq") == math.floor((u.time - t0) / 0.1 + 1e-6) + 1, u.time
            assert u.get("st_seq") == math.floor((u.time - t0) / 0.2 + 1e-6) + 1, u.time
            assert u.get("mag_valid") == 1.0
    finally:
        u.free()


# ----------------------------------------------------------------------------- seeds


def seed_run(seed):
    u = Unit(UNIT, instance_name=f"seed{seed}").init(seed=seed, mag_resolution=0.0)
    try:
        reals = Port(u, ["mag_b", "st_s", "st_v", "st_vmag"])
        ints = Port(u, ["st_n", "st_id", "st_seq", "mag_seq"], "Integer")
        a_in = Port(u, ["A_BN"])
        out = []
        for k, a in enumerate(random_dcms(30, seed=5)):
            a_in.write(a)
            step(u, 0.1)
            out.append(np.concatenate([reals.read(), ints.read()]))
        return np.array(out), reals
    finally:
        u.free()


def test_same_seed_same_outputs_other_seed_other_noise():
    """Truth: MISSION.md "the same seed gives bit-identical outputs". Default parameters except
    quantisation off (the 7.3 nT step would hide the 1.1 nT noise). Two instances with seed 7
    give identical outputs bit for bit over 30 steps with changing attitudes; seed 8 gives a
    different mag_b at every sample (white noise of 1.1 nT on each axis: equality has
    probability 0) and a different st_s for every star, while the noiseless parts (st_v, st_id,
    st_vmag, counters) stay identical; the mag difference is of the noise size (0.1-20 nT)."""
    a, reals = seed_run(7)
    b, _ = seed_run(7)
    c, _ = seed_run(8)
    np.testing.assert_array_equal(a, b)
    m = reals.slices["mag_b"]
    assert np.all(a[:, m] != c[:, m])
    d = np.abs(a[:, m] - c[:, m]) / NT
    assert 0.1 < np.median(d) < 20, np.median(d)
    s = reals.slices["st_s"]
    assert np.all(a[:, s] != c[:, s])
    rest = np.r_[reals.slices["st_v"], reals.slices["st_vmag"], np.arange(reals.n, a.shape[1])]
    np.testing.assert_array_equal(a[:, rest], c[:, rest])


# ----------------------------------------------------------------------------- magnetometer, deterministic


def random_fields(n, seed, scale=50_000 * NT):
    return np.random.default_rng(seed).uniform(-scale, scale, (n, 3))


def test_ideal_magnetometer_returns_the_truth():
    """Truth: the README pipeline with every error zero is the identity. Tolerance: none (bit
    for bit), 100 random fields within +-50 000 nT."""
    b = random_fields(100, 1)
    np.testing.assert_array_equal(mag_samples(b), b)


def test_bias0_alone_is_a_constant_offset():
    """Truth: README eq. 6 with q = 0: b_meas = b + bias0 at every sample. Tolerance 1e-19 T
    (rounding of the addition at 5e-5 T is 7e-21 T); the same offset for 200 fields and 200
    samples in time."""
    bias0 = np.array([50.0, -30.0, 20.0]) * NT
    b = random_fields(200, 2)
    np.testing.assert_allclose(mag_samples(b, mag_bias0=bias0) - b, np.tile(bias0, (200, 1)), rtol=0, atol=1e-19)


@pytest.mark.parametrize("s", [[5e-3, -3e-3, 2e-3], [0.2, -0.3, 0.05]])
def test_scale_alone_is_proportional(s):
    """Truth: README eq. 3, y = (1 + s) x per axis. Tolerance 1e-15 relative; the gain is the
    same for every field (200 random fields, both signs)."""
    b = random_fields(200, 3)
    np.testing.assert_allclose(mag_samples(b, mag_scale=s), b * (1 + np.array(s)), rtol=1e-15, atol=0)


def test_asymmetry_alone_gives_different_gains_for_plus_and_minus():
    """Truth: README eq. 4 / IEEE Std 528: gains K+ = 1 + a/2 for positive input, K- = 1 - a/2
    for negative, so (K+ - K-)/mean(K) = a. Tolerance 1e-14 on the gains, 1e-12 relative on a;
    each field magnitude 100 ... 59 000 nT on each axis."""
    a = np.array([1e-3, -1e-3, 2e-2])
    mags = np.geomspace(100, 59_000, 20)[:, None] * NT * np.ones(3)
    fields = np.concatenate([mags, -mags])
    out = mag_samples(fields, mag_scale_asymmetry=a)
    k_plus, k_minus = out[:20] / mags, out[20:] / (-mags)
    np.testing.assert_allclose(k_plus, np.tile(1 + a / 2, (20, 1)), rtol=0, atol=1e-14)
    np.testing.assert_allclose(k_minus, np.tile(1 - a / 2, (20, 1)), rtol=0, atol=1e-14)
    np.testing.assert_allclose((k_plus - k_minus) / ((k_plus + k_minus) / 2), np.tile(a, (20, 1)), rtol=1e-12)


def test_nonlinearity_alone_is_cubic():
    """Truth: README eq. 5, y = x (1 + k (x/R)^2), R = 60 000 nT: an odd cubic. Checks: the
    relative error (y - x)/x is a straight line in (x/R)^2 with slope k (1e-9 relative) and
    intercept 0 (1e-15); y(-x) = -y(x) bit for bit; y = x (1 + k (x/R)^2) to 1e-15 relative,
    for |x| from 600 to 59 400 nT (k = 1e-2, -2e-2, 1.5e-4: the last is the default)."""
    k = np.array([1e-2, -2e-2, 1.5e-4])
    x = np.linspace(0.01, 0.99, 40)[:, None] * MAG_RANGE * np.ones(3)
    out = mag_samples(np.concatenate([x, -x]), mag_scale_nonlinearity=k)
    y, y_neg = out[:40], out[40:]
    np.testing.assert_array_equal(y_neg, -y)
    np.testing.assert_allclose(y, x * (1 + k * (x / MAG_RANGE) ** 2), rtol=1e-15, atol=0)
    for j in range(3):
        slope, icpt = np.polyfit((x[:, j] / MAG_RANGE) ** 2, (y[:, j] - x[:, j]) / x[:, j], 1)
        assert abs(slope / k[j] - 1) < 1e-9 and abs(icpt) < 1e-15, (j, slope, icpt)


@pytest.mark.parametrize("phi", [np.radians([0.1, -0.1, 0.1]), [0.3, -0.2, 0.5]])
def test_misalignment_alone_is_a_rotation(phi):
    """Truth: README eq. 1, M_mis = A_SB = exp(-[phi x]) (passive rotation by the rotation
    vector phi), computed with scipy (Rotation.from_rotvec(phi).as_matrix().T). Tolerance
    1e-15 T-relative (5e-20 T absolute at 5e-5 T); |b| preserved to 1e-15 relative. Fields
    within +-30 000 nT per axis (|b| < 52 000 nT, so no rotated axis saturates)."""
    b = random_fields(100, 4, scale=30_000 * NT)
    out = mag_samples(b, mag_misalignment=phi)
    r = Rotation.from_rotvec(phi).as_matrix().T
    np.testing.assert_allclose(out, b @ r.T, rtol=0, atol=1e-15 * 5e-5)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), np.linalg.norm(b, axis=1), rtol=1e-15)


@pytest.mark.parametrize("alpha", [np.radians([0.5, -0.5, 0.5]), [0.05, -0.03, 0.08]])
def test_nonorthogonality_alone_sets_the_axis_pair_angles(alpha):
    """Each output axis measures the projection of the field on its sensing axis; the sensing
    axes (recovered here from the responses to fields along x, y, z of 40 000 nT) are unit
    vectors with angle(e_x, e_y) = 90 deg - a_xy, angle(e_y, e_z) = 90 deg - a_yz,
    angle(e_z, e_x) = 90 deg - a_zx (README eq. 2 and the ICD's "axis-pair angles"); e_x = x,
    e_y in the x-y plane (the README's convention). Tolerance 1e-14 rad on angles, 1e-15 on
    norms; linearity: 100 random fields give M b to 1e-15 x 5e-5 T."""
    b0 = 40_000 * NT
    m = mag_samples(np.eye(3) * b0, mag_nonorthogonality=alpha).T / b0  # column j: response to e_j
    e = m  # rows are the sensing axes
    np.testing.assert_allclose(np.linalg.norm(e, axis=1), 1.0, rtol=0, atol=1e-15)
    for (i, j), a in zip([(0, 1), (1, 2), (2, 0)], alpha):
        assert abs(angle(e[i], e[j]) - (np.pi / 2 - a)) < 1e-14, (i, j, angle(e[i], e[j]), a)
    np.testing.assert_array_equal(e[0], [1.0, 0.0, 0.0])
    assert e[1, 2] == 0.0
    b = random_fields(100, 5)
    np.testing.assert_allclose(mag_samples(b, mag_nonorthogonality=alpha), b @ e.T, rtol=0, atol=1e-15 * 5e-5)


def test_full_deterministic_pipeline_in_the_readme_order():
    """All deterministic sources on at once with larger-than-default values (noise and
    quantisation off), 300 random fields up to +-65 000 nT per axis (some saturate). Truth:
    mag_model(), the README equations re-written in numpy in the order
    Q(sat(S_nl(S_asym(S(M_orth M_mis b))) + bias)). Tolerance 1e-14 relative to the range
    (6e-19 T); a wrong order (e.g. bias before the scale factor, saturation before the bias)
    would differ by >= 1e-13 T. Also: with quantisation on, the output equals the model's to the
    bit except where the unquantised value is within 1e-9 of a half step."""
    p = dict(mag_misalignment=[0.02, -0.03, 0.01], mag_nonorthogonality=[0.01, -0.02, 0.015],
             mag_scale=[0.02, -0.01, 0.03], mag_scale_asymmetry=[0.01, -0.02, 0.015],
             mag_scale_nonlinearity=[0.01, 0.02, -0.01], mag_bias0=np.array([500.0, -300.0, 200.0]) * NT)
    b = random_fields(300, 6, scale=65_000 * NT)
    out = mag_samples(b, **p)
    np.testing.assert_allclose(out, mag_model(b, p), rtol=0, atol=1e-14 * MAG_RANGE)
    assert np.sum(np.abs(out) == MAG_RANGE) > 10  # the saturation branch was exercised
    pq = dict(p, mag_resolution=MAG_RES)
    outq, model = mag_samples(b, **pq), mag_model(b, pq)
    raw = mag_model(b, p) / MAG_RES
    near_half = np.abs(np.abs(raw - np.trunc(raw)) - 0.5) < 1e-9
    assert np.array_equal(outq[~near_half], model[~near_half])


def test_quantisation_is_exact_on_the_grid():
    """Truth: README eq. 10, mid-tread r round(x/r), half away from zero, r = 7.324 nT
    (datasheet = 2 x 60 000 nT / 2^14). Noise off: output = r round(b/r) bit for bit and
    |output - b| <= r/2 for 500 random fields; with every default noise on: each output is
    an integer multiple of r to 1e-9 of a step (1000 samples)."""
    b = random_fields(500, 7)
    out = mag_samples(b, mag_resolution=MAG_RES)
    expected = MAG_RES * np.sign(b) * np.floor(np.abs(b / MAG_RES) + 0.5)
    np.testing.assert_array_equal(out, expected)
    assert np.all(np.abs(out - b) <= MAG_RES / 2 * (1 + 1e-12))
    u = Unit(UNIT).init(b_B=B_TYPICAL)
    try:
        noisy = mag_record(u, 1000)
    finally:
        u.free()
    steps = noisy / MAG_RES
    assert np.max(np.abs(steps - np.round(steps))) < 1e-9
    assert len(np.unique(noisy[:, 0])) >= 2  # the 1.1 nT noise moves the reading across steps


def test_saturation_is_exact_at_the_range():
    """Truth: README eq. 9, clamp(., -R, R) per axis after the additive errors, R = 60 000 nT;
    then quantisation: a saturated axis reads r round(R/r) = 8192 r = 59 998.208 nT, within
    r/2 of R. Checks (exact, no tolerance): fields of +-60 001 ... +-1e6 nT read +-R (no
    quantisation); 59 990 nT + bias0 50 nT reads R; 59 000 nT with scale +5 % reads R; with
    r on, saturated axes read +-8192 r; with every default error and noise on, no output ever
    exceeds R in magnitude (2000 samples at +-1e5 nT)."""
    big = np.array([[60_001.0, -70_000.0, 1e6], [-1e6, 60_000.5, -60_000.000001]]) * NT
    np.testing.assert_array_equal(mag_samples(big), np.sign(big) * MAG_RANGE)
    out = mag_samples([[59_990 * NT, 0, 0]], mag_bias0=[50 * NT, 0, 0])
    assert out[0, 0] == MAG_RANGE
    out = mag_samples([[59_000 * NT, -59_000 * NT, 0]], mag_scale=[0.05, 0.05, 0])
    assert out[0, 0] == MAG_RANGE and out[0, 1] == -MAG_RANGE
    outq = mag_samples(big, mag_resolution=MAG_RES)
    np.testing.assert_array_equal(outq, np.sign(big) * 8192 * MAG_RES)
    assert abs(8192 * MAG_RES - MAG_RANGE) <= MAG_RES / 2
    u = Unit(UNIT).init(b_B=np.array([1e5, -1e5, 1e5]) * NT, mag_resolution=0.0)
    try:
        noisy = mag_record(u, 2000)
    finally:
        u.free()
    assert np.all(np.abs(noisy) <= MAG_RANGE)
    np.testing.assert_array_equal(noisy, np.tile([MAG_RANGE, -MAG_RANGE, MAG_RANGE], (2000, 1)))


# ----------------------------------------------------------------------------- magnetometer, noise


@pytest.mark.parametrize("period", [0.1, 0.05])
def test_white_noise_alone_has_sigma_d_sqrt_fs_over_2(period):
    """Truth: README eq. 7, sigma = D sqrt(fs/2) for a one-sided density D = 500 pT/sqrt(Hz)
    band-limited to Nyquist: 1.118 nT at 10 Hz, 1.581 nT at 20 Hz. With N = 3 x 10 000 samples
    (constant field): per-axis sd within 3 % (standard error 0.7 %), mean within 4 SE of 0,
    lag 1..5 autocorrelations and cross-axis correlations below 4/sqrt(N) (white, independent
    axes), normal by Kolmogorov-Smirnov at p > 1e-3."""
    sigma = MAG_D * math.sqrt(0.5 / period)
    u = mag_unit(mag_noise_density=MAG_D, mag_period=period, b_B=B_TYPICAL)
    try:
        e = mag_record(u, 10_000, h=period) - B_TYPICAL
    finally:
        u.free()
    n = len(e)
    for j in range(3):
        assert abs(np.std(e[:, j]) / sigma - 1) < 0.03, (j, np.std(e[:, j]) / NT, sigma / NT)
        assert abs(np.mean(e[:, j])) < 4 * sigma / math.sqrt(n)
        x = e[:, j] - e[:, j].mean()
        for lag in range(1, 6):
            rho = np.dot(x[:-lag], x[lag:]) / np.dot(x, x)
            assert abs(rho) < 4 / math.sqrt(n), (j, lag, rho)
    cc = np.corrcoef(e.T)
    assert np.all(np.abs(cc[np.triu_indices(3, 1)]) < 4 / math.sqrt(n)), cc
    assert stats.kstest(e.ravel() / sigma, "norm").pvalue > 1e-3


def test_bias_random_walk_alone_grows_linearly_in_variance():
    """Truth: README eq. 6, bias_k = bias_{k-1} + q sqrt(T) w_k from bias0 (0 here), q = 0.02
    nT/sqrt(s): Var[bias(t)] = q^2 t. An ensemble of 48 seeds x 3 axes = 144 walks of 100 s:
    Var(t)/(q^2 t) within 40 % at t = 1, 10, 100 s (chi-square with 144 dof: relative sd 12 %)
    and the log-log slope of Var(t) over t = 1 ... 100 s within 1 +- 0.15; the 144 000 one-step
    increments have sd q sqrt(T) within 1.5 % (SE 0.19 %) and lag-1 autocorrelation below
    4/sqrt(N). The first sample (t = 0) carries exactly bias0."""
    q, n = MAG_Q, 1000
    u = Unit(UNIT)
    walks = []
    try:
        for seed in range(1, 49):
            u.slave.reset()
            p = dict(IDEAL, mag_bias_random_walk=q, b_B=B_TYPICAL, seed=seed)
            u.init(**p)
            assert np.array_equal(u.get("mag_b"), B_TYPICAL)  # bias0 = 0 at t = 0
            walks.append(mag_record(u, n) - B_TYPICAL)
    finally:
        u.free()
    w = np.stack(walks)  # (seed, k, axis), k = 0 is t = 0.1 s
    flat = w.transpose(0, 2, 1).reshape(-1, n)  # (144, n)
    t = MAG_T * np.arange(1, n + 1)
    var = np.mean(flat**2, axis=0)
    for tt in (1.0, 10.0, 100.0):
        k = int(round(tt / MAG_T)) - 1
        assert abs(var[k] / (q**2 * t[k]) - 1) < 0.4, (tt, var[k] / (q**2 * t[k]))
    sel = slice(9, n)
    slope = loglog_slope(t[sel], var[sel])
    assert abs(slope - 1) < 0.15, slope
    inc = np.diff(np.concatenate([np.zeros((flat.shape[0], 1)), flat], axis=1), axis=1).ravel()
    assert abs(np.std(inc) / (q * math.sqrt(MAG_T)) - 1) < 0.015, np.std(inc) / (q * math.sqrt(MAG_T))
    d = np.diff(np.concatenate([np.zeros((flat.shape[0], 1)), flat], axis=1), axis=1)
    rho = np.sum(d[:, :-1] * d[:, 1:]) / np.sum(d * d)
    assert abs(rho) < 4 / math.sqrt(d.size), rho


def test_pink_noise_alone_has_a_one_over_f_spectrum():
    """Truth: README eq. 8, one-sided PSD S(f) = h^2/f, h = 0.1 nT. 2^17 samples (3.6 h) x 3
    axes; the PSD by scipy.signal.welch (Hann, 8192-sample segments, one-sided density): the
    log-log slope over 0.005 ... 1 Hz is -1 +- 0.1 (white noise would give 0, a random walk
    -2); the level S f / h^2 averaged (geometric mean) over 0.01 ... 1 Hz is within 25 % of 1
    (the README states the generator is within -0.1/+0.4 dB of h^2/f there). The Allan
    deviation is flat at the flicker floor h sqrt(2 ln 2) = 0.118 nT (NIST SP 1065, table 5):
    within 15 % at tau = 1 ... 100 s and slope within +-0.1 over that span."""
    h = MAG_H
    u = mag_unit(mag_pink_noise=h, b_B=B_TYPICAL)
    try:
        e = mag_record(u, 1 << 17) - B_TYPICAL
    finally:
        u.free()
    f, p = signal.welch(e.T, fs=1 / MAG_T, nperseg=8192, axis=-1)
    p = p.mean(axis=0)
    band = (f >= 0.005) & (f <= 1.0)
    slope = loglog_slope(f[band], p[band])
    assert abs(slope + 1) < 0.1, slope
    lvl = (f >= 0.01) & (f <= 1.0)
    level = np.exp(np.mean(np.log(p[lvl] * f[lvl] / h**2)))
    assert abs(level - 1) < 0.25, level
    floor = h * math.sqrt(2 * math.log(2))
    res = [allan_deviation(e[:, j], MAG_T, [10, 30, 100, 300, 1000]) for j in range(3)]
    tau = res[0][0]
    adev = np.sqrt(np.mean([r[1] ** 2 for r in res], axis=0))
    assert np.all(np.abs(adev / floor - 1) < 0.15), (tau, adev / NT)
    assert abs(loglog_slope(tau, adev)) < 0.1, loglog_slope(tau, adev)


def test_switching_one_source_off_leaves_the_others_unchanged():
    """Truth: the issue and README ("each source has its own stream; a source that is off draws
    nothing and leaves the others unchanged"). Same seed: the error with white + random walk +
    pink on equals the sum of the errors with each alone (constant field, noise sources
    additive in README eq. 6-8), to 1e-19 T (rounding at 5e-5 T), over 500 samples."""
    def err(**p):
        u = mag_unit(seed=3, b_B=B_TYPICAL, **p)
        try:
            return mag_record(u, 500) - B_TYPICAL
        finally:
            u.free()

    white, walk, pink = err(mag_noise_density=MAG_D), err(mag_bias_random_walk=MAG_Q), err(mag_pink_noise=MAG_H)
    allon = err(mag_noise_density=MAG_D, mag_bias_random_walk=MAG_Q, mag_pink_noise=MAG_H)
    np.testing.assert_allclose(allon, white + walk + pink, rtol=0, atol=1e-19)


def allan_checks(e, quant_sigma=0.0):
    """The Allan deviation of a default-noise error record e (N, 3): returns (tau, adev)."""
    factors = [1, 2, 3, 5, 7, 10, 30, 100, 300, 1000, 3000, 10_000, 30_000]
    res = [allan_deviation(e[:, j], MAG_T, factors) for j in range(3)]
    tau = res[0][0]
    adev = np.sqrt(np.mean([r[1] ** 2 for r in res], axis=0))
    white2 = MAG_D**2 / 2 + quant_sigma**2 * MAG_T  # one-sided density^2 / 2 (per tau)
    model = np.sqrt(white2 / tau + 2 * math.log(2) * MAG_H**2 + MAG_Q**2 * tau / 3)
    return tau, adev, model


@pytest.mark.parametrize("case", ["constant field, no quantisation", "moving field, quantisation on"])
def test_allan_deviation_of_the_default_error(case):
    """Every default error source on; 2e5 samples (5.6 h) x 3 axes; error = mag_b minus the
    deterministic part (README pipeline, mag_model) of the input held over each sample.

    Truth: the Allan deviation of white noise D/sqrt(2 tau), flicker h sqrt(2 ln 2), random walk
    q sqrt(tau/3) (IEEE Std 952, NIST SP 1065), D = 500 pT/sqrt(Hz), h = 0.1 nT, q = 0.02
    nT/sqrt(s); with quantisation and a field moving ~200 nT per sample, the quantisation error
    adds white noise of variance r^2/12 (r = 7.324 nT; README "Assumptions"). Checks: slope over
    tau = 0.1 ... 1 s is -1/2 +- 0.08; the level at every tau <= 300 s within 10 % of the sum of
    the three laws (sigma^2 adds), at 1000 s within 25 %; a rising branch at long tau:
    ADEV(3000 s) > 2 ADEV(30 s), slope over 300 ... 3000 s > 0.2, and the level at 3000 s within
    45 % of the model (about 13 independent averages of 3000 s on each axis).
    """
    n = 200_000
    if case.startswith("constant"):
        u = Unit(UNIT).init(b_B=B_TYPICAL, mag_resolution=0.0)
        fields = None
        det = mag_model(B_TYPICAL, DEFAULT_MAG)
        qs = 0.0
    else:
        u = Unit(UNIT).init(b_B=B_TYPICAL)
        t = MAG_T * np.arange(n)
        ang = 0.05 * t  # rad: field direction turning at 0.05 rad/s, |b| = 45 000 nT
        fields = 45_000 * NT * np.column_stack([np.cos(ang) * 0.8, np.sin(ang) * 0.8, 0.6 * np.cos(0.013 * t)])
        det = mag_model(fields, DEFAULT_MAG)
        qs = MAG_RES / math.sqrt(12)
    try:
        meas = mag_record(u, n, fields=fields)
    finally:
        u.free()
    e = meas - det
    tau, adev, model = allan_checks(e, qs)
    short = tau <= 1.0 + 1e-9
    s_short = loglog_slope(tau[short], adev[short])
    assert abs(s_short + 0.5) < 0.08, (s_short, adev[short] / NT)
    assert np.all(np.abs(adev[short] / model[short] - 1) < 0.10), (tau[short], adev[short] / model[short])
    i30, i300, i3000 = (int(np.argmin(np.abs(tau - x))) for x in (30, 300, 3000))
    assert adev[i3000] > 2 * adev[i30], (adev[i30] / NT, adev[i3000] / NT)
    assert loglog_slope(tau[i300 : i3000 + 1], adev[i300 : i3000 + 1]) > 0.2
    mid = tau <= 300 + 1e-9
    assert np.all(np.abs(adev[mid] / model[mid] - 1) < 0.10), (tau[mid], adev[mid] / model[mid])
    i1000 = int(np.argmin(np.abs(tau - 1000)))
    assert abs(adev[i1000] / model[i1000] - 1) < 0.25, (adev[i1000] / NT, model[i1000] / NT)
    assert abs(adev[i3000] / model[i3000] - 1) < 0.45, (adev[i3000] / NT, model[i3000] / NT)


# ----------------------------------------------------------------------------- bad input


def errors_of(u):
    return [m for s, _, m in u.messages if s == FMI2_ERROR]


@pytest.mark.parametrize("name, value", [("A_BN[2,3]", float("nan")), ("A_BN[1,1]", float("inf")),
                                         ("b_B[2]", float("nan"))])
def test_non_finite_truth_is_refused_at_set_real(name, value):
    """Truth: ICD / issue 3 (a NaN attitude is refused with a message). While stepping,
    fmi2SetReal of a non-finite input returns fmi2Error (status 3) and logs a message naming
    the variable; the instance is then freed without a crash."""
    u = Unit(UNIT).init()
    try:
        u.step(0.1)
        with pytest.raises(FMICallException) as exc:
            u.slave.setReal([u.vr[name]], [value])
        assert exc.value.status == FMI2_ERROR
        assert any(name in m and "finite" in m for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()


@pytest.mark.parametrize("label, a", [
    ("scaled 1.01 I", 1.01 * np.eye(3)),
    ("reflection", np.diag([1.0, 1.0, -1.0])),
    ("sheared", np.array([[1.0, 1e-3, 0], [0, 1, 0], [0, 0, 1]])),
])
def test_non_orthonormal_attitude_is_refused_at_do_step(label, a):
    """Truth: README check_inputs (|A A^T - I| <= 1e-6 and |det A - 1| <= 1e-6) and issue 3: a
    non-orthonormal or improper A_BN set while stepping is accepted by fmi2SetReal (each element
    is finite) and refused by fmi2DoStep with fmi2Error and a message naming A_BN and "rotation";
    the same matrix set before initialisation is refused at fmi2ExitInitializationMode."""
    u = Unit(UNIT).init()
    try:
        u.step(0.1)
        u.set("A_BN", a)
        with pytest.raises(FMICallException) as exc:
            u.step(0.1)
        assert exc.value.status == FMI2_ERROR
        assert any("A_BN" in m and "rotation" in m for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()
    u = Unit(UNIT)
    try:
        with pytest.raises(FMICallException) as exc:
            u.init(A_BN=a)
        assert exc.value.status == FMI2_ERROR
        assert any("A_BN" in m and "rotation" in m for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()


def test_nearly_orthonormal_attitude_from_another_plant_is_accepted():
    """The other side of the tolerance: a DCM with |A A^T - I| ~ 1e-8 (a plant in single
    precision or with a loose re-orthonormalisation) is not refused (README: limit 1e-6), and
    the stars are those of the exact rotation. Truth: README check_inputs tolerance."""
    a = random_dcms(1, 3)[0]
    a_off = a + 3e-9 * np.random.default_rng(1).standard_normal((3, 3))
    assert 1e-9 < np.linalg.norm(a_off @ a_off.T - np.eye(3)) < 1e-6
    u = Unit(UNIT).init(A_BN=a_off)
    v = Unit(UNIT, instance_name="exact").init(A_BN=a)
    try:
        u.step(0.2)
        v.step(0.2)
        assert np.array_equal(u.get("st_id"), v.get("st_id")) and u.get("st_n") == 4
    finally:
        u.free()
        v.free()


@pytest.mark.parametrize("name, value", [("mag_period", -0.1), ("st_period", -0.2),
                                         ("mag_period", 0.0), ("st_period", 0.0)])
def test_bad_period_is_refused_with_its_name(name, value):
    """Truth: ICD / README (periods refused outside [1e-6, 1e6] s, the message names the
    parameter). A negative period is refused at fmi2SetReal (below the variable's min = 0), a
    zero period at fmi2ExitInitializationMode (the model's validation); either way fmi2Error
    and a logged message containing the parameter's name; no crash."""
    u = Unit(UNIT)
    try:
        with pytest.raises(FMICallException) as exc:
            u.init(**{name: value})
        assert exc.value.status == FMI2_ERROR
        assert any(name in m for m in errors_of(u)), u.log_text()
    finally:
        u.slave.freeInstance()


@pytest.mark.parametrize("damage", ["missing", "truncated", "bad checksum", "empty"])
def test_missing_or_malformed_catalogue_is_refused_at_instantiation(damage, tmpdir_path):
    """Truth: issue 3 ("a missing or malformed catalogue is refused at instantiation with a
    message") and the README format. A copy of the unzipped FMU with resources/<catalogue>
    deleted, cut short by 100 bytes, with one record byte flipped, or empty: fmpy's
    fmi2Instantiate returns NULL ("Failed to instantiate"), and the logger got an error message
    that names the catalogue file; nothing crashes, the library unloads."""
    d = copy_fmu(tmpdir_path / "fmu")
    f = d / "resources" / CATALOGUE_FILE
    data = f.read_bytes()
    if damage == "missing":
        f.unlink()
    elif damage == "truncated":
        f.write_bytes(data[:-100])
    elif damage == "bad checksum":
        b = bytearray(data)
        b[len(b) // 2] ^= 0x01
        f.write_bytes(bytes(b))
    else:
        f.write_bytes(b"")
    ls = LoggedSlave(d)
    try:
        assert ls.error is not None and "Failed to instantiate" in str(ls.error)
        errs = [m for s, _, m in ls.messages if s >= FMI2_ERROR]
        assert any(CATALOGUE_FILE in m and "catalogue" in m for m in errs), ls.text()
    finally:
        ls.close()


@pytest.mark.parametrize("folder", ["dir with space/adcs sensors", "100% sure #1/été"])
def test_resource_location_with_special_characters_loads(folder, tmpdir_path):
    """Truth: issue 3 / RFC 8089 + RFC 3986 (fmpy passes a percent-encoded file URI,
    pathlib.as_uri(): space -> %20, % -> %25, # -> %23, UTF-8 bytes -> %XX). The FMU copied into
    such a folder instantiates, initialises and, after 1 s, reports the same 4 stars as the
    original location (catalogue read through the encoded URI, decoded exactly once)."""
    d = copy_fmu(tmpdir_path / folder)
    uri = (d / "resources").as_uri()
    assert "%20" in uri or "%25" in uri
    ls = LoggedSlave(d)
    ref = LoggedSlave(unzipped(UNIT))
    try:
        assert ls.error is None, ls.text()
        got, ref_ids = run_probe(ls), run_probe(ref)
        assert got[0] == 4 and got == ref_ids, (got, ref_ids)
    finally:
        ls.close()
        ref.close()


@pytest.mark.parametrize("form", ["file:/", "file://localhost/", "file:///", "trailing slash"])
def test_resource_uri_forms_that_other_importers_pass(form, tmpdir_path):
    """Truth: issue 3 ("accept file:/, file:/// and file://host/ forms and percent-encoded
    characters"), RFC 8089. fmi2Instantiate called directly with each form of the resources
    URI of a copy in a folder with a space; the instance runs and sees 4 stars."""
    d = copy_fmu(tmpdir_path / "a b")
    path = (d / "resources").as_posix()  # absolute, starts with '/'
    enc = (d / "resources").as_uri()[len("file://"):]  # percent-encoded path
    uri = {"file:/": "file:" + enc, "file://localhost/": "file://localhost" + enc,
           "file:///": "file://" + enc, "trailing slash": "file://" + enc + "/"}[form]
    assert path.startswith("/")
    ls = LoggedSlave(d, resource_uri=uri)
    try:
        assert ls.error is None, (uri, ls.text())
        n, _ = run_probe(ls)
        assert n == 4
    finally:
        ls.close()


def test_non_file_resource_location_is_refused_with_a_message(tmpdir_path):
    """Truth: the FMU's instantiate contract (fmus/adcs_sensors/model: the catalogue needs a
    file: URI of resources/) and issue 3 ("refused with a message"). An http: URI: NULL from
    fmi2Instantiate and a logged message naming fmuResourceLocation; no crash."""
    ls = LoggedSlave(unzipped(UNIT), resource_uri="http://example.com/resources")
    try:
        assert ls.error is not None
        errs = [m for st, _, m in ls.messages if st >= FMI2_ERROR]
        assert any("fmuResourceLocation" in m and "http://example.com/resources" in m for m in errs), ls.text()
    finally:
        ls.close()
