//! Analytic geocentric Sun and Moon positions in N = GCRF (ICRS axes), metres, from the TT
//! Julian date (two-part, as [`crate::time::Epoch::jd_tt`] gives it; TT is used for TDB, they
//! differ by < 2 ms).
//!
//! Positions are geometric (instantaneous, no light time, no aberration): astropy's GCRS
//! directions are apparent and differ from them by the annual aberration, ≈ 20.5″ for both.
//!
//! ## Sun
//! Mean elements and equation of the centre of J. Meeus, *Astronomical Formulae for
//! Calculators* (4th ed., Willmann-Bell 1988), "Solar coordinates", with its corrections for the
//! perturbations by Venus (A, B), Jupiter (C), the Moon (D, the Earth's motion about the
//! Earth-Moon barycentre) and the long-period inequality (E, H). With `T` = Julian centuries of
//! TT since 1900 January 0.5 (JD 2415020.0), angles in degrees:
//! ```text
//! L = 279.69668 + 36000.76892 T + 0.0003025 T²                      (mean longitude)
//! M = 358.47583 + 35999.04975 T − 0.000150 T² − 0.0000033 T³        (mean anomaly)
//! e = 0.01675104 − 0.0000418 T − 0.000000126 T²
//! C = (1.919460 − 0.004789 T − 0.000014 T²) sin M + (0.020094 − 0.000100 T) sin 2M + 0.000293 sin 3M
//! λ = L + C + 0.00134 cos A + 0.00154 cos B + 0.00200 cos C' + 0.00179 sin D + 0.00178 sin E
//! R = 1.0000002 (1 − e²) / (1 + e cos(M + C))
//!     + 5.43e-6 sin A + 15.75e-6 sin B + 16.27e-6 sin C' + 30.76e-6 cos D + 9.27e-6 sin H   [AU]
//! A = 153.23 + 22518.7541 T,  B = 216.57 + 45037.5082 T,  C' = 312.69 + 32964.3577 T,
//! D = 350.74 + 445267.1142 T − 0.00144 T²,  E = 231.19 + 20.20 T,  H = 353.40 + 65928.7155 T
//! ```
//! λ is the geometric longitude on the mean ecliptic and equinox of date, latitude 0 (< 1.2″).
//! *Why not Montenbruck & Gill eq. (3.43)*: its `λ = Ω + ω + M + 6892″ sin M + 72″ sin 2M` with
//! the constant `Ω + ω = 282.94°` (mean equinox J2000) omits the advance of the perihelion
//! (0.32°/century in a fixed frame): measured against SOFA's `epv00`, 586″ off by 2050, which
//! fails the 0.01° required here. The Meeus series without perturbation terms: 32″ max.
//!
//! ## Moon
//! O. Montenbruck, E. Gill, *Satellite Orbits* (Springer 2000), sec. 3.3.2, eqs. (3.47)–(3.49)
//! (after Brown's theory, the main perturbation terms). With `T` = Julian centuries of TT since
//! J2000 (JD 2451545.0):
//! ```text
//! L0 = 218.31617° + 481267.88088° T           (mean longitude, mean equinox of date*)
//! l  = 134.96292° + 477198.86753° T,  l' = 357.52543° + 35999.04944° T,
//! F  =  93.27283° + 483202.01873° T,  D  = 297.85027° + 445267.11135° T
//! λ = L0 + 22640″ sin l + 769″ sin 2l − 4586″ sin(l − 2D) + 2370″ sin 2D − 668″ sin l'
//!        − 412″ sin 2F − 212″ sin(2l − 2D) − 206″ sin(l + l' − 2D) + 192″ sin(l + 2D)
//!        − 165″ sin(l' − 2D) + 148″ sin(l − l') − 125″ sin D − 110″ sin(l + l') − 55″ sin(2F − 2D)
//! β = 18520″ sin(F + λ − L0 + 412″ sin 2F + 541″ sin l') − 526″ sin(F − 2D) + 44″ sin(l + F − 2D)
//!        − 31″ sin(−l + F − 2D) − 25″ sin(−2l + F) − 23″ sin(l' + F − 2D) + 21″ sin(−l + F)
//!        + 11″ sin(−l' + F − 2D)
//! r = 385000 − 20905 cos l − 3699 cos(2D − l) − 2956 cos 2D − 570 cos 2l + 246 cos(2l − 2D)
//!       − 205 cos(l' − 2D) − 171 cos(l + 2D) − 152 cos(l + l' − 2D)      [km]
//! ```
//! (*) M&G subtract 1.3972° T from L0 to refer λ to the equinox of J2000 and then rotate by the
//! J2000 obliquity; here λ, β stay on the ecliptic and equinox of date, the frame the theory is
//! built in, and are rotated rigorously as below.
//!
//! ## Frames
//! Ecliptic of date to GCRF: `r_N = A_ECL,Nᵀ r_ECL` with `A_ECL,N = R1(ε_A) · P·B` from
//! `sofars::coords::ecm06` (IAU 2006 mean obliquity ε_A and bias-precession matrix; the frame
//! bias EME2000 → GCRF, < 0.03″, is included, as is the tilt of the ecliptic of date against
//! that of J2000, 47″ per century). Nutation is not applied: both series give mean coordinates
//! of date, which bias-precession alone takes to GCRF.
//!
//! ## Accuracy (measured, 2000–2050)
//! Against SOFA `epv00` / `moon98` (Rust tests here; 20 000 dates for the Sun during
//! development) and astropy's built-in ephemerides (tests/test_sky.py, 300 random dates):
//! - Sun direction ≤ 15″ (mean 3.7″; residual: many planetary terms of ~2″ each), geometric;
//!   against astropy's apparent GCRS 0.0089° max, since that one contains the 20.5″ of
//!   aberration (worst case ≈ 35″ < 0.01°). Distance ≤ 2 700 km (2e-5).
//! - Moon direction ≤ 0.08° (mean 0.017°), distance ≤ 500 km.
//!
//! Valid 1900–2100, with errors growing slowly outside 2000–2050 (the Sun's mean elements are
//! polynomials of 1900, the Moon's linear in T).
//!
//! ## Cost (release, x86-64, best of 3 on a loaded 2-core machine)
//! [`sun_r_n_m`] 0.6 µs, [`moon_r_n_m`] 0.9 µs, [`SunMoon::at`] 1.3 µs (`ecm06` once).
//! The Sun moves 0.04″/s and the Moon 0.5″/s as seen from the Earth: callers may evaluate them
//! once per communication step rather than at every integration stage.

use crate::time::JD_J2000;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use sofars::coords::ecm06;

/// Astronomical unit [m] (IAU 2012 Resolution B2).
pub const AU_M: f64 = 149_597_870_700.0;
const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// Degrees, reduced to [0, 360), to radians.
fn rad(deg: f64) -> f64 {
    deg.rem_euclid(360.0).to_radians()
}

/// DCM from N (GCRF) to the mean ecliptic and equinox of date (`v_ECL = A v_N`).
pub fn a_ecl_n(jd_tt: (f64, f64)) -> Matrix3<f64> {
    let m = ecm06(jd_tt.0, jd_tt.1);
    Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
}

/// Geocentric Sun, mean ecliptic and equinox of date [m] (Meeus, see module docs).
pub fn sun_r_ecl_m(jd_tt: (f64, f64)) -> Vector3<f64> {
    let t = ((jd_tt.0 - 2_415_020.0) + jd_tt.1) / 36_525.0;
    let t2 = t * t;
    let l = 279.696_68 + 36_000.768_92 * t + 0.000_302_5 * t2;
    let m = rad(358.475_83 + 35_999.049_75 * t - 0.000_150 * t2 - 0.000_003_3 * t2 * t);
    let e = 0.016_751_04 - 0.000_041_8 * t - 0.000_000_126 * t2;
    let c = (1.919_460 - 0.004_789 * t - 0.000_014 * t2) * m.sin()
        + (0.020_094 - 0.000_100 * t) * (2.0 * m).sin()
        + 0.000_293 * (3.0 * m).sin();
    let a = rad(153.23 + 22_518.754_1 * t);
    let b = rad(216.57 + 45_037.508_2 * t);
    let cj = rad(312.69 + 32_964.357_7 * t);
    let d = rad(350.74 + 445_267.114_2 * t - 0.001_44 * t2);
    let ee = rad(231.19 + 20.20 * t);
    let h = rad(353.40 + 65_928.715_5 * t);
    let lambda = rad(l
        + c
        + 0.001_34 * a.cos()
        + 0.001_54 * b.cos()
        + 0.002_00 * cj.cos()
        + 0.001_79 * d.sin()
        + 0.001_78 * ee.sin());
    let nu = m + c.to_radians();
    let r_au = 1.000_000_2 * (1.0 - e * e) / (1.0 + e * nu.cos())
        + 5.43e-6 * a.sin()
        + 15.75e-6 * b.sin()
        + 16.27e-6 * cj.sin()
        + 30.76e-6 * d.cos()
        + 9.27e-6 * h.sin();
    let (s, co) = lambda.sin_cos();
    Vector3::new(co, s, 0.0) * (r_au * AU_M)
}

/// Geocentric Moon, mean ecliptic and equinox of date [m] (Montenbruck & Gill, module docs).
pub fn moon_r_ecl_m(jd_tt: (f64, f64)) -> Vector3<f64> {
    let t = ((jd_tt.0 - JD_J2000) + jd_tt.1) / 36_525.0;
    let l0 = rad(218.316_17 + 481_267.880_88 * t);
    let l = rad(134.962_92 + 477_198.867_53 * t);
    let lp = rad(357.525_43 + 35_999.049_44 * t);
    let f = rad(93.272_83 + 483_202.018_73 * t);
    let d = rad(297.850_27 + 445_267.111_35 * t);
    let sin = f64::sin;
    let cos = f64::cos;
    let lambda = l0
        + ARCSEC_RAD
            * (22_640.0 * sin(l) + 769.0 * sin(2.0 * l) - 4_586.0 * sin(l - 2.0 * d) + 2_370.0 * sin(2.0 * d)
                - 668.0 * sin(lp)
                - 412.0 * sin(2.0 * f)
                - 212.0 * sin(2.0 * l - 2.0 * d)
                - 206.0 * sin(l + lp - 2.0 * d)
                + 192.0 * sin(l + 2.0 * d)
                - 165.0 * sin(lp - 2.0 * d)
                + 148.0 * sin(l - lp)
                - 125.0 * sin(d)
                - 110.0 * sin(l + lp)
                - 55.0 * sin(2.0 * f - 2.0 * d));
    let beta = ARCSEC_RAD
        * (18_520.0 * sin(f + lambda - l0 + ARCSEC_RAD * (412.0 * sin(2.0 * f) + 541.0 * sin(lp)))
            - 526.0 * sin(f - 2.0 * d)
            + 44.0 * sin(l + f - 2.0 * d)
            - 31.0 * sin(-l + f - 2.0 * d)
            - 25.0 * sin(-2.0 * l + f)
            - 23.0 * sin(lp + f - 2.0 * d)
            + 21.0 * sin(-l + f)
            + 11.0 * sin(-lp + f - 2.0 * d));
    let r_km =
        385_000.0 - 20_905.0 * cos(l) - 3_699.0 * cos(2.0 * d - l) - 2_956.0 * cos(2.0 * d) - 570.0 * cos(2.0 * l)
            + 246.0 * cos(2.0 * l - 2.0 * d)
            - 205.0 * cos(lp - 2.0 * d)
            - 171.0 * cos(l + 2.0 * d)
            - 152.0 * cos(l + lp - 2.0 * d);
    let (sl, cl) = lambda.sin_cos();
    let (sb, cb) = beta.sin_cos();
    Vector3::new(cl * cb, sl * cb, sb) * (r_km * 1e3)
}

/// Geocentric Sun in GCRF [m].
pub fn sun_r_n_m(jd_tt: (f64, f64)) -> Vector3<f64> {
    a_ecl_n(jd_tt).transpose() * sun_r_ecl_m(jd_tt)
}

/// Geocentric Moon in GCRF [m].
pub fn moon_r_n_m(jd_tt: (f64, f64)) -> Vector3<f64> {
    a_ecl_n(jd_tt).transpose() * moon_r_ecl_m(jd_tt)
}

/// Unit vector from a spacecraft at `r_sc_n_m` to a body at `r_body_n_m` (both geocentric, N).
pub fn unit_from(r_body_n_m: &Vector3<f64>, r_sc_n_m: &Vector3<f64>) -> Vector3<f64> {
    (r_body_n_m - r_sc_n_m).normalize()
}

/// Sun and Moon at one instant (GCRF, m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SunMoon {
    pub r_sun_n_m: Vector3<f64>,
    pub r_moon_n_m: Vector3<f64>,
}

impl SunMoon {
    /// Both bodies at the TT Julian date `jd_tt` (one frame rotation shared).
    pub fn at(jd_tt: (f64, f64)) -> Self {
        let a_n_ecl = a_ecl_n(jd_tt).transpose();
        SunMoon { r_sun_n_m: a_n_ecl * sun_r_ecl_m(jd_tt), r_moon_n_m: a_n_ecl * moon_r_ecl_m(jd_tt) }
    }

    /// Unit vector from the spacecraft (geocentric `r_sc_n_m`) to the Sun, N.
    pub fn sun_from(&self, r_sc_n_m: &Vector3<f64>) -> Vector3<f64> {
        unit_from(&self.r_sun_n_m, r_sc_n_m)
    }

    /// Unit vector from the spacecraft to the Moon, N.
    pub fn moon_from(&self, r_sc_n_m: &Vector3<f64>) -> Vector3<f64> {
        unit_from(&self.r_moon_n_m, r_sc_n_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sofars::eph::{epv00, moon98};

    fn angle_deg(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        a.cross(b).norm().atan2(a.dot(b)).to_degrees()
    }

    fn dates() -> impl Iterator<Item = (f64, f64)> {
        // 2000-01-01 .. 2050-01-01, 977 dates with an irrational step (all phases of the Moon)
        (0..977).map(|i| (2_451_545.0, i as f64 * 18.691_234_5 + 0.37))
    }

    /// Truth: SOFA's epv00 (VSOP2000-based Earth ephemeris, ~km), geocentric Sun = −heliocentric
    /// Earth, in BCRS = ICRS axes.
    #[test]
    fn sun_against_sofa_epv00() {
        let (mut max_as, mut max_dr_km): (f64, f64) = (0.0, 0.0);
        for jd in dates() {
            let (pvh, _) = epv00(jd.0, jd.1).unwrap();
            let truth = -Vector3::new(pvh[0][0], pvh[0][1], pvh[0][2]) * AU_M;
            let ours = sun_r_n_m(jd);
            max_as = max_as.max(angle_deg(&ours, &truth) * 3600.0);
            max_dr_km = max_dr_km.max((ours.norm() - truth.norm()).abs() / 1e3);
        }
        eprintln!("Sun vs epv00: max {max_as:.2} arcsec, distance {max_dr_km:.0} km");
        assert!(max_as < 20.0, "{max_as}");
        assert!(max_dr_km < 4000.0, "{max_dr_km}");
    }

    /// Truth: SOFA's moon98 (Meeus' truncation of ELP-2000/82, ~10″), GCRS.
    #[test]
    fn moon_against_sofa_moon98() {
        let (mut max_deg, mut max_dr_km): (f64, f64) = (0.0, 0.0);
        for jd in dates() {
            let pv = moon98(jd.0, jd.1);
            let truth = Vector3::new(pv[0][0], pv[0][1], pv[0][2]) * AU_M;
            let ours = moon_r_n_m(jd);
            max_deg = max_deg.max(angle_deg(&ours, &truth));
            max_dr_km = max_dr_km.max((ours.norm() - truth.norm()).abs() / 1e3);
        }
        eprintln!("Moon vs moon98: max {max_deg:.4} deg, distance {max_dr_km:.0} km");
        assert!(max_deg < 0.12, "{max_deg}");
        assert!(max_dr_km < 800.0, "{max_dr_km}");
    }

    #[test]
    fn sun_moon_at_matches_the_single_functions_and_unit_vectors() {
        let jd = (2_461_034.5, 0.25);
        let sm = SunMoon::at(jd);
        assert!((sm.r_sun_n_m - sun_r_n_m(jd)).norm() < 1e-3);
        assert!((sm.r_moon_n_m - moon_r_n_m(jd)).norm() < 1e-6);
        let r_sc = Vector3::new(7000e3, 0.0, 0.0);
        let u = sm.sun_from(&r_sc);
        assert!((u.norm() - 1.0).abs() < 1e-15);
        assert!(angle_deg(&u, &sm.r_sun_n_m) < 7e6 / 1.47e11 * 57.3);
        let um = sm.moon_from(&r_sc);
        assert!((um - (sm.r_moon_n_m - r_sc).normalize()).norm() < 1e-15);
        // Sun near the winter solstice on 2025-12-25: declination ≈ −23.4°
        let dec = (sm.r_sun_n_m.z / sm.r_sun_n_m.norm()).asin().to_degrees();
        assert!((dec + 23.4).abs() < 0.2, "{dec}");
    }
}
