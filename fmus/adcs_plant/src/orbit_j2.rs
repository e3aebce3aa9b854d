//! Orbit under the Earth's J2 zonal harmonic, integrated numerically (Cowell's method).
//!
//! # Model
//!
//! The state is the position r and velocity v in N (GCRF, inertial), started from the same
//! osculating elements at t = 0 as [`KeplerOrbit`] (`orbit_a` … `orbit_nu0`). The force is the
//! point mass plus the J2 zonal term of the geopotential (e.g. Vallado, *Fundamentals of
//! Astrodynamics and Applications*, 4th ed., ch. 8), with z = r·p̂ the component along the
//! pole p̂ and r = |r|:
//!
//! ```text
//! V(r) = −μ/r + μ J2 R² (3 z²/r² − 1) / (2 r³)                      (potential per unit mass)
//! a(r) = −∇V = −μ r / r³ − (3/2) μ J2 R² / r⁵ · [(1 − 5 z²/r²) r + 2 z p̂]
//! H    = |v|²/2 + V(r)                                                (conserved)
//! ```
//!
//! μ = [`MU_EARTH_M3_S2`], R = 6378.137 km ([`R_EARTH_M`]), J2 = `orbit_j2` (default
//! [`DEFAULT_J2`] = 1.08262668e-3 = −√5 C̄20 of EGM2008). H is conserved because
//! the field is static in N; so is h_z = (r × v)·p̂ (axial symmetry).
//!
//! **Pole.** [`J2Orbit::new`] takes the pole along Z_N. With the IERS Earth the true pole
//! (the CIP) differs from Z_N of GCRF by precession–nutation: 0.002° in 2000, 0.145° at the
//! default epoch (2025-12-25), 0.28° in 2050 (< 0.5°). This model then turns the J2 field
//! about Z_N instead of the true pole, which tilts the axis of the nodal regression by that
//! angle δ: for a LEO orbit (~5°/day of regression) the orbit normal drifts off by
//! up to δ·ΔΩ ≈ 2e-4 rad (2026) to 4e-4 rad (2050) per day of simulation, 1.5–3 km at 7000 km.
//! [`J2Orbit::with_pole`] takes another (constant) pole direction in N, e.g. the CIP at the
//! epoch ([`crate::orbit_sgp4::cip_pole_gcrf`]), which removes that error up to the pole's
//! motion during the run (precession ~2.4e-7 rad/day).
//!
//! Not modelled: higher harmonics (J3 is 1/400 of J2), drag, Sun/Moon, radiation pressure; so
//! against a real orbit this is a J2-only model (km-level after a day in LEO).
//!
//! # Integration and call-sequence independence
//!
//! Butcher's 7-stage 6th-order Runge–Kutta method ([`RK6_BUTCHER`], the tableau of the
//! attitude integrator) with a fixed step [`J2_GRID_STEP_S`] = 20 s on a grid anchored at
//! t = 0: the nodes are t_k = k·h, k ∈ ℤ. [`J2Orbit::propagate_to`]`(t)` keeps the state at
//! the last node reached; it steps from node to node (away from t = 0) up to the last node
//! k = trunc(t/h) between 0 and t, then takes one step of the fraction τ = t − k h from that
//! node, which is returned but not stored. The stored trajectory is therefore a function of the node index only, and the
//! state at t is a function of t only: the same, bit for bit, whether t is reached in one call
//! or in many, with any communication steps, and after a clone or serde round trip. A call
//! behind the stored node (or across t = 0) restarts from the initial state at t = 0, which
//! gives the same bits again at a cost of O(|t|/h) steps (an FMU does not go back in time; a
//! restored state carries its node).
//!
//! # Accuracy (measured, `tests/test_orbits.py` and the tests below)
//!
//! * Against scipy `solve_ivp(DOP853, rtol=1e-12, atol=1e-6)` of the same force (written in
//!   the test): 2e-5 m to 4e-5 m after one orbit in LEO (6878 km e 0.02 i 40°, 7200 km e 0.1,
//!   7078 km i 98°), 5e-4 m for a HEO (26 000 km e 0.7); after 10 orbits 5e-4 m to 1e-3 m in
//!   LEO and ~1e-2 m for the HEO (against rtol 3e-14: the rtol 1e-12 reference is itself off by
//!   0.3 m there). Velocity: < 1e-6 m/s in LEO after 10 orbits.
//! * The J2 Hamiltonian H: relative drift 1.3e-12 over 10 orbits (test bound 1e-9); h_z 5e-13.
//! * With J2 = 0 it is the Kepler solution within 1 mm over one orbit (test bound).
//! * The nodal regression rate over 10 orbits (linear fit of Ω) is the secular
//!   −(3/2) n J2 (R/p)² cos i within 0.2 % to 0.5 % (the rest is O(J2): the formula wants mean
//!   elements, the test gives it the osculating ones at t = 0).
//!
//! Validity: closed orbits with the perigee above the Earth's surface (refused otherwise);
//! the orbit's shortest time scale, √(r_p³/μ) at perigee, is ≥ 806 s above the surface and
//! the fixed 20 s step resolves it with ≥ 40 steps whatever the eccentricity (measured up to
//! e = 0.7 above).
//!
//! # Cost (release, `orbit_points bench`; shared 2-core machine, ±50 % with its load)
//!
//! One force evaluation ~15 ns, one RK6 step ~160 ns. A [`J2Orbit::propagate_to`] call that
//! moves by a 0.1 s communication step costs one fractional step, the osculating anomaly and
//! 1/200 of a grid step: ~0.24 µs. A cold start at t costs t / 20 s grid steps (~46 µs per
//! orbit of 5700 s); so does a call behind the stored node.

use crate::dynamics::RK6_BUTCHER;
use crate::orbit::{KeplerOrbit, OrbitState};
use crate::params::{validate_orbit, OrbitElements};
use adcs_core::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Default J2 (`orbit_j2`): −√5 C̄20 with EGM2008's normalised C̄20 = −4.84165143790815e-4.
pub const DEFAULT_J2: f64 = 1.08262668e-3;
/// Largest |J2| accepted (ten times the Earth's; the model is a perturbation model).
pub const MAX_J2: f64 = 1.0e-2;
/// The fixed grid step of the integrator [s] (see the module docs for the accuracy it gives).
pub const J2_GRID_STEP_S: f64 = 20.0;

/// A J2 orbit: the model (elements, J2, R, pole) and the state at the last grid node.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct J2Orbit {
    elements: OrbitElements,
    j2: f64,
    r_eq_m: f64,
    /// Unit vector of the Earth's pole, N components.
    pole_n: Vector3<f64>,
    /// (3/2) μ J2 R² [m⁵/s²].
    k_j2_m5_s2: f64,
    /// Grid step h [s].
    h_s: f64,
    /// State at t = 0.
    r0_n_m: Vector3<f64>,
    v0_n_m_s: Vector3<f64>,
    /// The last node reached, t = node_index · h, and the state there.
    node_index: i64,
    node_r_n_m: Vector3<f64>,
    node_v_n_m_s: Vector3<f64>,
}

impl J2Orbit {
    /// The orbit of `el` (osculating at t = 0) under J2 `j2` with the equatorial radius
    /// `r_eq_m` [m], pole along Z_N. Refuses elements [`validate_orbit`] refuses (a perigee
    /// below the Earth's surface: the message names `orbit_a`, `orbit_e` and the perigee
    /// radius), a J2 outside [0, [`MAX_J2`]] and a radius that is not finite and > 0.
    pub fn new(el: &OrbitElements, j2: f64, r_eq_m: f64) -> Result<J2Orbit, String> {
        J2Orbit::with_pole(el, j2, r_eq_m, &Vector3::z())
    }

    /// As [`J2Orbit::new`] with the pole along `pole_n` (N components, normalised here; must
    /// be finite and not zero).
    pub fn with_pole(el: &OrbitElements, j2: f64, r_eq_m: f64, pole_n: &Vector3<f64>) -> Result<J2Orbit, String> {
        validate_orbit(el).map_err(|e| e.message)?;
        if !(0.0..=MAX_J2).contains(&j2) {
            return Err(format!("orbit_j2 = {j2} refused: must be in [0, {MAX_J2}]"));
        }
        if !(r_eq_m.is_finite() && r_eq_m > 0.0) {
            return Err(format!("the J2 reference radius {r_eq_m} m refused: must be finite and > 0"));
        }
        let norm = pole_n.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(format!("the J2 pole direction {:?} refused: must be finite and not zero", pole_n.as_slice()));
        }
        let s0 = KeplerOrbit::new(el).state_at(0.0);
        Ok(J2Orbit {
            elements: *el,
            j2,
            r_eq_m,
            pole_n: pole_n / norm,
            k_j2_m5_s2: 1.5 * MU_EARTH_M3_S2 * j2 * r_eq_m * r_eq_m,
            h_s: J2_GRID_STEP_S,
            r0_n_m: s0.r_n_m,
            v0_n_m_s: s0.v_n_m_s,
            node_index: 0,
            node_r_n_m: s0.r_n_m,
            node_v_n_m_s: s0.v_n_m_s,
        })
    }

    /// The orbit with Earth's J2 ([`DEFAULT_J2`]) and radius ([`R_EARTH_M`]), pole along Z_N.
    pub fn earth(el: &OrbitElements) -> Result<J2Orbit, String> {
        J2Orbit::new(el, DEFAULT_J2, R_EARTH_M)
    }

    /// The elements at t = 0.
    pub fn elements(&self) -> &OrbitElements {
        &self.elements
    }

    /// J2 [1].
    pub fn j2(&self) -> f64 {
        self.j2
    }

    /// The pole direction, N components (unit vector).
    pub fn pole_n(&self) -> Vector3<f64> {
        self.pole_n
    }

    /// The grid step h [s].
    pub fn grid_step_s(&self) -> f64 {
        self.h_s
    }

    /// The time of the stored node [s since epoch].
    pub fn node_time_s(&self) -> f64 {
        self.node_index as f64 * self.h_s
    }

    /// Two-body period of the osculating semi-major axis at t = 0 [s] (the nodal period differs
    /// by O(J2)).
    pub fn period_s(&self) -> f64 {
        std::f64::consts::TAU * (self.elements.a_m.powi(3) / MU_EARTH_M3_S2).sqrt()
    }

    /// True if `other` is the same model (elements, J2, radius, pole, step) whatever node each
    /// has reached (for a restored state: compare the model with [`J2Orbit::same_model`], then
    /// check the node with [`J2Orbit::verify_node`]).
    pub fn same_model(&self, other: &J2Orbit) -> bool {
        let (mut a, mut b) = (*self, *other);
        a.rewind();
        b.rewind();
        a == b
    }

    /// Acceleration a(r) = −∇V (two-body + J2), N components [m/s²].
    #[inline]
    pub fn acceleration_n_m_s2(&self, r_n_m: &Vector3<f64>) -> Vector3<f64> {
        let r2 = r_n_m.norm_squared();
        let inv_r = 1.0 / r2.sqrt();
        let inv_r2 = inv_r * inv_r;
        let inv_r3 = inv_r2 * inv_r;
        let z = r_n_m.dot(&self.pole_n);
        let z2_r2 = z * z * inv_r2;
        let c = self.k_j2_m5_s2 * inv_r3 * inv_r2;
        r_n_m * (-MU_EARTH_M3_S2 * inv_r3 - c * (1.0 - 5.0 * z2_r2)) - self.pole_n * (2.0 * c * z)
    }

    /// The J2 Hamiltonian (specific energy) H = |v|²/2 − μ/r + μ J2 R² (3 z²/r² − 1)/(2 r³)
    /// [J/kg], conserved along the exact trajectory.
    pub fn hamiltonian_j_kg(&self, r_n_m: &Vector3<f64>, v_n_m_s: &Vector3<f64>) -> f64 {
        let r2 = r_n_m.norm_squared();
        let r = r2.sqrt();
        let z = r_n_m.dot(&self.pole_n);
        let mu_j2_r2 = self.k_j2_m5_s2 / 1.5;
        0.5 * v_n_m_s.norm_squared() - MU_EARTH_M3_S2 / r + mu_j2_r2 * (3.0 * z * z / r2 - 1.0) / (2.0 * r2 * r)
    }

    /// One RK6 step of length `h` (either sign) from (r, v).
    fn rk_step(&self, r: &Vector3<f64>, v: &Vector3<f64>, h: f64) -> (Vector3<f64>, Vector3<f64>) {
        let a = &RK6_BUTCHER.a;
        let b = &RK6_BUTCHER.b;
        // Stage i: r_i = r + h Σ_j a_ij v_j, v_i = v + h Σ_j a_ij a(r_j), written out (the zero
        // coefficients of the tableau left out).
        let a0 = self.acceleration_n_m_s2(r);
        let (r1, v1) = (r + v * (h * a[1][0]), v + a0 * (h * a[1][0]));
        let a1 = self.acceleration_n_m_s2(&r1);
        let (r2, v2) = (r + v1 * (h * a[2][1]), v + a1 * (h * a[2][1]));
        let a2 = self.acceleration_n_m_s2(&r2);
        let (r3, v3) =
            (r + (v * a[3][0] + v1 * a[3][1] + v2 * a[3][2]) * h, v + (a0 * a[3][0] + a1 * a[3][1] + a2 * a[3][2]) * h);
        let a3 = self.acceleration_n_m_s2(&r3);
        let (r4, v4) = (
            r + (v * a[4][0] + v1 * a[4][1] + v2 * a[4][2] + v3 * a[4][3]) * h,
            v + (a0 * a[4][0] + a1 * a[4][1] + a2 * a[4][2] + a3 * a[4][3]) * h,
        );
        let a4 = self.acceleration_n_m_s2(&r4);
        let (r5, v5) = (
            r + (v1 * a[5][1] + v2 * a[5][2] + v3 * a[5][3] + v4 * a[5][4]) * h,
            v + (a1 * a[5][1] + a2 * a[5][2] + a3 * a[5][3] + a4 * a[5][4]) * h,
        );
        let a5 = self.acceleration_n_m_s2(&r5);
        let (r6, v6) = (
            r + (v * a[6][0] + v1 * a[6][1] + v2 * a[6][2] + v3 * a[6][3] + v5 * a[6][5]) * h,
            v + (a0 * a[6][0] + a1 * a[6][1] + a2 * a[6][2] + a3 * a[6][3] + a5 * a[6][5]) * h,
        );
        let a6 = self.acceleration_n_m_s2(&r6);
        debug_assert!(a[5][0] == 0.0 && a[6][4] == 0.0 && b[1] == 0.0);
        (
            r + (v * b[0] + v2 * b[2] + v3 * b[3] + v4 * b[4] + v5 * b[5] + v6 * b[6]) * h,
            v + (a0 * b[0] + a2 * b[2] + a3 * b[3] + a4 * b[4] + a5 * b[5] + a6 * b[6]) * h,
        )
    }

    fn rewind(&mut self) {
        self.node_index = 0;
        self.node_r_n_m = self.r0_n_m;
        self.node_v_n_m_s = self.v0_n_m_s;
    }

    /// Moves the stored node to `k` (see the module docs: away from 0 node by node, or from 0
    /// again when `k` is behind the stored node).
    fn advance_node_to(&mut self, k: i64) {
        let behind = k.signum() * self.node_index.signum() < 0 || k.abs() < self.node_index.abs();
        if behind {
            self.rewind();
        }
        let h = if k < 0 { -self.h_s } else { self.h_s };
        while self.node_index != k {
            let (r, v) = self.rk_step(&self.node_r_n_m, &self.node_v_n_m_s, h);
            self.node_r_n_m = r;
            self.node_v_n_m_s = v;
            self.node_index += k.signum();
        }
    }

    /// Position and velocity in N at `t_s` [s since epoch]; the stored node moves to the last
    /// grid node between 0 and `t_s`. The result depends on `t_s` only (module docs). A `t_s`
    /// that is not finite (or beyond ±2⁵³ h) returns NaN and leaves the node alone.
    ///
    /// The [`OrbitState`] eccentric anomaly is the osculating two-body one of (r, v)
    /// ([`osculating_orbit_state`]), for diagnostics; nothing here uses it.
    pub fn propagate_to(&mut self, t_s: f64) -> OrbitState {
        let q = (t_s / self.h_s).trunc();
        if q.is_nan() || q.abs() >= 9.0e15 {
            let nan = Vector3::repeat(f64::NAN);
            return OrbitState {
                r_n_m: nan,
                v_n_m_s: nan,
                ecc_anomaly_rad: f64::NAN,
                sin_e: f64::NAN,
                cos_e: f64::NAN,
            };
        }
        self.advance_node_to(q as i64);
        let tau = t_s - self.node_time_s();
        let (r, v) = if tau == 0.0 {
            (self.node_r_n_m, self.node_v_n_m_s)
        } else {
            self.rk_step(&self.node_r_n_m, &self.node_v_n_m_s, tau)
        };
        osculating_orbit_state(&r, &v)
    }

    /// Refuses a stored node that these parameters could not have reached: re-integrates from
    /// t = 0 to the node (O(node index) steps, ~40 ns each) and compares bit for bit.
    pub fn verify_node(&self) -> Result<(), String> {
        let mut fresh = *self;
        fresh.rewind();
        fresh.advance_node_to(self.node_index);
        if fresh == *self {
            Ok(())
        } else {
            Err(format!(
                "the J2 orbit's state at its node t = {} s is not the one its parameters give (off by {:e} m)",
                self.node_time_s(),
                (fresh.node_r_n_m - self.node_r_n_m).norm()
            ))
        }
    }
}

/// An [`OrbitState`] for a position and velocity in N, with the osculating two-body eccentric
/// anomaly E of (r, v) about μ = [`MU_EARTH_M3_S2`]: e cos E = 1 − r/a, e sin E = r·v/√(μ a),
/// E = atan2 of the two (0 for a circular orbit, NaN for an unbound one).
pub fn osculating_orbit_state(r_n_m: &Vector3<f64>, v_n_m_s: &Vector3<f64>) -> OrbitState {
    let r = r_n_m.norm();
    let inv_a = 2.0 / r - v_n_m_s.norm_squared() / MU_EARTH_M3_S2;
    let e_cos = 1.0 - r * inv_a;
    let e_sin = r_n_m.dot(v_n_m_s) * (inv_a / MU_EARTH_M3_S2).sqrt();
    let ecc = e_sin.atan2(e_cos);
    let (sin_e, cos_e) = ecc.sin_cos();
    OrbitState { r_n_m: *r_n_m, v_n_m_s: *v_n_m_s, ecc_anomaly_rad: ecc, sin_e, cos_e }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::PlantParams;

    fn default_elements() -> OrbitElements {
        PlantParams::default().orbit
    }

    fn tilted() -> OrbitElements {
        OrbitElements { a_m: 7.2e6, e: 0.1, i_rad: 1.1, raan_rad: 0.4, argp_rad: 2.0, nu0_rad: 0.7 }
    }

    /// Truth: H and h_z are conserved by the exact flow (static, axisymmetric field). Over 10
    /// orbits (sampled at every node and between nodes) the relative drift stays < 1e-9
    /// (measured < 2e-13).
    #[test]
    fn hamiltonian_and_axial_momentum_conserved_over_ten_orbits() {
        for el in [default_elements(), tilted()] {
            let mut orbit = J2Orbit::earth(&el).unwrap();
            let s0 = orbit.propagate_to(0.0);
            let h0 = orbit.hamiltonian_j_kg(&s0.r_n_m, &s0.v_n_m_s);
            let hz0 = s0.r_n_m.cross(&s0.v_n_m_s).z;
            let t_end = 10.0 * orbit.period_s();
            let (mut worst_h, mut worst_hz) = (0.0_f64, 0.0_f64);
            let mut t = 0.0;
            while t < t_end {
                t += 13.7;
                let s = orbit.propagate_to(t);
                let h = orbit.hamiltonian_j_kg(&s.r_n_m, &s.v_n_m_s);
                worst_h = worst_h.max(((h - h0) / h0).abs());
                worst_hz = worst_hz.max(((s.r_n_m.cross(&s.v_n_m_s).z - hz0) / hz0).abs());
            }
            assert!(worst_h < 1e-9 && worst_hz < 1e-9, "H {worst_h:e}, h_z {worst_hz:e}");
            // J2 does change the two-body energy (by O(J2)): the invariant is not trivially kept.
            let s = orbit.propagate_to(0.3 * orbit.period_s());
            let kepler_energy = |s: &OrbitState| 0.5 * s.v_n_m_s.norm_squared() - MU_EARTH_M3_S2 / s.r_n_m.norm();
            assert!(((kepler_energy(&s) - kepler_energy(&s0)) / h0).abs() > 1e-5);
        }
    }

    /// Truth: with J2 = 0 the force is two-body, whose analytic solution is Kepler's
    /// ([`KeplerOrbit`]). Within 1 mm over one orbit, forward and backward in time.
    #[test]
    fn without_j2_it_is_the_kepler_orbit() {
        let el = tilted();
        let mut orbit = J2Orbit::new(&el, 0.0, R_EARTH_M).unwrap();
        let kepler = KeplerOrbit::new(&el);
        let p = kepler.period_s();
        for t in [0.0, 7.3, 0.25 * p, p, -0.6 * p, 1.5 * p] {
            let s = orbit.propagate_to(t);
            let k = kepler.state_at(t);
            assert!((s.r_n_m - k.r_n_m).norm() < 1e-3, "t = {t}: {:e} m", (s.r_n_m - k.r_n_m).norm());
            assert!((s.v_n_m_s - k.v_n_m_s).norm() < 1e-6);
        }
    }

    /// Truth: the osculating eccentric anomaly equals Kepler's along a two-body orbit.
    #[test]
    fn osculating_eccentric_anomaly_matches_kepler() {
        let el = tilted();
        let kepler = KeplerOrbit::new(&el);
        for k in 0..50 {
            let s = kepler.state_at(k as f64 * 211.0);
            let o = osculating_orbit_state(&s.r_n_m, &s.v_n_m_s);
            let d = (o.ecc_anomaly_rad - s.ecc_anomaly_rad).rem_euclid(std::f64::consts::TAU);
            assert!(d.min(std::f64::consts::TAU - d) < 1e-9);
        }
    }

    /// The trajectory does not depend on the caller's steps: one call, 0.1 s steps, irregular
    /// steps, a rewind and a clone/postcard round trip all give the same bits at the same t.
    #[test]
    fn result_depends_on_time_only() {
        let el = default_elements();
        let t_end = 1234.56;
        let one_call = J2Orbit::earth(&el).unwrap().propagate_to(t_end);
        let mut fine = J2Orbit::earth(&el).unwrap();
        let mut t = 0.0;
        for _ in 0..12_345 {
            t += 0.1;
            fine.propagate_to(t);
        }
        assert_eq!(fine.propagate_to(t_end), one_call);
        let mut irregular = J2Orbit::earth(&el).unwrap();
        for t in [3.0, 19.999, 20.0, 20.0, 77.7, 400.0, 1000.0, 1200.0] {
            irregular.propagate_to(t);
        }
        let bytes = postcard::to_allocvec(&irregular).unwrap();
        let mut restored: J2Orbit = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(restored, irregular);
        assert_eq!(restored.propagate_to(t_end), one_call);
        assert_eq!(irregular.propagate_to(t_end), one_call);
        // back in time (and across t = 0): restarts from t = 0, same bits as a fresh orbit
        let at_500 = J2Orbit::earth(&el).unwrap().propagate_to(500.0);
        assert_eq!(irregular.propagate_to(500.0), at_500);
        let at_minus = J2Orbit::earth(&el).unwrap().propagate_to(-321.0);
        assert_eq!(irregular.propagate_to(-321.0), at_minus);
        assert_eq!(irregular.propagate_to(500.0), at_500);
        // on a node the stored state is returned as it is
        assert_eq!(irregular.propagate_to(1240.0).r_n_m, irregular.node_r_n_m);
        assert!(irregular.same_model(&J2Orbit::earth(&el).unwrap()));
    }

    /// A restored node is accepted when the parameters reach it and refused otherwise; a
    /// different model is not the same model.
    #[test]
    fn forged_node_is_refused() {
        let mut orbit = J2Orbit::earth(&default_elements()).unwrap();
        orbit.propagate_to(987.0);
        assert_eq!(orbit.verify_node(), Ok(()));
        let mut forged = orbit;
        forged.node_r_n_m.x += 1e-6;
        assert!(forged.verify_node().unwrap_err().contains("not the one its parameters give"));
        let other = J2Orbit::new(&default_elements(), 1.0e-3, R_EARTH_M).unwrap();
        assert!(!orbit.same_model(&other));
    }

    /// Refusals: perigee below the surface names orbit_a, orbit_e and the perigee radius; bad
    /// J2, radius, pole; a non-finite time gives NaN and leaves the node alone.
    #[test]
    fn bad_inputs_are_refused() {
        let low = OrbitElements { a_m: 7.0e6, e: 0.2, ..default_elements() };
        let e = J2Orbit::earth(&low).unwrap_err();
        assert!(e.contains("orbit_e") && e.contains("orbit_a") && e.contains("perigee radius 5600.0 km"), "{e}");
        assert!(J2Orbit::new(&default_elements(), f64::NAN, R_EARTH_M).unwrap_err().contains("orbit_j2"));
        assert!(J2Orbit::new(&default_elements(), -1e-3, R_EARTH_M).unwrap_err().contains("orbit_j2"));
        assert!(J2Orbit::new(&default_elements(), DEFAULT_J2, 0.0).is_err());
        assert!(J2Orbit::with_pole(&default_elements(), DEFAULT_J2, R_EARTH_M, &Vector3::zeros()).is_err());
        let mut orbit = J2Orbit::earth(&default_elements()).unwrap();
        orbit.propagate_to(100.0);
        let before = orbit;
        assert!(orbit.propagate_to(f64::INFINITY).r_n_m.x.is_nan());
        assert!(orbit.propagate_to(f64::NAN).r_n_m.x.is_nan());
        assert_eq!(orbit, before);
    }

    /// Truth: a pole p̂ = R Z_N is the same physics rotated: the orbit of rotated elements with
    /// the pole along Z_N, rotated by R, is the orbit with pole p̂ (here R = R1(−0.3), which
    /// maps the elements' frame about X; checked through the state at t = 0 rotated).
    #[test]
    fn pole_direction_is_a_rotation_of_the_field() {
        let el = tilted();
        let (s, c) = 0.3_f64.sin_cos();
        // R rotates vectors about X by +0.3 rad.
        let rot = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
        let mut z_pole = J2Orbit::earth(&el).unwrap();
        let mut tilted_pole = J2Orbit::with_pole(&el, DEFAULT_J2, R_EARTH_M, &(rot * Vector3::z())).unwrap();
        // Same initial state rotated: replace the tilted orbit's initial state.
        tilted_pole.r0_n_m = rot * z_pole.r0_n_m;
        tilted_pole.v0_n_m_s = rot * z_pole.v0_n_m_s;
        tilted_pole.rewind();
        for t in [100.0, 3000.0, 20_000.0] {
            let a = z_pole.propagate_to(t);
            let b = tilted_pole.propagate_to(t);
            assert!((rot * a.r_n_m - b.r_n_m).norm() < 1e-5, "t = {t}");
        }
    }
}
