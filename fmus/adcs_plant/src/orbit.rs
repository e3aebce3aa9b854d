//! Two-body Keplerian orbit: Kepler's equation solved at any time, position and velocity in N.
//!
//! **Limits:** point-mass Earth (no J2, no drag, no third bodies); the elements are osculating
//! and constant. The position is a pure function of time (no numerical orbit integration), so it
//! closes to rounding after any number of periods.

use crate::params::OrbitElements;
use adcs_core::constants::MU_EARTH_M3_S2;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Newton's iteration stops once its correction is below this [rad]; the last correction is
/// applied to sin E and cos E by the angle-addition formula, exact to O(δE²) < 1e-18.
const KEPLER_FINISH_RAD: f64 = 1e-9;
/// Newton iterations before giving up (never reached for e < 1: typically 1–3 are needed).
const KEPLER_MAX_ITER: usize = 60;

/// Where the spacecraft is at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitState {
    /// Position, inertial [m].
    pub r_n_m: Vector3<f64>,
    /// Velocity, inertial [m/s].
    pub v_n_m_s: Vector3<f64>,
    /// Eccentric anomaly E [rad] and its sine and cosine (kept to warm-start nearby solutions).
    pub ecc_anomaly_rad: f64,
    pub sin_e: f64,
    pub cos_e: f64,
}

/// An elliptical two-body orbit, with the constants of its elements precomputed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeplerOrbit {
    a_m: f64,
    e: f64,
    /// Semi-minor axis a√(1 − e²) [m].
    b_m: f64,
    /// Mean motion √(μ/a³) [rad/s].
    n_rad_s: f64,
    /// Mean anomaly at t = 0 [rad].
    m0_rad: f64,
    /// Unit vectors to perigee and 90° ahead of it in the orbit plane, inertial.
    p_hat_n: Vector3<f64>,
    q_hat_n: Vector3<f64>,
}

/// Solves Kepler's equation E − e sin E = M by Newton's method from `e_guess`.
/// Returns (E, sin E, cos E).
pub fn solve_kepler(mean_anomaly_rad: f64, e: f64, e_guess: f64) -> (f64, f64, f64) {
    let mut ecc = e_guess;
    let (mut s, mut c) = ecc.sin_cos();
    for _ in 0..KEPLER_MAX_ITER {
        let delta = (ecc - e * s - mean_anomaly_rad) / (1.0 - e * c);
        ecc -= delta;
        if delta.abs() < KEPLER_FINISH_RAD {
            // sin(E − δ) = s cos δ − c sin δ, with cos δ = 1 − δ²/2 and sin δ = δ to O(δ³).
            let half_d2 = 0.5 * delta * delta;
            let (s_new, c_new) = (s * (1.0 - half_d2) - c * delta, c * (1.0 - half_d2) + s * delta);
            return (ecc, s_new, c_new);
        }
        (s, c) = ecc.sin_cos();
    }
    (ecc, s, c)
}

impl KeplerOrbit {
    /// The orbit of validated elements (0 ≤ e < 1, a > 0).
    pub fn new(el: &OrbitElements) -> Self {
        let e = el.e;
        let (so, co) = el.raan_rad.sin_cos();
        let (sw, cw) = el.argp_rad.sin_cos();
        let (si, ci) = el.i_rad.sin_cos();
        // Columns of R3(−Ω) R1(−i) R3(−ω): perifocal x (perigee) and y axes in N.
        let p_hat_n = Vector3::new(co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si);
        let q_hat_n = Vector3::new(-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si);
        let (sh, ch) = (0.5 * el.nu0_rad).sin_cos();
        let e0 = 2.0 * ((1.0 - e).sqrt() * sh).atan2((1.0 + e).sqrt() * ch);
        let m0_rad = (e0 - e * e0.sin()).rem_euclid(TAU);
        KeplerOrbit {
            a_m: el.a_m,
            e,
            b_m: el.a_m * (1.0 - e * e).sqrt(),
            n_rad_s: (MU_EARTH_M3_S2 / el.a_m.powi(3)).sqrt(),
            m0_rad,
            p_hat_n,
            q_hat_n,
        }
    }

    /// Orbital period 2π/n [s].
    pub fn period_s(&self) -> f64 {
        TAU / self.n_rad_s
    }

    /// Mean motion n [rad/s].
    pub fn mean_motion_rad_s(&self) -> f64 {
        self.n_rad_s
    }

    /// Mean anomaly at `t_s`, reduced to [0, 2π] (by floor rather than `rem_euclid`: same
    /// accuracy, since n t itself carries a rounding of ulp(n t), at a third of the cost).
    #[inline]
    pub fn mean_anomaly_rad(&self, t_s: f64) -> f64 {
        let m = self.m0_rad + self.n_rad_s * t_s;
        m - TAU * (m / TAU).floor()
    }

    /// Position and velocity at `t_s`, solving Kepler's equation from a cold start.
    pub fn state_at(&self, t_s: f64) -> OrbitState {
        let m = self.mean_anomaly_rad(t_s);
        let guess = if self.e < 0.8 { m + self.e * m.sin() } else { std::f64::consts::PI };
        let (ecc, s, c) = solve_kepler(m, self.e, guess);
        self.state_from_anomaly(ecc, s, c)
    }

    /// Position and velocity at `t_s`, warm-starting Kepler's equation from `near`, the state at
    /// `near_t_s` (a second-order Taylor predictor of E; one Newton step for the RK stages).
    /// Beyond half a radian of mean motion the predictor is no help and a cold start is used.
    pub fn state_near(&self, t_s: f64, near: &OrbitState, near_t_s: f64) -> OrbitState {
        let dt = t_s - near_t_s;
        if (self.n_rad_s * dt).abs() > 0.5 {
            return self.state_at(t_s);
        }
        let m = self.mean_anomaly_rad(t_s);
        let denom = 1.0 - self.e * near.cos_e;
        let e_dot = self.n_rad_s / denom;
        let e_ddot = -self.e * near.sin_e * e_dot * e_dot / denom;
        let mut guess = near.ecc_anomaly_rad + e_dot * dt + 0.5 * e_ddot * dt * dt;
        // Same branch as the reduced mean anomaly (|E − M| ≤ e < 1 < π).
        guess -= TAU * ((guess - m) / TAU).round();
        let (ecc, s, c) = solve_kepler(m, self.e, guess);
        self.state_from_anomaly(ecc, s, c)
    }

    fn state_from_anomaly(&self, ecc: f64, s: f64, c: f64) -> OrbitState {
        let r_n_m = self.a_m * (c - self.e) * self.p_hat_n + self.b_m * s * self.q_hat_n;
        let k = self.n_rad_s / (1.0 - self.e * c);
        let v_n_m_s = k * (-self.a_m * s * self.p_hat_n + self.b_m * c * self.q_hat_n);
        OrbitState { r_n_m, v_n_m_s, ecc_anomaly_rad: ecc, sin_e: s, cos_e: c }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PlantParams;

    fn default_orbit() -> (OrbitElements, KeplerOrbit) {
        let el = PlantParams::default().orbit;
        (el, KeplerOrbit::new(&el))
    }

    /// Truth: periodicity of the two-body problem. Tolerance 1 m (MISSION.md), measured ~1e-8 m.
    #[test]
    fn orbit_closes_after_one_period() {
        for e in [0.0, 0.02, 0.5, 0.9] {
            // Perigee at 7000 km whatever e.
            let el = OrbitElements { a_m: 7.0e6 / (1.0 - e), e, ..default_orbit().0 };
            let orbit = KeplerOrbit::new(&el);
            let t = orbit.period_s();
            let (s0, s1) = (orbit.state_at(0.0), orbit.state_at(t));
            assert!((s0.r_n_m - s1.r_n_m).norm() < 1.0, "e = {e}: {}", (s0.r_n_m - s1.r_n_m).norm());
            assert!((s0.v_n_m_s - s1.v_n_m_s).norm() < 1e-3);
            // Also after 3 orbits (the mission length).
            assert!((s0.r_n_m - orbit.state_at(3.0 * t).r_n_m).norm() < 1.0);
        }
    }

    /// Truth: the conserved quantities of the two-body problem (Vallado, §1.3, §2.2):
    /// vis-viva v² = μ(2/r − 1/a), |r × v| = √(μ a (1 − e²)), the Laplace–Runge–Lenz vector
    /// e = v × h / μ − r̂ pointing to perigee with |e| = e. Relative tolerance 1e-12.
    #[test]
    fn vis_viva_and_angular_momentum() {
        let (el, orbit) = default_orbit();
        let h_expected = (MU_EARTH_M3_S2 * el.a_m * (1.0 - el.e * el.e)).sqrt();
        let h_dir = Vector3::new(0.0, -el.i_rad.sin(), el.i_rad.cos());
        for k in 0..500 {
            let t = k as f64 * 37.3;
            let s = orbit.state_at(t);
            let (r, v) = (s.r_n_m.norm(), s.v_n_m_s.norm());
            let vis_viva = MU_EARTH_M3_S2 * (2.0 / r - 1.0 / el.a_m);
            assert!((v * v - vis_viva).abs() / vis_viva < 1e-12, "t = {t}");
            let h = s.r_n_m.cross(&s.v_n_m_s);
            assert!((h.norm() - h_expected).abs() / h_expected < 1e-12);
            assert!((h.normalize() - h_dir).norm() < 1e-12);
            let lrl = s.v_n_m_s.cross(&h) / MU_EARTH_M3_S2 - s.r_n_m / r;
            assert!((lrl - el.e * Vector3::x()).norm() < 1e-12, "t = {t}");
        }
    }

    /// Truth: at t = 0 the state is at true anomaly ν0: r = a(1 − e²)/(1 + e cos ν0) and the
    /// angle from perigee is ν0.
    #[test]
    fn initial_true_anomaly() {
        let (mut el, _) = default_orbit();
        el.e = 0.3;
        el.a_m = 1.0e7;
        for nu0 in [0.0, 0.5, 2.0, 3.0, -2.5] {
            el.nu0_rad = nu0;
            let s = KeplerOrbit::new(&el).state_at(0.0);
            let r = el.a_m * (1.0 - el.e * el.e) / (1.0 + el.e * nu0.cos());
            assert!((s.r_n_m.norm() - r).abs() < 1e-6);
            let p_hat = Vector3::x(); // Ω = ω = 0 ⇒ perigee along X_N
            let nu = s.r_n_m.normalize().dot(&p_hat).clamp(-1.0, 1.0).acos();
            assert!((nu - nu0.abs()).abs() < 1e-9, "ν0 = {nu0}: got {nu}");
        }
    }

    /// Truth: an independent numerical (Cowell) integration of r̈ = −μ r/|r|³ with RK4 at 1 s
    /// written here; over one orbit it agrees with the Kepler solution within 1 mm.
    #[test]
    fn agrees_with_numerical_two_body_integration() {
        let el = OrbitElements { a_m: 7.2e6, e: 0.1, i_rad: 1.1, raan_rad: 0.4, argp_rad: 2.0, nu0_rad: 0.7 };
        let orbit = KeplerOrbit::new(&el);
        let s0 = orbit.state_at(0.0);
        let acc = |r: &Vector3<f64>| -MU_EARTH_M3_S2 * r / r.norm().powi(3);
        let (mut r, mut v) = (s0.r_n_m, s0.v_n_m_s);
        let h = 1.0;
        let steps = orbit.period_s().floor() as usize;
        for _ in 0..steps {
            let (k1r, k1v) = (v, acc(&r));
            let (k2r, k2v) = (v + 0.5 * h * k1v, acc(&(r + 0.5 * h * k1r)));
            let (k3r, k3v) = (v + 0.5 * h * k2v, acc(&(r + 0.5 * h * k2r)));
            let (k4r, k4v) = (v + h * k3v, acc(&(r + h * k3r)));
            r += h / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        let s = orbit.state_at(steps as f64 * h);
        assert!((s.r_n_m - r).norm() < 1e-3, "{} m", (s.r_n_m - r).norm());
        assert!((s.v_n_m_s - v).norm() < 1e-6);
    }

    /// Truth: the warm start converges to the same root as the cold start (Kepler's equation has
    /// one root); identical to 1e-15 rad / 1e-8 m, including across the 2π wrap of M.
    #[test]
    fn warm_start_equals_cold_start() {
        let (_, orbit) = default_orbit();
        let t_wrap = orbit.period_s();
        for &(t0, dt) in &[(100.0, 0.05), (t_wrap - 0.03, 0.05), (t_wrap - 1.0, 3.0), (10.0, 300.0), (10.0, 600.0)] {
            let near = orbit.state_at(t0);
            let warm = orbit.state_near(t0 + dt, &near, t0);
            let cold = orbit.state_at(t0 + dt);
            let de = (warm.ecc_anomaly_rad - cold.ecc_anomaly_rad).rem_euclid(TAU);
            assert!(de.min(TAU - de) < 1e-15, "t0 = {t0}, dt = {dt}");
            assert!((warm.r_n_m - cold.r_n_m).norm() < 1e-8);
        }
    }

    /// Truth: Kepler's equation itself, for eccentricities up to 0.99 and all mean anomalies.
    #[test]
    fn kepler_solver_residual() {
        for &e in &[0.0, 0.02, 0.3, 0.7, 0.9, 0.99] {
            for k in 0..400 {
                let m = k as f64 * TAU / 400.0;
                let guess = if e < 0.8 { m + e * m.sin() } else { std::f64::consts::PI };
                let (ecc, s, c) = solve_kepler(m, e, guess);
                assert!((ecc - e * ecc.sin() - m).abs() < 1e-14, "e = {e}, M = {m}");
                assert!((s - ecc.sin()).abs() < 1e-15 && (c - ecc.cos()).abs() < 1e-15);
            }
        }
    }
}
