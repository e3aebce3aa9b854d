"""IGRF-14 of adcs_core (fmus/core/src/igrf.rs, issue 16) against an independent implementation,
ppigrf 2.1.0 (pure Python, PyPI; the same coefficient file IGRF14.shc):
``ppigrf.igrf_gc(r_km, theta_deg, phi_deg, date)`` takes the geocentric radius [km], colatitude
and east longitude [deg] and a datetime, and returns (B_r, B_theta, B_phi) [nT] (up, south,
east), each of shape (n_dates, n_points). Our side is the example
``cargo run --release -q -p adcs_core --example igrf_points`` (lines "decimal_year r_m colat_rad
lon_rad degree" in, "B_r B_theta B_phi" [nT] out).

Dates. Between the 5-yearly epochs IGRF is linear in time. Our module is linear in decimal years
(the IGRF convention: ``(t - epoch)/5`` with t in decimal years); ppigrf interpolates linearly in
datetimes. A decimal year turned into a datetime by the civil calendar (Jan 1 + fraction x
length of that year) is up to 0.8 day away from the instant at the same fraction of the 5-year
interval, i.e. up to ~0.25 nT with the secular variation of the early 1900s (more than the 0.1 nT
asked of the evaluation). So the accuracy test
hands ppigrf the datetime at the same fraction of the interval as our decimal year (both models
then use the same coefficients: any difference is the evaluation), and a second test measures
the calendar effect with the civil conversion.

Poles. ppigrf divides B_phi by sin(theta): NaN at theta = 0 exactly. There B_phi is compared
with ppigrf 1e-12 deg off the pole (the limit along the meridian, which is what our module
returns; the field changes by ~1e-9 nT over that distance). B_r and B_theta are compared at the
exact poles."""

import calendar
from datetime import datetime, timedelta

import numpy as np
import ppigrf
import pytest

from rust_examples import run_example

R_REF_KM = 6371.2
EPOCHS = np.arange(1900, 2030, 5)  # interpolation intervals start here; 2025-2030 the SV one


def run_igrf_points(lines):
    """Our field [nT], one row (B_r, B_theta, B_phi) per input line."""
    r = run_example("adcs_core", "igrf_points", "".join(lines), timeout=900)
    assert r.returncode == 0, r.stderr
    out = np.array([[float(v) for v in line.split()] for line in r.stdout.splitlines()])
    assert out.shape == (len(lines), 3), (out.shape, r.stderr)
    return out


def line(year, r_km, colat_deg, lon_deg, degree=13):
    vals = (float(year), float(r_km) * 1e3, float(np.radians(colat_deg)), float(np.radians(lon_deg)))
    return " ".join(repr(v) for v in vals) + f" {degree}\n"


def same_fraction_datetime(year):
    """The instant at the same fraction of its 5-year interval as the decimal year (ppigrf's
    time-linear interpolation then gives the coefficients of our decimal-year-linear one)."""
    e = int(EPOCHS[np.searchsorted(EPOCHS, year, side="right") - 1])
    lo, hi = datetime(e, 1, 1), datetime(e + 5, 1, 1)
    return lo + (hi - lo) * ((year - e) / 5.0)


def civil_datetime(year):
    """The decimal year by the civil calendar: Jan 1 + fraction x (365 or 366 days)."""
    y = int(np.floor(year))
    return datetime(y, 1, 1) + timedelta(days=(year - y) * (366 if calendar.isleap(y) else 365))


def ppigrf_at(r_km, colat_deg, lon_deg, dates, degree=13):
    """ppigrf at point i and date i (the diagonal of its n_dates x n_points output)."""
    with np.errstate(divide="ignore", invalid="ignore"):  # B_phi at theta = 0: 0/0
        b = ppigrf.igrf_gc(r_km, colat_deg, lon_deg, list(dates), max_degree=degree)
    return np.stack([np.diagonal(c) for c in b], axis=1)


def points(seed, n, n_pole):
    """n random points and dates (altitude 0-2000 km above 6371.2 km, colatitude 0-180 deg,
    longitude 0-360 deg, 1900-2030), the first n_pole at colatitude exactly 0 and the next n_pole
    exactly 180; dates 1900.0, 2025.0 and 2030.0 (the ends and the last epoch) included."""
    rng = np.random.default_rng(seed)
    r_km = R_REF_KM + 2000.0 * rng.random(n)
    r_km[:4] = R_REF_KM  # on the reference sphere (both poles among them)
    r_km[n_pole : n_pole + 4] = R_REF_KM
    colat = 180.0 * rng.random(n)
    colat[:n_pole] = 0.0
    colat[n_pole : 2 * n_pole] = 180.0
    lon = 360.0 * rng.random(n)
    year = 1900.0 + 130.0 * rng.random(n)
    year[[0, n_pole, 2 * n_pole]] = 1900.0
    year[[1, n_pole + 1, 2 * n_pole + 1]] = 2030.0
    year[2 * n_pole + 2] = 2025.0
    return r_km, colat, lon, year


def reference(r_km, colat, lon, dates, degree=13):
    """ppigrf, with B_phi at the poles from 1e-12 deg off the pole."""
    ref = ppigrf_at(r_km, colat, lon, dates, degree)
    pole = (colat == 0.0) | (colat == 180.0)
    off = np.where(colat == 0.0, 1e-12, 180.0 - 1e-12)[pole]
    ref[pole, 2] = ppigrf_at(r_km[pole], off, lon[pole], np.asarray(dates)[pole], degree)[:, 2]
    return ref


def test_degree_13_matches_ppigrf():
    """1040 points (20 at each pole), 1900-2030, degree 13: max |ours - ppigrf| < 0.1 nT on each
    component (the requirement); found ~1e-10 nT, so asserted at 1e-6 nT (rounding level of
    6e4 nT fields). No NaN or infinity anywhere, the poles included."""
    r_km, colat, lon, year = points(seed=16, n=1040, n_pole=20)
    ours = run_igrf_points([line(*p) for p in zip(year, r_km, colat, lon)])
    assert np.isfinite(ours).all()
    ref = reference(r_km, colat, lon, [same_fraction_datetime(y) for y in year])
    assert np.isfinite(ref).all()
    err = np.abs(ours - ref).max(axis=0)
    print(f"max |ours - ppigrf| [nT]: B_r {err[0]:.2e}, B_theta {err[1]:.2e}, B_phi {err[2]:.2e}")
    assert (err < 0.1).all(), err
    assert (err < 1e-6).all(), err
    # the test is not empty: fields of 2e4-7e4 nT at the surface, the poles among the largest
    assert np.linalg.norm(ours, axis=1).max() > 5e4


@pytest.mark.parametrize("degree", [1, 2, 5, 10, 12])
def test_truncated_degrees_match_ppigrf(degree):
    """ppigrf's max_degree truncation: 200 points (5 at each pole) per degree, < 1e-6 nT."""
    r_km, colat, lon, year = points(seed=100 + degree, n=200, n_pole=5)
    ours = run_igrf_points([line(*p, degree=degree) for p in zip(year, r_km, colat, lon)])
    ref = reference(r_km, colat, lon, [same_fraction_datetime(y) for y in year], degree)
    err = np.abs(ours - ref).max(axis=0)
    assert (err < 1e-6).all(), (degree, err)


def test_civil_calendar_dates():
    """The same decimal years given to ppigrf as civil-calendar datetimes (the usual conversion):
    the difference is the 0-0.8 day between the two ways of placing a decimal year in its
    interval times the secular variation, bounded by 0.5 nT (found 0.17 nT for this sample, up to
    0.24 nT for others, at the surface in the early 1900s); at the epochs themselves (Jan 1 of 1900, 1905, ...) both agree to rounding."""
    r_km, colat, lon, year = points(seed=16, n=1040, n_pole=20)
    ours = run_igrf_points([line(*p) for p in zip(year, r_km, colat, lon)])
    ref = reference(r_km, colat, lon, [civil_datetime(y) for y in year])
    err = np.abs(ours - ref).max(axis=0)
    print(f"civil calendar: max |ours - ppigrf| [nT]: {err}")
    assert (err < 0.5).all(), err
    at_epoch = np.isin(year, [1900.0, 2025.0, 2030.0])
    assert at_epoch.sum() >= 7
    assert (np.abs(ours - ref)[at_epoch] < 1e-6).all()


def test_refuses_dates_outside_the_model():
    """Before 1900.0 and after 2035.0 the example stops with the module's reason."""
    for year in (1899.99, 2035.01):
        r = run_example("adcs_core", "igrf_points", f"{year} 7000000 1 1 13\n", timeout=900)
        assert r.returncode == 1 and "1900.0 to 2035.0" in r.stderr, r.stderr
