//! GNC parameters: mission defaults (MISSION.md, "Scenario") and their validation.
//!
//! Each field names the ICD variable it is set from (`ParamError::variable` uses that name).

use crate::field::{GncField, OnboardField, OnboardModel};
use adcs_core::attitude::is_rotation;
use adcs_core::constants::{IGRF13_G10_NT, IGRF13_G11_NT, IGRF13_H11_NT, R_EARTH_M};
use adcs_core::earth::{EarthModel, EarthOrientation};
use adcs_core::field::DipoleField;
use adcs_core::igrf::{Igrf, MAX_DEGREE as IGRF_MAX_DEGREE, VALID_UNTIL_YEAR as IGRF_VALID_UNTIL_YEAR};
use adcs_core::time::{Epoch, DEFAULT_EPOCH_JD_UTC};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use std::fmt;

/// One arcsecond [rad].
pub const ARCSEC: f64 = std::f64::consts::PI / (180.0 * 3600.0);

// Plausibility bounds (issue 15), the same as the `min`/`max` of the variable table
// (adcs_gnc_model): far beyond any spacecraft or tuning, far below what overflows.
/// Largest |element| of `J` [kg m²]: 100 × the ISS; the eigenvalue check stays finite
/// (J ≥ 1e15 gave NaN estimates).
pub const MAX_INERTIA_KG_M2: f64 = 1e10;
/// Largest |field_g10|, |field_g11|, |field_h11| [nT].
pub const MAX_FIELD_COEFFICIENT_NT: f64 = 1e6;
/// Largest `mekf_q_att` [rad²/s] and `mekf_q_rate` [rad²/s³] (1e14 and 1e13 × the defaults;
/// `mekf_q_rate` ≥ 1e15 gave NaN estimates).
pub const MAX_MEKF_Q: f64 = 1.0;
/// Largest `mekf_p0_att` [rad]: an attitude error is at most π.
pub const MAX_MEKF_P0_ATT_RAD: f64 = std::f64::consts::PI;
/// Largest `mekf_p0_rate` [rad/s] (5 × the plant's largest initial rate per axis; ≥ 1e30 gave NaN).
pub const MAX_MEKF_P0_RATE_RAD_S: f64 = 100.0;

/// Everything the GNC is told before it runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GncParams {
    /// `J` — inertia, body axes [kg m²]; symmetric positive definite.
    pub inertia_b_kg_m2: Matrix3<f64>,
    /// `A_BN_target` — target attitude (inertial pointing), a proper rotation.
    pub a_target_bn: Matrix3<f64>,
    /// `bdot_gain` — k of m = −(k/‖b‖) d(b̂)/dt [N m s]; 0 selects the sizing formula.
    pub bdot_gain_nms: f64,
    /// `bdot_tau` — time constant τ of the filtered derivative s/(τs + 1) [s].
    pub bdot_tau_s: f64,
    /// `bdot_rate_estimate` — once the MEKF's rate estimate has converged, the B-dot takes
    /// d(b̂)/dt = b̂ × (J ω_est)/J_min, the change of b̂ the body's rate makes with the rate
    /// weighted by the inertia (so the torque opposes the body's momentum ⟂ b), instead of the
    /// filtered derivative of the measured b̂ (which also holds the field's own turn along the
    /// orbit, ≈ 2n, as much as the rate left at the handover); false = the filtered derivative
    /// throughout (the plain M&C B-dot).
    pub bdot_rate_estimate: bool,
    /// `detumble_wheel_gain` — k_w of the wheel-assisted detumbling in DETUMBLE: the wheel
    /// damps the estimated body rate about +Z_B, ḣ = k_w ω_z,est (the body feels −k_w ω_z)
    /// [N m s/rad]; 0 = off (plain B-dot, wheel idle).
    pub detumble_wheel_gain_nms: f64,
    /// `detumble_wheel_h_max` — momentum budget of the wheel in DETUMBLE: the assist never
    /// drives |h_rw| beyond it (the pointing mode unloads it afterwards) [N m s].
    pub detumble_wheel_h_max_nms: f64,
    /// `detumble_assist_h[1..2]` — (H₀, H₁): the wheel assist's budget grows with the system
    /// momentum H at the first converged rate estimate, `detumble_wheel_h_max` ·
    /// clamp((H − H₀)/(H₁ − H₀), 0, 1): none below H₀, all from H₁ [N m s].
    pub detumble_assist_h_nms: [f64; 2],
    /// `detumble_assist_t[1..2]` — (t₀, t₁): a detumbling still going on t₀ after it began gets
    /// a budget growing with its duration τ, `detumble_wheel_h_max` · clamp((τ − t₀)/(t₁ − t₀), 0, 1),
    /// where that exceeds the momentum rule above: the slow end of a long detumbling (the field
    /// along the momentum left) is parked in the wheel, so that POINTING starts [s].
    pub detumble_assist_t_s: [f64; 2],
    /// `kp[1..3]` — proportional gains [N m/rad].
    pub kp: Vector3<f64>,
    /// `kd[1..3]` — derivative gains [N m s/rad].
    pub kd: Vector3<f64>,
    /// `pointing_rate_limit[1..3]` — slew-rate limit of the PD: the rate command
    /// −(kp/kd)∘θ is clipped to ± this (only when the error is large) [rad/s].
    pub pointing_rate_limit_rad_s: Vector3<f64>,
    /// `slew_accel[1..3]` — the deceleration the PD's rate command plans with: |ω_c,i| ≤
    /// √(2 aᵢ |θᵢ|), so that the slew can stop at the target (magnetorquers about X/Y, the
    /// wheel about Z) [rad/s²].
    pub slew_accel_rad_s2: Vector3<f64>,
    /// `ff_gravity_gradient` — feed forward the modelled gravity-gradient torque in POINTING.
    pub ff_gravity_gradient: bool,
    /// `handover_rate` — DETUMBLE → POINTING threshold on ‖ω_est‖ [rad/s].
    pub handover_rate_rad_s: f64,
    /// `handover_dwell` — time ‖ω_est‖ must stay below `handover_rate` [s].
    pub handover_dwell_s: f64,
    /// `pointing_exit_rate` — POINTING → DETUMBLE fallback when ‖ω_est‖ exceeds it [rad/s].
    pub pointing_exit_rate_rad_s: f64,
    /// `mtq_max` — per-axis dipole limit [A m²].
    pub mtq_max_am2: f64,
    /// `rw_torque_max` — wheel torque limit [N m].
    pub rw_torque_max_nm: f64,
    /// `rw_h_max` — wheel momentum limit [N m s].
    pub rw_h_max_nms: f64,
    /// `unload_gain` — magnetic unloading gain k_u: τ_demand,z += −k_u (h_rw − h_target) [1/s].
    pub unload_gain_1_s: f64,
    /// `pointing_unload_h` — on entering POINTING with the wheel momentum |h_rw − unload_h_target|
    /// above this, the body is only kept slow and the momentum of body + wheel is dumped first
    /// (cross-product law, `pointing::dump_momentum`); the PD slew starts once
    /// ‖Jω_est + (h_rw − unload_h_target)ẑ‖ is below it [N m s]. A value ≥ `rw_h_max` disables
    /// the phase.
    pub pointing_unload_h_nms: f64,

    /// `alloc_wheel_weight` — μ of the allocation: weight of the unloading wish against exact
    /// body torque (see `pointing::allocate`); a large value gives the plain scheme [1].
    pub alloc_wheel_weight: f64,
    /// `slew_angle` — POINTING slews (allocation weight `alloc_slew_weight`) while the attitude
    /// error exceeds this; it enters the slew above it and leaves below half of it
    /// (`SLEW_EXIT_FRACTION`) [rad].
    pub slew_angle_rad: f64,
    /// `alloc_slew_weight` — μ of the allocation during the slew: larger than
    /// `alloc_wheel_weight`, so that the wheel does not gather momentum while the body turns,
    /// and not so large that the torque along b̂ is lost altogether [1].
    pub alloc_slew_weight: f64,
    /// `slew_gyro_torque` — the gyroscopic torque the slew may ask of the magnetorquers: turning
    /// the wheel's momentum h ẑ at ω⟂ needs |ω⟂ × h ẑ| = |h| ω⟂ from outside, so the X/Y rate
    /// command stays below this / |h_rw| (0: no such limit) [N m].
    pub slew_gyro_torque_nm: f64,
    /// `ff_gyroscopic` — add ω × (Jω + h ẑ) to the POINTING torque demand.
    pub ff_gyroscopic: bool,
    /// `unload_h_target` — wheel momentum the unloading drives to [N m s].
    pub unload_h_target_nms: f64,
    /// `orbit_a` — semi-major axis used by the B-dot sizing formula [m].
    pub orbit_a_m: f64,
    /// `orbit_i` — inclination used by the B-dot sizing formula [rad].
    pub orbit_i_rad: f64,
    /// `field_model` — onboard field: aligned (0) or tilted (1) dipole, or IGRF-14 (2) to
    /// `field_degree` at the epoch's date (same codes and meaning as the plant's).
    pub field_model: GncField,
    /// `epoch_jd` — onboard copy of the Julian date (UTC) of t = 0 (1900-01-01 to 2100-01-01;
    /// the plant's seed world by default).
    pub epoch_jd_utc: f64,
    /// `earth_orientation` — onboard Earth: the seed's (uniform rotation about Z_N) or the IERS
    /// Earth (without UT1 − UTC and polar motion: below 1e-5 rad).
    pub earth_orientation: EarthModel,
    /// `field_degree` — degree of the onboard IGRF, 1…13 (`field_model` 2).
    pub field_degree: usize,
    /// `field_g10`, `field_g11`, `field_h11` — onboard dipole coefficients [nT] (`field_model`
    /// 0 and 1).
    pub field_g10_nt: f64,
    pub field_g11_nt: f64,
    pub field_h11_nt: f64,
    /// `st_sigma` — per-star 1σ noise assumed by the q-method and the MEKF [rad].
    pub st_sigma_rad: f64,
    /// `mag_sigma` — 1σ magnetometer error per axis, all sources (noise, bias,
    /// misalignment, model error) [T]; the MEKF uses σ_dir = mag_sigma/‖b‖ on b̂.
    pub mag_sigma_t: f64,
    /// `mekf_use_mag` — whether the MEKF takes magnetometer updates.
    pub mekf_use_mag: bool,
    /// `mekf_q_att` — attitude random-walk spectral density [rad²/s].
    pub mekf_q_att_rad2_s: f64,
    /// `mekf_q_rate` — unmodelled angular acceleration spectral density [rad²/s³].
    pub mekf_q_rate_rad2_s3: f64,
    /// `mekf_p0_att` — initial 1σ attitude error per axis [rad].
    pub mekf_p0_att_rad: f64,
    /// `mekf_p0_rate` — initial 1σ rate error per axis [rad/s] (the filter starts at ω = 0).
    pub mekf_p0_rate_rad_s: f64,
    /// `mekf_gravity_gradient` — include the gravity-gradient torque in the MEKF model.
    pub mekf_gravity_gradient: bool,
    /// `mekf_inertia_sigma` — relative 1σ of the inertia the MEKF knows: adds
    /// (σ‖ω‖²)²·0.2 s to `mekf_q_rate` (the acceleration error of a wrong J grows with ‖ω‖²;
    /// without it the filter diverges at tumbling rates when J is 10 % off) [1].
    pub mekf_inertia_sigma: f64,
    /// `mekf_converged_att` — handover needs 3√(tr P_αα) below this [rad].
    pub mekf_converged_att_rad: f64,
    /// `mekf_converged_rate` — handover needs 3√(tr P_ωω) below this [rad/s].
    pub mekf_converged_rate_rad_s: f64,
    /// `mekf_reinit_angle` — re-initialise the MEKF from the q-method when they disagree by
    /// more than this on 3 star sets in a row [rad].
    pub mekf_reinit_angle_rad: f64,
}

impl Default for GncParams {
    fn default() -> Self {
        GncParams {
            inertia_b_kg_m2: Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45)),
            a_target_bn: Matrix3::identity(),
            bdot_gain_nms: 0.0,
            bdot_tau_s: 0.5,
            bdot_rate_estimate: true,
            detumble_wheel_gain_nms: 5.0,
            detumble_wheel_h_max_nms: 4.0,
            detumble_assist_h_nms: [8.0, 12.0],
            detumble_assist_t_s: [9000.0, 10000.0],
            kp: Vector3::new(0.04, 0.04, 0.16),
            kd: Vector3::new(3.3, 3.3, 6.0),
            pointing_rate_limit_rad_s: Vector3::new(2e-3, 2e-3, 5e-3),
            slew_accel_rad_s2: Vector3::new(3e-6, 3e-6, 1e-4),
            ff_gravity_gradient: true,
            handover_rate_rad_s: 5e-3,
            handover_dwell_s: 30.0,
            pointing_exit_rate_rad_s: 0.05,
            mtq_max_am2: 30.0,
            rw_torque_max_nm: 26.5e-3,
            rw_h_max_nms: 18.0,
            unload_gain_1_s: 2e-3,
            unload_h_target_nms: 0.0,
            alloc_wheel_weight: 1e-4,
            slew_angle_rad: 10f64.to_radians(),
            alloc_slew_weight: 1e-3,
            slew_gyro_torque_nm: 3e-4,
            pointing_unload_h_nms: 0.3,
            ff_gyroscopic: true,
            orbit_a_m: 6878e3,
            orbit_i_rad: 40f64.to_radians(),
            field_model: GncField::Igrf,
            epoch_jd_utc: DEFAULT_EPOCH_JD_UTC,
            earth_orientation: EarthModel::Iers,
            field_degree: IGRF_MAX_DEGREE,
            field_g10_nt: IGRF13_G10_NT,
            field_g11_nt: IGRF13_G11_NT,
            field_h11_nt: IGRF13_H11_NT,
            st_sigma_rad: 10.0 * ARCSEC,
            mag_sigma_t: 1000e-9,
            mekf_use_mag: true,
            mekf_q_att_rad2_s: 1e-14,
            mekf_q_rate_rad2_s3: 1e-13,
            mekf_p0_att_rad: 1e-2,
            mekf_p0_rate_rad_s: 0.2,
            mekf_gravity_gradient: true,
            mekf_inertia_sigma: 0.05,
            mekf_converged_att_rad: 1e-3,
            mekf_converged_rate_rad_s: 1e-3,
            mekf_reinit_angle_rad: 0.05,
        }
    }
}

/// A parameter the GNC refuses: the ICD variable, the value seen and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    pub variable: String,
    pub message: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}`: {}", self.variable, self.message)
    }
}

impl std::error::Error for ParamError {}

fn err(variable: &str, message: String) -> ParamError {
    ParamError { variable: variable.to_string(), message }
}

fn positive(variable: &str, x: f64, unit: &str) -> Result<(), ParamError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(err(variable, format!("is {x:e} {unit}; allowed: finite and > 0")))
    }
}

/// `x` in [lo, hi] (a NaN is not).
fn within(variable: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Result<(), ParamError> {
    if (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(err(variable, format!("is {x:e} {unit}; allowed: {lo:e} to {hi:e} {unit}")))
    }
}

fn non_negative(variable: &str, x: f64, unit: &str) -> Result<(), ParamError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(err(variable, format!("is {x:e} {unit}; allowed: finite and ≥ 0")))
    }
}

/// A ramp (x₀, x₁) of `variable[1..2]`: 0 ≤ x₀ < x₁, both finite.
fn ramp(variable: &str, [x0, x1]: [f64; 2], unit: &str) -> Result<(), ParamError> {
    non_negative(&format!("{variable}[1]"), x0, unit)?;
    if x1 > x0 && x1.is_finite() {
        Ok(())
    } else {
        Err(err(
            &format!("{variable}[2]"),
            format!("is {x1:e} {unit}; allowed: finite and > {variable}[1] = {x0:e} {unit}"),
        ))
    }
}

fn positive_vec(variable: &str, v: &Vector3<f64>, unit: &str) -> Result<(), ParamError> {
    for i in 0..3 {
        if !(v[i].is_finite() && v[i] > 0.0) {
            return Err(err(
                &format!("{variable}[{}]", i + 1),
                format!("is {:e} {unit}; allowed: finite and > 0", v[i]),
            ));
        }
    }
    Ok(())
}

impl GncParams {
    /// Refuses what the GNC cannot fly: inertia not symmetric positive definite, a target
    /// that is not a rotation, non-positive gains, limits, noise levels, NaN anywhere.
    /// One check per group of parameters, always in this order: the first failure is the one
    /// reported.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_inertia()?;
        self.check_target()?;
        self.check_detumbling()?;
        self.check_pointing()?;
        self.check_actuators()?;
        self.check_orbit_and_field()?;
        self.check_estimation()
    }

    /// `J`: finite, every element within ±[`MAX_INERTIA_KG_M2`], symmetric, positive definite.
    /// Overflow-safe: the bound comes before any product of elements (the eigenvalues of
    /// elements ≤ 1e10 are finite).
    fn check_inertia(&self) -> Result<(), ParamError> {
        let j = &self.inertia_b_kg_m2;
        if j.iter().any(|x| !x.is_finite()) {
            return Err(err("J", format!("has a non-finite element: {j:?}; allowed: finite")));
        }
        if let Some(k) = j.iter().position(|x| x.abs() > MAX_INERTIA_KG_M2) {
            let (r, c) = (k % 3, k / 3);
            return Err(err(
                "J",
                format!(
                    "J[{},{}] is {:e} kg m²; allowed: |element| ≤ {MAX_INERTIA_KG_M2:e} kg m²",
                    r + 1,
                    c + 1,
                    j[(r, c)]
                ),
            ));
        }
        let asym = (j - j.transpose()).abs().max();
        if asym > 1e-9 * j.abs().max().max(1e-300) {
            return Err(err("J", format!("is not symmetric (|J − Jᵀ|max = {asym:e} kg m²); allowed: symmetric")));
        }
        let eig = j.symmetric_eigenvalues();
        if eig.min() <= 0.0 {
            return Err(err(
                "J",
                format!(
                    "is not positive definite (eigenvalues {:e}, {:e}, {:e} kg m²); allowed: all > 0",
                    eig[0], eig[1], eig[2]
                ),
            ));
        }
        Ok(())
    }

    /// `A_BN_target`: a proper rotation.
    fn check_target(&self) -> Result<(), ParamError> {
        if !is_rotation(&self.a_target_bn, 1e-6) {
            return Err(err(
                "A_BN_target",
                format!(
                    "is not a proper rotation (‖AAᵀ − I‖ = {:e}, det = {}); allowed: orthonormal within 1e-6, det +1",
                    adcs_core::attitude::orthonormality_error(&self.a_target_bn),
                    self.a_target_bn.determinant()
                ),
            ));
        }
        Ok(())
    }

    /// The B-dot and the wheel assist of DETUMBLE.
    fn check_detumbling(&self) -> Result<(), ParamError> {
        non_negative("bdot_gain", self.bdot_gain_nms, "N m s (0 selects the sizing formula)")?;
        positive("bdot_tau", self.bdot_tau_s, "s")?;
        non_negative("detumble_wheel_gain", self.detumble_wheel_gain_nms, "N m s/rad (0 = wheel idle in DETUMBLE)")?;
        positive("detumble_wheel_h_max", self.detumble_wheel_h_max_nms, "N m s")?;
        ramp("detumble_assist_h", self.detumble_assist_h_nms, "N m s")?;
        ramp("detumble_assist_t", self.detumble_assist_t_s, "s")
    }

    /// The PD and its rate command, and the thresholds of the mode switches.
    fn check_pointing(&self) -> Result<(), ParamError> {
        positive_vec("kp", &self.kp, "N m/rad")?;
        positive_vec("kd", &self.kd, "N m s/rad")?;
        positive_vec("pointing_rate_limit", &self.pointing_rate_limit_rad_s, "rad/s")?;
        positive_vec("slew_accel", &self.slew_accel_rad_s2, "rad/s2")?;
        positive("handover_rate", self.handover_rate_rad_s, "rad/s")?;
        non_negative("handover_dwell", self.handover_dwell_s, "s")?;
        positive("pointing_exit_rate", self.pointing_exit_rate_rad_s, "rad/s")?;
        if self.pointing_exit_rate_rad_s <= self.handover_rate_rad_s {
            return Err(err(
                "pointing_exit_rate",
                format!(
                    "is {:e} rad/s; allowed: > handover_rate = {:e} rad/s",
                    self.pointing_exit_rate_rad_s, self.handover_rate_rad_s
                ),
            ));
        }
        Ok(())
    }

    /// The actuator limits, the allocation, the slew and the wheel's unloading.
    fn check_actuators(&self) -> Result<(), ParamError> {
        positive("mtq_max", self.mtq_max_am2, "A m²")?;
        positive("rw_torque_max", self.rw_torque_max_nm, "N m")?;
        positive("rw_h_max", self.rw_h_max_nms, "N m s")?;
        if self.detumble_wheel_h_max_nms > self.rw_h_max_nms {
            return Err(err(
                "detumble_wheel_h_max",
                format!(
                    "is {:e} N m s; allowed: ≤ rw_h_max = {:e} N m s",
                    self.detumble_wheel_h_max_nms, self.rw_h_max_nms
                ),
            ));
        }
        non_negative("unload_gain", self.unload_gain_1_s, "1/s")?;
        positive("alloc_wheel_weight", self.alloc_wheel_weight, "")?;
        positive("alloc_slew_weight", self.alloc_slew_weight, "")?;
        non_negative("slew_gyro_torque", self.slew_gyro_torque_nm, "N m")?;
        non_negative("slew_angle", self.slew_angle_rad, "rad")?;
        positive("pointing_unload_h", self.pointing_unload_h_nms, "N m s")?;
        if !(self.unload_h_target_nms.is_finite() && self.unload_h_target_nms.abs() < 0.5 * self.rw_h_max_nms) {
            return Err(err(
                "unload_h_target",
                format!(
                    "is {:e} N m s; allowed: |value| < rw_h_max/2 = {:e} N m s",
                    self.unload_h_target_nms,
                    0.5 * self.rw_h_max_nms
                ),
            ));
        }
        Ok(())
    }

    /// The orbit of the B-dot sizing formula and the onboard dipole.
    fn check_orbit_and_field(&self) -> Result<(), ParamError> {
        if !(self.orbit_a_m.is_finite() && self.orbit_a_m > R_EARTH_M) {
            return Err(err(
                "orbit_a",
                format!("is {:e} m; allowed: finite and > the Earth radius {R_EARTH_M:e} m", self.orbit_a_m),
            ));
        }
        if !(self.orbit_i_rad.is_finite() && (0.0..=std::f64::consts::PI).contains(&self.orbit_i_rad)) {
            return Err(err("orbit_i", format!("is {:e} rad; allowed: [0, π]", self.orbit_i_rad)));
        }
        for (name, g) in
            [("field_g10", self.field_g10_nt), ("field_g11", self.field_g11_nt), ("field_h11", self.field_h11_nt)]
        {
            if !g.is_finite() {
                return Err(err(name, format!("is {g:e} nT; allowed: finite")));
            }
            within(name, g, -MAX_FIELD_COEFFICIENT_NT, MAX_FIELD_COEFFICIENT_NT, "nT")?;
        }
        self.onboard_world()?;
        if self.field_model.dipole().is_some() && self.onboard_dipole().is_none() {
            return Err(err(
                "field_g10",
                "g10 = g11 = h11 = 0 nT gives no field; allowed: at least one non-zero coefficient".into(),
            ));
        }
        Ok(())
    }

    /// The sensor noise levels and the MEKF's tuning and thresholds.
    fn check_estimation(&self) -> Result<(), ParamError> {
        positive("st_sigma", self.st_sigma_rad, "rad")?;
        positive("mag_sigma", self.mag_sigma_t, "T")?;
        positive("mekf_q_att", self.mekf_q_att_rad2_s, "rad²/s")?;
        within("mekf_q_att", self.mekf_q_att_rad2_s, 0.0, MAX_MEKF_Q, "rad²/s")?;
        positive("mekf_q_rate", self.mekf_q_rate_rad2_s3, "rad²/s³")?;
        within("mekf_q_rate", self.mekf_q_rate_rad2_s3, 0.0, MAX_MEKF_Q, "rad²/s³")?;
        non_negative("mekf_inertia_sigma", self.mekf_inertia_sigma, "")?;
        if self.mekf_inertia_sigma > 1.0 {
            return Err(err(
                "mekf_inertia_sigma",
                format!("is {:e}; allowed: 0 to 1 (a relative 1 sigma)", self.mekf_inertia_sigma),
            ));
        }
        positive("mekf_p0_att", self.mekf_p0_att_rad, "rad")?;
        within("mekf_p0_att", self.mekf_p0_att_rad, 0.0, MAX_MEKF_P0_ATT_RAD, "rad")?;
        positive("mekf_p0_rate", self.mekf_p0_rate_rad_s, "rad/s")?;
        within("mekf_p0_rate", self.mekf_p0_rate_rad_s, 0.0, MAX_MEKF_P0_RATE_RAD_S, "rad/s")?;
        positive("mekf_converged_att", self.mekf_converged_att_rad, "rad")?;
        positive("mekf_converged_rate", self.mekf_converged_rate_rad_s, "rad/s")?;
        positive("mekf_reinit_angle", self.mekf_reinit_angle_rad, "rad")
    }

    /// The onboard dipole of `field_model` 0 and 1 (None for IGRF and for all-zero coefficients).
    pub fn onboard_dipole(&self) -> Option<DipoleField> {
        DipoleField::new(self.field_model.dipole()?, self.field_g10_nt, self.field_g11_nt, self.field_h11_nt)
    }

    /// The onboard epoch (refused outside 1900–2100, as the plant's `epoch_jd`).
    pub fn epoch(&self) -> Result<Epoch, ParamError> {
        Epoch::from_jd_utc(self.epoch_jd_utc).map_err(|e| err("epoch_jd", e))
    }

    /// The onboard Earth orientation (no UT1 − UTC, no polar motion).
    pub fn earth(&self) -> Result<EarthOrientation, ParamError> {
        EarthOrientation::new(self.earth_orientation, self.epoch()?, 0.0, 0.0, 0.0)
            .map_err(|e| err("earth_orientation", e))
    }

    /// The onboard IGRF coefficients at the epoch's date, to `field_degree`, and whether that
    /// date is beyond the model's definitive range (2030: a warning; refused after 2035), the
    /// plant's messages.
    pub fn igrf(&self) -> Result<(Igrf, bool), ParamError> {
        self.check_field_degree()?;
        let year = self.epoch()?.decimal_year(0.0);
        let igrf = Igrf::at_decimal_year(year, self.field_degree)
            .map_err(|e| err("epoch_jd", format!("epoch_jd = {} refused: {e}", self.epoch_jd_utc)))?;
        Ok((igrf, year > IGRF_VALID_UNTIL_YEAR))
    }

    fn check_field_degree(&self) -> Result<(), ParamError> {
        if !(1..=IGRF_MAX_DEGREE).contains(&self.field_degree) {
            return Err(err(
                "field_degree",
                format!("field_degree = {} refused: allowed are 1 to {IGRF_MAX_DEGREE}", self.field_degree),
            ));
        }
        Ok(())
    }

    /// The epoch, the Earth and the degree (always checked, whatever `field_model`), and the
    /// IGRF date with `field_model` 2.
    fn onboard_world(&self) -> Result<(), ParamError> {
        self.earth()?;
        self.check_field_degree()?;
        if self.field_model == GncField::Igrf {
            self.igrf()?;
        }
        Ok(())
    }

    /// The onboard field model of these parameters: the dipole or IGRF, on the onboard Earth.
    pub fn onboard_field(&self) -> Result<OnboardField, ParamError> {
        let model = match self.field_model {
            GncField::Igrf => OnboardModel::Igrf(Box::new(self.igrf()?.0)),
            _ => OnboardModel::Dipole(self.onboard_dipole().ok_or_else(|| {
                err(
                    "field_g10",
                    "g10 = g11 = h11 = 0 nT gives no field; allowed: at least one non-zero coefficient".into(),
                )
            })?),
        };
        Ok(OnboardField::new(model, self.earth()?))
    }

    /// Whether the onboard IGRF's date is beyond its definitive range (2030) at `t_s` since the
    /// epoch: the text of the warning, the plant's (`None` for a dipole or an earlier date).
    pub fn igrf_date_warning(&self, t_s: f64) -> Option<String> {
        if self.field_model != GncField::Igrf {
            return None;
        }
        let year = self.epoch().ok()?.decimal_year(t_s);
        (year > IGRF_VALID_UNTIL_YEAR).then(|| {
            format!(
                "epoch_jd = {}: the date {year:.2} is beyond IGRF-14's definitive range (to 2030); the secular \
                 variation is extrapolated (allowed to 2035)",
                self.epoch_jd_utc
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: MISSION.md's scenario is a valid parameter set.
    #[test]
    fn defaults_validate() {
        GncParams::default().validate().unwrap();
    }

    /// Truth: ICD — inertia must be SPD, gains positive; the message names variable and value.
    #[test]
    fn bad_parameters_are_refused_with_their_name() {
        let mut p = GncParams::default();
        p.inertia_b_kg_m2[(0, 0)] = -1.0;
        let e = p.validate().unwrap_err();
        assert_eq!(e.variable, "J");
        assert!(e.to_string().contains("positive definite"), "{e}");

        let mut p = GncParams::default();
        p.kd[1] = 0.0;
        let e = p.validate().unwrap_err();
        assert_eq!(e.variable, "kd[2]");
        assert!(e.to_string().contains("> 0"), "{e}");

        let p = GncParams { bdot_tau_s: f64::NAN, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().variable, "bdot_tau");

        let mut p = GncParams::default();
        p.inertia_b_kg_m2[(0, 1)] = 1.0;
        assert!(p.validate().unwrap_err().message.contains("symmetric"));

        let mut p = GncParams::default();
        p.a_target_bn[(0, 0)] = 2.0;
        assert_eq!(p.validate().unwrap_err().variable, "A_BN_target");

        let p = GncParams { mtq_max_am2: -30.0, ..Default::default() };
        let e = p.validate().unwrap_err();
        assert_eq!(e.variable, "mtq_max");
        assert!(e.to_string().contains("-3e1"), "{e}");

        let p = GncParams { detumble_wheel_gain_nms: -1.0, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().variable, "detumble_wheel_gain");
        let p = GncParams { detumble_wheel_h_max_nms: 20.0, ..Default::default() };
        let e = p.validate().unwrap_err();
        assert_eq!(e.variable, "detumble_wheel_h_max");
        assert!(e.to_string().contains("rw_h_max"), "{e}");
        let p = GncParams { pointing_unload_h_nms: 0.0, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().variable, "pointing_unload_h");
        // the ramp of the wheel assist and the gyroscopic slew limit
        let h = |r| GncParams { detumble_assist_h_nms: r, ..Default::default() };
        let t = |r| GncParams { detumble_assist_t_s: r, ..Default::default() };
        for (p, var) in [
            (h([-1.0, 12.0]), "detumble_assist_h[1]"),
            (h([8.0, 8.0]), "detumble_assist_h[2]"),
            (h([8.0, f64::INFINITY]), "detumble_assist_h[2]"),
            (h([f64::NAN, 12.0]), "detumble_assist_h[1]"),
            (t([-1.0, 10000.0]), "detumble_assist_t[1]"),
            (t([8500.0, 8500.0]), "detumble_assist_t[2]"),
            (t([8500.0, f64::INFINITY]), "detumble_assist_t[2]"),
            (t([f64::NAN, 10000.0]), "detumble_assist_t[1]"),
        ] {
            let e = p.validate().unwrap_err();
            assert_eq!(e.variable, var, "{e}");
        }
        let e = GncParams { detumble_assist_h_nms: [8.0, 7.0], ..Default::default() }.validate().unwrap_err();
        assert!(e.to_string().contains("7e0") && e.to_string().contains("8e0"), "{e}");
        for v in [-1e-4, f64::NAN] {
            let p = GncParams { slew_gyro_torque_nm: v, ..Default::default() };
            assert_eq!(p.validate().unwrap_err().variable, "slew_gyro_torque");
        }
        assert!(GncParams { slew_gyro_torque_nm: 0.0, ..Default::default() }.validate().is_ok());
        // the inertia knowledge of the MEKF: a relative 1 sigma in [0, 1]
        for v in [-0.01, 1.5, f64::NAN, f64::INFINITY] {
            let e = GncParams { mekf_inertia_sigma: v, ..Default::default() }.validate().unwrap_err();
            assert_eq!(e.variable, "mekf_inertia_sigma", "{v}: {e}");
            assert!(e.to_string().contains(&format!("{v:e}")), "{e}");
        }
        for v in [0.0, 1.0] {
            assert!(GncParams { mekf_inertia_sigma: v, ..Default::default() }.validate().is_ok());
        }
    }

    /// Issue 16: the onboard world is refused as the plant's is, naming the variable: an epoch
    /// outside 1900–2100, a degree outside 1..13 (whatever the field model, as the table's
    /// conversion), an IGRF date after 2035; IGRF after 2030 is accepted with a warning.
    #[test]
    fn onboard_world_refusals_name_their_variable() {
        let igrf = |epoch_jd_utc, field_degree| GncParams {
            field_model: GncField::Igrf,
            earth_orientation: EarthModel::Iers,
            epoch_jd_utc,
            field_degree,
            ..Default::default()
        };
        for (p, var, words) in [
            (GncParams { epoch_jd_utc: 2400000.5, ..Default::default() }, "epoch_jd", "2400000.5"),
            (GncParams { epoch_jd_utc: f64::NAN, ..Default::default() }, "epoch_jd", "NaN"),
            (GncParams { epoch_jd_utc: 2488069.5, ..Default::default() }, "epoch_jd", "2100"),
            (GncParams { field_degree: 0, ..Default::default() }, "field_degree", "field_degree = 0"),
            (igrf(DEFAULT_EPOCH_JD_UTC, 14), "field_degree", "field_degree = 14"),
            (igrf(2465240.5, 13), "epoch_jd", "2035"),
        ] {
            let e = p.validate().unwrap_err();
            assert_eq!(e.variable, var, "{e}");
            assert!(e.to_string().contains(words), "{e}");
            assert!(crate::Gnc::new(p).is_err());
        }
        // the dipole does not look at the IGRF date (2038 is accepted)
        let dipole = |epoch_jd_utc| GncParams { field_model: GncField::Tilted, epoch_jd_utc, ..Default::default() };
        assert!(dipole(2465240.5).validate().is_ok());
        let p = igrf(2463232.5, 13); // 2032-07-01
        p.validate().unwrap();
        assert!(p.igrf().unwrap().1);
        assert!(p.igrf_date_warning(0.0).unwrap().contains("beyond IGRF-14's definitive range"));
        assert!(igrf(DEFAULT_EPOCH_JD_UTC, 13).igrf_date_warning(0.0).is_none());
        assert!(dipole(2463232.5).igrf_date_warning(0.0).is_none());
        // IGRF does not need the dipole coefficients
        let p = GncParams { field_g10_nt: 0.0, field_g11_nt: 0.0, field_h11_nt: 0.0, ..igrf(DEFAULT_EPOCH_JD_UTC, 13) };
        p.validate().unwrap();
        let p = GncParams { field_g10_nt: 0.0, field_g11_nt: 0.0, field_h11_nt: 0.0, ..dipole(DEFAULT_EPOCH_JD_UTC) };
        assert_eq!(p.validate().unwrap_err().variable, "field_g10");
    }

    /// The default onboard world is the plant's default (issue 16): IGRF-14 to degree 13 at the
    /// default epoch on the IERS Earth; the seed's world onboard (`field_model` 1,
    /// `earth_orientation` 0) is the seed's dipole on the seed's Earth.
    #[test]
    fn the_default_onboard_field_is_igrf_and_the_seed_dipole_stays_selectable() {
        let p = GncParams::default();
        let f = p.onboard_field().unwrap();
        assert!(matches!(f.model(), OnboardModel::Igrf(_)));
        assert_eq!(f.earth().model(), EarthModel::Iers);
        assert_eq!(p.onboard_dipole(), None);
        assert_eq!((p.epoch_jd_utc, p.field_degree), (DEFAULT_EPOCH_JD_UTC, 13));
        let seed = GncParams { field_model: GncField::Tilted, earth_orientation: EarthModel::Seed, ..p };
        let f = seed.onboard_field().unwrap();
        assert_eq!(f.model(), &OnboardModel::Dipole(DipoleField::igrf13_2020(adcs_core::field::FieldModel::Tilted)));
        assert_eq!(f.earth().model(), EarthModel::Seed);
        assert_eq!(seed.onboard_dipole(), Some(DipoleField::igrf13_2020(adcs_core::field::FieldModel::Tilted)));
    }

    /// Issue 15: values the old checks let through (NaN estimates later), refused with their
    /// name; J = ±DBL_MAX without an overflow in the check.
    #[test]
    fn implausible_values_are_refused_overflow_safe() {
        for x in [f64::MAX, -f64::MAX, 1e15, 1.1e10] {
            let mut p = GncParams::default();
            p.inertia_b_kg_m2[(1, 1)] = x;
            let e = p.validate().unwrap_err();
            assert_eq!(e.variable, "J", "{x}");
            assert!(e.message.contains("J[2,2]") && e.message.contains("1e10"), "{e}");
        }
        for (p, var) in [
            (GncParams { mekf_q_rate_rad2_s3: 1e15, ..Default::default() }, "mekf_q_rate"),
            (GncParams { mekf_q_att_rad2_s: 1e15, ..Default::default() }, "mekf_q_att"),
            (GncParams { mekf_p0_att_rad: 1e30, ..Default::default() }, "mekf_p0_att"),
            (GncParams { mekf_p0_rate_rad_s: 1e30, ..Default::default() }, "mekf_p0_rate"),
            (GncParams { field_g11_nt: 1e15, ..Default::default() }, "field_g11"),
        ] {
            let e = p.validate().unwrap_err();
            assert_eq!(e.variable, var, "{e}");
        }
        let p = GncParams { inertia_b_kg_m2: Matrix3::from_diagonal(&Vector3::repeat(1e10)), ..Default::default() };
        p.validate().unwrap();
    }
}
