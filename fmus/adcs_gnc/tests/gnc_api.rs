//! The top-level API: initialise/step timing, serde state round trip, bad input.

use adcs_core::attitude::{dcm_from_rotation_vector, principal_angle};
use adcs_gnc::{Gnc, GncParams, Measurements, Mode};
use nalgebra::{Matrix3, Vector3};

fn stars() -> [Vector3<f64>; 4] {
    [
        Vector3::new(0.1, 0.2, 1.0).normalize(),
        Vector3::new(-0.3, 0.1, 1.0).normalize(),
        Vector3::new(0.2, -0.35, 1.0).normalize(),
        Vector3::new(-0.1, -0.1, 1.0).normalize(),
    ]
}

/// Exact measurements of a body at attitude `a` rotating at `w` (about +Z) at time t.
fn meas(a: &Matrix3<f64>, t: f64) -> Measurements {
    let s = stars();
    let mut m = Measurements {
        mag_b_t: a * Vector3::new(2e-5, -1e-5, 2.5e-5),
        mag_valid: true,
        mag_new: true,
        st_n: 4,
        st_new: true,
        h_rw_nms: 0.0,
        r_n_m: Vector3::new(6878e3 * (1e-3 * t).cos(), 6878e3 * (1e-3 * t).sin(), 0.0),
        ..Default::default()
    };
    for (k, s_k) in s.iter().enumerate() {
        m.st_s_b[k] = *s_k;
        m.st_v_n[k] = a.transpose() * s_k;
    }
    m
}

/// Truth: exact star vectors of a known attitude ⇒ A_BN_qm equals it (< 1e-9 rad) at t = 0,
/// the MEKF starts from it, mode DETUMBLE.
#[test]
fn initialize_takes_the_q_method() {
    let a = dcm_from_rotation_vector(&Vector3::new(0.3, -0.2, 1.1));
    // the hand-made field is not the onboard dipole: keep it out of the filter here
    let mut g = Gnc::new(GncParams { mekf_use_mag: false, ..Default::default() }).unwrap();
    let o = g.initialize(0.0, &meas(&a, 0.0)).clone();
    assert!(o.qm_valid && o.mekf_initialised);
    assert!(principal_angle(&o.a_bn_qm, &a) < 1e-9);
    assert!(principal_angle(&o.a_bn_est, &a) < 1e-9);
    assert_eq!(o.mode, Mode::Detumble);
    let ev = g.take_events();
    assert!(ev.iter().any(|e| e.contains("MEKF initialised")), "{ev:?}");
}

/// The measurements at `t` of the test tumble: the body turned from the identity by the rotation
/// vector (0.01, −0.02, 0.015) rad/s · t.
fn tumble_meas(t: f64) -> Measurements {
    meas(&dcm_from_rotation_vector(&(Vector3::new(0.01, -0.02, 0.015) * t)), t)
}

/// Initialises `g` at the identity and flies `steps` steps of 0.1 s of the test tumble; the time
/// reached.
fn initialize_and_tumble(g: &mut Gnc, steps: usize) -> f64 {
    g.initialize(0.0, &meas(&Matrix3::identity(), 0.0));
    let mut t = 0.0;
    for _ in 0..steps {
        g.step(t, 0.1, &tumble_meas(t + 0.1));
        t += 0.1;
    }
    t
}

/// Truth: a serialised state continues bit for bit like the original (postcard round trip).
#[test]
fn serde_round_trip_is_bit_identical() {
    let mut g = Gnc::new(GncParams::default()).unwrap();
    let mut t = initialize_and_tumble(&mut g, 50);
    let bytes = postcard::to_stdvec(&g).unwrap();
    let mut g2: Gnc = postcard::from_bytes(&bytes).unwrap();
    for _ in 0..50 {
        let m = tumble_meas(t + 0.1);
        let o1 = g.step(t, 0.1, &m).clone();
        let o2 = g2.step(t, 0.1, &m).clone();
        assert_eq!(o1, o2);
        t += 0.1;
    }
    assert_eq!(postcard::to_stdvec(&g).unwrap(), postcard::to_stdvec(&g2).unwrap());
}

/// Truth: the brief's safe commands — fewer than 2 stars: qm_valid false, logged; zero or NaN
/// field: zero dipole, logged; NaN everything: no panic, finite outputs; tiny and invalid h.
#[test]
fn bad_input_gives_safe_commands() {
    let mut g = Gnc::new(GncParams::default()).unwrap();
    // nothing valid at all: no attitude, zero dipole, zero wheel torque
    let nan = Vector3::repeat(f64::NAN);
    let bad = Measurements {
        mag_b_t: nan,
        mag_valid: true,
        mag_new: true,
        st_n: 4,
        st_s_b: [nan; 4],
        st_v_n: [nan; 4],
        st_new: true,
        h_rw_nms: f64::NAN,
        r_n_m: nan,
    };
    let o = g.initialize(0.0, &bad).clone();
    assert!(!o.qm_valid && !o.mekf_initialised);
    assert_eq!(o.m_cmd_b_am2, Vector3::zeros());
    assert_eq!(o.rw_torque_cmd_nm, 0.0);
    let ev = g.take_warnings();
    assert!(ev.len() >= 4, "{ev:?}");
    assert!(ev.iter().any(|e| e.contains("0 valid star")), "{ev:?}");

    // one star only
    let a = Matrix3::identity();
    let mut m = meas(&a, 0.1);
    m.st_n = 1;
    let o = g.step(0.0, 0.1, &m).clone();
    assert!(!o.qm_valid && !o.mekf_initialised);
    // the few-stars condition is still the same occurrence: not logged again
    assert!(!g.take_warnings().iter().any(|e| e.contains("valid star")));

    // good stars, then a zero field
    let o = g.step(0.1, 0.1, &meas(&a, 0.2)).clone();
    assert!(o.qm_valid && o.mekf_initialised);
    let mut m = meas(&a, 0.3);
    m.mag_b_t = Vector3::zeros();
    let o = g.step(0.2, 0.1, &m).clone();
    assert_eq!(o.m_cmd_b_am2, Vector3::zeros());
    assert!(g.take_warnings().iter().any(|e| e.contains("magnetometer sample refused")));
    // mag_valid false: same, and the message says the flag is the reason, not the value
    // (issue #15: it printed the allowed range of |b| for a field that was in range)
    g.step(0.3, 0.1, &meas(&a, 0.4));
    let mut m = meas(&a, 0.5);
    m.mag_valid = false;
    assert_eq!(g.step(0.4, 0.1, &m).m_cmd_b_am2, Vector3::zeros());
    let w = g.take_warnings();
    let refused: Vec<&String> = w.iter().filter(|e| e.contains("magnetometer sample refused")).collect();
    assert_eq!(refused.len(), 1, "{w:?}");
    assert!(refused[0].contains("mag_valid = false") && !refused[0].contains("allowed"), "{w:?}");

    // tiny steps work, invalid steps are refused without change
    let mut t = 0.4;
    for _ in 0..10 {
        let o = g.step(t, 1e-16, &meas(&a, t + 1e-16)).clone();
        assert!(o.m_cmd_b_am2.iter().all(|x| x.is_finite()));
        assert!(o.a_bn_est.iter().all(|x| x.is_finite()));
        t += 1e-16;
    }
    let before = g.outputs().clone();
    assert_eq!(g.step(t, 0.0, &meas(&a, t)), &before);
    assert_eq!(g.step(t, f64::NAN, &meas(&a, t)), &before);
    assert!(g.take_warnings().iter().any(|e| e.contains("step refused")));
}

/// Truth: ICD — inertia or gains not positive are refused at construction with the variable name.
#[test]
fn new_refuses_bad_parameters() {
    let mut p = GncParams::default();
    p.kp[0] = -1.0;
    let e = Gnc::new(p).unwrap_err();
    assert_eq!(e.variable, "kp[1]");
    let p = GncParams { inertia_b_kg_m2: Matrix3::zeros(), ..Default::default() };
    assert_eq!(Gnc::new(p).unwrap_err().variable, "J");
}

/// Truth: B-dot sign in the closed call — a body spinning about +Z in a fixed inertial field
/// gets a dipole whose torque opposes the spin (ω·(m × b) < 0).
#[test]
fn detumble_command_dissipates() {
    let mut g = Gnc::new(GncParams::default()).unwrap();
    let w = Vector3::new(0.0, 0.0, 0.05);
    let b_n = Vector3::new(2e-5, 0.0, 1e-5);
    let mut t = 0.0;
    let mk = |t: f64| {
        let a = dcm_from_rotation_vector(&(w * t));
        Measurements { mag_b_t: a * b_n, mag_valid: true, mag_new: true, ..Default::default() }
    };
    g.initialize(0.0, &mk(0.0));
    for _ in 0..100 {
        g.step(t, 0.1, &mk(t + 0.1));
        t += 0.1;
    }
    let o = g.outputs();
    let b = dcm_from_rotation_vector(&(w * t)) * b_n;
    assert!(w.dot(&o.m_cmd_b_am2.cross(&b)) < 0.0);
    assert_eq!(o.rw_torque_cmd_nm, 0.0);
}

/// Parameters of the wheel-assist tests on a slow spin: stars only, a budget of 0.2 N m s, the
/// actuators' limits tiny (the scripted motion does not feel the commands), no handover.
fn slow_spin_params() -> GncParams {
    GncParams {
        mekf_use_mag: false,
        detumble_wheel_h_max_nms: 0.2,
        mtq_max_am2: 1e-9,
        rw_torque_max_nm: 1e-9,
        handover_rate_rad_s: 1e-3,
        ..Default::default()
    }
}

/// Truth: the wheel assist of DETUMBLE through `Gnc` — a body spinning at 0.01 rad/s about +Z
/// (a principal axis, so the scripted motion is torque-free; actuator limits set tiny so that
/// the commands do not matter for it), exact stars. The wheel command is zero until the MEKF
/// rate 3σ is below `mekf_converged_rate`, then exactly `bdot::wheel_assist_torque` of the
/// estimated ω_z (here the clamp +rw_torque_max, since k_w ω_z ≫ it), zero at the momentum
/// budget, and always zero with `detumble_wheel_gain` = 0 (plain B-dot). Exact. (The budget,
/// 0.2 N m s here, is granted in full since the system momentum exceeds three times it.)
#[test]
fn wheel_assist_in_detumble() {
    let w = Vector3::new(0.0, 0.0, 0.01);
    let run = |gain: f64, h_rw: f64| {
        let p = GncParams {
            detumble_wheel_gain_nms: gain,
            // a budget granted whole: the momentum of the spin, 0.62 N m s, is above
            // detumble_assist_h[2] (`momentum::Estimate::wheel_assist_budget`)
            detumble_assist_h_nms: [0.4, 0.6],
            ..slow_spin_params()
        };
        let tmax = p.rw_torque_max_nm;
        let cap = p.detumble_wheel_h_max_nms;
        let mut g = Gnc::new(p).unwrap();
        let mk = |t: f64| {
            let mut m = meas(&dcm_from_rotation_vector(&(w * t)), t);
            m.h_rw_nms = h_rw;
            m
        };
        g.initialize(0.0, &mk(0.0));
        let mut converged_once = false;
        let mut t = 0.0;
        for _ in 0..600 {
            let o = g.step(t, 0.1, &mk(t + 0.1)).clone();
            t += 0.1;
            assert_eq!(o.mode, Mode::Detumble);
            let converged = g.mekf().rate_3sigma_rad_s() < 1e-3;
            let expect = if gain > 0.0 && converged {
                adcs_gnc::bdot::wheel_assist_torque(gain, o.omega_bn_b_est_rad_s.z, h_rw, tmax, cap)
            } else {
                0.0
            };
            assert_eq!(o.rw_torque_cmd_nm, expect, "t = {t}");
            converged_once |= converged;
        }
        assert!(converged_once);
        assert!((g.outputs().omega_bn_b_est_rad_s - w).norm() < 1e-5);
        g.outputs().rw_torque_cmd_nm
    };
    assert_eq!(run(5.0, 0.0), 1e-9);
    assert_eq!(run(5.0, 2.5), 0.0);
    assert_eq!(run(5.0, 0.2), 0.0);
    assert_eq!(run(5.0, -2.5), 1e-9);
    assert_eq!(run(0.0, 0.0), 0.0);
}

/// Truth: the budget a long detumbling grows (`detumble_assist_t`), by hand — a spin of 0.01
/// rad/s about +Z (0.62 N m s, below `detumble_assist_h[1]`, so the momentum rule grants
/// nothing), exact stars, the wheel reporting 0.1 N m s. With (t₀, t₁) = (100, 140) s and
/// b = 0.2 N m s the budget is b·clamp((τ − 100)/40, 0, 1), τ the time since the start: the
/// wheel command is zero while it is below |h_rw| (τ ≤ 120 s; the MEKF has converged by then),
/// and from there exactly `bdot::wheel_assist_torque` with that budget, and one event says so.
/// Exact.
#[test]
fn a_long_detumbling_grows_the_wheel_budget() {
    late_budget_by_hand(0.0);
}

/// The same from a start time of one day (`Gnc::initialize` at t = 86 400 s, as an importer's
/// startTime): the detumbling's duration is counted from the start, not from t = 0, so nothing
/// changes (before, the budget was full at the first step).
#[test]
fn the_detumbling_is_timed_from_the_start_time() {
    late_budget_by_hand(86_400.0);
}

fn late_budget_by_hand(t_start: f64) {
    let w = Vector3::new(0.0, 0.0, 0.01);
    let p = GncParams { detumble_assist_t_s: [100.0, 140.0], ..slow_spin_params() };
    let (gain, tmax) = (p.detumble_wheel_gain_nms, p.rw_torque_max_nm);
    let mut g = Gnc::new(p).unwrap();
    let h_rw = 0.1;
    let mk = |tau: f64| {
        let mut m = meas(&dcm_from_rotation_vector(&(w * tau)), t_start + tau);
        m.h_rw_nms = h_rw;
        m
    };
    g.initialize(t_start, &mk(0.0));
    let (mut t, mut nonzero) = (t_start, 0);
    for k in 1..=2000 {
        let tau = k as f64 * 0.1;
        let o = g.step(t, 0.1, &mk(tau)).clone();
        t = t_start + tau;
        assert_eq!(o.mode, Mode::Detumble);
        if tau < 90.0 {
            continue;
        }
        assert!(g.mekf().rate_3sigma_rad_s() < 1e-3, "tau = {tau}");
        let budget = 0.2 * ((tau - 100.0) / 40.0).clamp(0.0, 1.0);
        let expect = adcs_gnc::bdot::wheel_assist_torque(gain, o.omega_bn_b_est_rad_s.z, h_rw, tmax, budget);
        assert_eq!(o.rw_torque_cmd_nm, expect, "tau = {tau}");
        if tau <= 120.0 - 1e-6 {
            assert_eq!(o.rw_torque_cmd_nm, 0.0, "tau = {tau}");
        } else if o.rw_torque_cmd_nm != 0.0 {
            nonzero += 1;
        }
    }
    assert!(nonzero > 700, "{nonzero}");
    let events = g.take_events().join("\n");
    assert_eq!(events.matches("detumble_assist_t[1] = 100.0 s").count(), 1, "{events}");
}

/// Truth: the momentum dump before the slew through `Gnc` — a body at rest (exact stars), the
/// wheel reporting 2 N m s > `pointing_unload_h` at the handover: the switch is followed by the
/// dump (event, `momentum_dump` output), whose dipole stays within ±30 A m² and whose wheel
/// command takes the magnetic Z torque (the body feels −k_z ω_z about Z: `tau_demand` z, 1e-12);
/// when the tachometer reports 0.1 N m s the slew starts (event, flag cleared, PD demand again).
/// The body is upside down (160° about X), so the wheel keeps nothing along the target's Z and
/// the whole momentum is to dump.
#[test]
fn momentum_dump_before_the_slew() {
    let p = GncParams { mekf_use_mag: false, handover_dwell_s: 1.0, ..Default::default() };
    let mut g = Gnc::new(p).unwrap();
    let a = dcm_from_rotation_vector(&Vector3::new(2.8, -0.3, 0.2));
    let mk = |t: f64, h: f64| {
        let mut m = meas(&a, t);
        m.h_rw_nms = h;
        m
    };
    g.initialize(0.0, &mk(0.0, 2.0));
    let mut t = 0.0;
    let mut dumping_steps = 0;
    for _ in 0..3000 {
        let o = g.step(t, 0.1, &mk(t + 0.1, 2.0)).clone();
        t += 0.1;
        if o.mode == Mode::Pointing {
            assert!(o.momentum_dump);
            let b = mk(t, 2.0).mag_b_t;
            let m = o.m_cmd_b_am2;
            // the dump's dipole (cross-product law, each axis clamped to ±mtq_max)
            assert!(m.norm() > 0.0 && m.amax() <= 30.0, "{m:?}");
            let _ = &b;
            let mz = m.cross(&b).z;
            assert!((mz - o.rw_torque_cmd_nm - o.tau_demand_b_nm.z).abs() <= 1e-12 * mz.abs().max(1e-9));
            dumping_steps += 1;
            if dumping_steps == 5 {
                break;
            }
        }
    }
    assert_eq!(dumping_steps, 5, "no handover");
    let ev = g.take_events();
    assert!(
        ev.iter().any(|e| e.contains("DETUMBLE -> POINTING")) && ev.iter().any(|e| e.contains("dumping the momentum")),
        "{ev:?}"
    );
    let o = g.step(t, 0.1, &mk(t + 0.1, 0.1)).clone();
    assert!(!o.momentum_dump && o.mode == Mode::Pointing);
    let ev = g.take_events();
    assert!(ev.iter().any(|e| e.contains("slew starts")), "{ev:?}");
}

/// Issue 16: with IGRF-14 on the IERS Earth onboard, a serialised state (the Earth orientation's
/// cache is not part of it) continues bit for bit and is accepted by `check_restored` at its time;
/// other onboard world parameters are refused.
#[test]
fn igrf_on_the_iers_earth_round_trips_and_restores() {
    use adcs_core::earth::EarthModel;
    use adcs_gnc::GncField;
    let params = GncParams { field_model: GncField::Igrf, earth_orientation: EarthModel::Iers, ..Default::default() };
    let mut g = Gnc::new(params.clone()).unwrap();
    assert!(g.bdot_gain_nms() > 0.0);
    let mut t = initialize_and_tumble(&mut g, 50);
    let mut g2: Gnc = postcard::from_bytes(&postcard::to_stdvec(&g).unwrap()).unwrap();
    assert_eq!(g2.check_restored(&params, t), Ok(()));
    for other in [
        GncParams { earth_orientation: EarthModel::Seed, ..params.clone() },
        GncParams { field_degree: 12, ..params.clone() },
        GncParams { epoch_jd_utc: params.epoch_jd_utc + 1.0, ..params.clone() },
    ] {
        assert!(g2.check_restored(&other, t).unwrap_err().contains("parameters or derived values differ"));
    }
    for _ in 0..50 {
        let m = tumble_meas(t + 0.1);
        assert_eq!(g.step(t, 0.1, &m).clone(), g2.step(t, 0.1, &m).clone());
        t += 0.1;
    }
    assert_eq!(postcard::to_stdvec(&g).unwrap(), postcard::to_stdvec(&g2).unwrap());
}
