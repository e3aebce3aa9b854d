//! The environment at one instant (orbit position, geomagnetic field, gravity-gradient factor)
//! as the torque models read it.
//!
//! The field is `adcs_core::field::DipoleField` evaluated at the Kepler position; nothing here
//! depends on the attitude, so the integrator evaluates it once per distinct stage time.

use crate::orbit::{KeplerOrbit, OrbitState};
use crate::params::PlantParams;
use adcs_core::constants::MU_EARTH_M3_S2;
use adcs_core::field::DipoleField;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The exogenous quantities at time `t_s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Time since epoch [s].
    pub t_s: f64,
    /// Orbit position and velocity.
    pub orbit: OrbitState,
    /// Unit vector from the Earth's centre to the spacecraft, inertial.
    pub r_hat_n: Vector3<f64>,
    /// 3μ/|r|³ [1/s²], the factor of the gravity-gradient torque.
    pub gg_factor_s2: f64,
    /// Geomagnetic field, inertial [T].
    pub b_n_t: Vector3<f64>,
}

/// Orbit and field models together.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnvironmentModel {
    pub orbit: KeplerOrbit,
    pub field: DipoleField,
}

impl EnvironmentModel {
    /// The models of validated parameters (`None` only for an all-zero dipole, which
    /// validation refuses).
    pub fn new(params: &PlantParams) -> Option<Self> {
        let field =
            DipoleField::new(params.field_model, params.field_g10_nt, params.field_g11_nt, params.field_h11_nt)?;
        Some(EnvironmentModel { orbit: KeplerOrbit::new(&params.orbit), field })
    }

    /// The environment at `t_s`, Kepler's equation solved from a cold start.
    pub fn at(&self, t_s: f64) -> Environment {
        self.complete(t_s, self.orbit.state_at(t_s))
    }

    /// The environment at `t_s`, Kepler's equation warm-started from `near` (same result to
    /// rounding; one Newton step instead of two or three within a 0.1 s step).
    pub fn at_near(&self, t_s: f64, near: &Environment) -> Environment {
        self.complete(t_s, self.orbit.state_near(t_s, &near.orbit, near.t_s))
    }

    fn complete(&self, t_s: f64, orbit: OrbitState) -> Environment {
        let r_m = orbit.r_n_m.norm();
        Environment {
            t_s,
            orbit,
            r_hat_n: orbit.r_n_m / r_m,
            gg_factor_s2: 3.0 * MU_EARTH_M3_S2 / (r_m * r_m * r_m),
            b_n_t: self.field.b_n(&orbit.r_n_m, t_s),
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use adcs_core::constants::*;
    use adcs_core::field::FieldModel;
    use std::f64::consts::PI;

    /// Small deterministic generator for test inputs (SplitMix64).
    pub(crate) struct TestRng(pub u64);
    impl TestRng {
        pub(crate) fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        pub(crate) fn unit_vector(&mut self) -> Vector3<f64> {
            let z = 2.0 * self.uniform() - 1.0;
            let phi = 2.0 * PI * self.uniform();
            let s = (1.0 - z * z).sqrt();
            Vector3::new(s * phi.cos(), s * phi.sin(), z)
        }
    }

    fn model(field_model: FieldModel, i_deg: f64, e: f64) -> EnvironmentModel {
        let mut p = PlantParams::default();
        p.field_model = field_model;
        p.orbit.i_rad = i_deg.to_radians();
        p.orbit.e = e;
        EnvironmentModel::new(&p).unwrap()
    }

    /// The analytic dipole, written here from MISSION.md independently of adcs_core:
    /// B = (R_ref/r)³ B₀ [3 (m̂·r̂) r̂ − m̂], m̂ = (g11, h11, g10)/B₀ rotated by ω_E t about Z_N
    /// (tilted), or −Z_N (aligned).
    fn analytic_dipole(aligned: bool, r: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let (g10, g11, h11) = (IGRF13_G10_NT, IGRF13_G11_NT, IGRF13_H11_NT);
        let b0 = (g10 * g10 + g11 * g11 + h11 * h11).sqrt() * 1e-9;
        let m = if aligned {
            Vector3::new(0.0, 0.0, -1.0)
        } else {
            let th = OMEGA_EARTH_RAD_S * t;
            let (x, y, z) = (g11 * 1e-9 / b0, h11 * 1e-9 / b0, g10 * 1e-9 / b0);
            Vector3::new(x * th.cos() - y * th.sin(), x * th.sin() + y * th.cos(), z)
        };
        let rn = r.norm();
        let u = r / rn;
        (6371.2e3 / rn).powi(3) * b0 * (3.0 * m.dot(&u) * u - m)
    }

    /// Truth: on the dipole axis the field is radial, on the magnetic equator it is horizontal
    /// (textbook dipole). Aligned model, polar circular orbit: the poles are at u = 90°, 270°,
    /// the equator at u = 0°, 180°. Tolerance 1e-12 on sin/cos of the angle to the vertical.
    #[test]
    fn aligned_field_vertical_at_poles_horizontal_at_equator() {
        let env = model(FieldModel::Aligned, 90.0, 0.0);
        let t_orb = env.orbit.period_s();
        for (frac, vertical) in [(0.0, false), (0.25, true), (0.5, false), (0.75, true)] {
            let s = env.at(frac * t_orb);
            let b_hat = s.b_n_t.normalize();
            if vertical {
                assert!(b_hat.cross(&s.r_hat_n).norm() < 1e-12, "u = {}", frac * 360.0);
            } else {
                assert!(b_hat.dot(&s.r_hat_n).abs() < 1e-12, "u = {}", frac * 360.0);
            }
        }
    }

    /// Truth: same property for the tilted dipole at positions placed on its axis and on its
    /// equator at arbitrary times.
    #[test]
    fn tilted_field_vertical_on_axis_horizontal_on_equator() {
        let env = model(FieldModel::Tilted, 40.0, 0.02);
        let mut rng = TestRng(7);
        for _ in 0..50 {
            let t = 1e5 * rng.uniform();
            let m_hat = env.field.m_hat_n(t);
            let r_pole = 7.0e6 * m_hat;
            let b = env.field.b_n(&r_pole, t);
            assert!(b.normalize().cross(&m_hat).norm() < 1e-12);
            let r_eq = 7.0e6 * m_hat.cross(&rng.unit_vector()).normalize();
            let b = env.field.b_n(&r_eq, t);
            assert!(b.normalize().dot(&r_eq.normalize()).abs() < 1e-12);
        }
    }

    /// Truth: the analytic formula above. 200 random positions (radius 6.4e6..4.2e7 m, time
    /// 0..1e5 s) for each model; relative tolerance 1e-13.
    #[test]
    fn field_equals_analytic_dipole_at_random_positions() {
        let mut rng = TestRng(2024);
        for (model_kind, aligned) in [(FieldModel::Aligned, true), (FieldModel::Tilted, false)] {
            let env = model(model_kind, 40.0, 0.02);
            for _ in 0..200 {
                let r = (6.4e6 + 3.56e7 * rng.uniform()) * rng.unit_vector();
                let t = 1e5 * rng.uniform();
                let want = analytic_dipole(aligned, &r, t);
                let got = env.field.b_n(&r, t);
                assert!((got - want).norm() <= 1e-13 * want.norm(), "{model_kind:?} r = {r}, t = {t}");
            }
        }
    }

    /// Truth: the analytic formula, at the plant's own orbit positions (the wiring orbit → field).
    #[test]
    fn environment_field_is_the_dipole_at_the_orbit_position() {
        for (model_kind, aligned) in [(FieldModel::Aligned, true), (FieldModel::Tilted, false)] {
            let env = model(model_kind, 40.0, 0.02);
            for k in 0..200 {
                let t = 85.1 * k as f64;
                let s = env.at(t);
                let want = analytic_dipole(aligned, &s.orbit.r_n_m, t);
                assert!((s.b_n_t - want).norm() <= 1e-13 * want.norm());
                let r = s.orbit.r_n_m.norm();
                assert!((s.gg_factor_s2 - 3.0 * MU_EARTH_M3_S2 / r.powi(3)).abs() < 1e-15 * s.gg_factor_s2);
            }
        }
    }

    /// Truth: along a circular polar orbit the aligned dipole's inertial components are
    /// B₀(R/r)³ (−1.5 sin 2u, 0, −0.5 + 1.5 cos 2u) (substitute r̂ = (cos u, 0, sin u) into
    /// the formula): a pure double-frequency signal, period T/2. Tolerance 1e-12 relative.
    #[test]
    fn polar_orbit_double_frequency_modulation() {
        let mut p = PlantParams::default();
        p.field_model = FieldModel::Aligned;
        p.orbit = crate::params::OrbitElements {
            a_m: 7.0e6,
            e: 0.0,
            i_rad: PI / 2.0,
            raan_rad: 0.0,
            argp_rad: 0.0,
            nu0_rad: 0.0,
        };
        let env = EnvironmentModel::new(&p).unwrap();
        let t_orb = env.orbit.period_s();
        let k = env.field.b0_t() * (R_FIELD_REF_M / 7.0e6).powi(3);
        for j in 0..100 {
            let t = j as f64 * t_orb / 100.0;
            let u = env.orbit.mean_motion_rad_s() * t;
            let want = k * Vector3::new(-1.5 * (2.0 * u).sin(), 0.0, -0.5 + 1.5 * (2.0 * u).cos());
            let got = env.at(t).b_n_t;
            assert!((got - want).norm() < 1e-12 * k, "t = {t}");
            assert!((got - env.at(t + 0.5 * t_orb).b_n_t).norm() < 1e-12 * k);
        }
    }
}
