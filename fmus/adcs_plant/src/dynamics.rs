//! Rigid body with one reaction wheel: Euler's equations, DCM kinematics, the explicit
//! Runge–Kutta integrator, orthonormality upkeep and the conserved quantities.
//!
//! Conventions: `J` is the inertia of the whole spacecraft with the wheel as if locked;
//! `h_w` is the wheel's axial momentum *relative to the body*, `h_w = I_w Ω` with Ω the wheel
//! speed relative to the body, along +Z_B. Then
//! - total momentum `H_B = J ω + h_w ẑ`, `H_N = A_BNᵀ H_B`;
//! - `J ω̇ = τ_ext − ω × H_B − ḣ_w ẑ`, `ḣ_w = τ_w` (the applied wheel torque);
//! - `dA_BN/dt = −[ω×] A_BN`;
//! - kinetic energy `E = ½ ωᵀ J ω + h_w ω_z + h_w² / (2 I_w)` (the wheel's absolute axial rate
//!   is ω_z + Ω; J already holds its ½ I_w ω_z² share).

use crate::environment::Environment;
use crate::torques::ExternalTorques;
use adcs_core::attitude::{orthonormalise_step, orthonormality_error_sq};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// `A ← 1.5 A − 0.5 A AᵀA` is applied after an internal step when ‖A Aᵀ − I‖_F exceeds this
/// (the error after a correction is at rounding, ~1e-15).
pub const ORTHONORMALITY_THRESHOLD: f64 = 1e-13;
/// Corrections applied at most per internal step (each squares the error).
const ORTHONORMALISE_MAX_PASSES: usize = 4;

/// The integrated state (also used for its time derivative).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyState {
    /// Attitude, v_B = A_BN v_N.
    pub a_bn: Matrix3<f64>,
    /// Rate of B relative to N, body axes [rad/s].
    pub omega_bn_b_rad_s: Vector3<f64>,
    /// Wheel momentum relative to the body, about +Z_B [N m s].
    pub h_rw_nms: f64,
}

/// Inertia data, with the inverse precomputed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// J, symmetric positive definite [kg m²].
    pub inertia_b_kg_m2: Matrix3<f64>,
    /// J⁻¹ [1/(kg m²)].
    pub inertia_inv_b: Matrix3<f64>,
    /// Wheel axial inertia I_w [kg m²].
    pub rw_inertia_kg_m2: f64,
}

impl MassProperties {
    /// From a validated inertia (symmetrised here) and wheel inertia.
    pub fn new(inertia_b_kg_m2: &Matrix3<f64>, rw_inertia_kg_m2: f64) -> Self {
        let j = 0.5 * (inertia_b_kg_m2 + inertia_b_kg_m2.transpose());
        let inv = j.try_inverse().expect("validated inertia is positive definite");
        MassProperties { inertia_b_kg_m2: j, inertia_inv_b: 0.5 * (inv + inv.transpose()), rw_inertia_kg_m2 }
    }

    /// Total angular momentum in body axes, J ω + h_w ẑ [N m s].
    #[inline]
    pub fn momentum_b_nms(&self, s: &BodyState) -> Vector3<f64> {
        let mut h = self.inertia_b_kg_m2 * s.omega_bn_b_rad_s;
        h.z += s.h_rw_nms;
        h
    }

    /// Total angular momentum in inertial axes, A_BNᵀ (J ω + h_w ẑ) [N m s].
    pub fn momentum_n_nms(&self, s: &BodyState) -> Vector3<f64> {
        s.a_bn.tr_mul(&self.momentum_b_nms(s))
    }

    /// Rotational kinetic energy of body and wheel [J] (convention in the module doc).
    pub fn kinetic_energy_j(&self, s: &BodyState) -> f64 {
        let w = &s.omega_bn_b_rad_s;
        0.5 * w.dot(&(self.inertia_b_kg_m2 * w))
            + s.h_rw_nms * w.z
            + s.h_rw_nms * s.h_rw_nms / (2.0 * self.rw_inertia_kg_m2)
    }
}

/// What is held constant over one internal step: the torque models, the saturated dipole and
/// the applied wheel torque.
#[derive(Clone, Copy, Debug)]
pub struct HeldInputs<'a> {
    pub torques: &'a ExternalTorques,
    pub m_applied_b_am2: Vector3<f64>,
    pub rw_torque_nm: f64,
}

/// The time derivative of the state in environment `env`.
#[inline]
pub fn derivative(mass: &MassProperties, s: &BodyState, env: &Environment, u: &HeldInputs) -> BodyState {
    let w = &s.omega_bn_b_rad_s;
    let tau_ext = u.torques.total_b_nm(&mass.inertia_b_kg_m2, &s.a_bn, env, &u.m_applied_b_am2);
    let mut rhs = tau_ext - w.cross(&mass.momentum_b_nms(s));
    rhs.z -= u.rw_torque_nm;
    // −[ω×] A, column by column: d(col_j)/dt = −ω × col_j.
    let a = &s.a_bn;
    let c0 = a.column(0).into_owned();
    let c1 = a.column(1).into_owned();
    let c2 = a.column(2).into_owned();
    let a_dot = Matrix3::from_columns(&[c0.cross(w), c1.cross(w), c2.cross(w)]);
    BodyState { a_bn: a_dot, omega_bn_b_rad_s: mass.inertia_inv_b * rhs, h_rw_nms: u.rw_torque_nm }
}

/// An explicit Runge–Kutta method with `S` stages evaluated at `K` distinct times
/// (`nodes`, from 0 to 1); `stage_node[i]` is the node of stage i.
#[derive(Debug)]
pub struct ExplicitRk<const S: usize, const K: usize> {
    pub name: &'static str,
    pub order: u32,
    pub a: [[f64; S]; S],
    pub b: [f64; S],
    pub nodes: [f64; K],
    pub stage_node: [usize; S],
}

/// Butcher's 7-stage, 6th-order method (J. C. Butcher, *Numerical Methods for Ordinary
/// Differential Equations*, 2nd ed., §325; c = 0, 1/3, 2/3, 1/3, 1/2, 1/2, 1).
/// Four distinct new stage times per step, so four orbit/field evaluations.
pub const RK6_BUTCHER: ExplicitRk<7, 5> = ExplicitRk {
    name: "Butcher RK6 (7 stages)",
    order: 6,
    a: [
        [0.0; 7],
        [1.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 2.0 / 3.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0 / 12.0, 1.0 / 3.0, -1.0 / 12.0, 0.0, 0.0, 0.0, 0.0],
        [-1.0 / 16.0, 9.0 / 8.0, -3.0 / 16.0, -3.0 / 8.0, 0.0, 0.0, 0.0],
        [0.0, 9.0 / 8.0, -3.0 / 8.0, -3.0 / 4.0, 1.0 / 2.0, 0.0, 0.0],
        [9.0 / 44.0, -9.0 / 11.0, 63.0 / 44.0, 18.0 / 11.0, 0.0, -16.0 / 11.0, 0.0],
    ],
    b: [11.0 / 120.0, 0.0, 27.0 / 40.0, 27.0 / 40.0, -4.0 / 15.0, -4.0 / 15.0, 11.0 / 120.0],
    nodes: [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0 / 2.0, 1.0],
    stage_node: [0, 1, 2, 1, 3, 3, 4],
};

/// The classical RK4, kept for the accuracy comparison that motivates RK6 (README).
pub const RK4_CLASSIC: ExplicitRk<4, 3> = ExplicitRk {
    name: "classical RK4",
    order: 4,
    a: [[0.0; 4], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    nodes: [0.0, 0.5, 1.0],
    stage_node: [0, 1, 1, 2],
};

/// Number of scalars in [`BodyState`]: A_BN (9, column-major), ω (3), h_w (1).
const STATE_LEN: usize = 13;

impl BodyState {
    #[inline(always)]
    fn pack(&self) -> [f64; STATE_LEN] {
        let mut y = [0.0; STATE_LEN];
        y[..9].copy_from_slice(self.a_bn.as_slice());
        y[9..12].copy_from_slice(self.omega_bn_b_rad_s.as_slice());
        y[12] = self.h_rw_nms;
        y
    }

    #[inline(always)]
    fn unpack(y: &[f64; STATE_LEN]) -> BodyState {
        BodyState {
            a_bn: Matrix3::from_column_slice(&y[..9]),
            omega_bn_b_rad_s: Vector3::new(y[9], y[10], y[11]),
            h_rw_nms: y[12],
        }
    }
}

impl<const S: usize, const K: usize> ExplicitRk<S, K> {
    /// One step of length `h_s` from `s`; `envs[k]` is the environment at `t + nodes[k] h_s`.
    /// The result is not orthonormalised (see [`keep_orthonormal`]).
    #[inline(always)]
    pub fn step(
        &self,
        mass: &MassProperties,
        s: &BodyState,
        h_s: f64,
        envs: &[&Environment; K],
        u: &HeldInputs,
    ) -> BodyState {
        // Flat arrays, so that the stage combinations are plain vectorisable loops.
        let y0 = s.pack();
        let mut k = [[0.0; STATE_LEN]; S];
        k[0] = derivative(mass, s, envs[self.stage_node[0]], u).pack();
        for i in 1..S {
            let mut yi = y0;
            for (aij, kj) in self.a[i].iter().zip(k.iter()).take(i) {
                let w = h_s * aij;
                if w != 0.0 {
                    for (y, d) in yi.iter_mut().zip(kj.iter()) {
                        *y += w * d;
                    }
                }
            }
            k[i] = derivative(mass, &BodyState::unpack(&yi), envs[self.stage_node[i]], u).pack();
        }
        let mut out = y0;
        for (bi, ki) in self.b.iter().zip(k.iter()) {
            let w = h_s * bi;
            if w != 0.0 {
                for (y, d) in out.iter_mut().zip(ki.iter()) {
                    *y += w * d;
                }
            }
        }
        BodyState::unpack(&out)
    }
}

impl BodyState {
    /// `self + k · d`.
    #[inline(always)]
    fn add_scaled(&self, k: f64, d: &BodyState) -> BodyState {
        BodyState {
            a_bn: self.a_bn + d.a_bn * k,
            omega_bn_b_rad_s: self.omega_bn_b_rad_s + d.omega_bn_b_rad_s * k,
            h_rw_nms: self.h_rw_nms + d.h_rw_nms * k,
        }
    }
}

/// One classical RK4 step, written out (the plant's integrator; same result as
/// `RK4_CLASSIC.step` to rounding). `envs` are the environments at t, t + h/2 and t + h.
#[inline]
pub fn rk4_step(mass: &MassProperties, s: &BodyState, h_s: f64, envs: &[&Environment; 3], u: &HeldInputs) -> BodyState {
    let half = 0.5 * h_s;
    let k1 = derivative(mass, s, envs[0], u);
    let k2 = derivative(mass, &s.add_scaled(half, &k1), envs[1], u);
    let k3 = derivative(mass, &s.add_scaled(half, &k2), envs[1], u);
    let k4 = derivative(mass, &s.add_scaled(h_s, &k3), envs[2], u);
    let sixth = h_s / 6.0;
    let third = h_s / 3.0;
    BodyState {
        a_bn: s.a_bn + (k1.a_bn + k4.a_bn) * sixth + (k2.a_bn + k3.a_bn) * third,
        omega_bn_b_rad_s: s.omega_bn_b_rad_s
            + (k1.omega_bn_b_rad_s + k4.omega_bn_b_rad_s) * sixth
            + (k2.omega_bn_b_rad_s + k3.omega_bn_b_rad_s) * third,
        h_rw_nms: s.h_rw_nms + (k1.h_rw_nms + k4.h_rw_nms) * sixth + (k2.h_rw_nms + k3.h_rw_nms) * third,
    }
}

/// Restores orthonormality when ‖A Aᵀ − I‖_F > [`ORTHONORMALITY_THRESHOLD`]; returns whether a
/// correction was applied.
#[inline]
pub fn keep_orthonormal(a: &mut Matrix3<f64>) -> bool {
    let mut corrected = false;
    for _ in 0..ORTHONORMALISE_MAX_PASSES {
        // the squared norm against the squared threshold: no square root per internal step
        if orthonormality_error_sq(a) <= ORTHONORMALITY_THRESHOLD * ORTHONORMALITY_THRESHOLD {
            break;
        }
        *a = orthonormalise_step(a);
        corrected = true;
    }
    corrected
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::EnvironmentModel;
    use crate::params::PlantParams;
    use adcs_core::attitude::{dcm_from_rotation_vector, orthonormality_error};

    /// The default scenario in the seed's world (the integrator's tests are independent of the world).
    fn setup() -> (MassProperties, Environment) {
        let p = PlantParams::seed_world();
        let env = EnvironmentModel::new(&p).unwrap().at(0.0);
        (MassProperties::new(&p.inertia_b_kg_m2, p.rw_inertia_kg_m2), env)
    }

    fn state() -> BodyState {
        BodyState {
            a_bn: dcm_from_rotation_vector(&Vector3::new(0.3, -1.2, 0.7)),
            omega_bn_b_rad_s: Vector3::new(0.08, -0.05, 0.11),
            h_rw_nms: 1.3,
        }
    }

    /// Truth: Euler's law in inertial axes, dH_N/dt = A_BNᵀ τ_ext (the wheel torque is
    /// internal), and the power balance dE/dt = ω·τ_ext + Ω τ_motor, with Ω = h_w/I_w the
    /// relative wheel speed and τ_motor = I_w (ω̇_z + Ω̇) the axial torque the motor exerts on
    /// the wheel. The time derivatives of H_N = Aᵀ H_B and of E are formed from `derivative`'s
    /// output by the chain rule; tolerance 1e-13 relative.
    #[test]
    fn derivative_obeys_eulers_law_and_the_energy_balance() {
        let (mass, env) = setup();
        let s = state();
        let torques =
            ExternalTorques { gravity_gradient: true, residual_dipole_b_am2: Some(Vector3::new(0.05, 0.05, 0.1)) };
        let u = HeldInputs { torques: &torques, m_applied_b_am2: Vector3::new(20.0, -5.0, 3.0), rw_torque_nm: 0.02 };
        let d = derivative(&mass, &s, &env, &u);
        let h_b = mass.momentum_b_nms(&s);
        let mut h_b_dot = mass.inertia_b_kg_m2 * d.omega_bn_b_rad_s;
        h_b_dot.z += d.h_rw_nms;
        let h_n_dot = d.a_bn.transpose() * h_b + s.a_bn.transpose() * h_b_dot;
        let tau = torques.total_b_nm(&mass.inertia_b_kg_m2, &s.a_bn, &env, &u.m_applied_b_am2);
        let want = s.a_bn.transpose() * tau;
        assert!((h_n_dot - want).norm() < 1e-13 * (want.norm() + h_b.norm() * 0.1), "{h_n_dot} vs {want}");

        let w = &s.omega_bn_b_rad_s;
        let e_dot = w.dot(&(mass.inertia_b_kg_m2 * d.omega_bn_b_rad_s))
            + d.h_rw_nms * w.z
            + s.h_rw_nms * d.omega_bn_b_rad_s.z
            + s.h_rw_nms * d.h_rw_nms / mass.rw_inertia_kg_m2;
        let big_omega = s.h_rw_nms / mass.rw_inertia_kg_m2;
        let tau_motor = mass.rw_inertia_kg_m2 * d.omega_bn_b_rad_s.z + u.rw_torque_nm;
        let want_e_dot = w.dot(&tau) + big_omega * tau_motor;
        assert!((e_dot - want_e_dot).abs() < 1e-13 * (want_e_dot.abs() + 1e-3), "{e_dot} vs {want_e_dot}");
    }

    /// Truth: the kinematics dA/dt = −[ω×]A (MISSION.md), written with adcs_core's skew.
    #[test]
    fn kinematics_match_the_skew_form() {
        let (mass, env) = setup();
        let s = state();
        let torques = ExternalTorques { gravity_gradient: false, residual_dipole_b_am2: None };
        let u = HeldInputs { torques: &torques, m_applied_b_am2: Vector3::zeros(), rw_torque_nm: 0.0 };
        let d = derivative(&mass, &s, &env, &u);
        let want = -adcs_core::attitude::skew(&s.omega_bn_b_rad_s) * s.a_bn;
        assert!((d.a_bn - want).norm() < 1e-16);
    }

    /// Truth: the order of the method (global error ∝ hᵖ) on the torque-free body over 200 s,
    /// against the same method at h/16. Halving h divides the error by 2⁶ = 64 (accepted
    /// 45..90) for RK6 and by 2⁴ = 16 (12..20) for RK4.
    #[test]
    fn convergence_orders() {
        let (mass, env) = setup();
        let torques = ExternalTorques { gravity_gradient: false, residual_dipole_b_am2: None };
        let u = HeldInputs { torques: &torques, m_applied_b_am2: Vector3::zeros(), rw_torque_nm: 0.0 };
        let mut s0 = state();
        s0.omega_bn_b_rad_s *= 10.0; // ~1.5 rad/s, so the truncation error dominates rounding
        fn run<const S: usize, const K: usize>(
            m: &ExplicitRk<S, K>,
            mass: &MassProperties,
            s0: &BodyState,
            h: f64,
            env: &Environment,
            u: &HeldInputs,
        ) -> BodyState {
            let n = (200.0 / h).round() as usize;
            let envs = [env; K];
            let mut s = *s0;
            for _ in 0..n {
                s = m.step(mass, &s, h, &envs, u);
            }
            s
        }
        let err =
            |a: &BodyState, b: &BodyState| (a.omega_bn_b_rad_s - b.omega_bn_b_rad_s).norm() + (a.a_bn - b.a_bn).norm();
        let (lo6, hi6) = (45.0, 90.0);
        let r6 = run(&RK6_BUTCHER, &mass, &s0, 0.1 / 16.0, &env, &u);
        let e1 = err(&run(&RK6_BUTCHER, &mass, &s0, 0.2, &env, &u), &r6);
        let e2 = err(&run(&RK6_BUTCHER, &mass, &s0, 0.1, &env, &u), &r6);
        assert!((lo6..hi6).contains(&(e1 / e2)), "RK6 ratio {}", e1 / e2);
        let r4 = run(&RK4_CLASSIC, &mass, &s0, 0.1 / 16.0, &env, &u);
        let e1 = err(&run(&RK4_CLASSIC, &mass, &s0, 0.2, &env, &u), &r4);
        let e2 = err(&run(&RK4_CLASSIC, &mass, &s0, 0.1, &env, &u), &r4);
        assert!((12.0..20.0).contains(&(e1 / e2)), "RK4 ratio {}", e1 / e2);
    }

    /// Truth: the written-out RK4 is the tableau's classical RK4 (Butcher's table of RK4), to
    /// rounding (1e-15), with all torques and a wheel torque on.
    #[test]
    fn written_out_rk4_equals_the_tableau() {
        let (mass, env) = setup();
        let env2 = EnvironmentModel::new(&PlantParams::seed_world()).unwrap().at(0.05);
        let env3 = EnvironmentModel::new(&PlantParams::seed_world()).unwrap().at(0.1);
        let torques =
            ExternalTorques { gravity_gradient: true, residual_dipole_b_am2: Some(Vector3::new(0.05, 0.05, 0.1)) };
        let u = HeldInputs { torques: &torques, m_applied_b_am2: Vector3::new(20.0, -5.0, 3.0), rw_torque_nm: 0.02 };
        let s = state();
        let a = rk4_step(&mass, &s, 0.1, &[&env, &env2, &env3], &u);
        let b = RK4_CLASSIC.step(&mass, &s, 0.1, &[&env, &env2, &env3], &u);
        assert!((a.a_bn - b.a_bn).norm() < 1e-15);
        assert!((a.omega_bn_b_rad_s - b.omega_bn_b_rad_s).norm() < 1e-17);
        assert!((a.h_rw_nms - b.h_rw_nms).abs() < 1e-15);
    }

    /// Truth: Bar-Itzhack's iteration converges quadratically to the nearest rotation.
    #[test]
    fn orthonormality_is_restored_below_threshold() {
        let mut a = dcm_from_rotation_vector(&Vector3::new(0.1, 0.2, 0.3)) * 1.0001;
        assert!(keep_orthonormal(&mut a));
        let (err, det_err) = (orthonormality_error(&a), (a.determinant() - 1.0).abs());
        assert!(err < 5e-15 && det_err < 5e-15, "{err:e} {det_err:e}");
        assert!(!keep_orthonormal(&mut a), "no correction below the threshold");
    }
}
