//! Spacecraft plant physics: rigid body with a reaction wheel, DCM kinematics, Keplerian orbit,
//! dipole field, disturbance torques and actuator physics. Nothing here knows about FMI.
//!
//! Conventions (MISSION.md): `A_BN` maps N components to B components, `v_B = A_BN v_N`, and
//! is integrated directly, `dA_BN/dt = −[ω×] A_BN`, `ω = omega_BN_B`. `J` is the spacecraft's
//! inertia with the wheel as if locked; `h_w` is the wheel's momentum relative to the body, along
//! +Z_B (see [`dynamics`] for the equations and the energy convention).
//!
//! [`Plant::step`] advances by any `h > 0` in `n = ⌈h / h_max_internal⌉` equal internal steps of
//! the classical 4th-order Runge–Kutta method, holding the command over the whole step.

#![cfg_attr(test, allow(clippy::field_reassign_with_default))]

pub mod actuators;
pub mod dynamics;
pub mod environment;
pub mod orbit;
pub mod orbit_j2;
pub mod orbit_sgp4;
pub mod params;
pub mod torques;

pub use adcs_core::field::FieldModel;
pub use params::{
    OrbitElements, OrbitModel, ParamError, PlantField, PlantParams, WorldParams, DEFAULT_H_MAX_INTERNAL_S,
};

use actuators::{saturate_dipole_b_am2, WheelLimits};
use dynamics::{keep_orthonormal, rk4_step, BodyState, HeldInputs, MassProperties};
use environment::{Environment, EnvironmentModel};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use torques::ExternalTorques;

/// Relative slack in ⌈h / h_max_internal⌉, so that a step which is a multiple of h_max up to
/// rounding (0.30000000000000004 / 0.1) is not split once more.
const SUBSTEP_COUNT_SLACK: f64 = 1e-12;

/// The inputs of the plant, held constant over one [`Plant::step`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantCommand {
    /// Commanded magnetorquer dipole, body axes [A m²] (`m_cmd`).
    pub m_cmd_b_am2: Vector3<f64>,
    /// Commanded torque on the wheel about +Z_B [N m]; the body feels the opposite
    /// (`rw_torque_cmd`).
    pub rw_torque_cmd_nm: f64,
}

impl PlantCommand {
    /// Refuses a non-finite command (the plant would apply zero for it, see
    /// [`actuators::saturate_dipole_b_am2`]); for the glue to report it.
    pub fn check(&self) -> Result<(), ParamError> {
        for (k, m) in self.m_cmd_b_am2.iter().enumerate() {
            if !m.is_finite() {
                return Err(ParamError {
                    variable: "m_cmd".into(),
                    message: format!("m_cmd[{}] = {m} A m² refused: must be finite", k + 1),
                });
            }
        }
        if !self.rw_torque_cmd_nm.is_finite() {
            return Err(ParamError {
                variable: "rw_torque_cmd".into(),
                message: format!("rw_torque_cmd = {} N m refused: must be finite", self.rw_torque_cmd_nm),
            });
        }
        Ok(())
    }
}

/// Everything the plant reports at one instant (ICD names in brackets).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// Attitude, v_B = A_BN v_N (`A_BN`).
    pub a_bn: Matrix3<f64>,
    /// Rate of B relative to N, body axes [rad/s] (`omega_BN_B`).
    pub omega_bn_b_rad_s: Vector3<f64>,
    /// Position and velocity, inertial [m, m/s] (`r_N`, `v_N`).
    pub r_n_m: Vector3<f64>,
    pub v_n_m_s: Vector3<f64>,
    /// True geomagnetic field, body and inertial axes [T] (`b_B`, `b_N`).
    pub b_b_t: Vector3<f64>,
    pub b_n_t: Vector3<f64>,
    /// Wheel momentum relative to the body [N m s] (`h_rw`).
    pub h_rw_nms: f64,
    /// Magnetorquer dipole after saturation [A m²] (`m_applied`).
    pub m_applied_b_am2: Vector3<f64>,
    /// Wheel torque after the torque and momentum limits, in effect now [N m]
    /// (`rw_torque_applied`).
    pub rw_torque_applied_nm: f64,
    /// Gravity-gradient, residual-dipole and magnetorquer torques, zero when switched off
    /// [N m] (`tau_gg_B`, `tau_res_B`, `tau_mtq_B`).
    pub tau_gg_b_nm: Vector3<f64>,
    pub tau_res_b_nm: Vector3<f64>,
    pub tau_mtq_b_nm: Vector3<f64>,
    /// Total angular momentum (body + wheel), inertial axes [N m s] (`H_N`).
    pub h_total_n_nms: Vector3<f64>,
    /// Unit vectors from the spacecraft to the Sun and the Moon, inertial (`sun_N`, `moon_N`).
    pub sun_n: Vector3<f64>,
    pub moon_n: Vector3<f64>,
    /// 1 in sunlight, 0 in umbra, the visible fraction of the solar disc in penumbra
    /// (`illumination`).
    pub illumination: f64,
    /// Rotational kinetic energy of body and wheel [J] (`E_kin`).
    pub e_kin_j: f64,
}

/// The plant: parameters, derived models and the state at [`Plant::time_s`]. Cloning or a serde
/// round trip (use a format that keeps `f64` exactly, e.g. postcard, or serde_json with its
/// `float_roundtrip` feature) gives a plant that continues bit-identically.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    mass: MassProperties,
    env_model: EnvironmentModel,
    torques: ExternalTorques,
    wheel: WheelLimits,
    t_s: f64,
    state: BodyState,
    /// The environment at `t_s` (always current between steps).
    env: Environment,
    m_applied_b_am2: Vector3<f64>,
    rw_torque_applied_nm: f64,
    /// Internal steps after which the DCM was re-orthonormalised (diagnostic).
    orthonormalisations: u64,
}

impl Plant {
    /// A plant at t = 0 from validated `params` (the first refusal is returned).
    pub fn new(params: PlantParams) -> Result<Plant, ParamError> {
        Plant::new_at(params, 0.0)
    }

    /// A plant starting at `t_start_s` [s since epoch]: the orbit is where Kepler's equation puts
    /// it at that time (`orbit_nu0` is the true anomaly at t = 0) and the Earth-fixed frame has
    /// turned by ω_E·t_start_s; the attitude, rate and wheel momentum of `params` are the state at
    /// `t_start_s`. A start time that is not finite is refused.
    pub fn new_at(params: PlantParams, t_start_s: f64) -> Result<Plant, ParamError> {
        if !t_start_s.is_finite() {
            return Err(ParamError {
                variable: "startTime".into(),
                message: format!("startTime = {t_start_s} refused: must be finite"),
            });
        }
        params.validate()?;
        let mut env_model = EnvironmentModel::new(&params)?;
        let mut a0 = params.a0_bn;
        keep_orthonormal(&mut a0);
        let state = BodyState { a_bn: a0, omega_bn_b_rad_s: params.omega0_bn_b_rad_s, h_rw_nms: params.h_rw0_nms };
        Ok(Plant {
            mass: MassProperties::new(&params.inertia_b_kg_m2, params.rw_inertia_kg_m2),
            torques: ExternalTorques {
                gravity_gradient: params.gravity_gradient,
                residual_dipole_b_am2: params.residual_dipole.then_some(params.m_res_b_am2),
            },
            wheel: WheelLimits { torque_max_nm: params.rw_torque_max_nm, h_limit_nms: params.rw_h_limit_nms() },
            t_s: t_start_s,
            state,
            env: env_model.at(t_start_s),
            env_model,
            m_applied_b_am2: Vector3::zeros(),
            rw_torque_applied_nm: 0.0,
            orthonormalisations: 0,
            params,
        })
    }

    /// The parameters the plant was built from (as given; `A0_BN` before orthonormalisation).
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// Refuses a plant (a restored FMU state) that these `params`, started at `t_start_s`, could
    /// not have become by time `t_s`: parameters or derived models (inertia inverse, orbit, field,
    /// torques, wheel limits) that differ bit for bit from those `params` give, a time other than
    /// `t_s` (beyond 1e-9 relative), an attitude that is not a rotation (‖A Aᵀ − I‖ > 1e-9, what the integrator keeps at
    /// 1e-13), a rate or environment that is not finite, a rate faster than one internal step can
    /// follow (|ω| h_max_internal > 1 rad), or a wheel momentum, dipole or wheel torque beyond its
    /// limit. (Issue 15: a state altered with its checksum redone must not be run.)
    pub fn check_restored(&self, params: &PlantParams, t_start_s: f64, t_s: f64) -> Result<(), String> {
        let fresh = Plant::new_at(params.clone(), t_start_s).map_err(|e| e.to_string())?;
        let derived = [
            ("parameters", self.params == fresh.params),
            ("inertia", self.mass == fresh.mass),
            ("orbit and field models", self.env_model.same_model(&fresh.env_model)),
            ("torque models", self.torques == fresh.torques),
            ("wheel limits", self.wheel == fresh.wheel),
        ];
        if let Some((what, _)) = derived.iter().find(|(_, same)| !same) {
            return Err(format!("the plant's {what} differ from those of its parameters"));
        }
        // the plant sums its steps, the importer's communication points may round otherwise
        let tol = 1e-9 * t_s.abs().max(1.0);
        let near = |x: f64| (x - t_s).abs() <= tol;
        if !(near(self.t_s) && near(self.env.t_s)) {
            return Err(format!(
                "the plant is at t = {} s, its environment at {} s, the state at {t_s} s",
                self.t_s, self.env.t_s
            ));
        }
        let s = &self.state;
        let err = adcs_core::attitude::orthonormality_error(&s.a_bn);
        if err.is_nan() || err > 1e-9 {
            return Err(format!("the plant's attitude is not a rotation: ‖A Aᵀ − I‖ = {err:e}, allowed ≤ 1e-9"));
        }
        if s.a_bn.determinant() < 0.0 {
            return Err("the plant's attitude is a reflection (det A_BN < 0)".into());
        }
        let w = s.omega_bn_b_rad_s.norm();
        if w.is_nan() || w * self.params.h_max_internal_s > 1.0 {
            return Err(format!(
                "the plant's rate |omega| = {w:e} rad/s refused: allowed |omega| h_max_internal <= 1 rad ({:e} rad/s)",
                1.0 / self.params.h_max_internal_s
            ));
        }
        let e = &self.env;
        let o = &e.orbit;
        let env_finite = o.r_n_m.iter().chain(&o.v_n_m_s).chain(&e.b_n_t).chain(&e.r_hat_n).all(|x| x.is_finite())
            && [o.ecc_anomaly_rad, o.sin_e, o.cos_e, e.gg_factor_s2].iter().all(|x| x.is_finite());
        if !env_finite {
            return Err("the plant's environment (orbit, field) is not finite".into());
        }
        let limits = [
            ("h_rw", s.h_rw_nms.abs(), self.wheel.h_limit_nms),
            ("rw_torque_applied", self.rw_torque_applied_nm.abs(), self.params.rw_torque_max_nm),
            ("m_applied", self.m_applied_b_am2.amax(), self.params.mtq_max_am2),
        ];
        for (name, value, limit) in limits {
            if value.is_nan() || value > limit * (1.0 + 1e-12) {
                return Err(format!("the plant's {name} = {value:e} refused: beyond its limit {limit:e}"));
            }
        }
        Ok(())
    }

    /// Why the orbit propagation failed (SGP4: a decayed orbit), if it did: the orbit is then
    /// held where it was; the FMU refuses the step with this reason.
    pub fn failure(&self) -> Option<&str> {
        self.env_model.failure()
    }

    /// Current time since epoch [s].
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// The integrated state (attitude, rate, wheel momentum).
    pub fn body_state(&self) -> &BodyState {
        &self.state
    }

    /// Orbital period of the two-body orbit [s].
    pub fn orbit_period_s(&self) -> f64 {
        self.env_model.orbit.period_s()
    }

    /// The wheel momentum limit min(rw_h_max, rw_inertia · rw_speed_max) [N m s].
    pub fn rw_h_limit_nms(&self) -> f64 {
        self.wheel.h_limit_nms
    }

    /// How many internal steps ended with a re-orthonormalisation of A_BN (diagnostic).
    pub fn orthonormalisation_count(&self) -> u64 {
        self.orthonormalisations
    }

    /// Number of equal internal steps [`Plant::step`] takes for a step `h_s` (≥ 1).
    pub fn substep_count(&self, h_s: f64) -> u64 {
        let n = (h_s / self.params.h_max_internal_s * (1.0 - SUBSTEP_COUNT_SLACK)).ceil();
        if n >= 1.0 {
            n as u64
        } else {
            1
        }
    }

    /// Advances by `h_s` > 0 with `cmd` held: ⌈h_s / h_max_internal⌉ equal RK4 steps. The
    /// magnetorquer dipole is saturated once; the wheel torque is limited at the start of each
    /// internal step, and an internal step in which the wheel reaches its momentum limit is
    /// split at that instant (the torque is zero afterwards). A step with `h_s` ≤ 0 or not
    /// finite does nothing. No heap allocation.
    pub fn step(&mut self, h_s: f64, cmd: &PlantCommand) {
        if !(h_s > 0.0 && h_s.is_finite()) {
            return;
        }
        self.m_applied_b_am2 = saturate_dipole_b_am2(&cmd.m_cmd_b_am2, self.params.mtq_max_am2);
        let needs_env = self.torques.needs_environment(&self.m_applied_b_am2);
        let n = self.substep_count(h_s);
        let h_sub = h_s / n as f64;
        let t0 = self.t_s;
        for k in 1..=n {
            let t_end = if k == n { t0 + h_s } else { t0 + k as f64 * h_sub };
            self.advance_to(t_end, cmd.rw_torque_cmd_nm, needs_env);
        }
        if !needs_env {
            self.env = self.env_model.at_near(self.t_s, &self.env);
        }
    }

    /// One internal step to `t_end`, split where the wheel reaches its momentum limit.
    fn advance_to(&mut self, t_end: f64, rw_cmd_nm: f64, needs_env: bool) {
        let tau = self.wheel.applied_torque_nm(rw_cmd_nm, self.state.h_rw_nms);
        match self.wheel.time_to_limit_s(tau, self.state.h_rw_nms, t_end - self.t_s) {
            None => {
                self.integrate_to(t_end, tau, needs_env);
                // A hit within rounding of the step's end is not split: keep |h_w| ≤ limit.
                let limit = self.wheel.h_limit_nms;
                self.state.h_rw_nms = self.state.h_rw_nms.clamp(-limit, limit);
                self.rw_torque_applied_nm = tau;
            }
            Some((t_hit_s, h_limit_nms)) => {
                let t_split = (self.t_s + t_hit_s).min(t_end);
                self.integrate_to(t_split, tau, needs_env);
                self.state.h_rw_nms = h_limit_nms;
                let tau_after = self.wheel.applied_torque_nm(rw_cmd_nm, h_limit_nms);
                self.integrate_to(t_end, tau_after, needs_env);
                self.rw_torque_applied_nm = tau_after;
            }
        }
    }

    /// One RK4 step from `t_s` to `t_end` with the wheel torque `rw_torque_nm`. The orbit and
    /// field are evaluated at the two new stage times only (t + h/2, t + h; IGRF-14's field at
    /// t + h/2 is the mean of the ends', [`EnvironmentModel::stages`]), and only when a torque
    /// reads them.
    fn integrate_to(&mut self, t_end: f64, rw_torque_nm: f64, needs_env: bool) {
        let h = t_end - self.t_s;
        if h <= 0.0 {
            return;
        }
        let u = HeldInputs { torques: &self.torques, m_applied_b_am2: self.m_applied_b_am2, rw_torque_nm };
        let mut next = if needs_env {
            let start = self.env;
            let (mid, end) = self.env_model.stages(&start, self.t_s + 0.5 * h, t_end);
            let next = rk4_step(&self.mass, &self.state, h, &[&start, &mid, &end], &u);
            self.env = end;
            next
        } else {
            // No torque reads the environment: it is brought up to date at the end of `step`.
            rk4_step(&self.mass, &self.state, h, &[&self.env; 3], &u)
        };
        if keep_orthonormal(&mut next.a_bn) {
            self.orthonormalisations += 1;
        }
        self.state = next;
        self.t_s = t_end;
    }

    /// Everything at the current time (valid at the start right after [`Plant::new_at`]; the applied
    /// actuator values are those of the last command, zero before the first step).
    pub fn outputs(&self) -> PlantOutputs {
        let s = &self.state;
        let env = &self.env;
        let tq = self.torques.evaluate(&self.mass.inertia_b_kg_m2, &s.a_bn, env, &self.m_applied_b_am2);
        let (sun_n, moon_n, illumination) = self.env_model.sky(&env.orbit.r_n_m, env.t_s);
        PlantOutputs {
            a_bn: s.a_bn,
            omega_bn_b_rad_s: s.omega_bn_b_rad_s,
            r_n_m: env.orbit.r_n_m,
            v_n_m_s: env.orbit.v_n_m_s,
            b_b_t: s.a_bn * env.b_n_t,
            b_n_t: env.b_n_t,
            h_rw_nms: s.h_rw_nms,
            m_applied_b_am2: self.m_applied_b_am2,
            rw_torque_applied_nm: self.rw_torque_applied_nm,
            tau_gg_b_nm: tq.tau_gg_b_nm,
            tau_res_b_nm: tq.tau_res_b_nm,
            tau_mtq_b_nm: tq.tau_mtq_b_nm,
            h_total_n_nms: self.mass.momentum_n_nms(s),
            e_kin_j: self.mass.kinetic_energy_j(s),
            sun_n,
            moon_n,
            illumination,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use orbit::KeplerOrbit;

    /// A plant that ran 50 steps from t = 100 s with a saturating dipole and a wheel torque.
    fn ran() -> (PlantParams, Plant) {
        let p = PlantParams::default();
        let mut plant = Plant::new_at(p.clone(), 100.0).unwrap();
        let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(500.0, -3.0, 0.0), rw_torque_cmd_nm: 1.0 };
        for _ in 0..50 {
            plant.step(0.1, &cmd);
        }
        (p, plant)
    }

    /// Truth: the plant's own history is accepted (at its time, and at an importer's time that
    /// rounds otherwise); each alteration a forged state could make (issue 15) is refused with
    /// its reason.
    #[test]
    fn a_restored_plant_must_be_one_its_parameters_could_reach() {
        let (p, plant) = ran();
        let t = plant.time_s();
        assert_eq!(plant.check_restored(&p, 100.0, t), Ok(()));
        assert_eq!(plant.check_restored(&p, 100.0, 100.0 + 50.0 * 0.1), Ok(()));
        type Forge = fn(&mut Plant);
        let cases: [(&str, Forge); 11] = [
            ("parameters differ", |q| q.params.mtq_max_am2 = 10.0),
            ("inertia differ", |q| q.mass.inertia_inv_b[(0, 0)] *= 2.0),
            ("orbit and field models differ", |q| {
                q.env_model.orbit = KeplerOrbit::new(&OrbitElements { e: 0.1, ..q.params.orbit })
            }),
            ("torque models differ", |q| q.torques.gravity_gradient = false),
            ("wheel limits differ", |q| q.wheel.h_limit_nms = 1e3),
            ("the plant is at t", |q| q.t_s = -1e5),
            ("not a rotation", |q| q.state.a_bn[(0, 0)] = 2.0),
            ("reflection", |q| q.state.a_bn = -q.state.a_bn),
            ("rate", |q| q.state.omega_bn_b_rad_s.y = 1e7),
            ("environment", |q| q.env.orbit.sin_e = f64::NAN),
            ("h_rw", |q| q.state.h_rw_nms = 1e3),
        ];
        for (why, forge) in cases {
            let mut q = plant.clone();
            forge(&mut q);
            let e = q.check_restored(&p, 100.0, t).expect_err(why);
            assert!(e.contains(why), "{why}: {e}");
        }
        let other = PlantParams { mtq_max_am2: 10.0, ..p.clone() };
        assert!(plant.check_restored(&other, 100.0, t).unwrap_err().contains("parameters differ"));
    }
}
