//! Closed-loop runs of the GNC on the simple truth model of `sim/` (MISSION.md default
//! scenario). The goals asserted are MISSION.md's "our goal on the default scenario".

mod sim;

use adcs_gnc::GncParams;
use sim::{run, Scenario};

const T_ORB: f64 = 5676.8;

fn print(tag: &str, m: &sim::Metrics) {
    eprintln!(
        "{tag}: detumble {:.3} orb, |w|<=5e-3 {:.3} orb, handover {:.3} orb, APE {:.4} deg, RPE {:.2e} deg/s, \
         AD {:.2e} deg, rate err {:.2e} rad/s, AD(detumble) {:.2e} deg, |h|max {:.3} Nms, mtq sat {:.3}, n {}, \
         h(handover) {:+.3} Nms, |H|(handover) {:.3} Nms, h(end) {:+.3} Nms, APE>0.5 until HO+{:.0} s = {:.3} orb, rw sat {:.4}, rw h-limited {}",
        m.detumble_time_s / T_ORB,
        m.rate_5e3_time_s / T_ORB,
        m.handover_time_s / T_ORB,
        m.ape_p9973_deg,
        m.rpe_p9973_deg_s,
        m.ad_error_p9973_deg,
        m.rate_error_p9973_rad_s,
        m.ad_error_detumble_p9973_deg,
        m.rw_h_max_abs_nms,
        m.mtq_saturated_fraction,
        m.pointing_samples,
        m.rw_h_at_handover_nms,
        m.h_total_at_handover_nms,
        m.rw_h_end_nms,
        m.ape_settle_s,
        (m.handover_time_s + m.ape_settle_s) / T_ORB,
        m.rw_torque_saturated_fraction,
        m.rw_momentum_limited_steps
    );
}

fn assert_pointing_goals(m: &sim::Metrics) {
    assert!(m.pointing_samples > 10_000, "{} samples", m.pointing_samples);
    assert!(m.ape_p9973_deg < 0.5, "APE {}", m.ape_p9973_deg);
    assert!(m.rpe_p9973_deg_s < 0.005, "RPE {}", m.rpe_p9973_deg_s);
    assert!(m.ad_error_p9973_deg < 0.01, "AD {}", m.ad_error_p9973_deg);
    assert!(m.rate_error_p9973_rad_s < 1e-5, "rate error {}", m.rate_error_p9973_rad_s);
}

/// Truth: the simple truth model of `sim/` over 3 orbits with the default parameters, i.e.
/// wheel-assisted detumbling (`detumble_wheel_gain` = 5 N m s/rad, budget
/// `detumble_wheel_h_max` = 4 N m s scaled by the system momentum: 1.6 N m s for this tip-off)
/// and the momentum dump before the slew (`pointing_unload_h` = 0.3 N m s). Limits: MISSION.md's
/// goals — detumbling (‖ω‖ ≤ 0.05 rad/s) ≤ 0.9 orbit (achieved 0.858), ‖ω‖ ≤ 5e-3 rad/s and
/// handover ≤ 1.75 orbit (1.428 / 1.433); APE < 0.5°, RPE < 0.005 °/s, AD < 0.01°, rate error
/// < 1e-5 rad/s as 99.73th percentiles from 6500 s after the handover. That window start covers
/// the dump of the ≈ 1.8 N m s body + wheel hold at the handover and the slew after it: the APE
/// is last above 0.5° at handover + 4552 s, so the window starts 1948 s after the settling. The
/// wheel: never at its momentum limit, |h_rw| ≤ 3 N m s (1.79 achieved), the dump logged and
/// ended; the time to fine pointing (APE ≤ 0.5° for good) ≤ 2.7 orbits (2.235 achieved; 2.150
/// with the plain B-dot, see `plain_bdot_default_scenario`).
#[test]
fn default_scenario_meets_goals() {
    let sc = Scenario { settle_s: 6500.0, ..Default::default() };
    let m = run(&sc, GncParams::default());
    print("default", &m);
    for e in &m.events {
        eprintln!("  event: {e}");
    }
    assert!(m.detumble_time_s <= 0.9 * T_ORB, "detumble {} s", m.detumble_time_s);
    assert!(m.rate_5e3_time_s <= 1.75 * T_ORB, "|w| <= 5e-3 at {} s", m.rate_5e3_time_s);
    assert!(m.handover_time_s <= 1.75 * T_ORB, "handover {} s", m.handover_time_s);
    assert_pointing_goals(&m);
    assert!(m.ape_settle_s < 6500.0, "APE > 0.5 deg until handover + {} s", m.ape_settle_s);
    assert!(
        m.handover_time_s + m.ape_settle_s <= 2.7 * T_ORB,
        "fine pointing from {} s",
        m.handover_time_s + m.ape_settle_s
    );
    assert_eq!(m.rw_momentum_limited_steps, 0);
    assert!(m.rw_h_max_abs_nms < 3.0, "wheel {}", m.rw_h_max_abs_nms);
    assert!(
        m.events.iter().any(|e| e.contains("dumping the momentum"))
            && m.events.iter().any(|e| e.contains("slew starts")),
        "{:?}",
        m.events
    );
}

/// Truth: as `default_scenario_meets_goals` with the plain B-dot (`detumble_wheel_gain` = 0:
/// the wheel idle in DETUMBLE). It does NOT reach MISSION.md's 0.9 / 1.75 orbit detumbling goals
/// on this model (1.009 / 1.868 orbits with the per-axis saturation and the rate form of the
/// B-dot; 1.006 / 1.824 with the filtered derivative throughout; 1.242 / 2.022
/// when it scaled the dipole, see README "Tuning"): the limits asserted are what it achieves,
/// with 5 % margin; the wheel holds nothing at the handover, so no momentum dump, and the
/// pointing goals hold from 4000 s after the handover (APE last above 0.5° at + 1602 s).
#[test]
fn plain_bdot_default_scenario() {
    let sc = Scenario { settle_s: 4000.0, ..Default::default() };
    let m = run(&sc, GncParams { detumble_wheel_gain_nms: 0.0, ..Default::default() });
    print("plain B-dot", &m);
    assert!(m.detumble_time_s <= 1.06 * T_ORB, "detumble {} s", m.detumble_time_s);
    assert!(m.handover_time_s <= 1.92 * T_ORB, "handover {} s", m.handover_time_s);
    assert_eq!(m.rw_h_at_handover_nms, 0.0);
    assert!(!m.events.iter().any(|e| e.contains("dumping")), "{:?}", m.events);
    assert_pointing_goals(&m);
    assert!(m.rw_h_max_abs_nms < 0.5 * 18.0, "wheel {}", m.rw_h_max_abs_nms);
}

/// The tuning study behind the B-dot defaults, wheel idle (run with `-- --ignored --nocapture`).
#[test]
#[ignore]
fn tuning_study_bdot() {
    for &k in &[0.0, 0.5, 1.0, 2.0, 4.0, 8.0] {
        for &tau in &[0.2, 0.5, 1.0, 2.0] {
            let sc = Scenario { stop_at_rate: Some(4e-3), duration_s: 2.2 * T_ORB, ..Default::default() };
            let p = GncParams {
                bdot_gain_nms: k,
                bdot_tau_s: tau,
                handover_rate_rad_s: 1e-9,
                detumble_wheel_gain_nms: 0.0,
                ..Default::default()
            };
            let m = run(&sc, p);
            print(&format!("bdot k={k} tau={tau}"), &m);
        }
    }
}

/// Pointing alone: start slow (2e-3 rad/s) at a 120° error, trace the slew.
#[test]
#[ignore]
fn tuning_study_pointing_trace() {
    let ang: f64 = std::env::var("ANG0").map(|s| s.parse().unwrap()).unwrap_or(120.0);
    let a0 = adcs_core::attitude::dcm_from_rotation_vector(
        &(nalgebra::Vector3::new(1.0, -2.0, 0.5).normalize() * ang.to_radians()),
    );
    let w0: f64 = std::env::var("W0").map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    let sc = Scenario {
        omega0: nalgebra::Vector3::new(w0, -w0, w0),
        a0,
        duration_s: 1.5 * T_ORB,
        settle_s: 3000.0,
        trace_every_s: Some(200.0),
        ..Default::default()
    };
    let mut p = GncParams::default();
    if let Ok(v) = std::env::var("KPXY") {
        let kp: f64 = v.parse().unwrap();
        p.kp.x = kp;
        p.kp.y = kp;
        p.kd.x = 2.0 * (kp * 70.0f64).sqrt();
        p.kd.y = p.kd.x;
    }
    if let Ok(v) = std::env::var("KU") {
        p.unload_gain_1_s = v.parse().unwrap();
    }
    let m = run(&sc, p);
    print("pointing", &m);
}

/// Pointing gain grid from a 120° initial error at 2e-3 rad/s (ζ = 1 on X/Y).
#[test]
#[ignore]
fn tuning_study_pointing_grid() {
    let a0 = adcs_core::attitude::dcm_from_rotation_vector(
        &(nalgebra::Vector3::new(1.0, -2.0, 0.5).normalize() * 120f64.to_radians()),
    );
    let kps: Vec<f64> = std::env::var("KPS")
        .map(|s| s.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or(vec![0.01, 0.02, 0.04]);
    let zeta: f64 = std::env::var("ZETA").map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let ku: f64 = std::env::var("KU").map(|s| s.parse().unwrap()).unwrap_or(2e-3);
    let rl: f64 = std::env::var("RL").map(|s| s.parse().unwrap()).unwrap_or(1e-3);
    for &kp in &kps {
        let kd = 2.0 * zeta * (kp * 70.0f64).sqrt();
        let sc = Scenario {
            omega0: nalgebra::Vector3::new(1e-3, -1e-3, 1e-3),
            a0,
            duration_s: 2.0 * T_ORB,
            settle_s: 4000.0,
            ..Default::default()
        };
        let mut p = GncParams::default();
        p.kp.x = kp;
        p.kp.y = kp;
        p.kd.x = kd;
        p.kd.y = kd;
        p.unload_gain_1_s = ku;
        if let Ok(v) = std::env::var("MU") {
            p.alloc_wheel_weight = v.parse().unwrap();
        }
        p.pointing_rate_limit_rad_s.x = rl;
        p.pointing_rate_limit_rad_s.y = rl;
        let m = run(&sc, p);
        print(&format!("kp_xy={kp} kd_xy={kd:.3} ku={ku} rl={rl}"), &m);
    }
}

/// The default scenario with a trace (run with `-- --ignored --nocapture`).
#[test]
#[ignore]
fn default_scenario_trace() {
    let sc = Scenario {
        trace_every_s: Some(300.0),
        settle_s: std::env::var("SETTLE").map(|s| s.parse().unwrap()).unwrap_or(2000.0),
        ..Default::default()
    };
    let mut p = GncParams::default();
    if let Ok(v) = std::env::var("RL") {
        let r: f64 = v.parse().unwrap();
        p.pointing_rate_limit_rad_s.x = r;
        p.pointing_rate_limit_rad_s.y = r;
    }
    if let Ok(v) = std::env::var("KW") {
        p.detumble_wheel_gain_nms = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("HCAP") {
        p.detumble_wheel_h_max_nms = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("KU") {
        p.unload_gain_1_s = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("MU") {
        p.alloc_wheel_weight = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("HUNLOAD") {
        p.pointing_unload_h_nms = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("BDOTK") {
        p.bdot_gain_nms = v.parse().unwrap();
    }
    let m = run(&sc, p);
    print("default", &m);
    for e in &m.events {
        eprintln!("  event: {e}");
    }
}

/// Wheel-assisted detumbling grid: k_w (`detumble_wheel_gain`) × momentum budget
/// (`detumble_wheel_h_max`), full 3-orbit runs (run with `-- --ignored --nocapture`;
/// KWS / HCAPS override the grid, comma-separated).
#[test]
#[ignore]
fn tuning_study_wheel_assist() {
    let list = |name: &str, def: Vec<f64>| -> Vec<f64> {
        std::env::var(name).map(|s| s.split(',').map(|x| x.parse().unwrap()).collect()).unwrap_or(def)
    };
    let kws = list("KWS", vec![0.05, 0.2, 1.0, 5.0]);
    let caps = list("HCAPS", vec![0.5, 1.0, 2.0, 4.0, 8.0]);
    for &kw in &kws {
        for &cap in &caps {
            let sc = Scenario {
                settle_s: std::env::var("SETTLE").map(|s| s.parse().unwrap()).unwrap_or(3000.0),
                ..Default::default()
            };
            let mut p = GncParams { detumble_wheel_gain_nms: kw, detumble_wheel_h_max_nms: cap, ..Default::default() };
            if let Ok(v) = std::env::var("HUNLOAD") {
                p.pointing_unload_h_nms = v.parse().unwrap();
            }
            if let Ok(v) = std::env::var("BDOTK") {
                p.bdot_gain_nms = v.parse().unwrap();
            }
            let m = run(&sc, p);
            print(&format!("kw={kw} cap={cap}"), &m);
        }
    }
}

/// Robustness of the wheel-assisted detumbling: seeds (sensor noise, star sky) and the signs
/// of the initial rate (run with `-- --ignored --nocapture`; KW / HCAP override the defaults).
#[test]
#[ignore]
fn robustness_study_wheel_assist() {
    let mut p = GncParams::default();
    if let Ok(v) = std::env::var("KW") {
        p.detumble_wheel_gain_nms = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("HCAP") {
        p.detumble_wheel_h_max_nms = v.parse().unwrap();
    }
    let signs = [(1.0, 1.0, 1.0), (1.0, -1.0, 1.0), (-1.0, 1.0, 1.0), (1.0, 1.0, -1.0)];
    for seed in 1..=3u64 {
        for &(sx, sy, sz) in &signs {
            let sc = Scenario {
                seed,
                omega0: nalgebra::Vector3::new(0.08 * sx, 0.08 * sy, 0.08 * sz),
                settle_s: 3000.0,
                ..Default::default()
            };
            let m = run(&sc, p.clone());
            print(&format!("seed={seed} w0 signs=({sx},{sy},{sz})"), &m);
        }
    }
}
