//! ADCS flight software of the `adcs_gnc` unit: q-method, gyro-less MEKF, B-dot detumbling,
//! PD inertial pointing with wheel/magnetorquer allocation and magnetic unloading, and the
//! mode manager. Nothing here knows about FMI; the unit's model (`model/`: its variable table) maps variables to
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
mod command;
pub mod field;
pub mod linear;
pub mod mekf;
pub mod modes;
mod momentum;
pub mod params;
pub mod pointing;
pub mod qmethod;

pub use field::{GncField, OnboardField, OnboardModel};
pub use linear::{loop_analysis, LoopAnalysis};
pub use modes::Mode;
pub use params::{GncParams, ParamError};

use adcs_core::attitude::principal_angle;
use adcs_core::quaternion::Quat;
use bdot::DerivativeFilter;
use mekf::{DynamicsInput, Mekf};
use modes::{ModeInputs, ModeManager, ModeThresholds};
use momentum::{Estimate, MomentumManager};
use nalgebra::{Matrix3, Vector3};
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
/// A field stronger than this is refused [T]: a thousand times the strongest LEO field (the
/// Earth's surface field is below 7e-5 T).
pub const MAG_MAX_T: f64 = 1e-3;
/// A tachometer reading |h_rw| above this multiple of `rw_h_max` is refused (the wheel cannot
/// hold more than its limit; the margin is for a plant wheel a little larger than the one
/// known onboard and for tachometer error).
pub const H_RW_MAX_FACTOR: f64 = 2.0;
/// Every star of this many star sets in a row rejected by the innovation gate: the filter,
/// not the stars, is wrong, and it is re-initialised from the q-method (as for
/// `mekf_reinit_angle`).
pub const GATE_REINIT_SETS: u32 = 3;
/// After a failed health check the MEKF restarts from the latest q-method solution if it is
/// at most this old [s] (2.5 star periods); otherwise it waits for the next one.
pub const QM_MAX_AGE_S: f64 = 0.5;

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
    star_gated: bool,
    mag_gated: bool,
    bad_command: bool,
}

/// The GNC: state of every module, serialisable as a whole (FMI get/set/serialise state).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Gnc {
    params: GncParams,
    inertia_inv: Matrix3<f64>,
    /// The onboard field model (dipole or IGRF on the seed's or the IERS Earth).
    field: OnboardField,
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
    /// Star sets in a row whose every star the innovation gate rejected.
    gated_sets: u32,
    /// Time and attitude of the latest q-method solution (a restart point for the MEKF).
    qm_last: Option<(f64, Quat)>,
    /// In `initialize`: an absent measurement (no stars yet, `mag_valid` false) is an event,
    /// not a warning.
    #[serde(skip)]
    starting: bool,
    /// The dump, the slew, the wheel assist's budgets and what the wheel keeps.
    momentum: MomentumManager,
    outputs: GncOutputs,
    events: Vec<String>,
    /// Input problems since the last `take_warnings` (each logged once per occurrence).
    warning_events: Vec<String>,
    warnings: Warnings,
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
        let field = params.onboard_field()?;
        // the sizing formula takes a dipole: the onboard one, or IGRF's own degree 1
        let sizing_dipole = field.sizing_dipole().ok_or_else(|| ParamError {
            variable: "field_g10".into(),
            message: "all coefficients zero; allowed: a non-zero dipole".into(),
        })?;
        let j_min = params.inertia_b_kg_m2.symmetric_eigenvalues().min();
        let bdot_gain_nms = if params.bdot_gain_nms > 0.0 {
            params.bdot_gain_nms
        } else {
            bdot::bdot_gain_sizing(params.orbit_a_m, params.orbit_i_rad, &sizing_dipole, j_min)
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
            gated_sets: 0,
            qm_last: None,
            starting: false,
            momentum: MomentumManager::default(),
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
    /// counted from here; the onboard field model's Earth turns with t since epoch (with IGRF past
    /// 2030 a warning says the date is extrapolated).
    pub fn initialize(&mut self, t_start_s: f64, meas: &Measurements) -> &GncOutputs {
        self.t_s = t_start_s;
        self.momentum.detumble_start_s = t_start_s;
        if let Some(w) = self.params.igrf_date_warning(t_start_s) {
            self.warning_events.push(w);
        }
        let mut m = *meas;
        m.mag_new = true;
        m.st_new = true;
        self.starting = true;
        self.process(t_start_s, 0.0, &m);
        self.starting = false;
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
            self.check_mekf(t_from_s + h_s, "after the propagation");
        }
        let t = t_from_s + h_s;
        self.t_s = t;
        self.process(t, h_s, meas);
        &self.outputs
    }

    /// Refuses a restored GNC (an FMU state) that these `params` could not have become by time
    /// `t_s` (issue 15: a state altered with its checksum redone must not be run): other
    /// parameters or derived values (inverse inertia, onboard field, B-dot gain, J_min) than
    /// `params` give bit for bit, a time other than `t_s` (beyond 1e-9 relative), an initialised
    /// MEKF that fails its health check (finite, SPD covariance, rate within bounds), or held
    /// commands that are not finite.
    pub fn check_restored(&self, params: &GncParams, t_s: f64) -> Result<(), String> {
        let fresh = Gnc::new(params.clone()).map_err(|e| e.to_string())?;
        let same = self.params == fresh.params
            && self.inertia_inv == fresh.inertia_inv
            && self.field == fresh.field
            && self.bdot_gain_nms.to_bits() == fresh.bdot_gain_nms.to_bits()
            && self.j_min_kg_m2.to_bits() == fresh.j_min_kg_m2.to_bits();
        if !same {
            return Err("the GNC's parameters or derived values differ from those of its parameters".into());
        }
        let near = (self.t_s - t_s).abs() <= 1e-9 * t_s.abs().max(1.0);
        if !near {
            return Err(format!("the GNC is at t = {} s, the state at {t_s} s", self.t_s));
        }
        if self.mekf.initialised {
            self.mekf.health().map_err(|why| format!("the GNC's MEKF: {why}"))?;
        }
        let held = [self.m_cmd_b_am2, self.b_n_hold_t, self.r_n_m, self.mag_b_last_t];
        if !(held.iter().all(finite3) && self.rw_torque_cmd_nm.is_finite() && self.h_rw_nms.is_finite()) {
            return Err("the GNC's held command or measurements are not finite".into());
        }
        Ok(())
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
        self.report(flag, bad, false, msg);
    }

    /// Logs `msg` once when `bad` begins (a warning, or an event if `as_event`: what is normal,
    /// such as no star yet at the start); `flag` remembers the occurrence until `bad` ends.
    fn report(
        &mut self,
        flag: fn(&mut Warnings) -> &mut bool,
        bad: bool,
        as_event: bool,
        msg: impl FnOnce() -> String,
    ) {
        let f = flag(&mut self.warnings);
        if bad && !*f {
            *f = true;
            let m = msg();
            if as_event {
                self.events.push(m);
            } else {
                self.warning_events.push(m);
            }
        } else if !bad {
            *f = false;
        }
    }

    /// The MEKF's health check ([`Mekf::health`]) at time t: a filter that fails it restarts
    /// from the latest q-method solution if it is at most `QM_MAX_AGE_S` old, otherwise it
    /// stops (`mekf_initialised` false, outputs identity / zero) until the next solution.
    /// Either way an event says why. Read-only when the filter is healthy.
    fn check_mekf(&mut self, t: f64, when: &str) -> bool {
        if !self.mekf.initialised {
            return true;
        }
        let Err(why) = self.mekf.health() else {
            return true;
        };
        match self.qm_last {
            Some((t_qm, q)) if t - t_qm <= QM_MAX_AGE_S => {
                self.init_mekf(q);
                self.events.push(format!(
                    "t = {t:.3} s: MEKF re-initialised from the q-method of t = {t_qm:.3} s: {why} {when}"
                ));
            }
            _ => {
                self.mekf.initialised = false;
                self.events.push(format!(
                    "t = {t:.3} s: MEKF stopped: {why} {when}; it restarts from the next q-method solution"
                ));
            }
        }
        self.qm_disagree_count = 0;
        self.gated_sets = 0;
        false
    }

    /// Takes the measurements at time t (h after the previous ones), runs the mode logic and
    /// computes the command for the next interval.
    fn process(&mut self, t: f64, h: f64, meas: &Measurements) {
        self.take_wheel_and_position(t, meas);
        if meas.st_new {
            self.process_stars(t, meas);
        }
        if meas.mag_new {
            self.process_mag(t, meas);
        }
        self.update_mode(t, h);
        self.command(t);
        self.guard_command(t);
        self.fill_outputs();
    }

    /// The last line of defence: a command that is not finite (no input the checks let through
    /// should make one) is replaced by the safe command (zero dipole, zero wheel torque), with a
    /// warning, so that neither the outputs nor the MEKF's torque model see it.
    fn guard_command(&mut self, t: f64) {
        let ok = finite3(&self.m_cmd_b_am2)
            && self.rw_torque_cmd_nm.is_finite()
            && finite3(&self.outputs.tau_demand_b_nm)
            && finite3(&self.b_n_hold_t);
        self.warn(
            |w| &mut w.bad_command,
            !ok,
            || format!("t = {t:.3} s: the command is not finite; zero dipole and wheel torque instead"),
        );
        if !ok {
            self.m_cmd_b_am2 = Vector3::zeros();
            self.rw_torque_cmd_nm = 0.0;
            self.outputs.tau_demand_b_nm = Vector3::zeros();
            self.b_n_hold_t = Vector3::zeros();
        }
    }

    /// The wheel tachometer (a reading that is not finite or beyond `H_RW_MAX_FACTOR`
    /// `rw_h_max` is refused: the last good value is kept) and the known position.
    fn take_wheel_and_position(&mut self, t: f64, meas: &Measurements) {
        let h_limit = H_RW_MAX_FACTOR * self.params.rw_h_max_nms;
        let h_ok = meas.h_rw_nms.abs() <= h_limit;
        if h_ok {
            self.h_rw_nms = meas.h_rw_nms;
        }
        let h_kept = self.h_rw_nms;
        self.warn(
            |w| &mut w.bad_h_rw,
            !h_ok,
            || {
                format!(
                    "t = {t:.3} s: h_rw = {:e} N m s refused (allowed: finite, |h_rw| <= {H_RW_MAX_FACTOR} rw_h_max = {h_limit:e} N m s); \
                     last good value {:e} N m s kept",
                    meas.h_rw_nms, h_kept
                )
            },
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
    }

    /// The mode logic at time t, and what a switch and the time in POINTING mean for the
    /// momentum management (the dump decided at the handover, its end).
    fn update_mode(&mut self, t: f64, h: f64) {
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
        let switched = self.modes.update(t, h, &mi, &th);
        let e = Estimate::new(&self.params, &self.mekf, self.h_rw_nms);
        if let Some(reason) = switched {
            self.events.push(reason);
            self.momentum.mode_switched(t, self.modes.mode, &e, &mut self.events);
        }
        if self.modes.mode == Mode::Pointing {
            self.momentum.update_dump(t, &e, &mut self.events, &mut self.warning_events);
        }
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
        // no star (or one) given is normal at the start: an event then, a warning later or when
        // the vectors given were bad
        let as_event = self.starting && bad == 0;
        self.report(
            |w| &mut w.few_stars,
            n < 2,
            as_event,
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
            self.qm_last = Some((t, sol.q_bn));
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
            self.update_stars(t, &s[..n], &v[..n], sol.map(|sol| sol.q_bn));
        }
    }

    /// The MEKF updates of the star set `s`, `v` (body, catalogue) at time t, each behind the
    /// innovation gate and followed by the health check; every star of `GATE_REINIT_SETS` sets
    /// in a row with a q-method solution `qm` rejected re-initialises the filter from it. A set
    /// of which the gate took at least two stars and rejected some has an outlier: it does not
    /// count towards the `mekf_reinit_angle` rule (the q-method has no outlier rejection).
    fn update_stars(&mut self, t: f64, s: &[Vector3<f64>], v: &[Vector3<f64>], qm: Option<Quat>) {
        let (mut rejected, mut worst) = (0, 0.0f64);
        for (sk, vk) in s.iter().zip(v) {
            if let mekf::VectorUpdate::Rejected(nis) =
                self.mekf.update_vector_gated(sk, vk, self.params.st_sigma_rad, mekf::NIS_GATE)
            {
                rejected += 1;
                worst = worst.max(nis);
            }
            if !self.check_mekf(t, "after a star update") {
                return;
            }
        }
        self.warn(
            |w| &mut w.star_gated,
            rejected > 0,
            || {
                format!(
                    "t = {t:.3} s: {rejected} of {} star(s) rejected by the MEKF's innovation gate (NIS {worst:.3e} > {:e}); \
                     not used",
                    s.len(),
                    mekf::NIS_GATE
                )
            },
        );
        if rejected > 0 && s.len() - rejected >= 2 {
            self.qm_disagree_count = 0;
        }
        let Some(q) = qm.filter(|_| rejected == s.len()) else {
            self.gated_sets = 0;
            return;
        };
        self.gated_sets += 1;
        if self.gated_sets >= GATE_REINIT_SETS {
            self.init_mekf(q);
            self.gated_sets = 0;
            self.qm_disagree_count = 0;
            self.events.push(format!(
                "t = {t:.3} s: MEKF re-initialised from the q-method: every star of {GATE_REINIT_SETS} sets in a row \
                 rejected by the innovation gate"
            ));
        }
    }

    fn init_mekf(&mut self, q: Quat) {
        self.mekf.initialise(q, Vector3::zeros(), self.params.mekf_p0_att_rad, self.params.mekf_p0_rate_rad_s);
    }

    fn process_mag(&mut self, t: f64, meas: &Measurements) {
        let b = meas.mag_b_t;
        let ok = meas.mag_valid && finite3(&b) && b.norm() > MAG_MIN_T && b.norm() < MAG_MAX_T;
        // no sample yet (the flag) is normal at the start: an event then
        let as_event = self.starting && !meas.mag_valid;
        self.report(
            |w| &mut w.bad_mag,
            !ok,
            as_event,
            || {
                // say the real reason: the sensor's flag, or the value (issue #15)
                let why = if !meas.mag_valid {
                    "the sensor flags it invalid (mag_valid = false)".to_string()
                } else {
                    format!("|b| = {:e} T, allowed: finite, > {MAG_MIN_T:e} T and < {MAG_MAX_T:e} T", b.norm())
                };
                format!("t = {t:.3} s: magnetometer sample refused: {why}; zero dipole until a good sample")
            },
        );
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
            let u = self.mekf.update_vector_gated(&b_hat, &b_n.normalize(), sigma_dir, mekf::NIS_GATE);
            let nis = if let mekf::VectorUpdate::Rejected(nis) = u { Some(nis) } else { None };
            self.warn(
                |w| &mut w.mag_gated,
                nis.is_some(),
                || {
                    format!(
                        "t = {t:.3} s: magnetometer sample rejected by the MEKF's innovation gate (NIS {:.3e} > {:e}); \
                         not used by the MEKF",
                        nis.unwrap_or(f64::NAN),
                        mekf::NIS_GATE
                    )
                },
            );
            self.check_mekf(t, "after a magnetometer update");
        }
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
        o.momentum_dump = self.momentum.dump_active && self.modes.mode == Mode::Pointing;
    }
}
