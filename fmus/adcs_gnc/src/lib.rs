//! ADCS flight software of the `adcs_gnc` unit: q-method, gyro-less MEKF, B-dot detumbling,
//! PD inertial pointing with wheel/magnetorquer allocation and magnetic unloading, and the
//! mode manager. Nothing here knows about FMI; the FMU glue (`fmu/`) maps variables to
//! [`Measurements`], [`GncParams`] and [`GncOutputs`].
//!
//! Conventions (adcs_core): `A_BN` maps N to B components, dA_BN/dt = −[ω×]A_BN,
//! quaternions scalar-last with A(q ⊗ p) = A(q)A(p). The GNC never sees truth.
//!
//! Timing of [`Gnc::step`]: propagate the MEKF over [t, t + h] with the command held since
//! the last call, then take the measurements tagged t + h, run the mode logic and compute the
//! command held over the next interval.

// `!(x > 0.0)` is used on purpose: it is true for NaN, which must be refused too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod bdot;
pub mod linear;
pub mod mekf;
pub mod modes;
pub mod params;
pub mod pointing;
pub mod qmethod;

pub use linear::{loop_analysis, LoopAnalysis};
pub use modes::Mode;
pub use params::{GncParams, ParamError};

use adcs_core::attitude::principal_angle;
use adcs_core::field::DipoleField;
use adcs_core::quaternion::Quat;
use bdot::DerivativeFilter;
use mekf::{DynamicsInput, Mekf};
use modes::{ModeInputs, ModeManager, ModeThresholds};
use nalgebra::{Matrix3, Vector3};
use pointing::ActuatorLimits;
use serde::{Deserialize, Serialize};

/// A magnetometer sample older than this is not used for commands [s].
pub const MAG_MAX_AGE_S: f64 = 1.0;
/// A field weaker than this counts as "no field" (LEO fields are > 2e-5 T) [T].
pub const MAG_MIN_T: f64 = 1e-7;
/// The momentum dump before the slew stops after this many orbits even if incomplete.
pub const DUMP_MAX_ORBITS: f64 = 2.0;
/// The slew (`slew_angle`) ends once the attitude error is below this fraction of `slew_angle`.
pub const SLEW_EXIT_FRACTION: f64 = 0.5;
/// Star vectors whose norm differs from 1 by more than this are refused.
pub const UNIT_TOL: f64 = 1e-3;

/// The inputs of one GNC call (ICD `adcs_gnc` inputs, plus the "new sample" flags the glue
/// derives from the sensor timing).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// `mag_b[1..3]` [T].
    pub mag_b_t: Vector3<f64>,
    /// `mag_valid`.
    pub mag_valid: bool,
    /// A new magnetometer sample is present at this call.
    pub mag_new: bool,
    /// `st_n`, valid stars 0..4.
    pub st_n: usize,
    /// `st_s[k, 1..3]`, body unit vectors.
    pub st_s_b: [Vector3<f64>; 4],
    /// `st_v[k, 1..3]`, inertial unit vectors.
    pub st_v_n: [Vector3<f64>; 4],
    /// A new star set is present at this call.
    pub st_new: bool,
    /// `h_rw` [N m s].
    pub h_rw_nms: f64,
    /// `r_N[1..3]` [m].
    pub r_n_m: Vector3<f64>,
}

impl Default for Measurements {
    fn default() -> Self {
        Measurements {
            mag_b_t: Vector3::zeros(),
            mag_valid: false,
            mag_new: false,
            st_n: 0,
            st_s_b: [Vector3::zeros(); 4],
            st_v_n: [Vector3::zeros(); 4],
            st_new: false,
            h_rw_nms: 0.0,
            r_n_m: Vector3::new(6878e3, 0.0, 0.0),
        }
    }
}

/// The outputs (ICD `adcs_gnc` outputs, plus diagnostics).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GncOutputs {
    /// `m_cmd[1..3]` [A m²].
    pub m_cmd_b_am2: Vector3<f64>,
    /// `rw_torque_cmd`: torque on the wheel about +Z_B; the body feels the opposite [N m].
    pub rw_torque_cmd_nm: f64,
    /// `mode`.
    pub mode: Mode,
    /// `A_BN_est[1..3,1..3]` (identity until the MEKF is initialised).
    pub a_bn_est: Matrix3<f64>,
    /// `omega_BN_B_est[1..3]` [rad/s].
    pub omega_bn_b_est_rad_s: Vector3<f64>,
    /// `A_BN_qm[1..3,1..3]`, the q-method solution of the latest valid star set.
    pub a_bn_qm: Matrix3<f64>,
    /// `qm_valid`: the latest star set gave a q-method solution.
    pub qm_valid: bool,
    /// `mekf_initialised`.
    pub mekf_initialised: bool,
    /// `P_diag[1..6]`: diagonal of the MEKF covariance [rad², rad²/s²].
    pub p_diag: [f64; 6],
    /// Torque demanded of the actuators in POINTING (PD + feed-forward), zero in DETUMBLE [N m].
    pub tau_demand_b_nm: Vector3<f64>,
    /// B-dot gain in use (after the sizing formula when `bdot_gain` = 0) [N m s].
    pub bdot_gain_nms: f64,
    /// `momentum_dump`: POINTING is dumping the momentum before the slew.
    pub momentum_dump: bool,
}

/// Which input problems are being reported (so each is logged once per occurrence).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Warnings {
    few_stars: bool,
    bad_star: bool,
    bad_mag: bool,
    bad_h_rw: bool,
    bad_r_n: bool,
    bad_step: bool,
}

/// The GNC: state of every module, serialisable as a whole (FMI get/set/serialise state).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Gnc {
    params: GncParams,
    inertia_inv: Matrix3<f64>,
    field: DipoleField,
    bdot_gain_nms: f64,
    /// J_min, the smallest principal moment of the known inertia [kg m²].
    j_min_kg_m2: f64,
    t_s: f64,
    mekf: Mekf,
    deriv: DerivativeFilter,
    modes: ModeManager,
    /// Command held over the current interval.
    m_cmd_b_am2: Vector3<f64>,
    rw_torque_cmd_nm: f64,
    /// Field in N used by the MEKF for the magnetic torque over the interval [T].
    b_n_hold_t: Vector3<f64>,
    h_rw_nms: f64,
    r_n_m: Vector3<f64>,
    r_n_valid: bool,
    mag_b_last_t: Vector3<f64>,
    mag_t_last_s: f64,
    mag_ok: bool,
    qm_disagree_count: u32,
    /// POINTING is dumping the momentum before the slew (`pointing_unload_h`), since this time.
    dump_active: bool,
    dump_start_s: f64,
    /// POINTING is slewing (`slew_angle`): the allocation uses `alloc_slew_weight`.
    slewing: bool,
    /// The wheel assist's budget (`wheel_assist_budget`), once the rate estimate has converged.
    assist_budget_nms: Option<f64>,
    /// Start of the present DETUMBLE (0, or the fallback from POINTING) [s].
    detumble_start_s: f64,
    /// The growth of the wheel assist's budget with the detumbling's duration has been reported.
    late_assist_reported: bool,
    /// The momentum the wheel keeps along ẑ_T in POINTING, decided at the handover.
    kept_nms: Option<f64>,
    outputs: GncOutputs,
    events: Vec<String>,
    /// Input problems since the last `take_warnings` (each logged once per occurrence).
    warning_events: Vec<String>,
    warnings: Warnings,
}

/// clamp((x − x₀)/(x₁ − x₀), 0, 1): the share of a budget ramp (`detumble_assist_h`,
/// `detumble_assist_t`) reached at x.
fn ramp_fraction(x: f64, [x0, x1]: [f64; 2]) -> f64 {
    ((x - x0) / (x1 - x0)).clamp(0.0, 1.0)
}

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Gnc {
    /// Validates the parameters and builds the GNC at rest (DETUMBLE, MEKF not initialised).
    pub fn new(params: GncParams) -> Result<Gnc, ParamError> {
        params.validate()?;
        let inertia_inv = params.inertia_b_kg_m2.try_inverse().ok_or_else(|| ParamError {
            variable: "J".into(),
            message: "is singular; allowed: symmetric positive definite".into(),
        })?;
        let field = params.onboard_field().ok_or_else(|| ParamError {
            variable: "field_g10".into(),
            message: "all coefficients zero; allowed: a non-zero dipole".into(),
        })?;
        let j_min = params.inertia_b_kg_m2.symmetric_eigenvalues().min();
        let bdot_gain_nms = if params.bdot_gain_nms > 0.0 {
            params.bdot_gain_nms
        } else {
            bdot::bdot_gain_sizing(params.orbit_a_m, params.orbit_i_rad, &field, j_min)
        };
        let outputs = GncOutputs {
            m_cmd_b_am2: Vector3::zeros(),
            rw_torque_cmd_nm: 0.0,
            mode: Mode::Detumble,
            a_bn_est: Matrix3::identity(),
            omega_bn_b_est_rad_s: Vector3::zeros(),
            a_bn_qm: Matrix3::identity(),
            qm_valid: false,
            mekf_initialised: false,
            p_diag: [0.0; 6],
            tau_demand_b_nm: Vector3::zeros(),
            bdot_gain_nms,
            momentum_dump: false,
        };
        Ok(Gnc {
            params,
            inertia_inv,
            field,
            bdot_gain_nms,
            j_min_kg_m2: j_min,
            t_s: 0.0,
            mekf: Mekf::default(),
            deriv: DerivativeFilter::default(),
            modes: ModeManager::default(),
            m_cmd_b_am2: Vector3::zeros(),
            rw_torque_cmd_nm: 0.0,
            b_n_hold_t: Vector3::zeros(),
            h_rw_nms: 0.0,
            r_n_m: Vector3::zeros(),
            r_n_valid: false,
            mag_b_last_t: Vector3::zeros(),
            mag_t_last_s: f64::NEG_INFINITY,
            mag_ok: false,
            qm_disagree_count: 0,
            dump_active: false,
            dump_start_s: 0.0,
            slewing: false,
            assist_budget_nms: None,
            detumble_start_s: 0.0,
            late_assist_reported: false,
            kept_nms: None,
            outputs,
            events: Vec::new(),
            warning_events: Vec::new(),
            warnings: Warnings::default(),
        })
    }

    pub fn params(&self) -> &GncParams {
        &self.params
    }

    /// The MEKF (read-only), for diagnostics and tests.
    pub fn mekf(&self) -> &Mekf {
        &self.mekf
    }

    /// Time of the latest measurements taken [s].
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// Takes the measurements at the start time `t_start_s` [s since epoch] (all samples count as
    /// new) and computes the first command. The detumbling's duration (`detumble_assist_t`) is
    /// counted from here; the onboard field model turns the Earth by ω_E·t, t since epoch.
    pub fn initialize(&mut self, t_start_s: f64, meas: &Measurements) -> &GncOutputs {
        self.t_s = t_start_s;
        self.detumble_start_s = t_start_s;
        let mut m = *meas;
        m.mag_new = true;
        m.st_new = true;
        self.process(t_start_s, 0.0, &m);
        &self.outputs
    }

    /// Propagates over [t_from, t_from + h], takes the measurements tagged t_from + h, runs the
    /// mode logic and computes the next command. A non-positive or non-finite h is refused
    /// (logged, outputs unchanged).
    pub fn step(&mut self, t_from_s: f64, h_s: f64, meas: &Measurements) -> &GncOutputs {
        if !(h_s > 0.0 && h_s.is_finite() && t_from_s.is_finite()) {
            if !self.warnings.bad_step {
                self.warning_events
                    .push(format!("step refused: t = {t_from_s:e} s, h = {h_s:e} s; allowed: finite t, h > 0"));
                self.warnings.bad_step = true;
            }
            return &self.outputs;
        }
        self.warnings.bad_step = false;
        if self.mekf.initialised {
            let r = if self.params.mekf_gravity_gradient && self.r_n_valid { Some(self.r_n_m) } else { None };
            let inp = DynamicsInput {
                inertia: &self.params.inertia_b_kg_m2,
                inertia_inv: &self.inertia_inv,
                inertia_rel_sigma: self.params.mekf_inertia_sigma,
                m_cmd_b_am2: self.m_cmd_b_am2,
                b_n_hold_t: self.b_n_hold_t,
                rw_torque_nm: self.rw_torque_cmd_nm,
                h_rw0_nms: self.h_rw_nms,
                r_n_m: r,
            };
            self.mekf.propagate(&inp, h_s, self.params.mekf_q_att_rad2_s, self.params.mekf_q_rate_rad2_s3);
        }
        let t = t_from_s + h_s;
        self.t_s = t;
        self.process(t, h_s, meas);
        &self.outputs
    }

    pub fn outputs(&self) -> &GncOutputs {
        &self.outputs
    }

    /// Mode switches with their reasons and MEKF (re)initialisations, since the last call.
    pub fn take_events(&mut self) -> Vec<String> {
        std::mem::take(&mut self.events)
    }

    /// Warnings about bad input (too few stars, no field, NaN, bad step) since the last call.
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warning_events)
    }

    /// B-dot gain in use [N m s].
    pub fn bdot_gain_nms(&self) -> f64 {
        self.bdot_gain_nms
    }

    fn warn(&mut self, flag: fn(&mut Warnings) -> &mut bool, bad: bool, msg: impl FnOnce() -> String) {
        let f = flag(&mut self.warnings);
        if bad && !*f {
            *f = true;
            let m = msg();
            self.warning_events.push(m);
        } else if !bad {
            *f = false;
        }
    }

    fn process(&mut self, t: f64, h: f64, meas: &Measurements) {
        // wheel tachometer and position
        let h_ok = meas.h_rw_nms.is_finite();
        if h_ok {
            self.h_rw_nms = meas.h_rw_nms;
        }
        self.warn(
            |w| &mut w.bad_h_rw,
            !h_ok,
            || format!("t = {t:.3} s: h_rw = {} N m s is not finite; last value kept", meas.h_rw_nms),
        );
        let r_ok = finite3(&meas.r_n_m) && meas.r_n_m.norm() > 1e6;
        if r_ok {
            self.r_n_m = meas.r_n_m;
        }
        self.r_n_valid = r_ok;
        self.warn(
            |w| &mut w.bad_r_n,
            !r_ok,
            || {
                format!(
                    "t = {t:.3} s: r_N = [{:e}, {:e}, {:e}] m is not a valid position (finite, |r| > 1000 km); \
                 no magnetometer update and no gravity-gradient model until it is",
                    meas.r_n_m.x, meas.r_n_m.y, meas.r_n_m.z
                )
            },
        );

        if meas.st_new {
            self.process_stars(t, meas);
        }
        if meas.mag_new {
            self.process_mag(t, meas);
        }

        // mode logic
        let th = ModeThresholds {
            handover_rate_rad_s: self.params.handover_rate_rad_s,
            handover_dwell_s: self.params.handover_dwell_s,
            exit_rate_rad_s: self.params.pointing_exit_rate_rad_s,
            converged_att_rad: self.params.mekf_converged_att_rad,
            converged_rate_rad_s: self.params.mekf_converged_rate_rad_s,
        };
        let mi = ModeInputs {
            mekf_initialised: self.mekf.initialised,
            rate_est_rad_s: if self.mekf.initialised { self.mekf.omega_bn_b.norm() } else { f64::INFINITY },
            att_3sigma_rad: self.mekf.att_3sigma_rad(),
            rate_3sigma_rad_s: self.mekf.rate_3sigma_rad_s(),
        };
        if let Some(reason) = self.modes.update(t, h, &mi, &th) {
            self.events.push(reason);
            self.dump_active = false;
            self.kept_nms = None;
            if self.modes.mode == Mode::Detumble {
                self.detumble_start_s = t;
                self.late_assist_reported = false;
            }
            if self.modes.mode == Mode::Pointing {
                // what the wheel keeps is decided now, once (a wheel momentum that followed ΔH
                // would justify whatever the allocation piled into it)
                self.kept_nms = Some(self.momentum_to_keep());
                // the wheel's momentum beyond what it may keep at the target decides
                let (dump_b, kept_z) = self.momentum_to_dump();
                let dh_w = self.wheel_excess_nms(kept_z).abs();
                if dh_w > self.params.pointing_unload_h_nms
                    && self.params.pointing_unload_h_nms < self.params.rw_h_max_nms
                {
                    self.dump_active = true;
                    self.dump_start_s = t;
                    self.events.push(format!(
                        "t = {t:.3} s: POINTING: wheel momentum to dump |h_rw - unload_h_target - kept| = {dh_w:.3} N m s > pointing_unload_h \
                         {:.3} N m s (h_rw = {:.3} N m s, kept along the target's Z {:.3} N m s): dumping the momentum of body + wheel \
                         ({:.3} N m s) before the slew",
                        self.params.pointing_unload_h_nms,
                        self.h_rw_nms,
                        kept_z,
                        dump_b.norm()
                    ));
                }
            }
        }
        if self.dump_active && self.modes.mode == Mode::Pointing {
            let dh = self.momentum_to_dump().0.norm();
            let done = self.dump_threshold_nms();
            let limit_s = DUMP_MAX_ORBITS * bdot::orbit_period_s(self.params.orbit_a_m);
            if dh <= done {
                self.dump_active = false;
                self.events.push(format!(
                    "t = {t:.3} s: POINTING: momentum of body + wheel {dh:.3} N m s (h_rw = {:.3} N m s) <= pointing_unload_h \
                     / (1 + |kept| / 0.5 N m s) = {:.3} N m s after {:.1} s of dumping: slew starts",
                    self.h_rw_nms,
                    done,
                    t - self.dump_start_s
                ));
            } else if t - self.dump_start_s >= limit_s {
                self.dump_active = false;
                self.warning_events.push(format!(
                    "t = {t:.3} s: POINTING: momentum dump stopped after {:.1} s ({DUMP_MAX_ORBITS} orbits) with {dh:.3} N m s \
                     left (> pointing_unload_h {:.3} N m s; the field geometry does not allow more): slew starts anyway",
                    t - self.dump_start_s,
                    self.params.pointing_unload_h_nms
                ));
            }
        }
        self.command(t);
        self.fill_outputs();
    }

    fn process_stars(&mut self, t: f64, meas: &Measurements) {
        let mut s = [Vector3::zeros(); 4];
        let mut v = [Vector3::zeros(); 4];
        let mut n = 0;
        let mut bad = 0;
        for k in 0..meas.st_n.min(4) {
            let (sk, vk) = (meas.st_s_b[k], meas.st_v_n[k]);
            let (ns, nv) = (sk.norm(), vk.norm());
            if finite3(&sk) && finite3(&vk) && (ns - 1.0).abs() < UNIT_TOL && (nv - 1.0).abs() < UNIT_TOL {
                // = normalize(), with the norm already at hand
                s[n] = sk / ns;
                v[n] = vk / nv;
                n += 1;
            } else {
                bad += 1;
            }
        }
        self.warn(
            |w| &mut w.bad_star,
            bad > 0,
            || {
                format!(
                    "t = {t:.3} s: {bad} star vector(s) not finite or not unit length (tolerance {UNIT_TOL}); skipped"
                )
            },
        );
        self.warn(
            |w| &mut w.few_stars,
            n < 2,
            || {
                format!(
                    "t = {t:.3} s: {n} valid star(s) (st_n = {}); the q-method needs 2 non-parallel: qm_valid = false",
                    meas.st_n
                )
            },
        );
        let w2 = 1.0 / (self.params.st_sigma_rad * self.params.st_sigma_rad);
        let sol = qmethod::solve(&s[..n], &v[..n], &[w2; 4][..n]);
        self.outputs.qm_valid = sol.is_some();
        if let Some(sol) = sol {
            self.outputs.a_bn_qm = sol.a_bn;
            if !self.mekf.initialised {
                self.init_mekf(sol.q_bn);
                self.events.push(format!("t = {t:.3} s: MEKF initialised from the q-method ({n} stars), rate 0"));
                return;
            }
            let disagreement = principal_angle(&sol.a_bn, &self.mekf.a_bn());
            if disagreement > self.params.mekf_reinit_angle_rad {
                self.qm_disagree_count += 1;
                if self.qm_disagree_count >= 3 {
                    self.init_mekf(sol.q_bn);
                    self.qm_disagree_count = 0;
                    self.events.push(format!(
                        "t = {t:.3} s: MEKF re-initialised from the q-method: they disagreed by {:.3} deg > mekf_reinit_angle \
                         {:.3} deg on 3 star sets in a row",
                        disagreement.to_degrees(),
                        self.params.mekf_reinit_angle_rad.to_degrees()
                    ));
                    return;
                }
            } else {
                self.qm_disagree_count = 0;
            }
        }
        if self.mekf.initialised {
            for k in 0..n {
                self.mekf.update_vector(&s[k], &v[k], self.params.st_sigma_rad);
            }
        }
    }

    fn init_mekf(&mut self, q: Quat) {
        self.mekf.initialise(q, Vector3::zeros(), self.params.mekf_p0_att_rad, self.params.mekf_p0_rate_rad_s);
    }

    fn process_mag(&mut self, t: f64, meas: &Measurements) {
        let b = meas.mag_b_t;
        let ok = meas.mag_valid && finite3(&b) && b.norm() > MAG_MIN_T;
        self.warn(|w| &mut w.bad_mag, !ok, || {
            format!(
                "t = {t:.3} s: magnetometer sample refused (mag_valid = {}, |b| = {:e} T, allowed: finite and > {MAG_MIN_T:e} T); \
                 zero dipole until a good sample",
                meas.mag_valid,
                b.norm()
            )
        });
        if !ok {
            self.mag_ok = false;
            self.deriv.initialised = false;
            return;
        }
        let b_hat = b.normalize();
        let dt = t - self.mag_t_last_s;
        if self.mag_ok && self.deriv.initialised && dt > 0.0 && dt <= MAG_MAX_AGE_S {
            self.deriv.update(&b_hat, dt, self.params.bdot_tau_s);
        } else {
            self.deriv.reset(&b_hat);
        }
        self.mag_b_last_t = b;
        self.mag_t_last_s = t;
        self.mag_ok = true;
        if self.mekf.initialised && self.params.mekf_use_mag && self.r_n_valid {
            let b_n = self.field.b_n(&self.r_n_m, t);
            let sigma_dir = self.params.mag_sigma_t / b.norm();
            self.mekf.update_vector(&b_hat, &b_n.normalize(), sigma_dir);
        }
    }

    fn command(&mut self, t: f64) {
        let field = if self.mag_ok && t - self.mag_t_last_s <= MAG_MAX_AGE_S { Some(self.mag_b_last_t) } else { None };
        let lim = ActuatorLimits {
            mtq_max_am2: self.params.mtq_max_am2,
            rw_torque_max_nm: self.params.rw_torque_max_nm,
            rw_h_max_nms: self.params.rw_h_max_nms,
        };
        let mut tau_demand = Vector3::zeros();
        let (m, rw) = match self.modes.mode {
            Mode::Detumble => {
                // wheel assist and the rate form of the B-dot: only on a converged rate
                // estimate (measurements only)
                let converged =
                    self.mekf.initialised && self.mekf.rate_3sigma_rad_s() < self.params.mekf_converged_rate_rad_s;
                let m = match field {
                    Some(b) => {
                        let bhat_dot = if converged && self.params.bdot_rate_estimate {
                            // the rate weighted by the inertia, Jω/J_min: the torque then opposes
                            // the body's momentum ⟂ b (cross-product law), with the same gain
                            let w_h = self.params.inertia_b_kg_m2 * self.mekf.omega_bn_b / self.j_min_kg_m2;
                            bdot::bhat_rate_from_omega(&b, &w_h)
                        } else {
                            self.deriv.y
                        };
                        bdot::bdot_dipole(self.bdot_gain_nms, &b, &bhat_dot, lim.mtq_max_am2)
                    }
                    None => Vector3::zeros(),
                };
                if converged && self.assist_budget_nms.is_none() {
                    self.assist_budget_nms = Some(self.wheel_assist_budget());
                }
                let p = &self.params;
                // the budget fixed at convergence, or the one a long detumbling has grown to
                let late = self.late_assist_budget(t);
                if late > 0.0 && !self.late_assist_reported {
                    self.late_assist_reported = true;
                    let [t0, t1] = p.detumble_assist_t_s;
                    self.events.push(format!(
                        "t = {t:.3} s: DETUMBLE for {:.1} s > detumble_assist_t[1] = {t0:.1} s: the wheel assist's budget grows \
                         to detumble_wheel_h_max = {:.3} N m s at {t1:.1} s of detumbling (the system momentum gave {:.3} N m s)",
                        t - self.detumble_start_s,
                        p.detumble_wheel_h_max_nms,
                        self.assist_budget_nms.unwrap_or(0.0)
                    ));
                }
                let budget = self.assist_budget_nms.unwrap_or(0.0).max(late);
                let rw = if p.detumble_wheel_gain_nms > 0.0 && converged && budget > 0.0 {
                    bdot::wheel_assist_torque(
                        p.detumble_wheel_gain_nms,
                        self.mekf.omega_bn_b.z,
                        self.h_rw_nms,
                        lim.rw_torque_max_nm,
                        budget.min(lim.rw_h_max_nms),
                    )
                } else {
                    0.0
                };
                (m, rw)
            }
            Mode::Pointing if self.dump_active && self.mekf.initialised => {
                let p = &self.params;
                let a = pointing::dump_momentum_vector(
                    &self.momentum_to_dump().0,
                    self.mekf.omega_bn_b.z,
                    self.h_rw_nms,
                    p.unload_gain_1_s,
                    p.kd.z,
                    field.as_ref(),
                    &lim,
                );
                // the demand the actuators meet: the magnetic torque, and −k_z ω_z about Z
                tau_demand = Vector3::new(a.tau_mtq_b_nm.x, a.tau_mtq_b_nm.y, -p.kd.z * self.mekf.omega_bn_b.z);
                (a.m_cmd_b_am2, a.rw_torque_cmd_nm)
            }
            Mode::Pointing => {
                if self.mekf.initialised {
                    let p = &self.params;
                    let a_est = self.mekf.a_bn();
                    let theta = pointing::attitude_error(&a_est, &p.a_target_bn);
                    // slew with hysteresis: from above slew_angle until below SLEW_EXIT_FRACTION of it
                    let err = theta.norm();
                    let slewing =
                        if self.slewing { err > SLEW_EXIT_FRACTION * p.slew_angle_rad } else { err > p.slew_angle_rad };
                    if slewing != self.slewing {
                        self.events.push(if slewing {
                            format!("t = {t:.3} s: POINTING: slew starts, attitude error {:.3} deg > slew_angle {:.3} deg", err.to_degrees(), p.slew_angle_rad.to_degrees())
                        } else {
                            format!("t = {t:.3} s: POINTING: slew ends, attitude error {:.3} deg < slew_angle · {SLEW_EXIT_FRACTION} = {:.3} deg", err.to_degrees(), SLEW_EXIT_FRACTION * p.slew_angle_rad.to_degrees())
                        });
                        self.slewing = slewing;
                        if !slewing {
                            // near the target the wheel's momentum lies along ẑ_T: keep what it
                            // holds rather than unload it against the attitude (see `kept_nms`)
                            self.kept_nms = Some(self.momentum_to_keep());
                        }
                    }
                    // during the slew the weight of the unloading wish grows steeply with the
                    // wheel's excess momentum (x = Δh / pointing_unload_h): 2× at x = 1, 17× at 2,
                    // so that the along-b̂ torque the wheel makes cannot pile up momentum that
                    // would stiffen the body against the slew
                    let excess = self.wheel_excess_nms(self.momentum_to_dump().1);
                    let mu = if slewing {
                        let x = excess / p.pointing_unload_h_nms;
                        p.alloc_slew_weight * (1.0 + x.powi(4))
                    } else {
                        p.alloc_wheel_weight
                    };
                    let rate_limit = pointing::gyroscopic_rate_limit(
                        &p.pointing_rate_limit_rad_s,
                        self.h_rw_nms,
                        p.slew_gyro_torque_nm,
                    );
                    let mut tau = pointing::pd_torque_braking(
                        &theta,
                        &self.mekf.omega_bn_b,
                        &p.kp,
                        &p.kd,
                        &rate_limit,
                        &p.slew_accel_rad_s2,
                    );
                    if p.ff_gravity_gradient && self.r_n_valid {
                        tau -= pointing::gravity_gradient_torque(&a_est, &self.r_n_m, &p.inertia_b_kg_m2);
                    }
                    if p.ff_gyroscopic {
                        let w = &self.mekf.omega_bn_b;
                        tau += w.cross(&(p.inertia_b_kg_m2 * w + self.h_rw_nms * Vector3::z()));
                    }
                    tau_demand = tau;
                    // unloading of what the wheel need not keep (see `momentum_to_dump`)
                    let tau_u = p.unload_gain_1_s * excess;
                    let a = pointing::allocate(&tau, tau_u, mu, field.as_ref(), self.h_rw_nms, &lim);
                    (a.m_cmd_b_am2, a.rw_torque_cmd_nm)
                } else {
                    (Vector3::zeros(), 0.0)
                }
            }
        };
        self.m_cmd_b_am2 = m;
        self.rw_torque_cmd_nm = rw;
        self.outputs.tau_demand_b_nm = tau_demand;
        self.b_n_hold_t = match (field, self.mekf.initialised) {
            (Some(b), true) => self.mekf.a_bn().transpose() * b,
            _ => Vector3::zeros(),
        };
    }

    /// The wheel assist's momentum budget for this detumbling [N m s], fixed at the first
    /// converged rate estimate from the system momentum then, H = ‖Jω_est + h_rw ẑ‖:
    /// `detumble_wheel_h_max` · clamp((H − H₀)/(H₁ − H₀), 0, 1) with (H₀, H₁) =
    /// `detumble_assist_h`, i.e. nothing below H₀, the full budget from H₁. A small tip-off is detumbled by
    /// the B-dot alone soon enough, and whatever the wheel takes must be dumped again in
    /// POINTING, less efficiently than the B-dot removes it.
    fn wheel_assist_budget(&self) -> f64 {
        let p = &self.params;
        let h = (p.inertia_b_kg_m2 * self.mekf.omega_bn_b + self.h_rw_nms * Vector3::z()).norm();
        let b = p.detumble_wheel_h_max_nms;
        if !(b > 0.0 && h.is_finite()) {
            return 0.0;
        }
        b * ramp_fraction(h, p.detumble_assist_h_nms)
    }

    /// The wheel assist's budget from the duration τ of this detumbling [N m s]:
    /// `detumble_wheel_h_max` · clamp((τ − t₀)/(t₁ − t₀), 0, 1) with (t₀, t₁) = `detumble_assist_t`.
    /// A detumbling that lasts is slow because the field lies along the momentum left (the B-dot
    /// then removes it at a fraction of its authority, for thousands of seconds): the wheel takes
    /// that momentum, the body slows, POINTING starts (star tracker, slew) and its dump removes the
    /// momentum later, with the same magnetic authority, once the field has turned.
    fn late_assist_budget(&self, t: f64) -> f64 {
        let p = &self.params;
        p.detumble_wheel_h_max_nms * ramp_fraction(t - self.detumble_start_s, p.detumble_assist_t_s)
    }

    /// The momentum of body + wheel that POINTING has to dump (body axes) [N m s], and the
    /// wheel momentum it keeps [N m s]. ΔH = Jω_est + (h_rw − unload_h_target)ẑ; at the target,
    /// at rest, the wheel holds the component of ΔH along the target's Z axis ẑ_T, so only the
    /// rest must leave through the magnetorquers. The wheel keeps k = f·clamp(ΔH·ẑ_T,
    /// ±detumble_wheel_h_max) with f = clamp(5 ẑ_B·ẑ_T, 0, 1): only when the body's Z axis is in
    /// the target's hemisphere (a body at rest holds ΔH along its own Z, so the dump then turns
    /// it towards +ẑ_T, not −ẑ_T). Returns (ΔH − k ẑ_T, k (ẑ_T)_z).
    fn momentum_to_dump(&self) -> (Vector3<f64>, f64) {
        let dh = self.momentum_error_b();
        if !self.mekf.initialised {
            return (dh, 0.0);
        }
        let z_t = self.target_z_b();
        let keep = self.kept_nms.unwrap_or_else(|| self.momentum_to_keep());
        (dh - keep * z_t, keep * z_t.z)
    }

    /// The wheel's momentum beyond its target and what it keeps, h_rw − unload_h_target − kept_z,
    /// with `kept_z` the second value of `momentum_to_dump` [N m s].
    fn wheel_excess_nms(&self, kept_z: f64) -> f64 {
        self.h_rw_nms - self.params.unload_h_target_nms - kept_z
    }

    /// ΔH = Jω_est + (h_rw − unload_h_target)ẑ, body axes [N m s].
    fn momentum_error_b(&self) -> Vector3<f64> {
        let p = &self.params;
        let w = if self.mekf.initialised { self.mekf.omega_bn_b } else { Vector3::zeros() };
        p.inertia_b_kg_m2 * w + (self.h_rw_nms - p.unload_h_target_nms) * Vector3::z()
    }

    /// ẑ_T, the target's Z axis in body axes: A_BN A_TNᵀ e₃.
    fn target_z_b(&self) -> Vector3<f64> {
        self.mekf.a_bn() * self.params.a_target_bn.transpose().column(2)
    }

    /// k of `momentum_to_dump` from the present state (frozen at the handover in `kept_nms`).
    fn momentum_to_keep(&self) -> f64 {
        if !self.mekf.initialised {
            return 0.0;
        }
        let p = &self.params;
        let z_t = self.target_z_b();
        let f = (5.0 * z_t.z).clamp(0.0, 1.0);
        f * self.momentum_error_b().dot(&z_t).clamp(-p.detumble_wheel_h_max_nms, p.detumble_wheel_h_max_nms)
    }

    /// The dump ends below pointing_unload_h / (1 + |k|/0.5 N m s): the residual ⟂ ẑ_T tilts the
    /// wheel axis, held by k, by atan(residual/|k|), which the slew could only remove as slowly as
    /// the dump itself (0.3 N m s against k = 2 N m s: 8.5°; 0.06 N m s: 1.7°).
    fn dump_threshold_nms(&self) -> f64 {
        let k = self.kept_nms.unwrap_or(0.0);
        self.params.pointing_unload_h_nms / (1.0 + k.abs() / 0.5)
    }

    fn fill_outputs(&mut self) {
        let o = &mut self.outputs;
        o.m_cmd_b_am2 = self.m_cmd_b_am2;
        o.rw_torque_cmd_nm = self.rw_torque_cmd_nm;
        o.mode = self.modes.mode;
        o.mekf_initialised = self.mekf.initialised;
        if self.mekf.initialised {
            o.a_bn_est = self.mekf.a_bn();
            o.omega_bn_b_est_rad_s = self.mekf.omega_bn_b;
            for i in 0..6 {
                o.p_diag[i] = self.mekf.p[(i, i)];
            }
        } else {
            o.a_bn_est = Matrix3::identity();
            o.omega_bn_b_est_rad_s = Vector3::zeros();
            o.p_diag = [0.0; 6];
        }
        o.bdot_gain_nms = self.bdot_gain_nms;
        o.momentum_dump = self.dump_active && self.modes.mode == Mode::Pointing;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gnc_at(q: Quat, h_rw: f64) -> Gnc {
        let mut g = Gnc::new(GncParams::default()).unwrap();
        g.mekf.initialised = true;
        g.mekf.q_bn = q;
        g.mekf.omega_bn_b = Vector3::zeros();
        g.h_rw_nms = h_rw;
        g
    }

    /// Truth: what the wheel keeps is the value frozen at the handover, not the present ΔH·ẑ_T
    /// (frozen 0 → the whole ΔH is to dump even at the target); the dump ends below
    /// 0.3/(1 + |k|/0.5): 0.06 N m s for k = 2, 0.3 for k = 0. Exact.
    #[test]
    fn kept_momentum_is_frozen_and_sets_the_dump_threshold() {
        let mut g = gnc_at(Quat::identity(), 2.0);
        g.kept_nms = Some(0.0);
        let (dump, keep) = g.momentum_to_dump();
        assert_eq!((dump, keep), (Vector3::new(0.0, 0.0, 2.0), 0.0));
        assert_eq!(g.dump_threshold_nms(), 0.3);
        g.kept_nms = Some(2.0);
        assert!((g.dump_threshold_nms() - 0.06).abs() < 1e-15);
        assert!(g.momentum_to_dump().0.norm() < 1e-12);
    }

    /// Truth: the rate form of the B-dot by hand — with a converged MEKF (P = 0 here) the dipole
    /// is `bdot_dipole(k, b, b̂ × Jω/J_min)` exactly, its torque opposes the body's momentum
    /// ((m × b)·Jω < 0), and with `bdot_rate_estimate` = false it is the filtered derivative's
    /// (zero after a reset on a still field).
    #[test]
    fn rate_form_bdot_opposes_the_body_momentum() {
        let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
        for rate_form in [true, false] {
            let mut g = gnc_at(Quat::identity(), 0.0);
            g.params.bdot_rate_estimate = rate_form;
            g.params.detumble_wheel_gain_nms = 0.0;
            g.mekf.omega_bn_b = Vector3::new(0.004, -0.003, 0.002);
            g.mekf.p = nalgebra::Matrix6::zeros(); // converged
            (g.mag_ok, g.mag_b_last_t, g.mag_t_last_s) = (true, b, 100.0);
            g.deriv.reset(&b.normalize());
            g.command(100.0);
            let jw = g.params.inertia_b_kg_m2 * g.mekf.omega_bn_b;
            if rate_form {
                let want = bdot::bdot_dipole(g.bdot_gain_nms, &b, &b.normalize().cross(&(jw / 62.45)), 30.0);
                assert_eq!(g.m_cmd_b_am2, want);
                assert!(g.m_cmd_b_am2.cross(&b).dot(&jw) < 0.0);
            } else {
                assert_eq!(g.m_cmd_b_am2, Vector3::zeros());
            }
        }
    }

    /// Truth: the slew's hysteresis [slew_angle/2, slew_angle] = [5°, 10°] by hand, and what the
    /// wheel keeps re-decided when the slew ends: 6° about X (above 5°) stays in the slew with
    /// the handover's k = 0; 4° leaves it and keeps the wheel's 1 N m s, which lies along ẑ_T
    /// within cos 4°: k = ΔH·ẑ_T = 1·cos 4° (f = 1), exact to 1e-12.
    #[test]
    fn slew_ends_below_half_the_slew_angle_and_keeps_the_wheel_momentum() {
        let rot_x = |deg: f64| {
            let half = (deg.to_radians()) / 2.0;
            Quat(nalgebra::Vector4::new(half.sin(), 0.0, 0.0, half.cos()))
        };
        for (deg, still_slewing) in [(6.0, true), (4.0, false)] {
            let mut g = gnc_at(rot_x(deg), 1.0);
            g.modes.mode = Mode::Pointing;
            g.slewing = true;
            g.kept_nms = Some(0.0);
            g.command(100.0);
            assert_eq!(g.slewing, still_slewing, "{deg} deg");
            let want = if still_slewing { 0.0 } else { deg.to_radians().cos() };
            assert!((g.kept_nms.unwrap() - want).abs() < 1e-12, "{deg} deg: {:?}", g.kept_nms);
        }
    }

    /// Truth: the budget rule b·clamp((H − H₀)/(H₁ − H₀), 0, 1) with b = 2.5, (H₀, H₁) = (5, 7.5)
    /// N m s, by hand: H = 4 N m s (below H₀) → 0; H = 6.25 → 1.25 (half); H = 9.6 (the nominal
    /// tip-off) → 2.5. Exact.
    #[test]
    fn wheel_assist_budget_grows_with_the_momentum() {
        let mut g = gnc_at(Quat::identity(), 0.0);
        g.params.detumble_wheel_h_max_nms = 2.5; // the rule, whatever the defaults
        g.params.detumble_assist_h_nms = [5.0, 7.5];
        let jz = g.params.inertia_b_kg_m2[(2, 2)];
        for (h, want) in [(4.0, 0.0), (6.25, 1.25), (9.6, 2.5)] {
            g.mekf.omega_bn_b = Vector3::new(0.0, 0.0, h / jz);
            let got = g.wheel_assist_budget();
            assert!((got - want).abs() < 1e-12, "H = {h}: {got}");
        }
    }

    /// Truth: at rest at the target (A_BN = A_target = I) the wheel's momentum is along ẑ_T, so
    /// it is kept (up to detumble_wheel_h_max = 2.5 N m s) and nothing is to dump; with the body
    /// upside down (ẑ_B·ẑ_T = −1) nothing is kept. Always dump + keep·ẑ_T = ΔH (1e-12).
    #[test]
    fn momentum_to_dump_keeps_what_the_wheel_holds_at_the_target() {
        let g = gnc_at(Quat::identity(), 2.0);
        let (dump, keep) = g.momentum_to_dump();
        assert!(dump.norm() < 1e-12 && (keep - 2.0).abs() < 1e-12, "{dump:?} {keep}");
        let mut g = gnc_at(Quat::identity(), -3.0);
        g.params.detumble_wheel_h_max_nms = 2.5; // the clamp, whatever the default
        let (dump, keep) = g.momentum_to_dump();
        assert!((dump - Vector3::new(0.0, 0.0, -0.5)).norm() < 1e-12 && (keep + 2.5).abs() < 1e-12);
        // 180° about X: ẑ_B = −ẑ_T
        let g = gnc_at(Quat(nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0)), 2.0);
        let (dump, keep) = g.momentum_to_dump();
        assert!((dump - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-12 && keep == 0.0);
        // 60° about X, body rate: part kept along ẑ_T, the sum is ΔH
        let half = 30f64.to_radians();
        let mut g = gnc_at(Quat(nalgebra::Vector4::new(half.sin(), 0.0, 0.0, half.cos())), 1.0);
        g.mekf.omega_bn_b = Vector3::new(1e-3, -2e-3, 5e-4);
        let (dump, keep) = g.momentum_to_dump();
        let dh = g.params.inertia_b_kg_m2 * g.mekf.omega_bn_b + Vector3::new(0.0, 0.0, 1.0);
        let z_t = g.mekf.a_bn() * Vector3::z();
        assert!(keep.abs() > 0.1);
        assert!((dump + keep / z_t.z * z_t - dh).norm() < 1e-12);
        assert!(dump.dot(&z_t).abs() < 1e-12);
    }
}
