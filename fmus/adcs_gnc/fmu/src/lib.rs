//! `adcs_gnc` as an FMI 2.0 Co-Simulation unit: the variable table (ICD.md, section adcs_gnc)
//! and the glue from the measurements to the flight software of the `adcs_gnc` crate.
//! The GNC never takes true attitude or true rate.

use adcs_core::field::FieldModel;
use adcs_fmi2::{
    decode, encode, export_fmi2, Attr, Bool, Causality::*, Declarations, InstantiateContext, Int, Log, Model,
    ModelInfo, Real, RealMat, RealVec, Values,
};
use adcs_gnc::{Gnc, GncOutputs, GncParams, Measurements};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Handles to every variable of the unit.
pub struct Vars {
    // inputs
    mag_b: RealVec<3>,
    mag_valid: Bool,
    mag_seq: Int,
    st_n: Int,
    st_s: RealMat<4, 3>,
    st_v: RealMat<4, 3>,
    st_seq: Int,
    h_rw: Real,
    r_n: RealVec<3>,
    // outputs
    m_cmd: RealVec<3>,
    rw_torque_cmd: Real,
    mode: Int,
    a_bn_est: RealMat<3, 3>,
    omega_bn_b_est: RealVec<3>,
    a_bn_qm: RealMat<3, 3>,
    qm_valid: Bool,
    mekf_initialised: Bool,
    p_diag: RealVec<6>,
    tau_demand_b: RealVec<3>,
    bdot_gain_used: Real,
    momentum_dump: Bool,
    // parameters
    j: RealMat<3, 3>,
    a_bn_target: RealMat<3, 3>,
    bdot_gain: Real,
    bdot_tau: Real,
    bdot_rate_estimate: Bool,
    detumble_wheel_gain: Real,
    detumble_wheel_h_max: Real,
    detumble_assist_h: RealVec<2>,
    detumble_assist_t: RealVec<2>,
    kp: RealVec<3>,
    kd: RealVec<3>,
    pointing_rate_limit: RealVec<3>,
    slew_accel: RealVec<3>,
    ff_gravity_gradient: Bool,
    ff_gyroscopic: Bool,
    handover_rate: Real,
    handover_dwell: Real,
    pointing_exit_rate: Real,
    mtq_max: Real,
    rw_torque_max: Real,
    rw_h_max: Real,
    unload_gain: Real,
    unload_h_target: Real,
    alloc_wheel_weight: Real,
    slew_angle: Real,
    alloc_slew_weight: Real,
    slew_gyro_torque: Real,
    pointing_unload_h: Real,
    orbit_a: Real,
    orbit_i: Real,
    field_model: Int,
    field_g10: Real,
    field_g11: Real,
    field_h11: Real,
    st_sigma: Real,
    mag_sigma: Real,
    mekf_use_mag: Bool,
    mekf_q_att: Real,
    mekf_q_rate: Real,
    mekf_p0_att: Real,
    mekf_p0_rate: Real,
    mekf_gravity_gradient: Bool,
    mekf_inertia_sigma: Real,
    mekf_converged_att: Real,
    mekf_converged_rate: Real,
    mekf_reinit_angle: Real,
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
        let mag_seq = values.int(v.mag_seq);
        let st_seq = values.int(v.st_seq);
        let mag_b = values.array(v.mag_b);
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

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn read_params(v: &Vars, values: &Values) -> Result<GncParams, String> {
    let field_model = match values.int(v.field_model) {
        0 => FieldModel::Aligned,
        1 => FieldModel::Tilted,
        other => {
            return Err(format!(
            "field_model = {other} refused: allowed are 0 (aligned dipole) and 1 (tilted dipole on the rotating Earth)"
        ))
        }
    };
    Ok(GncParams {
        inertia_b_kg_m2: values.mat3(v.j),
        a_target_bn: values.mat3(v.a_bn_target),
        bdot_gain_nms: values.real(v.bdot_gain),
        bdot_tau_s: values.real(v.bdot_tau),
        bdot_rate_estimate: values.bool(v.bdot_rate_estimate),
        detumble_wheel_gain_nms: values.real(v.detumble_wheel_gain),
        detumble_wheel_h_max_nms: values.real(v.detumble_wheel_h_max),
        detumble_assist_h_nms: values.array(v.detumble_assist_h),
        detumble_assist_t_s: values.array(v.detumble_assist_t),
        kp: values.vec3(v.kp),
        kd: values.vec3(v.kd),
        pointing_rate_limit_rad_s: values.vec3(v.pointing_rate_limit),
        slew_accel_rad_s2: values.vec3(v.slew_accel),
        ff_gravity_gradient: values.bool(v.ff_gravity_gradient),
        ff_gyroscopic: values.bool(v.ff_gyroscopic),
        handover_rate_rad_s: values.real(v.handover_rate),
        handover_dwell_s: values.real(v.handover_dwell),
        pointing_exit_rate_rad_s: values.real(v.pointing_exit_rate),
        mtq_max_am2: values.real(v.mtq_max),
        rw_torque_max_nm: values.real(v.rw_torque_max),
        rw_h_max_nms: values.real(v.rw_h_max),
        unload_gain_1_s: values.real(v.unload_gain),
        unload_h_target_nms: values.real(v.unload_h_target),
        alloc_wheel_weight: values.real(v.alloc_wheel_weight),
        slew_angle_rad: values.real(v.slew_angle),
        alloc_slew_weight: values.real(v.alloc_slew_weight),
        slew_gyro_torque_nm: values.real(v.slew_gyro_torque),
        pointing_unload_h_nms: values.real(v.pointing_unload_h),
        orbit_a_m: values.real(v.orbit_a),
        orbit_i_rad: values.real(v.orbit_i),
        field_model,
        field_g10_nt: values.real(v.field_g10),
        field_g11_nt: values.real(v.field_g11),
        field_h11_nt: values.real(v.field_h11),
        st_sigma_rad: values.real(v.st_sigma),
        mag_sigma_t: values.real(v.mag_sigma),
        mekf_use_mag: values.bool(v.mekf_use_mag),
        mekf_q_att_rad2_s: values.real(v.mekf_q_att),
        mekf_q_rate_rad2_s3: values.real(v.mekf_q_rate),
        mekf_p0_att_rad: values.real(v.mekf_p0_att),
        mekf_p0_rate_rad_s: values.real(v.mekf_p0_rate),
        mekf_gravity_gradient: values.bool(v.mekf_gravity_gradient),
        mekf_inertia_sigma: values.real(v.mekf_inertia_sigma),
        mekf_converged_att_rad: values.real(v.mekf_converged_att),
        mekf_converged_rate_rad_s: values.real(v.mekf_converged_rate),
        mekf_reinit_angle_rad: values.real(v.mekf_reinit_angle),
    })
}

fn measurements(v: &Vars, values: &Values, mag_new: bool, st_new: bool) -> Measurements {
    let st_n = values.int(v.st_n).clamp(0, 4) as usize;
    Measurements {
        mag_b_t: values.vec3(v.mag_b),
        mag_valid: values.bool(v.mag_valid),
        mag_new,
        st_n,
        st_s_b: std::array::from_fn(|k| values.row3(v.st_s, k)),
        st_v_n: std::array::from_fn(|k| values.row3(v.st_v, k)),
        st_new,
        h_rw_nms: values.real(v.h_rw),
        r_n_m: values.vec3(v.r_n),
    }
}

fn write_outputs(v: &Vars, values: &mut Values, o: &GncOutputs) {
    values.set_vec3(v.m_cmd, &o.m_cmd_b_am2);
    values.set_real(v.rw_torque_cmd, o.rw_torque_cmd_nm);
    values.set_int(v.mode, o.mode as i32);
    values.set_mat3(v.a_bn_est, &o.a_bn_est);
    values.set_vec3(v.omega_bn_b_est, &o.omega_bn_b_est_rad_s);
    values.set_mat3(v.a_bn_qm, &o.a_bn_qm);
    values.set_bool(v.qm_valid, o.qm_valid);
    values.set_bool(v.mekf_initialised, o.mekf_initialised);
    values.real[v.p_diag.0..v.p_diag.0 + 6].copy_from_slice(&o.p_diag);
    values.set_vec3(v.tau_demand_b, &o.tau_demand_b_nm);
    values.set_real(v.bdot_gain_used, o.bdot_gain_nms);
    values.set_bool(v.momentum_dump, o.momentum_dump);
}

fn forward_events(gnc: &mut Gnc, log: &mut Log) {
    for e in gnc.take_events() {
        log.event(e);
    }
    for w in gnc.take_warnings() {
        log.warning(w);
    }
}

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

    fn declare(d: &mut Declarations) -> Vars {
        let p = GncParams::default();
        let one = Attr::unit("1");
        let tesla = Attr::unit("T").display("nT");
        let rad = Attr::unit("rad").display("deg");
        let rads = Attr::unit("rad/s").display("deg/s");
        let nm = Attr::unit("N.m").display("mN.m");
        Vars {
            mag_b: d.real_vec("mag_b", Input, [2.0e-5, -1.0e-5, 3.0e-5], tesla, "Measured magnetic field, body axes"),
            mag_valid: d.boolean("mag_valid", Input, false, "A magnetometer sample is present"),
            mag_seq: d.int("mag_seq", Input, 0, Attr::default(),
                "Magnetometer sample counter from the sensors (0: not connected, new samples are told by a change of mag_b)"),
            st_n: d.int("st_n", Input, 0, Attr::default().range(0.0, 4.0), "Number of valid stars, 0..4"),
            st_s: d.real_mat::<4, 3>("st_s", Input, &[], one, "Measured star directions, body axes (row k = star k)"),
            st_v: d.real_mat::<4, 3>("st_v", Input, &[], one, "Catalogue directions of the same stars, inertial axes"),
            st_seq: d.int("st_seq", Input, 0, Attr::default(),
                "Star tracker update counter from the sensors (0: not connected, new sets are told by a change of st_s)"),
            h_rw: d.real("h_rw", Input, 0.0, Attr::unit("N.m.s"), "Wheel momentum from the tachometer"),
            r_n: d.real_vec("r_N", Input, [p.orbit_a_m, 0.0, 0.0], Attr::unit("m").display("km"),
                "Known position, inertial axes (ideal orbit knowledge)"),
            m_cmd: d.real_vec("m_cmd", Output, [0.0; 3], Attr::unit("A.m2"), "Commanded magnetorquer dipole, body axes"),
            rw_torque_cmd: d.real("rw_torque_cmd", Output, 0.0, nm,
                "Commanded torque on the wheel about +Z_B (the body feels the opposite)"),
            mode: d.int("mode", Output, 1, Attr::default().range(1.0, 2.0), "1 DETUMBLE, 2 POINTING"),
            a_bn_est: d.real_mat3("A_BN_est", Output, &nalgebra::Matrix3::identity(), one, "MEKF attitude estimate"),
            omega_bn_b_est: d.real_vec("omega_BN_B_est", Output, [0.0; 3], rads, "MEKF rate estimate, body axes"),
            a_bn_qm: d.real_mat3("A_BN_qm", Output, &nalgebra::Matrix3::identity(), one,
                "q-method solution of the latest star set"),
            qm_valid: d.boolean("qm_valid", Output, false, "The latest star set gave a q-method solution (>= 2 non-parallel stars)"),
            mekf_initialised: d.boolean("mekf_initialised", Output, false, "The MEKF has been initialised from the q-method"),
            p_diag: d.real_vec("P_diag", Output, [0.0; 6], one,
                "Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)"),
            tau_demand_b: d.real_vec("tau_demand_B", Output, [0.0; 3], nm, "Torque demanded of the actuators in POINTING"),
            bdot_gain_used: d.real("bdot_gain_used", Output, 0.0, Attr::unit("N.m.s"),
                "B-dot gain in use (the sizing formula when bdot_gain = 0)"),
            momentum_dump: d.boolean("momentum_dump", Output, false,
                "POINTING is dumping the momentum of body + wheel before the slew (see pointing_unload_h)"),
            j: d.real_mat3("J", Parameter, &p.inertia_b_kg_m2, Attr::unit("kg.m2"), "Inertia known onboard, body axes"),
            a_bn_target: d.real_mat3("A_BN_target", Parameter, &p.a_target_bn, one, "Target attitude (inertial pointing)"),
            bdot_gain: d.real("bdot_gain", Parameter, p.bdot_gain_nms, Attr::unit("N.m.s").min(0.0),
                "Gain k of m = -(k/|b|) d(b/|b|)/dt; 0 selects k = 4 pi/T_orb (1 + sin xi_m) J_min"),
            bdot_tau: d.real("bdot_tau", Parameter, p.bdot_tau_s, Attr::unit("s").min(0.0),
                "Time constant of the filtered derivative s/(tau s + 1)"),
            bdot_rate_estimate: d.boolean("bdot_rate_estimate", Parameter, p.bdot_rate_estimate,
                "Once the MEKF rate has converged the B-dot takes d(b/|b|)/dt = (b/|b|) x (J omega_est)/J_min, not the filtered derivative \
                 (which also holds the field's own turn along the orbit); false = the filtered derivative throughout"),
            detumble_wheel_gain: d.real("detumble_wheel_gain", Parameter, p.detumble_wheel_gain_nms,
                Attr::unit("N.m.s/rad").min(0.0),
                "Wheel-assisted detumbling: in DETUMBLE the wheel torque is k_w omega_z,est (the body feels -k_w omega_z), \
                 once the MEKF rate 3 sigma < mekf_converged_rate; 0 = wheel idle (plain B-dot)"),
            detumble_wheel_h_max: d.real("detumble_wheel_h_max", Parameter, p.detumble_wheel_h_max_nms,
                Attr::unit("N.m.s").min(0.0),
                "Momentum budget of the wheel assist in DETUMBLE: it never drives |h_rw| beyond this (<= rw_h_max)"),
            detumble_assist_h: d.real_vec("detumble_assist_h", Parameter, p.detumble_assist_h_nms, Attr::unit("N.m.s").min(0.0),
                "(H0, H1): the assist gets detumble_wheel_h_max * clamp((H - H0)/(H1 - H0), 0, 1) of the system momentum H at the first converged rate"),
            detumble_assist_t: d.real_vec("detumble_assist_t", Parameter, p.detumble_assist_t_s, Attr::unit("s").min(0.0),
                "(t0, t1): a detumbling still going on after t0 gets at least detumble_wheel_h_max * clamp((tau - t0)/(t1 - t0), 0, 1) \
                 of its duration tau (the momentum left is parked in the wheel so that POINTING starts)"),
            kp: d.real_vec("kp", Parameter, arr3(&p.kp), Attr::unit("N.m/rad"), "PD proportional gains"),
            kd: d.real_vec("kd", Parameter, arr3(&p.kd), Attr::unit("N.m.s/rad"), "PD derivative gains"),
            pointing_rate_limit: d.real_vec("pointing_rate_limit", Parameter, arr3(&p.pointing_rate_limit_rad_s), rads,
                "Slew-rate limit of the PD for large errors"),
            slew_accel: d.real_vec("slew_accel", Parameter, arr3(&p.slew_accel_rad_s2), Attr::unit("rad/s2"),
                "Deceleration the slew plans with: the rate command stays below sqrt(2 a |theta|) per axis"),
            ff_gravity_gradient: d.boolean("ff_gravity_gradient", Parameter, p.ff_gravity_gradient,
                "Feed forward the modelled gravity-gradient torque in POINTING"),
            ff_gyroscopic: d.boolean("ff_gyroscopic", Parameter, p.ff_gyroscopic,
                "Feed forward the gyroscopic torque w x (J w + h z) in POINTING"),
            handover_rate: d.real("handover_rate", Parameter, p.handover_rate_rad_s, rads.min(0.0),
                "DETUMBLE -> POINTING threshold on the estimated rate"),
            handover_dwell: d.real("handover_dwell", Parameter, p.handover_dwell_s, Attr::unit("s").min(0.0),
                "Time the estimated rate must stay below handover_rate"),
            pointing_exit_rate: d.real("pointing_exit_rate", Parameter, p.pointing_exit_rate_rad_s, rads.min(0.0),
                "POINTING -> DETUMBLE fallback when the estimated rate exceeds it"),
            mtq_max: d.real("mtq_max", Parameter, p.mtq_max_am2, Attr::unit("A.m2").min(0.0), "Magnetorquer limit known onboard, per axis"),
            rw_torque_max: d.real("rw_torque_max", Parameter, p.rw_torque_max_nm, nm.min(0.0), "Wheel torque limit known onboard"),
            rw_h_max: d.real("rw_h_max", Parameter, p.rw_h_max_nms, Attr::unit("N.m.s").min(0.0), "Wheel momentum limit known onboard"),
            unload_gain: d.real("unload_gain", Parameter, p.unload_gain_1_s, Attr::unit("1/s").min(0.0),
                "Magnetic unloading gain k_u of -k_u (h_rw - h_target)"),
            unload_h_target: d.real("unload_h_target", Parameter, p.unload_h_target_nms, Attr::unit("N.m.s"),
                "Wheel momentum the unloading drives to"),
            alloc_wheel_weight: d.real("alloc_wheel_weight", Parameter, p.alloc_wheel_weight, one.min(0.0),
                "Weight of the unloading wish against an exact body torque in the allocation"),
            slew_angle: d.real("slew_angle", Parameter, p.slew_angle_rad, rad.min(0.0),
                "POINTING slews (allocation weight alloc_slew_weight) from an attitude error above this until it is below half of it"),
            alloc_slew_weight: d.real("alloc_slew_weight", Parameter, p.alloc_slew_weight, one.min(0.0),
                "Allocation weight of the unloading wish during the slew (above alloc_wheel_weight: the wheel gathers less momentum)"),
            slew_gyro_torque: d.real("slew_gyro_torque", Parameter, p.slew_gyro_torque_nm, Attr::unit("N.m").min(0.0),
                "Gyroscopic torque |h_rw| w_xy the slew may ask of the magnetorquers: the X/Y rate command stays below this / |h_rw| (0: off)"),
            pointing_unload_h: d.real("pointing_unload_h", Parameter, p.pointing_unload_h_nms,
                Attr::unit("N.m.s").min(0.0),
                "If |h_rw - unload_h_target| exceeds this at the handover, POINTING first dumps the momentum of body + wheel \
                 (cross-product law, gain unload_gain) and slews once it is below this; >= rw_h_max disables"),
            orbit_a: d.real("orbit_a", Parameter, p.orbit_a_m, Attr::unit("m").display("km").min(0.0),
                "Semi-major axis known onboard (B-dot sizing formula)"),
            orbit_i: d.real("orbit_i", Parameter, p.orbit_i_rad, rad, "Inclination known onboard (B-dot sizing formula)"),
            field_model: d.int("field_model", Parameter, 1, Attr::default().range(0.0, 1.0),
                "Onboard field model: 0 aligned dipole, 1 tilted dipole on the rotating Earth"),
            field_g10: d.real("field_g10", Parameter, p.field_g10_nt, Attr::unit("nT"), "Onboard dipole coefficient g10"),
            field_g11: d.real("field_g11", Parameter, p.field_g11_nt, Attr::unit("nT"), "Onboard dipole coefficient g11"),
            field_h11: d.real("field_h11", Parameter, p.field_h11_nt, Attr::unit("nT"), "Onboard dipole coefficient h11"),
            st_sigma: d.real("st_sigma", Parameter, p.st_sigma_rad, Attr::unit("rad").display("arcsec").min(0.0),
                "Per-star 1 sigma noise assumed by the q-method and the MEKF"),
            mag_sigma: d.real("mag_sigma", Parameter, p.mag_sigma_t, tesla.min(0.0),
                "1 sigma magnetometer error per axis assumed by the MEKF (noise, bias, misalignment, model error)"),
            mekf_use_mag: d.boolean("mekf_use_mag", Parameter, p.mekf_use_mag, "The MEKF takes magnetometer updates"),
            mekf_q_att: d.real("mekf_q_att", Parameter, p.mekf_q_att_rad2_s, Attr::unit("1").min(0.0),
                "MEKF attitude random-walk spectral density [rad^2/s]"),
            mekf_q_rate: d.real("mekf_q_rate", Parameter, p.mekf_q_rate_rad2_s3, Attr::unit("1").min(0.0),
                "MEKF unmodelled angular-acceleration spectral density [rad^2/s^3]"),
            mekf_p0_att: d.real("mekf_p0_att", Parameter, p.mekf_p0_att_rad, rad.min(0.0), "MEKF initial 1 sigma attitude error per axis"),
            mekf_p0_rate: d.real("mekf_p0_rate", Parameter, p.mekf_p0_rate_rad_s, rads.min(0.0), "MEKF initial 1 sigma rate error per axis"),
            mekf_gravity_gradient: d.boolean("mekf_gravity_gradient", Parameter, p.mekf_gravity_gradient,
                "Include the gravity-gradient torque in the MEKF model"),
            mekf_inertia_sigma: d.real("mekf_inertia_sigma", Parameter, p.mekf_inertia_sigma, Attr::unit("1").min(0.0).max(1.0),
                "Relative 1 sigma of the inertia the MEKF knows: adds (sigma |omega|^2)^2 * 0.2 s to mekf_q_rate (the acceleration error of a wrong inertia)"),
            mekf_converged_att: d.real("mekf_converged_att", Parameter, p.mekf_converged_att_rad, rad.min(0.0),
                "Handover needs the MEKF 3 sigma attitude below this"),
            mekf_converged_rate: d.real("mekf_converged_rate", Parameter, p.mekf_converged_rate_rad_s, rads.min(0.0),
                "Handover needs the MEKF 3 sigma rate below this"),
            mekf_reinit_angle: d.real("mekf_reinit_angle", Parameter, p.mekf_reinit_angle_rad, rad.min(0.0),
                "Re-initialise the MEKF when it disagrees with the q-method by more than this on 3 star sets"),
        }
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(GncFmu { gnc: None, tracker: SampleTracker::default() })
    }

    fn setup(&mut self, v: &Vars, values: &mut Values, t_start: f64, log: &mut Log) -> Result<(), String> {
        let params = read_params(v, values)?;
        let mut gnc = Gnc::new(params).map_err(|e| e.to_string())?;
        self.tracker = SampleTracker::default();
        let _ = self.tracker.update(values, v);
        let meas = measurements(v, values, true, true);
        write_outputs(v, values, gnc.initialize(t_start, &meas));
        forward_events(&mut gnc, log);
        self.gnc = Some(gnc);
        Ok(())
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), String> {
        let (mag_new, st_new) = self.tracker.update(values, v);
        let meas = measurements(v, values, mag_new, st_new);
        let gnc = self.gnc.as_mut().ok_or("the GNC is not initialised")?;
        write_outputs(v, values, gnc.step(t, h, &meas));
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
}

export_fmi2!(GncFmu);
