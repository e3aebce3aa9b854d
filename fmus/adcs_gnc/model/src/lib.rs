//! `adcs_gnc` as an FMI 2.0 Co-Simulation model: the variable table (ICD.md, section adcs_gnc)
//! and the glue from the measurements to the flight software of the `adcs_gnc` crate.
//! The GNC never takes true attitude or true rate.
//! The C symbols are exported by the cdylib `adcs_gnc_fmu` (`fmus/adcs_gnc/fmu`); this rlib has
//! none, so that other crates can link the model (e.g. fill `GncParams` from named values with
//! `adcs_fmi2::params_from_named::<GncFmu>`).

// The table's min/max are literals (the macro takes no constants): π is written 3.141592653589793.
#![allow(clippy::approx_constant)]

use adcs_core::earth::{EarthModel, EARTH_MODEL_CODES};
use adcs_fmi2::prelude::*;
use adcs_gnc::{Gnc, GncField, GncOutputs, GncParams, Measurements};
use serde::{Deserialize, Serialize};

variables! {
    /// Handles to every variable of the unit (ICD.md, section adcs_gnc), in value-reference order.
    pub struct Vars;
    params p: GncParams;
    outputs o: &GncOutputs;

    // inputs
    mag_b: RealVec<3> = "mag_b", Input(start [2.0e-5, -1.0e-5, 3.0e-5]) unit "T" display "nT"
        min -1e3 max 1e3, "Measured magnetic field, body axes (|value| <= 1e3 T keeps |b|^2 finite; the GNC gates implausible fields)";
    mag_valid: Bool = "mag_valid", Input(start false), "A magnetometer sample is present";
    mag_seq: Int = "mag_seq", Input(start 0),
        "Magnetometer sample counter from the sensors (0: not connected, new samples are told by a change of mag_b)";
    st_n: Int = "st_n", Input(start 0) min 0 max 4, "Number of valid stars, 0..4";
    st_s: RealMat<4, 3> = "st_s", Input(start [[0.0; 3]; 4]) unit "1" min -1e3 max 1e3,
        "Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)";
    st_v: RealMat<4, 3> = "st_v", Input(start [[0.0; 3]; 4]) unit "1" min -1e3 max 1e3,
        "Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)";
    st_seq: Int = "st_seq", Input(start 0),
        "Star tracker update counter from the sensors (0: not connected, new sets are told by a change of st_s)";
    h_rw: Real = "h_rw", Input(start 0.0) unit "N.m.s" min -1e7 max 1e7,
        "Wheel momentum from the tachometer (|value| <= 1e7 N.m.s, 1e3 x the largest rw_h_max)";
    r_n: RealVec<3> = "r_N", Input(start [p.orbit_a_m, 0.0, 0.0]) unit "m" display "km" min -1e10 max 1e10,
        "Known position, inertial axes (ideal orbit knowledge)";

    // outputs; `depends`: the inputs each may depend on at the end of initialisation (issue 15,
    // <InitialUnknowns>). The q-method reads the stars; the MEKF is initialised from it (its rate
    // estimate starts at zero) and takes the magnetometer sample (the field model needs r_N).
    // Mode and commands are declared on every measurement (the mode on those of the estimator,
    // which its convergence test reads): with the defaults they are zero at t0 (DETUMBLE, no field
    // derivative yet), but the mode logic and the command laws read the estimates, the field and
    // h_rw, and the parameters decide whether they already act at t0 (handover_dwell = 0 and a
    // small mekf_p0_*: POINTING). bdot_gain_used depends on parameters only; the counters mag_seq
    // and st_seq reach no output. Checked by tests/test_dependencies.py.
    m_cmd: RealVec<3> = "m_cmd", Output(o.m_cmd_b_am2) unit "A.m2"
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "h_rw", "r_N"], "Commanded magnetorquer dipole, body axes";
    rw_torque_cmd: Real = "rw_torque_cmd", Output(o.rw_torque_cmd_nm) unit "N.m" display "mN.m"
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "h_rw", "r_N"],
        "Commanded torque on the wheel about +Z_B (the body feels the opposite)";
    mode: Int = "mode", Output(o.mode as i32) min 1 max 2
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "r_N"], "1 DETUMBLE, 2 POINTING";
    a_bn_est: RealMat<3, 3> = "A_BN_est", Output(o.a_bn_est) unit "1"
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "r_N"], "MEKF attitude estimate";
    omega_bn_b_est: RealVec<3> = "omega_BN_B_est", Output(o.omega_bn_b_est_rad_s) unit "rad/s" display "deg/s",
        "MEKF rate estimate, body axes";
    a_bn_qm: RealMat<3, 3> = "A_BN_qm", Output(o.a_bn_qm) unit "1" depends ["st_n", "st_s", "st_v"], "q-method solution of the latest star set";
    qm_valid: Bool = "qm_valid", Output(o.qm_valid) depends ["st_n", "st_s", "st_v"],
        "The latest star set gave a q-method solution (>= 2 non-parallel stars)";
    mekf_initialised: Bool = "mekf_initialised", Output(o.mekf_initialised) depends ["st_n", "st_s", "st_v"],
        "The MEKF has been initialised from the q-method";
    p_diag: RealVec<6> = "P_diag", Output(o.p_diag) unit "1"
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "r_N"],
        "Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)";
    tau_demand_b: RealVec<3> = "tau_demand_B", Output(o.tau_demand_b_nm) unit "N.m" display "mN.m"
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "h_rw", "r_N"],
        "Torque demanded of the actuators in POINTING";
    bdot_gain_used: Real = "bdot_gain_used", Output(o.bdot_gain_nms) unit "N.m.s",
        "B-dot gain in use (the sizing formula when bdot_gain = 0)";
    momentum_dump: Bool = "momentum_dump", Output(o.momentum_dump)
        depends ["mag_b", "mag_valid", "st_n", "st_s", "st_v", "h_rw", "r_N"],
        "POINTING is dumping the momentum of body + wheel before the slew (see pointing_unload_h)";

    // parameters
    j: RealMat<3, 3> = "J", Parameter(p.inertia_b_kg_m2) unit "kg.m2" min -1e10 max 1e10,
        "Inertia known onboard, body axes (|element| <= 1e10: 100 x the ISS, keeps the eigenvalue check finite)";
    a_bn_target: RealMat<3, 3> = "A_BN_target", Parameter(p.a_target_bn) unit "1" min -1.1 max 1.1, "Target attitude (inertial pointing)";
    bdot_gain: Real = "bdot_gain", Parameter(p.bdot_gain_nms) unit "N.m.s" min 0.0 max 1e10,
        "Gain k of m = -(k/|b|) d(b/|b|)/dt; 0 selects k = 4 pi/T_orb (1 + sin xi_m) J_min";
    bdot_tau: Real = "bdot_tau", Parameter(p.bdot_tau_s) unit "s" min 0.0 max 1e4,
        "Time constant of the filtered derivative s/(tau s + 1)";
    bdot_rate_estimate: Bool = "bdot_rate_estimate", Parameter(p.bdot_rate_estimate),
        "Once the MEKF rate has converged the B-dot takes d(b/|b|)/dt = (b/|b|) x (J omega_est)/J_min, not the filtered derivative \
         (which also holds the field's own turn along the orbit); false = the filtered derivative throughout";
    detumble_wheel_gain: Real = "detumble_wheel_gain", Parameter(p.detumble_wheel_gain_nms) unit "N.m.s/rad" min 0.0 max 1e10,
        "Wheel-assisted detumbling: in DETUMBLE the wheel torque is k_w omega_z,est (the body feels -k_w omega_z), \
         once the MEKF rate 3 sigma < mekf_converged_rate; 0 = wheel idle (plain B-dot)";
    detumble_wheel_h_max: Real = "detumble_wheel_h_max", Parameter(p.detumble_wheel_h_max_nms) unit "N.m.s" min 0.0 max 1e4,
        "Momentum budget of the wheel assist in DETUMBLE: it never drives |h_rw| beyond this (<= rw_h_max)";
    detumble_assist_h: RealVec<2> = "detumble_assist_h", Parameter(p.detumble_assist_h_nms) unit "N.m.s" min 0.0 max 1e12,
        "(H0, H1): the assist gets detumble_wheel_h_max * clamp((H - H0)/(H1 - H0), 0, 1) of the system momentum H at the first converged rate";
    detumble_assist_t: RealVec<2> = "detumble_assist_t", Parameter(p.detumble_assist_t_s) unit "s" min 0.0 max 1e9,
        "(t0, t1): a detumbling still going on after t0 gets at least detumble_wheel_h_max * clamp((tau - t0)/(t1 - t0), 0, 1) \
         of its duration tau (the momentum left is parked in the wheel so that POINTING starts)";
    kp: RealVec<3> = "kp", Parameter(p.kp) unit "N.m/rad" max 1e10, "PD proportional gains (> 0)";
    kd: RealVec<3> = "kd", Parameter(p.kd) unit "N.m.s/rad" max 1e10, "PD derivative gains (> 0)";
    pointing_rate_limit: RealVec<3> = "pointing_rate_limit", Parameter(p.pointing_rate_limit_rad_s)
        unit "rad/s" display "deg/s" min 0.0 max 10.0, "Slew-rate limit of the PD for large errors";
    slew_accel: RealVec<3> = "slew_accel", Parameter(p.slew_accel_rad_s2) unit "rad/s2" min 0.0 max 10.0,
        "Deceleration the slew plans with: the rate command stays below sqrt(2 a |theta|) per axis";
    ff_gravity_gradient: Bool = "ff_gravity_gradient", Parameter(p.ff_gravity_gradient),
        "Feed forward the modelled gravity-gradient torque in POINTING";
    ff_gyroscopic: Bool = "ff_gyroscopic", Parameter(p.ff_gyroscopic),
        "Feed forward the gyroscopic torque w x (J w + h z) in POINTING";
    handover_rate: Real = "handover_rate", Parameter(p.handover_rate_rad_s) unit "rad/s" display "deg/s" min 0.0 max 10.0,
        "DETUMBLE -> POINTING threshold on the estimated rate";
    handover_dwell: Real = "handover_dwell", Parameter(p.handover_dwell_s) unit "s" min 0.0 max 1e6,
        "Time the estimated rate must stay below handover_rate";
    pointing_exit_rate: Real = "pointing_exit_rate", Parameter(p.pointing_exit_rate_rad_s)
        unit "rad/s" display "deg/s" min 0.0 max 100.0, "POINTING -> DETUMBLE fallback when the estimated rate exceeds it";
    mtq_max: Real = "mtq_max", Parameter(p.mtq_max_am2) unit "A.m2" min 0.0 max 1e3, "Magnetorquer limit known onboard, per axis";
    rw_torque_max: Real = "rw_torque_max", Parameter(p.rw_torque_max_nm) unit "N.m" display "mN.m" min 0.0 max 1e3,
        "Wheel torque limit known onboard";
    rw_h_max: Real = "rw_h_max", Parameter(p.rw_h_max_nms) unit "N.m.s" min 0.0 max 1e4, "Wheel momentum limit known onboard";
    unload_gain: Real = "unload_gain", Parameter(p.unload_gain_1_s) unit "1/s" min 0.0 max 1e3,
        "Magnetic unloading gain k_u of -k_u (h_rw - h_target)";
    unload_h_target: Real = "unload_h_target", Parameter(p.unload_h_target_nms) unit "N.m.s" min -5e3 max 5e3,
        "Wheel momentum the unloading drives to";
    alloc_wheel_weight: Real = "alloc_wheel_weight", Parameter(p.alloc_wheel_weight) unit "1" min 0.0 max 1e9,
        "Weight of the unloading wish against an exact body torque in the allocation";
    slew_angle: Real = "slew_angle", Parameter(p.slew_angle_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "POINTING slews (allocation weight alloc_slew_weight) from an attitude error above this until it is below half of it";
    alloc_slew_weight: Real = "alloc_slew_weight", Parameter(p.alloc_slew_weight) unit "1" min 0.0 max 1e9,
        "Allocation weight of the unloading wish during the slew (above alloc_wheel_weight: the wheel gathers less momentum)";
    slew_gyro_torque: Real = "slew_gyro_torque", Parameter(p.slew_gyro_torque_nm) unit "N.m" min 0.0 max 1e3,
        "Gyroscopic torque |h_rw| w_xy the slew may ask of the magnetorquers: the X/Y rate command stays below this / |h_rw| (0: off)";
    pointing_unload_h: Real = "pointing_unload_h", Parameter(p.pointing_unload_h_nms) unit "N.m.s" min 0.0 max 1e12,
        "If |h_rw - unload_h_target| exceeds this at the handover, POINTING first dumps the momentum of body + wheel \
         (cross-product law, gain unload_gain) and slews once it is below this; >= rw_h_max disables";
    orbit_a: Real = "orbit_a", Parameter(p.orbit_a_m) unit "m" display "km" min 6378137.0 max 1e9,
        "Semi-major axis known onboard (B-dot sizing formula)";
    orbit_i: Real = "orbit_i", Parameter(p.orbit_i_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "Inclination known onboard (B-dot sizing formula)";
    field_model: Int = "field_model", Parameter(p.field_model via field_model, start 2) min 0 max 2,
        "Onboard field model: 0 aligned dipole, 1 tilted dipole on the rotating Earth (earth_orientation), \
         2 IGRF-14 to field_degree at the date epoch_jd, fixed to the Earth (the plant's codes)";
    field_g10: Real = "field_g10", Parameter(p.field_g10_nt) unit "nT" min -1e6 max 1e6,
        "Onboard dipole coefficient g10 (|value| <= 1e6 nT, 30 x the Earth's)";
    field_g11: Real = "field_g11", Parameter(p.field_g11_nt) unit "nT" min -1e6 max 1e6,
        "Onboard dipole coefficient g11 (|value| <= 1e6 nT, 30 x the Earth's)";
    field_h11: Real = "field_h11", Parameter(p.field_h11_nt) unit "nT" min -1e6 max 1e6,
        "Onboard dipole coefficient h11 (|value| <= 1e6 nT, 30 x the Earth's)";
    st_sigma: Real = "st_sigma", Parameter(p.st_sigma_rad) unit "rad" display "arcsec" min 0.0 max 0.1,
        "Per-star 1 sigma noise assumed by the q-method and the MEKF";
    mag_sigma: Real = "mag_sigma", Parameter(p.mag_sigma_t) unit "T" display "nT" min 0.0 max 1e-2,
        "1 sigma magnetometer error per axis assumed by the MEKF (noise, bias, misalignment, model error)";
    mekf_use_mag: Bool = "mekf_use_mag", Parameter(p.mekf_use_mag), "The MEKF takes magnetometer updates";
    mekf_q_att: Real = "mekf_q_att", Parameter(p.mekf_q_att_rad2_s) unit "1" min 0.0 max 1.0,
        "MEKF attitude random-walk spectral density [rad^2/s] (> 0, <= 1: a radian per root second, 1e14 x the default)";
    mekf_q_rate: Real = "mekf_q_rate", Parameter(p.mekf_q_rate_rad2_s3) unit "1" min 0.0 max 1.0,
        "MEKF unmodelled angular-acceleration spectral density [rad^2/s^3] (> 0, <= 1, 1e13 x the default; 1e15 gave NaN)";
    mekf_p0_att: Real = "mekf_p0_att", Parameter(p.mekf_p0_att_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "MEKF initial 1 sigma attitude error per axis (> 0, <= pi)";
    mekf_p0_rate: Real = "mekf_p0_rate", Parameter(p.mekf_p0_rate_rad_s) unit "rad/s" display "deg/s" min 0.0 max 100.0,
        "MEKF initial 1 sigma rate error per axis (> 0, <= 100 rad/s, 5 x the plant's largest initial rate)";
    mekf_gravity_gradient: Bool = "mekf_gravity_gradient", Parameter(p.mekf_gravity_gradient),
        "Include the gravity-gradient torque in the MEKF model";
    mekf_inertia_sigma: Real = "mekf_inertia_sigma", Parameter(p.mekf_inertia_sigma) unit "1" min 0.0 max 1.0,
        "Relative 1 sigma of the inertia the MEKF knows: adds (sigma |omega|^2)^2 * 0.2 s to mekf_q_rate (the acceleration error of a wrong inertia)";
    mekf_converged_att: Real = "mekf_converged_att", Parameter(p.mekf_converged_att_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "Handover needs the MEKF 3 sigma attitude below this";
    mekf_converged_rate: Real = "mekf_converged_rate", Parameter(p.mekf_converged_rate_rad_s)
        unit "rad/s" display "deg/s" min 0.0 max 100.0, "Handover needs the MEKF 3 sigma rate below this";
    mekf_reinit_angle: Real = "mekf_reinit_angle", Parameter(p.mekf_reinit_angle_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "Re-initialise the MEKF when it disagrees with the q-method by more than this on 3 star sets";
    epoch_jd: Real = "epoch_jd", Parameter(p.epoch_jd_utc) unit "d" min 2415020.5 max 2488069.5,
        "Onboard copy of the plant's epoch_jd: Julian date (UTC) of t = 0 (1900-01-01 to 2100-01-01; IGRF-14: \
         1900 to 2035, a warning after 2030); defaults to the plant's";
    earth_orientation: Int = "earth_orientation", Parameter(p.earth_orientation via earth_orientation, start 1)
        min 0 max 1,
        "Onboard copy of the plant's earth_orientation: 0 the seed's Earth (uniform rotation about Z_N), 1 IERS \
         (IAU 2006/2000A, no UT1 - UTC or polar motion onboard); defaults to the plant's";
    field_degree: Int = "field_degree", Parameter(p.field_degree via field_degree, start 13) min 1 max 13,
        "Onboard copy of the plant's field_degree: IGRF degree, 1 to 13 (field_model = 2)";
}

/// `field_model`: the onboard field of each code (the plant's codes).
const FIELD_MODELS: [(GncField, &str); 3] = [
    (GncField::Aligned, "aligned dipole"),
    (GncField::Tilted, "tilted dipole on the rotating Earth"),
    (GncField::Igrf, "IGRF-14"),
];

fn field_model(code: i32) -> Result<GncField, String> {
    choose(code, &FIELD_MODELS)
}

fn earth_orientation(code: i32) -> Result<EarthModel, String> {
    choose(code, &EARTH_MODEL_CODES)
}

fn field_degree(degree: i32) -> Result<usize, String> {
    adcs_core::igrf::degree_from_code(degree)
}

/// Tells new samples from held ones: by the sensors' sequence counters when connected
/// (non-zero), otherwise by a change of the measured values.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct SampleTracker {
    mag_seq: i32,
    st_seq: i32,
    mag_b: [f64; 3],
    st_s: [f64; 12],
}

impl SampleTracker {
    fn update(&mut self, values: &Values, v: &Vars) -> (bool, bool) {
        let mag_seq = values.get(v.mag_seq);
        let st_seq = values.get(v.st_seq);
        let mag_b = values.get(v.mag_b);
        let st_s: [f64; 12] = std::array::from_fn(|k| values.real[v.st_s.0 + k]);
        let mag_new = if mag_seq != 0 { mag_seq != self.mag_seq } else { mag_b != self.mag_b };
        let st_new = if st_seq != 0 { st_seq != self.st_seq } else { st_s != self.st_s };
        self.mag_seq = mag_seq;
        self.st_seq = st_seq;
        self.mag_b = mag_b;
        self.st_s = st_s;
        (mag_new, st_new)
    }
}

/// The unit: the flight software exists once its parameters are known.
#[derive(Serialize, Deserialize)]
pub struct GncFmu {
    gnc: Option<Gnc>,
    tracker: SampleTracker,
}

fn measurements(v: &Vars, values: &Values, mag_new: bool, st_new: bool) -> Measurements {
    let st_n: i32 = values.get(v.st_n);
    Measurements {
        mag_b_t: values.get(v.mag_b),
        mag_valid: values.get(v.mag_valid),
        mag_new,
        st_n: st_n.clamp(0, 4) as usize,
        st_s_b: values.get(v.st_s),
        st_v_n: values.get(v.st_v),
        st_new,
        h_rw_nms: values.get(v.h_rw),
        r_n_m: values.get(v.r_n),
    }
}

fn forward_events(gnc: &mut Gnc, log: &mut Log) {
    for e in gnc.take_events() {
        log.event(e);
    }
    for w in gnc.take_warnings() {
        log.warning(w);
    }
}

/// A step whose MEKF propagation would take more sub-steps than this (1e5 s of 0.1 s sub-steps,
/// about a second of work) is refused rather than computed for hours: found by the C-API fuzz
/// harness with ADCS_FUZZ_EXTREME (a step of 1e300 s hung the unit once its MEKF was running).
const MAX_MEKF_SUBSTEPS_PER_STEP: f64 = 1e6;

impl Model for GncFmu {
    type Vars = Vars;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "adcs_gnc",
            description: "ADCS flight software: q-method, gyro-less MEKF, B-dot detumbling, PD inertial pointing with \
                          wheel/magnetorquer allocation and magnetic unloading, mode manager",
            version: env!("CARGO_PKG_VERSION"),
            default_step_s: 0.1,
            default_stop_s: 17030.0,
        }
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(GncFmu { gnc: None, tracker: SampleTracker::default() })
    }

    fn setup(&mut self, v: &Vars, values: &mut Values, t_start: f64, log: &mut Log) -> Result<(), String> {
        let mut gnc = Gnc::new(v.read_params(values)?).map_err(|e| e.to_string())?;
        self.tracker = SampleTracker::default();
        let _ = self.tracker.update(values, v);
        let meas = measurements(v, values, true, true);
        v.write_outputs(values, gnc.initialize(t_start, &meas));
        forward_events(&mut gnc, log);
        self.gnc = Some(gnc);
        Ok(())
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), String> {
        let substeps = h / adcs_gnc::mekf::MAX_SUBSTEP_S;
        if substeps > MAX_MEKF_SUBSTEPS_PER_STEP {
            return Err(format!(
                "communicationStepSize = {h} s refused: the MEKF propagates in sub-steps of at most {} s, so this step \
                 would take {substeps:.3e} of them; at most {MAX_MEKF_SUBSTEPS_PER_STEP:e} a step (h <= {:e} s; use \
                 smaller steps)",
                adcs_gnc::mekf::MAX_SUBSTEP_S,
                MAX_MEKF_SUBSTEPS_PER_STEP * adcs_gnc::mekf::MAX_SUBSTEP_S
            ));
        }
        let (mag_new, st_new) = self.tracker.update(values, v);
        let meas = measurements(v, values, mag_new, st_new);
        let gnc = self.gnc.as_mut().ok_or("the GNC is not initialised")?;
        v.write_outputs(values, gnc.step(t, h, &meas));
        forward_events(gnc, log);
        Ok(())
    }

    fn save_state(&self) -> Result<Vec<u8>, String> {
        encode(self)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        *self = decode(bytes)?;
        Ok(())
    }

    /// The restored GNC must be what its parameters could have become (`Gnc::check_restored`).
    fn check_restored(&self, v: &Vars, values: &Values, _t_start: f64, t: f64) -> Result<(), String> {
        let params = v.read_params(values)?;
        let gnc = self.gnc.as_ref().ok_or("the state holds no GNC")?;
        gnc.check_restored(&params, t)
    }
}

#[cfg(test)]
mod tests {
    /// Every field of the parameters has its row; a refused `field_model` code (read_params
    /// answers "field_model = 3 refused: " and the reason) lists the codes; so do
    /// `earth_orientation` and `field_degree`.
    #[test]
    fn the_table_fills_every_gnc_parameter() {
        adcs_fmi2::check_table::<super::Vars>();
        let why = "allowed are 0 (aligned dipole), 1 (tilted dipole on the rotating Earth) and 2 (IGRF-14)";
        assert_eq!(super::field_model(3), Err(why.to_string()));
        assert_eq!(super::field_model(2), Ok(adcs_gnc::GncField::Igrf));
        assert!(super::earth_orientation(2).unwrap_err().contains("1 (IERS)"));
        for d in [0, 14, -1] {
            assert_eq!(super::field_degree(d), Err("allowed are 1 to 13".to_string()));
        }
        assert_eq!(super::field_degree(13), Ok(13));
    }

    /// The onboard world's rows fill their fields; the defaults are the plant's (issue 16:
    /// IGRF-14 to degree 13 on the IERS Earth at 2025-12-25).
    #[test]
    fn named_values_fill_the_onboard_world() {
        use adcs_fmi2::NamedValue::{Integer, Real};
        let d = super::GncParams::default();
        assert_eq!(
            (d.field_model, d.epoch_jd_utc, d.earth_orientation, d.field_degree),
            (adcs_gnc::GncField::Igrf, 2461034.5, super::EarthModel::Iers, 13)
        );
        let p = adcs_fmi2::params_from_named::<super::GncFmu>(&[
            ("field_model", Integer(1)),
            ("earth_orientation", Integer(0)),
            ("field_degree", Integer(8)),
            ("epoch_jd", Real(2460000.5)),
        ])
        .unwrap();
        assert_eq!(
            (p.field_model, p.epoch_jd_utc, p.earth_orientation, p.field_degree),
            (adcs_gnc::GncField::Tilted, 2460000.5, super::EarthModel::Seed, 8)
        );
    }

    /// Arrays are given element by element; the name of the whole array is refused with a hint.
    #[test]
    fn named_values_fill_the_gnc_parameters() {
        use adcs_fmi2::NamedValue::Real;
        let p = adcs_fmi2::params_from_named::<super::GncFmu>(&[("kp[3]", Real(0.2))]).unwrap();
        let mut kp = super::GncParams::default().kp;
        kp.z = 0.2;
        assert_eq!(p.kp, kp);
        let e = adcs_fmi2::params_from_named::<super::GncFmu>(&[("kp", Real(0.2))]);
        let why = "\"kp\" = 0.2 refused: adcs_gnc has no variable of that name (\"kp\" is an array: give its elements, \"kp[1]\" and on)";
        assert_eq!(e, Err(why.to_string()));
    }
}
