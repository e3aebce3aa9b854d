//! Earth orientation: the DCM `A_EN` from N = GCRF (ICRS axes) to E = ITRF (Earth-fixed),
//! `v_E = A_EN v_N`, at FMU time `t` (seconds since the [`Epoch`]).
//!
//! Two models (parameter `earth_orientation`):
//! - **0 = [`EarthModel::Seed`]**, the seed's Earth: E aligned with N at t = 0 and turning about
//!   Z_N at `OMEGA_EARTH_RAD_S`: `A_EN = R3(OMEGA_EARTH_RAD_S · t)` ([`a_en_seed`]), bit for bit
//!   the rotation `field.rs` applies to the dipole axis (`A_NE m_E = A_ENᵀ m_E` equals
//!   `DipoleField::m_hat_n`, tested). Epoch, `dut1` and polar motion are ignored.
//! - **1 = [`EarthModel::Iers`]**, the IERS 2010 CIO-based transformation with the IAU 2006
//!   precession and IAU 2000A nutation (IERS Conventions 2010, ch. 5, eq. 5.1):
//!   `A_EN = W(t) · R3(ERA(UT1)) · Q(TT)`, where `Q = C2I` is the celestial-to-intermediate
//!   matrix (frame bias, precession, nutation via the CIP's X, Y and the CIO locator s;
//!   `sofars::pnp::c2i06a`), `ERA = 2π (0.7790572732640 + 1.00273781191135448 Du)` with `Du`
//!   = days of UT1 since J2000.0 (`sofars::erst::era00`), and the polar motion matrix
//!   `W = R1(−y_p) R2(−x_p) R3(s')` (SOFA's frame rotations; `sofars::pnp::pom00`, the TIO
//!   locator s' from `sp00`). The same product as ERFA's `c2t06a`.
//!
//! **Interpolation (the fast path, [`EarthOrientation::a_en`]).** The full IAU 2000A series
//! costs tens of µs per call, too much at every integration step. `Q` is evaluated at nodes
//! `t_k = k · NODE_SPACING_S` (k integer, 1 h apart, counted from the epoch), and between the two
//! nodes around `t` interpolated linearly element by element; ERA is applied exactly at every
//! call and W is a constant (s' taken at the epoch: it changes by 47 µas per century). Each node
//! is a pure function of `k`, so the result is a deterministic function of `t` alone: the
//! [`EarthOrientationCache`] only keeps the last two nodes to avoid recomputing them, and a
//! restored or fresh cache gives the same bits.
//!
//! *Interpolation error bound:* for a term of amplitude A and angular frequency ω the linear
//! interpolation error is at most A ω² h²/8. At h = 1 h the short-period nutation terms give
//! ≈ 6 µas (13.66 d, 0.23″ in Δψ and 0.10″ in Δε), ≈ 3 µas (9.13 d) and ≈ 1 µas (27.55 d); the
//! 18.6-yr, annual and precession terms far less: bound ≈ 10 µas. The chord of two rotations
//! ~6 mas apart shrinks the matrix by ~1e-16 (orthogonality is kept to that level). Measured
//! against the full model over 30 days (test `interpolated_matches_full_model`): max 7.7 µas;
//! against ERFA's `c2t06a` at 300 random dates of 2000–2050 (tests/test_sky.py): max 7.8 µas
//! interpolated, < 0.0001 µas full.
//!
//! **Angular velocity.** [`EarthOrientation::omega_en_e`]: ω of E relative to N in E
//! components, `W (0, 0, dERA/dt)` (IERS) or `(0, 0, OMEGA_EARTH_RAD_S)` (seed). The precession-
//! nutation rate (~1e-11 rad/s, i.e. < 1.5e-7 relative) is neglected.
//!
//! **Accuracy of the IERS model** is set by the inputs: the IAU 2006/2000A model itself is good
//! to ~0.1 mas; without the IERS celestial pole offsets dX, dY (not modelled, < 0.5 mas) and with
//! constant `dut1` (see `time.rs`, ≈ 0.02″ per day of run) and constant polar motion.
//!
//! **Cost** (release build, x86-64, `examples/sky_points.rs` `bench`, best of 3 runs on a
//! loaded 2-core machine): interpolated [`EarthOrientation::a_en`] 0.17 µs per call (one new
//! node per simulated hour, ≈ 75 µs, amortized in that figure); the full model
//! [`EarthOrientation::a_en_full`] 77 µs; the seed [`a_en_seed`] 0.03 µs.

use crate::constants::OMEGA_EARTH_RAD_S;
use crate::time::{Epoch, DAY_S};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use sofars::erst::era00;
use sofars::pnp::{c2i06a, c2t06a, pom00, sp00};

/// Spacing of the interpolation nodes of the celestial-to-intermediate matrix [s].
pub const NODE_SPACING_S: f64 = 3600.0;
/// Rate of the Earth rotation angle, 2π · 1.00273781191135448 rad per UT1 day [rad/s].
pub const ERA_RATE_RAD_S: f64 = 2.0 * std::f64::consts::PI * (1.0 + 0.002_737_811_911_354_48) / DAY_S;
/// Largest accepted |dut1| [s] (UTC keeps |UT1 − UTC| < 0.9 s).
pub const DUT1_MAX_S: f64 = 1.0;
/// Largest accepted |x_p|, |y_p| [rad] (1e-5 rad ≈ 2.06″; the observed pole wanders < 0.6″).
pub const POLAR_MAX_RAD: f64 = 1e-5;

/// Which Earth (parameter `earth_orientation`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum EarthModel {
    /// 0: E aligned with N at t = 0, rotating about Z_N at `OMEGA_EARTH_RAD_S`.
    Seed,
    /// 1: IAU 2006/2000A precession-nutation, ERA, polar motion (IERS Conventions 2010).
    Iers,
}

/// The codes of `earth_orientation` and their labels, for the units' parameter tables.
pub const EARTH_MODEL_CODES: [(EarthModel, &str); 2] =
    [(EarthModel::Seed, "the seed's Earth"), (EarthModel::Iers, "IERS")];

impl EarthModel {
    /// From the parameter value: 0 = seed, 1 = IERS.
    pub fn from_code(code: i32) -> Result<Self, String> {
        match code {
            0 => Ok(EarthModel::Seed),
            1 => Ok(EarthModel::Iers),
            _ => Err(format!("earth_orientation = {code}: must be 0 (seed: uniform rotation about Z_N) or 1 (IERS)")),
        }
    }
}

/// `A_EN` of the seed's Earth: `R3(OMEGA_EARTH_RAD_S · t_s)` (v_E = A_EN v_N).
pub fn a_en_seed(t_s: f64) -> Matrix3<f64> {
    let (s, c) = (OMEGA_EARTH_RAD_S * t_s).sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

fn to_matrix(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
}

/// R3(θ) as a frame rotation (SOFA's `iauRz` convention).
fn r3(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The Earth orientation of a run: model, epoch and Earth orientation parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EarthOrientation {
    model: EarthModel,
    epoch: Epoch,
    dut1_s: f64,
    polar_x_rad: f64,
    polar_y_rad: f64,
    /// UT1 at the epoch, two-part Julian date.
    ut1: (f64, f64),
    /// Polar motion matrix W (ITRF from TIRS), s' at the epoch.
    w: Matrix3<f64>,
}

/// The two interpolation nodes around the last `t` asked for. Owned by the caller; never
/// changes a result (nodes are pure functions of their index), only saves recomputing them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EarthOrientationCache {
    nodes: Option<Nodes>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Nodes {
    /// TT of the epoch the nodes belong to.
    key: (f64, f64),
    /// Index k of the first node.
    k: i64,
    /// Q(t_k), Q(t_{k+1}).
    q0: Matrix3<f64>,
    q1: Matrix3<f64>,
}

impl EarthOrientation {
    /// Validates the parameters: `dut1_s` finite with |dut1| ≤ [`DUT1_MAX_S`], polar motion
    /// finite with |x_p|, |y_p| ≤ [`POLAR_MAX_RAD`].
    pub fn new(
        model: EarthModel,
        epoch: Epoch,
        dut1_s: f64,
        polar_x_rad: f64,
        polar_y_rad: f64,
    ) -> Result<Self, String> {
        if !(dut1_s.is_finite() && dut1_s.abs() <= DUT1_MAX_S) {
            return Err(format!("dut1 = {dut1_s} s: must be finite with |UT1 - UTC| <= {DUT1_MAX_S} s"));
        }
        for (name, v) in [("polar_x", polar_x_rad), ("polar_y", polar_y_rad)] {
            if !(v.is_finite() && v.abs() <= POLAR_MAX_RAD) {
                return Err(format!(
                    "{name} = {v} rad: must be finite with magnitude <= {POLAR_MAX_RAD} rad (2.06 arcsec)"
                ));
            }
        }
        let ut1 = epoch.jd_ut1(0.0, dut1_s);
        let tt = epoch.jd_tt(0.0);
        let w = to_matrix(&pom00(polar_x_rad, polar_y_rad, sp00(tt.0, tt.1)));
        Ok(EarthOrientation { model, epoch, dut1_s, polar_x_rad, polar_y_rad, ut1, w })
    }

    /// The seed's Earth (model 0) at the default epoch.
    pub fn seed() -> Self {
        EarthOrientation::new(EarthModel::Seed, Epoch::default(), 0.0, 0.0, 0.0).expect("valid defaults")
    }

    pub fn model(&self) -> EarthModel {
        self.model
    }

    pub fn epoch(&self) -> &Epoch {
        &self.epoch
    }

    /// UT1 − UTC at the epoch [s].
    pub fn dut1_s(&self) -> f64 {
        self.dut1_s
    }

    /// Polar motion (x_p, y_p) [rad].
    pub fn polar_rad(&self) -> (f64, f64) {
        (self.polar_x_rad, self.polar_y_rad)
    }

    /// Earth rotation angle at `t_s` [rad, 0..2π] (IERS model).
    pub fn era_rad(&self, t_s: f64) -> f64 {
        era00(self.ut1.0, self.ut1.1 + t_s / DAY_S)
    }

    /// The celestial-to-intermediate matrix Q at node `k` (a pure function of `k`).
    fn node(&self, k: i64) -> Matrix3<f64> {
        let (tt1, tt2) = self.epoch.jd_tt(k as f64 * NODE_SPACING_S);
        to_matrix(&c2i06a(tt1, tt2))
    }

    /// `A_EN` at `t_s` (finite), the fast path: Q interpolated between hourly nodes (see the
    /// module docs for the error bound), ERA exact, W constant.
    pub fn a_en(&self, t_s: f64, cache: &mut EarthOrientationCache) -> Matrix3<f64> {
        match self.model {
            EarthModel::Seed => a_en_seed(t_s),
            EarthModel::Iers => {
                let kf = (t_s / NODE_SPACING_S).floor();
                let k = kf as i64;
                let key = self.epoch.jd_tt(0.0);
                let nodes = match cache.nodes {
                    Some(n) if n.key == key && n.k == k => n,
                    Some(n) if n.key == key && n.k + 1 == k => Nodes { key, k, q0: n.q1, q1: self.node(k + 1) },
                    _ => Nodes { key, k, q0: self.node(k), q1: self.node(k + 1) },
                };
                cache.nodes = Some(nodes);
                let (q0, q1) = (nodes.q0, nodes.q1);
                let f = (t_s - kf * NODE_SPACING_S) / NODE_SPACING_S;
                let q = q0.zip_map(&q1, |a, b| a + f * (b - a));
                self.w * (r3(self.era_rad(t_s)) * q)
            }
        }
    }

    /// `A_EN` at `t_s` from the full model at every call (IERS: `sofars::pnp::c2t06a`, i.e.
    /// ERFA's `c2t06a` with TT and UT1 from the epoch; seed: [`a_en_seed`]). Reference for the
    /// interpolation; ≈ 80 µs per call.
    pub fn a_en_full(&self, t_s: f64) -> Matrix3<f64> {
        match self.model {
            EarthModel::Seed => a_en_seed(t_s),
            EarthModel::Iers => {
                let (tt1, tt2) = self.epoch.jd_tt(t_s);
                let (u1, u2) = (self.ut1.0, self.ut1.1 + t_s / DAY_S);
                to_matrix(&c2t06a(tt1, tt2, u1, u2, self.polar_x_rad, self.polar_y_rad))
            }
        }
    }

    /// Angular velocity of E relative to N, in E components [rad/s]:
    /// `dA_EN/dt = −[ω×] A_EN`.
    pub fn omega_en_e(&self) -> Vector3<f64> {
        match self.model {
            EarthModel::Seed => Vector3::new(0.0, 0.0, OMEGA_EARTH_RAD_S),
            EarthModel::Iers => self.w * Vector3::new(0.0, 0.0, ERA_RATE_RAD_S),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{DipoleField, FieldModel};

    /// Rotation angle between two DCMs [arcsec].
    fn angle_as(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
        let d = a.transpose() * b;
        let v = Vector3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]);
        (0.5 * v.norm()).asin().to_degrees() * 3600.0
    }

    fn iers(jd_utc: f64, dut1: f64, xp: f64, yp: f64) -> EarthOrientation {
        EarthOrientation::new(EarthModel::Iers, Epoch::from_jd_utc(jd_utc).unwrap(), dut1, xp, yp).unwrap()
    }

    /// Truth: field.rs's own rotation of the dipole axis (the seed), bit for bit.
    #[test]
    fn seed_matches_field_rs_bit_for_bit() {
        let f = DipoleField::igrf13_2020(FieldModel::Tilted);
        let m_e = f.m_hat_n(0.0);
        let eo = EarthOrientation::seed();
        let mut cache = EarthOrientationCache::default();
        for t in [0.0, 1e-3, 1.0, 97.3, 5400.0, 86_164.1, 1.234_567e6, -42.0, 3.1e7] {
            let a_en = eo.a_en(t, &mut cache);
            assert_eq!(a_en, a_en_seed(t));
            assert_eq!(a_en, eo.a_en_full(t));
            let ours = a_en.transpose() * m_e;
            let field = f.m_hat_n(t);
            for i in 0..3 {
                assert_eq!(ours[i].to_bits() | (1 << 63), field[i].to_bits() | (1 << 63), "t = {t}, component {i}");
                assert_eq!(ours[i], field[i]);
            }
        }
        assert_eq!(eo.omega_en_e(), Vector3::new(0.0, 0.0, OMEGA_EARTH_RAD_S));
    }

    /// Truth: the full IAU 2006/2000A model (sofars c2t06a) at every call. Bound of the module
    /// docs: ~2 µas; the test requires < 20 µas and prints the max.
    #[test]
    fn interpolated_matches_full_model() {
        let eo = iers(2_461_034.5, 0.1, 1e-6, 1.5e-6);
        let mut cache = EarthOrientationCache::default();
        let mut max_as: f64 = 0.0;
        let n = 3000;
        for i in 0..n {
            // 30 days, irrational step so that every phase between nodes is visited
            let t = i as f64 * (30.0 * DAY_S / n as f64) * 0.999_873_1 + 17.0;
            let d = angle_as(&eo.a_en(t, &mut cache), &eo.a_en_full(t));
            max_as = max_as.max(d);
        }
        eprintln!("interpolated vs full A_EN: max {:.3} µas", max_as * 1e6);
        assert!(max_as < 20e-6, "max {max_as} arcsec");
        // at a node the interpolation is exact up to s' (constant) and rounding
        let d = angle_as(&eo.a_en(7.0 * NODE_SPACING_S, &mut cache), &eo.a_en_full(7.0 * NODE_SPACING_S));
        assert!(d < 1e-8, "{d}");
    }

    /// The result depends on t only, not on the cache's history (restored states continue
    /// bit for bit).
    #[test]
    fn deterministic_whatever_the_cache_history() {
        let eo = iers(2_455_000.3, -0.2, 0.0, 0.0);
        let other = iers(2_455_001.3, -0.2, 0.0, 0.0);
        let times = [0.0, 3599.999, 3600.0, 3600.001, 10_000.0, 7.3e5, -100.0, 12.5, 3600.0 * 200.5];
        let mut shared = EarthOrientationCache::default();
        let mut other_cache = EarthOrientationCache::default();
        let fresh: Vec<_> = times.iter().map(|&t| eo.a_en(t, &mut EarthOrientationCache::default())).collect();
        for pass in 0..3 {
            for (i, &t) in times.iter().enumerate().rev().skip(pass) {
                assert_eq!(eo.a_en(t, &mut shared), fresh[i], "t = {t}");
                // a cache filled by another run must not leak into this one
                other.a_en(t + 1.0, &mut shared);
                assert_eq!(eo.a_en(t, &mut shared), fresh[i]);
                other.a_en(t, &mut other_cache);
            }
        }
        // stepping forward node by node (the shift path) gives the same bits too
        let mut c = EarthOrientationCache::default();
        for i in 0..200 {
            let t = i as f64 * 1234.5;
            assert_eq!(eo.a_en(t, &mut c), eo.a_en(t, &mut EarthOrientationCache::default()));
        }
    }

    /// Truth: A_EN is a rotation; `dA/dt = −[ω×] A` (central difference of the full model).
    #[test]
    fn orthogonal_and_omega_consistent() {
        let eo = iers(2_458_000.25, 0.3, 5e-7, -2e-6);
        let mut cache = EarthOrientationCache::default();
        let t = 5000.0;
        let a = eo.a_en(t, &mut cache);
        assert!((a * a.transpose() - Matrix3::identity()).norm() < 1e-14);
        assert!((a.determinant() - 1.0).abs() < 1e-14);
        let h = 1.0;
        let da = (eo.a_en_full(t + h) - eo.a_en_full(t - h)) / (2.0 * h);
        let w = eo.omega_en_e();
        let expected = -w.cross_matrix() * eo.a_en_full(t);
        // the neglected precession-nutation rate is ~1e-11 rad/s
        assert!((da - expected).norm() < 3e-7 * w.norm(), "{}", (da - expected).norm());
        assert!((w.norm() - ERA_RATE_RAD_S).abs() < 1e-20);
    }

    /// Truth: the Earth turns once per 1/1.00273781191135448 UT1 day in ERA, and dut1 shifts
    /// the rotation by dut1 · dERA/dt (definitions of ERA and UT1).
    #[test]
    fn rotation_period_and_dut1() {
        let eo = iers(2_461_034.5, 0.0, 0.0, 0.0);
        let sidereal = DAY_S / (1.0 + 0.002_737_811_911_354_48);
        let (a, b) = (eo.a_en_full(100.0), eo.a_en_full(100.0 + sidereal));
        // only precession-nutation in a day (~0.14″ of precession) remains
        assert!(angle_as(&a, &b) < 1.0, "{}", angle_as(&a, &b));
        let late = iers(2_461_034.5, 0.5, 0.0, 0.0);
        let d = angle_as(&eo.a_en_full(0.0), &late.a_en_full(0.0));
        let expected = 0.5 * ERA_RATE_RAD_S * 180.0 / std::f64::consts::PI * 3600.0;
        assert!((d - expected).abs() < 1e-6 * expected, "{d} vs {expected}");
    }

    #[test]
    fn parameters_are_validated() {
        let e = Epoch::default();
        assert!(EarthOrientation::new(EarthModel::Iers, e, 1.5, 0.0, 0.0).unwrap_err().contains("dut1"));
        assert!(EarthOrientation::new(EarthModel::Iers, e, f64::NAN, 0.0, 0.0).is_err());
        assert!(EarthOrientation::new(EarthModel::Iers, e, 0.0, 1e-3, 0.0).unwrap_err().contains("polar_x"));
        assert!(EarthOrientation::new(EarthModel::Iers, e, 0.0, 0.0, f64::INFINITY).unwrap_err().contains("polar_y"));
        assert_eq!(EarthModel::from_code(0), Ok(EarthModel::Seed));
        assert_eq!(EarthModel::from_code(1), Ok(EarthModel::Iers));
        assert!(EarthModel::from_code(2).unwrap_err().contains("0 (seed"));
    }
}
