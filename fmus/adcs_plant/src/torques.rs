//! External torques on the body: gravity gradient, residual dipole and magnetorquers, each a
//! small function, composed by [`ExternalTorques`].
//!
//! **Limits:** no aerodynamic drag, solar radiation pressure or internal flexible/fuel torques;
//! the gravity gradient is the first-order term of a point-mass Earth.

use crate::environment::Environment;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Gravity-gradient torque τ = 3μ/|r|³ · r̂_B × (J r̂_B) [N m], with `gg_factor_s2` = 3μ/|r|³
/// and `r_hat_b` the unit vector from the Earth's centre to the spacecraft in body axes.
#[inline]
pub fn gravity_gradient_b_nm(
    gg_factor_s2: f64,
    r_hat_b: &Vector3<f64>,
    inertia_b_kg_m2: &Matrix3<f64>,
) -> Vector3<f64> {
    gg_factor_s2 * r_hat_b.cross(&(inertia_b_kg_m2 * r_hat_b))
}

/// Torque of a magnetic dipole in a field, τ = m × b [N m] (m in A m², b in T, body axes).
#[inline]
pub fn dipole_torque_b_nm(m_b_am2: &Vector3<f64>, b_b_t: &Vector3<f64>) -> Vector3<f64> {
    m_b_am2.cross(b_b_t)
}

/// The external torques, each on its own (what the plant reports as `tau_*_B`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TorqueBreakdown {
    pub tau_gg_b_nm: Vector3<f64>,
    pub tau_res_b_nm: Vector3<f64>,
    pub tau_mtq_b_nm: Vector3<f64>,
}

impl TorqueBreakdown {
    /// τ_ext, the sum of all three [N m].
    pub fn total_b_nm(&self) -> Vector3<f64> {
        self.tau_gg_b_nm + self.tau_res_b_nm + self.tau_mtq_b_nm
    }
}

/// Which external torques act. A switched-off torque is zero, also in the outputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExternalTorques {
    pub gravity_gradient: bool,
    /// The residual dipole [A m²], `None` when switched off.
    pub residual_dipole_b_am2: Option<Vector3<f64>>,
}

impl ExternalTorques {
    /// Whether any torque reads the field for the magnetorquer dipole `m_applied_b_am2`.
    pub fn needs_field(&self, m_applied_b_am2: &Vector3<f64>) -> bool {
        self.residual_dipole_b_am2.is_some() || *m_applied_b_am2 != Vector3::zeros()
    }

    /// Whether any torque reads the environment at all (otherwise the integrator skips it).
    pub fn needs_environment(&self, m_applied_b_am2: &Vector3<f64>) -> bool {
        self.gravity_gradient || self.needs_field(m_applied_b_am2)
    }

    /// Each torque at attitude `a_bn` in environment `env`, with magnetorquer dipole
    /// `m_applied_b_am2` (already saturated).
    pub fn evaluate(
        &self,
        inertia_b_kg_m2: &Matrix3<f64>,
        a_bn: &Matrix3<f64>,
        env: &Environment,
        m_applied_b_am2: &Vector3<f64>,
    ) -> TorqueBreakdown {
        let mut out = TorqueBreakdown::default();
        if self.gravity_gradient {
            out.tau_gg_b_nm = gravity_gradient_b_nm(env.gg_factor_s2, &(a_bn * env.r_hat_n), inertia_b_kg_m2);
        }
        if self.needs_field(m_applied_b_am2) {
            let b_b_t = a_bn * env.b_n_t;
            if let Some(m_res) = &self.residual_dipole_b_am2 {
                out.tau_res_b_nm = dipole_torque_b_nm(m_res, &b_b_t);
            }
            out.tau_mtq_b_nm = dipole_torque_b_nm(m_applied_b_am2, &b_b_t);
        }
        out
    }

    /// τ_ext alone, summed in the same order as [`TorqueBreakdown::total_b_nm`].
    #[inline]
    pub fn total_b_nm(
        &self,
        inertia_b_kg_m2: &Matrix3<f64>,
        a_bn: &Matrix3<f64>,
        env: &Environment,
        m_applied_b_am2: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.evaluate(inertia_b_kg_m2, a_bn, env, m_applied_b_am2).total_b_nm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::tests::TestRng;
    use adcs_core::constants::MU_EARTH_M3_S2;

    fn default_inertia() -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45))
    }

    /// Truth: the cross product's definition: |m × b| = |m||b| sin θ, m × b ⟂ m and ⟂ b, zero
    /// for m ∥ b, and the right-hand rule x × y = z. Tolerances at rounding (1e-15 relative).
    #[test]
    fn magnetic_torque_properties() {
        let b = Vector3::new(2e-5, -1e-5, 3e-5);
        for k in [-3.0, -0.5, 1.0, 30.0] {
            assert_eq!(dipole_torque_b_nm(&(k * b * 1e6), &b), Vector3::zeros(), "m ∥ b");
        }
        // Right-hand rule: m along X, b along Y gives a torque along +Z.
        let tau = dipole_torque_b_nm(&Vector3::new(10.0, 0.0, 0.0), &Vector3::new(0.0, 3e-5, 0.0));
        assert!((tau - Vector3::new(0.0, 0.0, 3e-4)).norm() < 1e-19);
        let mut rng = TestRng(11);
        for _ in 0..200 {
            let m = 30.0 * rng.uniform() * rng.unit_vector();
            let b = 5e-5 * rng.uniform() * rng.unit_vector();
            let tau = dipole_torque_b_nm(&m, &b);
            let theta = (m.dot(&b) / (m.norm() * b.norm())).clamp(-1.0, 1.0).acos();
            let expected = m.norm() * b.norm() * theta.sin();
            assert!((tau.norm() - expected).abs() <= 1e-12 * m.norm() * b.norm());
            assert!(tau.dot(&b).abs() <= 1e-15 * tau.norm() * b.norm(), "⟂ b");
            assert!(tau.dot(&m).abs() <= 1e-15 * tau.norm() * m.norm(), "⟂ m");
            // Right-handed: (m, b, τ) has a positive triple product.
            assert!(m.cross(&b).dot(&tau) >= 0.0);
        }
    }

    /// Truth: r̂ along a principal axis gives J r̂ ∥ r̂, so the cross product vanishes.
    #[test]
    fn gravity_gradient_zero_along_principal_axes() {
        let j = default_inertia();
        let k = 3.0 * MU_EARTH_M3_S2 / 7.0e6_f64.powi(3);
        for axis in [Vector3::x(), Vector3::y(), Vector3::z(), -Vector3::x(), -Vector3::y(), -Vector3::z()] {
            assert_eq!(gravity_gradient_b_nm(k, &axis, &j), Vector3::zeros());
        }
    }

    /// Truth: for J = diag(Jx, Jy, Jz) the formula expands to
    /// τ = 3μ/r³ (ry rz (Jz − Jy), rz rx (Jx − Jz), rx ry (Jy − Jx)) (Wertz, §17.2).
    /// At the three diagonal directions only one component survives, ±½ 3μ/r³ ΔJ.
    #[test]
    fn gravity_gradient_at_diagonal_directions() {
        let j = default_inertia();
        let (jx, jy, jz) = (62.46, 81.04, 62.45);
        let k = 3.0 * MU_EARTH_M3_S2 / 6878.0e3_f64.powi(3);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let cases = [
            (Vector3::new(s, s, 0.0), Vector3::new(0.0, 0.0, 0.5 * k * (jy - jx))),
            (Vector3::new(s, 0.0, s), Vector3::new(0.0, 0.5 * k * (jx - jz), 0.0)),
            (Vector3::new(0.0, s, s), Vector3::new(0.5 * k * (jz - jy), 0.0, 0.0)),
        ];
        for (r_hat, want) in cases {
            let got = gravity_gradient_b_nm(k, &r_hat, &j);
            assert!((got - want).norm() <= 1e-13 * want.norm(), "r̂ = {r_hat}: {got} vs {want}");
        }
        // Hand value: [1,1,0]/√2 at 6878 km, Jy − Jx = 18.58 kg m²: ½ · 3.67513e-6 · 18.58 = 3.4142e-5 N m.
        assert!((cases[0].1.z - 3.4142e-5).abs() < 1e-9);
    }

    /// Truth: the component formula above, written independently, for a full (non-diagonal)
    /// inertia expressed in its principal frame. 200 random directions, relative error < 1e-7
    /// (MISSION.md); measured ≈ 1e-15.
    #[test]
    fn gravity_gradient_random_directions_against_formula() {
        let mut rng = TestRng(99);
        let k = 3.0 * MU_EARTH_M3_S2 / 7.0e6_f64.powi(3);
        // A rotated inertia: J = R diag(Jp) Rᵀ, so in principal axes the formula applies.
        let jp = Vector3::new(62.46, 81.04, 62.45);
        let rot = adcs_core::attitude::dcm_from_rotation_vector(&Vector3::new(0.3, -0.7, 1.1));
        let j = rot.transpose() * Matrix3::from_diagonal(&jp) * rot;
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let r_b = rng.unit_vector();
            let got = gravity_gradient_b_nm(k, &r_b, &j);
            let p = rot * r_b; // principal-frame components
            let want_p =
                k * Vector3::new(p.y * p.z * (jp.z - jp.y), p.z * p.x * (jp.x - jp.z), p.x * p.y * (jp.y - jp.x));
            let want = rot.transpose() * want_p;
            let rel = (got - want).norm() / want.norm().max(1e-300);
            worst = worst.max(rel);
        }
        assert!(worst < 1e-7, "worst relative error {worst}");
    }

    /// Truth: switched-off torques are zero; a zero dipole never reads the field.
    #[test]
    fn switches() {
        let env = crate::environment::EnvironmentModel::new(&crate::params::PlantParams::default()).unwrap().at(123.0);
        let j = default_inertia();
        let a = adcs_core::attitude::dcm_from_rotation_vector(&Vector3::new(0.4, 0.2, -0.9));
        let off = ExternalTorques { gravity_gradient: false, residual_dipole_b_am2: None };
        assert!(!off.needs_environment(&Vector3::zeros()));
        assert_eq!(off.evaluate(&j, &a, &env, &Vector3::zeros()), TorqueBreakdown::default());
        let on = ExternalTorques { gravity_gradient: true, residual_dipole_b_am2: Some(Vector3::new(0.05, 0.05, 0.1)) };
        let m = Vector3::new(1.0, -2.0, 3.0);
        let t = on.evaluate(&j, &a, &env, &m);
        let b_b = a * env.b_n_t;
        assert_eq!(t.tau_mtq_b_nm, m.cross(&b_b));
        assert_eq!(t.tau_res_b_nm, Vector3::new(0.05, 0.05, 0.1).cross(&b_b));
        assert!(t.tau_gg_b_nm.norm() > 0.0);
    }
}
