//! Plant-level tests through the public API only: conservation laws, stability of spins, an
//! independent integration, wheel physics, stepping rules, validation and determinism.
//! Each test states its tolerance and where its truth comes from.

#![allow(clippy::field_reassign_with_default)]

use adcs_core::attitude::{dcm_from_rotation_vector, orthonormality_error, principal_angle};
use adcs_core::constants::{MU_EARTH_M3_S2, OMEGA_EARTH_RAD_S, R_FIELD_REF_M};
use adcs_core::quaternion::Quat;
use adcs_plant::{Plant, PlantCommand, PlantField, PlantOutputs, PlantParams};
use nalgebra::{Matrix3, Vector3, Vector4};

/// 3 orbits of the default scenario (MISSION.md).
const THREE_ORBITS_S: f64 = 17_030.0;
const COMM_STEP_S: f64 = 0.1;
/// Required by the brief: relative drift of |H| and E_kin, DCM orthonormality and det.
const DRIFT_TOL: f64 = 1e-9;
const DCM_TOL: f64 = 1e-12;

fn torque_free(omega0: Vector3<f64>) -> PlantParams {
    let mut p = PlantParams::default();
    p.gravity_gradient = false;
    p.residual_dipole = false;
    p.omega0_bn_b_rad_s = omega0;
    p
}

fn steps(duration_s: f64, h_s: f64) -> usize {
    (duration_s / h_s).round() as usize
}

struct Drift {
    h_abs: f64,
    h_vec: f64,
    e: f64,
}

/// Runs torque-free for 3 orbits, asserting the DCM at every step; returns the worst drifts.
fn run_torque_free(omega0: Vector3<f64>) -> Drift {
    let mut plant = Plant::new(torque_free(omega0)).unwrap();
    let o0 = plant.outputs();
    let (h0, e0) = (o0.h_total_n_nms, o0.e_kin_j);
    let mut d = Drift { h_abs: 0.0, h_vec: 0.0, e: 0.0 };
    for k in 0..steps(THREE_ORBITS_S, COMM_STEP_S) {
        plant.step(COMM_STEP_S, &PlantCommand::default());
        let o = plant.outputs();
        let ortho = orthonormality_error(&o.a_bn);
        let det = (o.a_bn.determinant() - 1.0).abs();
        assert!(ortho < DCM_TOL && det < DCM_TOL, "step {k}: ‖AAᵀ−I‖ = {ortho:e}, |det−1| = {det:e}");
        d.h_abs = d.h_abs.max((o.h_total_n_nms.norm() - h0.norm()).abs() / h0.norm());
        d.h_vec = d.h_vec.max((o.h_total_n_nms - h0).norm() / h0.norm());
        d.e = d.e.max((o.e_kin_j - e0).abs() / e0);
    }
    d
}

/// Truth: torque-free rigid body (Euler): H_N and E are constants of motion; the DCM stays a
/// rotation. Tolerance 1e-9 (drift), 1e-12 (DCM, every step). Measured (README): |H| 1.2e-13,
/// H_N 1.1e-11, E 2.7e-13, ‖AAᵀ−I‖ < 1e-15.
#[test]
fn torque_free_conserves_momentum_energy_and_dcm_over_three_orbits() {
    let d = run_torque_free(Vector3::new(0.08, 0.08, 0.08));
    assert!(d.h_abs < DRIFT_TOL && d.e < DRIFT_TOL, "|H| {:e}, E {:e}", d.h_abs, d.e);
    assert!(d.h_vec < DRIFT_TOL, "H_N {:e}", d.h_vec);
}

/// Same truth and tolerances for spins near each principal axis (same |ω| as the default).
#[test]
fn torque_free_conservation_near_each_principal_axis() {
    let w = 0.08 * 3f64.sqrt();
    for (axis, omega0) in
        [("X", Vector3::new(w, 1e-3, 1e-3)), ("Y", Vector3::new(1e-3, w, 1e-3)), ("Z", Vector3::new(1e-3, 1e-3, w))]
    {
        let d = run_torque_free(omega0);
        assert!(
            d.h_abs < DRIFT_TOL && d.e < DRIFT_TOL && d.h_vec < DRIFT_TOL,
            "{axis}: {:e} {:e} {:e}",
            d.h_abs,
            d.h_vec,
            d.e
        );
    }
}

/// Largest angle between ω and the spin axis over `duration_s`, plus samples at given times.
fn spin_deviation(axis: Vector3<f64>, duration_s: f64, sample_at_s: &[f64]) -> (f64, f64, Vec<f64>) {
    let spin = 0.1;
    let perturbation = 1e-5 * (Vector3::new(1.0, 1.0, 1.0) - axis);
    let mut plant = Plant::new(torque_free(spin * axis + perturbation)).unwrap();
    let angle = |o: &PlantOutputs| o.omega_bn_b_rad_s.normalize().dot(&axis).clamp(-1.0, 1.0).acos();
    let initial = angle(&plant.outputs());
    let mut worst: f64 = 0.0;
    let mut samples = Vec::new();
    for k in 1..=steps(duration_s, COMM_STEP_S) {
        plant.step(COMM_STEP_S, &PlantCommand::default());
        let a = angle(&plant.outputs());
        worst = worst.max(a);
        if sample_at_s.iter().any(|&t| (t - k as f64 * COMM_STEP_S).abs() < 1e-6) {
            samples.push(a);
        }
    }
    (initial, worst, samples)
}

/// Truth: the stability of torque-free rotation about principal axes (Landau & Lifshitz §37;
/// Markley & Crassidis §3.3): spin about the major (Y, 81.04) or minor (Z, 62.45) axis is
/// stable, about the intermediate axis (X, 62.46) unstable. With J_x − J_z = 0.01 kg m² the
/// minor-axis polhode is a 49:1 ellipse, so the Z deviation legitimately grows ~49× from a
/// perturbation along Y and then stays bounded; the X growth rate is
/// ω √((J_y−J_x)(J_x−J_z)/(J_y J_z)) = 6.1e-4 1/s (e-folding 1650 s).
/// Tolerances: Y ≤ 3× initial, Z ≤ 100× initial, X ≥ 1 rad and growing between 1000 s and 3000 s.
#[test]
fn spin_stable_about_major_and_minor_axes_unstable_about_intermediate() {
    let (y0, y_worst, _) = spin_deviation(Vector3::y(), THREE_ORBITS_S, &[]);
    assert!(y_worst < 3.0 * y0, "Y: initial {y0:e}, worst {y_worst:e}");
    let (z0, z_worst, _) = spin_deviation(Vector3::z(), THREE_ORBITS_S, &[]);
    assert!(z_worst < 100.0 * z0 && z_worst < 0.02, "Z: initial {z0:e}, worst {z_worst:e}");
    let (x0, x_worst, samples) = spin_deviation(Vector3::x(), THREE_ORBITS_S, &[1000.0, 3000.0]);
    assert!(x_worst > 1.0, "X: initial {x0:e}, worst {x_worst:e}");
    // e^(6.1e-4 · 2000) = 3.4: the deviation grows between the samples.
    assert!(samples[1] > 2.0 * samples[0], "X: {samples:?}");
    println!(
        "spin deviation (initial → worst over 3 orbits): Y {y0:.2e} → {y_worst:.2e}, Z {z0:.2e} → \
         {z_worst:.2e}, X {x0:.2e} → {x_worst:.2e} (at 1000 s {:.2e}, at 3000 s {:.2e})",
        samples[0], samples[1]
    );
}

// ---------------------------------------------------------------------------------------------
// An independent integration: quaternion kinematics, Cowell orbit, formulas written here.

/// State of the independent model: q (scalar-last, A(q) = A_BN), ω, h_w, r_N, v_N.
#[derive(Clone, Copy)]
struct Reference {
    q: Vector4<f64>,
    w: Vector3<f64>,
    h: f64,
    r: Vector3<f64>,
    v: Vector3<f64>,
}

impl Reference {
    fn add(&self, k: f64, d: &Reference) -> Reference {
        Reference {
            q: self.q + k * d.q,
            w: self.w + k * d.w,
            h: self.h + k * d.h,
            r: self.r + k * d.r,
            v: self.v + k * d.v,
        }
    }
}

/// Markley & Crassidis eq. 2.125 written out: A(q) = (q4² − |e|²) I − 2 q4 [e×] + 2 e eᵀ.
fn dcm_of(q: &Vector4<f64>) -> Matrix3<f64> {
    let e = Vector3::new(q[0], q[1], q[2]);
    let s = q[3];
    let ex = Matrix3::new(0.0, -e.z, e.y, e.z, 0.0, -e.x, -e.y, e.x, 0.0);
    (s * s - e.norm_squared()) * Matrix3::identity() - 2.0 * s * ex + 2.0 * e * e.transpose()
}

struct ReferenceModel {
    j: Matrix3<f64>,
    j_inv: Matrix3<f64>,
    m_total: Vector3<f64>,
    rw_torque: f64,
    m_hat_e: Vector3<f64>,
    b0: f64,
}

impl ReferenceModel {
    fn rate(&self, t: f64, s: &Reference) -> Reference {
        let a = dcm_of(&s.q);
        let rn = s.r.norm();
        // Field: tilted dipole rotating with the Earth (MISSION.md formula).
        let th = OMEGA_EARTH_RAD_S * t;
        let m = Vector3::new(
            self.m_hat_e.x * th.cos() - self.m_hat_e.y * th.sin(),
            self.m_hat_e.x * th.sin() + self.m_hat_e.y * th.cos(),
            self.m_hat_e.z,
        );
        let u = s.r / rn;
        let b_n = (R_FIELD_REF_M / rn).powi(3) * self.b0 * (3.0 * m.dot(&u) * u - m);
        let b_b = a * b_n;
        // Gravity gradient in the 3μ/r⁵ (r_B × J r_B) form.
        let r_b = a * s.r;
        let tau = 3.0 * MU_EARTH_M3_S2 / rn.powi(5) * r_b.cross(&(self.j * r_b)) + self.m_total.cross(&b_b);
        let h_b = self.j * s.w + Vector3::new(0.0, 0.0, s.h);
        let w_dot = self.j_inv * (tau - s.w.cross(&h_b) - Vector3::new(0.0, 0.0, self.rw_torque));
        // q̇ = ½ Ω(ω) q, scalar-last (Markley & Crassidis eq. 3.20).
        let e = Vector3::new(s.q[0], s.q[1], s.q[2]);
        let e_dot = 0.5 * (s.q[3] * s.w - s.w.cross(&e));
        let q_dot = Vector4::new(e_dot.x, e_dot.y, e_dot.z, -0.5 * s.w.dot(&e));
        Reference { q: q_dot, w: w_dot, h: self.rw_torque, r: s.v, v: -MU_EARTH_M3_S2 * s.r / rn.powi(3) }
    }
}

/// Runs the independent model for `duration` s at RK4 step `h`; returns the final state.
fn run_reference(p: &PlantParams, m_applied: Vector3<f64>, rw_torque: f64, duration: f64, h: f64) -> Reference {
    let (g10, g11, h11) = (p.field_g10_nt, p.field_g11_nt, p.field_h11_nt);
    let b0_nt = (g10 * g10 + g11 * g11 + h11 * h11).sqrt();
    let model = ReferenceModel {
        j: p.inertia_b_kg_m2,
        j_inv: p.inertia_b_kg_m2.try_inverse().unwrap(),
        m_total: p.m_res_b_am2 + m_applied,
        rw_torque,
        m_hat_e: Vector3::new(g11, h11, g10) / b0_nt,
        b0: b0_nt * 1e-9,
    };
    // Perigee on X_N, velocity in the plane tilted by i (Ω = ω = ν0 = 0).
    let (a, e, i) = (p.orbit.a_m, p.orbit.e, p.orbit.i_rad);
    let v_p = (MU_EARTH_M3_S2 * (1.0 + e) / (a * (1.0 - e))).sqrt();
    let mut s = Reference {
        q: Vector4::new(0.0, 0.0, 0.0, 1.0),
        w: p.omega0_bn_b_rad_s,
        h: p.h_rw0_nms,
        r: Vector3::new(a * (1.0 - e), 0.0, 0.0),
        v: v_p * Vector3::new(0.0, i.cos(), i.sin()),
    };
    let mut t = 0.0;
    for k in 1..=steps(duration, h) {
        let k1 = model.rate(t, &s);
        let k2 = model.rate(t + 0.5 * h, &s.add(0.5 * h, &k1));
        let k3 = model.rate(t + 0.5 * h, &s.add(0.5 * h, &k2));
        let k4 = model.rate(t + h, &s.add(h, &k3));
        s = s.add(h / 6.0, &k1).add(h / 3.0, &k2).add(h / 3.0, &k3).add(h / 6.0, &k4);
        s.q /= s.q.norm();
        t = k as f64 * h;
    }
    s
}

/// Truth: a separately written model (quaternion attitude, numerically integrated two-body
/// orbit, field, gravity-gradient and magnetic torques from the MISSION.md formulas) integrated
/// by RK4 at 0.005 s. Default scenario with all torques, a saturating magnetorquer command and
/// a wheel torque, 600 s of tumbling at 0.14 rad/s.
/// - The plant at its default 0.1 s internal step: attitude within 1e-6 rad, rate 2e-8 rad/s
///   (measured 1.5e-7 rad, 3.0e-9 rad/s: the plant's own RK4 truncation error at 0.1 s).
/// - The plant with h_max_internal = 0.01 s: the same model to 1e-9 rad, 5e-11 rad/s (measured
///   5e-11 rad, 6.5e-12 rad/s: the difference falls by ~3000 for a 10× finer step, so the two
///   models integrate the same equations).
/// - Wheel 1e-10 N m s, position 1e-3 m in both.
#[test]
fn agrees_with_an_independent_quaternion_integration() {
    // the reference model's field is the seed's tilted dipole on the seed's Earth
    let p = PlantParams::seed_world();
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(40.0, -10.0, 5.0), rw_torque_cmd_nm: 0.02 };
    let duration = 600.0;
    let reference = run_reference(&p, Vector3::new(30.0, -10.0, 5.0), 0.02, duration, 0.005); // 40 saturates at 30
    for (h_max, angle_tol, rate_tol) in [(0.1, 1e-6, 2e-8), (0.01, 1e-9, 5e-11)] {
        let mut params = p.clone();
        params.h_max_internal_s = h_max;
        let mut plant = Plant::new(params).unwrap();
        for _ in 0..steps(duration, COMM_STEP_S) {
            plant.step(COMM_STEP_S, &cmd);
        }
        let o = plant.outputs();
        let angle = principal_angle(&o.a_bn, &dcm_of(&reference.q));
        let dw = (o.omega_bn_b_rad_s - reference.w).norm();
        let dh = (o.h_rw_nms - reference.h).abs();
        let dr = (o.r_n_m - reference.r).norm();
        println!("h_max {h_max} s, after {duration} s: angle {angle:e} rad, ω {dw:e} rad/s, h_w {dh:e}, r {dr:e} m");
        assert!(angle < angle_tol, "h_max {h_max}: attitude differs by {angle:e} rad");
        assert!(dw < rate_tol, "h_max {h_max}: rate differs by {dw:e} rad/s");
        assert!(dh < 1e-10, "wheel differs by {dh:e} N m s");
        assert!(dr < 1e-3, "position differs by {dr:e} m");
        // Sanity: the quaternion of the core crate describes the same attitude.
        let q_core = Quat::from_dcm(&o.a_bn);
        assert!(principal_angle(&q_core.to_dcm(), &o.a_bn) < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Orbit and outputs through the plant.

/// Truth: two-body periodicity (< 1 m after one period, MISSION.md) and the elements at t = 0:
/// r = a(1 − e) along X_N, b_B = A_BN b_N, H_N = J ω0, E = ½ ω0ᵀ J ω0 (A0 = I, h_w = 0).
#[test]
fn orbit_closes_and_initial_outputs_are_consistent() {
    let p = PlantParams::default();
    let mut plant = Plant::new(p.clone()).unwrap();
    let o0 = plant.outputs();
    assert!((o0.r_n_m - Vector3::new(p.orbit.a_m * (1.0 - p.orbit.e), 0.0, 0.0)).norm() < 1e-6);
    assert_eq!(o0.b_b_t, o0.a_bn * o0.b_n_t);
    assert_eq!(o0.m_applied_b_am2, Vector3::zeros());
    assert_eq!(o0.rw_torque_applied_nm, 0.0);
    let h0 = p.inertia_b_kg_m2 * p.omega0_bn_b_rad_s;
    assert!((o0.h_total_n_nms - h0).norm() < 1e-15 * h0.norm());
    let e0 = 0.5 * p.omega0_bn_b_rad_s.dot(&h0);
    assert!((o0.e_kin_j - e0).abs() < 1e-15 * e0);
    // r̂_B = X_B, a principal axis: no gravity gradient yet; no magnetorquer command yet.
    assert_eq!(o0.tau_gg_b_nm, Vector3::zeros());
    assert!(o0.tau_res_b_nm.norm() > 0.0 && o0.tau_mtq_b_nm == Vector3::zeros());

    let period = plant.orbit_period_s();
    assert!((period - 5676.8).abs() < 0.1, "T = {period} (MISSION.md: 5676.8 s)");
    let n = (period / COMM_STEP_S).floor() as usize;
    for _ in 0..n {
        plant.step(COMM_STEP_S, &PlantCommand::default());
    }
    plant.step(period - plant.time_s(), &PlantCommand::default());
    assert!((plant.time_s() - period).abs() < 1e-9);
    let o1 = plant.outputs();
    let closure = (o1.r_n_m - o0.r_n_m).norm();
    assert!(closure < 1.0, "orbit closes to {closure} m");
    // Vis-viva at the end too.
    let (r, v) = (o1.r_n_m.norm(), o1.v_n_m_s.norm());
    let vv = MU_EARTH_M3_S2 * (2.0 / r - 1.0 / p.orbit.a_m);
    assert!((v * v - vv).abs() < 1e-12 * vv);
}

/// Truth: a start time T (an importer's startTime) is time since epoch, as MISSION.md's frames
/// are (Earth-fixed frame aligned with N at t = 0). With T one orbital period, two-body
/// periodicity puts the spacecraft back at perigee, r = a(1 − e) along X_N (1e-3 m: Kepler's
/// equation to rounding), and the Earth has turned by θ = ω_E T: the field there equals
/// R_z(θ) times the field at t = 0 of an orbit whose node is θ less (the same point of the
/// Earth-fixed frame), 1e-9 relative. The body state is the parameters' (the state at T); a start
/// time that is not finite is refused.
#[test]
fn a_start_time_puts_the_orbit_and_the_earth_where_they_are_then() {
    // the seed's Earth turns uniformly about Z_N (the IERS Earth: tests/test_plant_world.py)
    let p = PlantParams::seed_world();
    let period = Plant::new(p.clone()).unwrap().orbit_period_s();
    let plant = Plant::new_at(p.clone(), period).unwrap();
    assert_eq!(plant.time_s(), period);
    let o = plant.outputs();
    let perigee = Vector3::new(p.orbit.a_m * (1.0 - p.orbit.e), 0.0, 0.0);
    assert!((o.r_n_m - perigee).norm() < 1e-3, "{:?}", o.r_n_m - perigee);
    assert_eq!(o.omega_bn_b_rad_s, p.omega0_bn_b_rad_s);
    assert_eq!(o.h_rw_nms, p.h_rw0_nms);

    let theta = OMEGA_EARTH_RAD_S * period;
    let mut same_point = p.clone();
    same_point.orbit.raan_rad -= theta;
    let b0 = Plant::new(same_point).unwrap().outputs().b_n_t;
    let rz = Matrix3::new(theta.cos(), -theta.sin(), 0.0, theta.sin(), theta.cos(), 0.0, 0.0, 0.0, 1.0);
    let expect = rz * b0;
    assert!((o.b_n_t - expect).norm() < 1e-9 * expect.norm(), "{:?} vs {expect:?}", o.b_n_t);
    // and it is not the field at t = 0 (the Earth has turned by 1.4 rad)
    assert!((o.b_n_t - Plant::new(p.clone()).unwrap().outputs().b_n_t).norm() > 0.1 * expect.norm());

    for t in [f64::NAN, f64::INFINITY] {
        let e = Plant::new_at(p.clone(), t).unwrap_err();
        assert!(e.message.contains("startTime") && e.message.contains("finite"), "{e:?}");
    }
}

/// Truth: the torque outputs are the formulas at the current state (m × b, 3μ/r³ r̂ × J r̂),
/// with the saturated dipole; all to rounding (1e-15 relative).
#[test]
fn torque_outputs_follow_the_formulas() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(-50.0, 3.0, 12.0), rw_torque_cmd_nm: 0.0 };
    for _ in 0..77 {
        plant.step(COMM_STEP_S, &cmd);
    }
    let o = plant.outputs();
    let p = plant.params();
    assert_eq!(o.m_applied_b_am2, Vector3::new(-30.0, 3.0, 12.0));
    let b_b = o.a_bn * o.b_n_t;
    let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() <= 1e-15 * b.norm().max(1e-30);
    assert!(close(o.tau_mtq_b_nm, o.m_applied_b_am2.cross(&b_b)));
    assert!(close(o.tau_res_b_nm, p.m_res_b_am2.cross(&b_b)));
    let r = o.r_n_m.norm();
    let r_b = o.a_bn * o.r_n_m / r;
    let gg = 3.0 * MU_EARTH_M3_S2 / r.powi(3) * r_b.cross(&(p.inertia_b_kg_m2 * r_b));
    assert!((o.tau_gg_b_nm - gg).norm() < 1e-12 * gg.norm());
    // Field magnitude in the expected range for 500 km (≈ 20–50 µT).
    assert!(o.b_b_t.norm() > 1.5e-5 && o.b_b_t.norm() < 5.5e-5);
}

// ---------------------------------------------------------------------------------------------
// Wheel.

/// Truth: the wheel torque is internal, so a torque-free body + wheel conserves H_N while the
/// momentum moves from the body to the wheel (h_w = τ t exactly for a constant τ). Tolerance
/// 1e-10 relative on H_N (measured 1.6e-11, RK4 truncation while the body rate changes from
/// 0.037 to 0.07 rad/s), 1e-12 on h_w.
#[test]
fn wheel_momentum_exchange_conserves_total_momentum() {
    let mut plant = Plant::new(torque_free(Vector3::new(0.01, -0.02, 0.03))).unwrap();
    let h0 = plant.outputs().h_total_n_nms;
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: 0.02 };
    let mut worst: f64 = 0.0;
    for _ in 0..steps(300.0, COMM_STEP_S) {
        plant.step(COMM_STEP_S, &cmd);
        worst = worst.max((plant.outputs().h_total_n_nms - h0).norm() / h0.norm());
    }
    let o = plant.outputs();
    assert!(worst < 1e-10, "H_N drift {worst:e}");
    assert!((o.h_rw_nms - 0.02 * 300.0).abs() < 1e-12, "h_w = {}", o.h_rw_nms);
    assert_eq!(o.rw_torque_applied_nm, 0.02);
    // The body spun down about Z by the momentum the wheel took (J z-row · Δω ≈ −6 N m s).
    assert!((p_zz() * (o.omega_bn_b_rad_s.z - 0.03)).abs() > 1.0);
}

fn p_zz() -> f64 {
    PlantParams::default().inertia_b_kg_m2[(2, 2)]
}

/// Truth: the limits of MISSION.md: torque clamped to ±26.5 mN m.
#[test]
fn wheel_torque_is_clamped() {
    let mut plant = Plant::new(torque_free(Vector3::zeros())).unwrap();
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: -1.0 };
    for _ in 0..100 {
        plant.step(COMM_STEP_S, &cmd);
    }
    let o = plant.outputs();
    assert_eq!(o.rw_torque_applied_nm, -26.5e-3);
    assert!((o.h_rw_nms + 26.5e-3 * 10.0).abs() < 1e-14);
}

/// Truth: momentum limit min(18 N m s, 0.04297 · 4000 rpm) = 17.99923 N m s: the wheel stops
/// exactly there (the internal step is split at the instant it is reached), the applied torque
/// drops to zero, H_N is conserved across the event (1e-12), and a reversed command unloads it.
#[test]
fn wheel_stops_at_its_momentum_limit_and_can_unload() {
    let mut p = torque_free(Vector3::new(0.0, 0.0, 0.01));
    p.h_rw0_nms = 17.9;
    let limit = p.rw_h_limit_nms();
    let mut plant = Plant::new(p).unwrap();
    let h0 = plant.outputs().h_total_n_nms;
    let push = PlantCommand { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: 0.05 };
    for _ in 0..100 {
        plant.step(COMM_STEP_S, &push);
        assert!(plant.outputs().h_rw_nms <= limit);
    }
    let o = plant.outputs();
    assert_eq!(o.h_rw_nms, limit);
    assert_eq!(o.rw_torque_applied_nm, 0.0);
    assert!((o.h_total_n_nms - h0).norm() < 1e-12 * h0.norm());
    // Reached after (17.99923 − 17.9)/0.0265 = 3.74 s; the body took exactly that momentum.
    let pull = PlantCommand { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: -0.01 };
    plant.step(1.0, &pull);
    let o = plant.outputs();
    assert_eq!(o.rw_torque_applied_nm, -0.01);
    assert!((o.h_rw_nms - (limit - 0.01)).abs() < 1e-12);
}

/// Truth: with a slower wheel the speed limit binds: 2000 rpm · 0.04297 = 9.0 N m s < 18.
#[test]
fn wheel_speed_limit_binds_when_lower() {
    let mut p = torque_free(Vector3::zeros());
    p.rw_speed_max_rad_s = 2000.0 * std::f64::consts::PI / 30.0;
    let limit = p.rw_inertia_kg_m2 * p.rw_speed_max_rad_s;
    let mut plant = Plant::new(p).unwrap();
    assert_eq!(plant.rw_h_limit_nms(), limit);
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: -1.0 };
    plant.step(400.0, &cmd); // 0.0265 · 400 = 10.6 > 9.0
    assert_eq!(plant.outputs().h_rw_nms, -limit);
}

// ---------------------------------------------------------------------------------------------
// Stepping rules and determinism.

/// Truth: the stepping contract: ⌈h/h_max⌉ equal internal steps (with 1e-12 slack for
/// rounding), time advanced by exactly h; one 3 s step equals thirty 0.1 s steps to rounding
/// (the same internal steps; 1e-12 relative); h ≤ 0 or NaN does nothing.
#[test]
fn any_step_size_works() {
    let plant = Plant::new(PlantParams::default()).unwrap();
    assert_eq!(plant.substep_count(0.1), 1);
    assert_eq!(plant.substep_count(0.3), 3);
    assert_eq!(plant.substep_count(0.1 + 0.2), 3); // 0.30000000000000004
    assert_eq!(plant.substep_count(0.31), 4);
    assert_eq!(plant.substep_count(0.0537), 1);
    assert_eq!(plant.substep_count(1e-16), 1);

    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(5.0, -3.0, 1.0), rw_torque_cmd_nm: 0.001 };
    let mut fine = plant.clone();
    let mut coarse = plant.clone();
    for _ in 0..30 {
        fine.step(0.1, &cmd);
    }
    coarse.step(3.0, &cmd);
    let (a, b) = (fine.outputs(), coarse.outputs());
    assert!((a.omega_bn_b_rad_s - b.omega_bn_b_rad_s).norm() < 1e-12 * a.omega_bn_b_rad_s.norm());
    assert!((a.a_bn - b.a_bn).norm() < 1e-12);
    assert!((a.r_n_m - b.r_n_m).norm() < 1e-6);

    let mut odd = plant.clone();
    for k in 1..=100 {
        odd.step(0.0537, &cmd);
        assert_eq!(odd.time_s(), {
            let mut t = 0.0;
            for _ in 0..k {
                t += 0.0537;
            }
            t
        });
    }
    let before = odd.outputs();
    odd.step(1e-16, &cmd);
    assert!((odd.outputs().omega_bn_b_rad_s - before.omega_bn_b_rad_s).norm() < 1e-18);
    let t = odd.time_s();
    odd.step(0.0, &cmd);
    odd.step(-1.0, &cmd);
    odd.step(f64::NAN, &cmd);
    assert_eq!(odd.time_s(), t);
    let mut tiny = plant.clone();
    tiny.step(1e-16, &cmd);
    assert_eq!(tiny.time_s(), 1e-16);
}

fn bits(o: &PlantOutputs) -> Vec<u64> {
    let mut v: Vec<f64> = Vec::new();
    v.extend(o.a_bn.iter());
    for x in [
        o.omega_bn_b_rad_s,
        o.r_n_m,
        o.v_n_m_s,
        o.b_b_t,
        o.b_n_t,
        o.m_applied_b_am2,
        o.tau_gg_b_nm,
        o.tau_res_b_nm,
        o.tau_mtq_b_nm,
        o.h_total_n_nms,
    ] {
        v.extend(x.iter());
    }
    v.extend([o.h_rw_nms, o.rw_torque_applied_nm, o.e_kin_j]);
    v.into_iter().map(f64::to_bits).collect()
}

/// Truth: determinism (the FMU's get/set/serialize state contract): a postcard round trip of
/// the plant continues bit for bit like the original, through varied step sizes, the wheel
/// limit event and command changes.
#[test]
fn serde_round_trip_continues_bit_identically() {
    let mut p = PlantParams::default();
    p.h_rw0_nms = 17.99;
    let mut plant = Plant::new(p).unwrap();
    let cmd = |k: usize| PlantCommand {
        m_cmd_b_am2: Vector3::new((k as f64 * 0.3).sin() * 40.0, 10.0, -5.0),
        rw_torque_cmd_nm: if k % 50 < 25 { 0.02 } else { -0.005 },
    };
    for k in 0..500 {
        plant.step(COMM_STEP_S, &cmd(k));
    }
    let bytes = postcard::to_stdvec(&plant).unwrap();
    let mut restored: Plant = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(postcard::to_stdvec(&restored).unwrap(), bytes);
    let mut cloned = plant.clone();
    for (k, h) in [0.1, 0.0537, 3.0, 1e-16, 0.1, 7.3, 0.1].iter().cycle().take(300).enumerate() {
        plant.step(*h, &cmd(k));
        restored.step(*h, &cmd(k));
        cloned.step(*h, &cmd(k));
        let want = bits(&plant.outputs());
        assert_eq!(bits(&restored.outputs()), want, "step {k}");
        assert_eq!(bits(&cloned.outputs()), want, "step {k}");
    }
    assert_eq!(restored.time_s().to_bits(), plant.time_s().to_bits());
}

/// Truth: the same parameters and commands give the same outputs bit for bit (no hidden state).
#[test]
fn two_runs_are_identical() {
    let run = || {
        let mut plant = Plant::new(PlantParams::default()).unwrap();
        for k in 0..2000 {
            let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(k as f64 % 7.0, -3.0, 2.0), rw_torque_cmd_nm: 1e-3 };
            plant.step(COMM_STEP_S, &cmd);
        }
        bits(&plant.outputs())
    };
    assert_eq!(run(), run());
}

// ---------------------------------------------------------------------------------------------
// Validation through Plant::new.

/// Truth: the lead's specified message for the seed's e = 0.2, and a refusal for each class.
#[test]
fn new_refuses_invalid_parameters() {
    let mut p = PlantParams::default();
    p.orbit.e = 0.2;
    let err = Plant::new(p).expect_err("refused");
    assert_eq!(err.variable, "orbit_e");
    assert_eq!(
        err.to_string(),
        "orbit_e = 0.2 refused: perigee radius 5502.4 km is below the Earth's surface (6378.137 km); \
         with orbit_a = 6878 km, orbit_e must be < 0.0727"
    );
    let std_err: Box<dyn std::error::Error> = Box::new(err);
    assert!(std_err.to_string().contains("orbit_e"));

    type Mutation = fn(&mut PlantParams);
    let cases: [(&str, Mutation); 10] = [
        ("J", |p| p.inertia_b_kg_m2[(1, 2)] = 3.0),
        ("J", |p| p.inertia_b_kg_m2 = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, -3.0))),
        ("J", |p| p.inertia_b_kg_m2 = Matrix3::from_diagonal(&Vector3::new(10.0, 10.0, 25.0))),
        ("A0_BN", |p| p.a0_bn = 1.01 * Matrix3::identity()),
        ("A0_BN", |p| p.a0_bn = -Matrix3::identity()),
        ("mtq_max", |p| p.mtq_max_am2 = -30.0),
        ("rw_torque_max", |p| p.rw_torque_max_nm = 0.0),
        ("h_max_internal", |p| p.h_max_internal_s = f64::NAN),
        ("omega0_BN_B", |p| p.omega0_bn_b_rad_s.x = f64::NAN),
        ("orbit_a", |p| p.orbit.a_m = -1.0),
    ];
    for (var, set) in cases {
        let mut p = PlantParams::default();
        set(&mut p);
        let err = Plant::new(p).err().unwrap_or_else(|| panic!("{var} accepted"));
        assert_eq!(err.variable, var, "{err}");
        assert!(err.to_string().contains(var), "{err}");
    }
}

/// Truth: an accepted A0_BN within 1e-9 of a rotation is orthonormalised before use, so the
/// 1e-12 DCM requirement holds from the first output.
#[test]
fn slightly_non_orthonormal_a0_is_cleaned() {
    let mut p = PlantParams::default();
    p.a0_bn = dcm_from_rotation_vector(&Vector3::new(0.5, -0.2, 2.0));
    p.a0_bn[(0, 0)] += 5e-10;
    let plant = Plant::new(p).unwrap();
    let a = plant.outputs().a_bn;
    assert!(orthonormality_error(&a) < 1e-14 && (a.determinant() - 1.0).abs() < 1e-14);
}

/// Truth: aligned-model plumbing: the field of the plant is the −Z_N dipole when chosen.
#[test]
fn aligned_field_model_is_selectable() {
    let mut p = PlantParams::seed_world();
    p.field_model = PlantField::Aligned;
    let plant = Plant::new(p).unwrap();
    let o = plant.outputs();
    // At perigee on X_N (magnetic equator of the aligned dipole) the field is +Z_N, horizontal.
    assert!(o.b_n_t.x.abs() < 1e-20 && o.b_n_t.y.abs() < 1e-20 && o.b_n_t.z > 0.0);
}

/// Truth: a non-finite command is reported by `check` and applies nothing.
#[test]
fn non_finite_commands() {
    let bad = PlantCommand { m_cmd_b_am2: Vector3::new(1.0, f64::NAN, 0.0), rw_torque_cmd_nm: f64::INFINITY };
    assert_eq!(bad.check().unwrap_err().variable, "m_cmd");
    let bad_rw = PlantCommand { m_cmd_b_am2: Vector3::zeros(), rw_torque_cmd_nm: f64::NAN };
    assert_eq!(bad_rw.check().unwrap_err().variable, "rw_torque_cmd");
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    plant.step(COMM_STEP_S, &bad);
    let o = plant.outputs();
    assert_eq!(o.m_applied_b_am2, Vector3::new(1.0, 0.0, 0.0));
    assert_eq!(o.rw_torque_applied_nm, 0.0);
    assert!(o.omega_bn_b_rad_s.iter().all(|x| x.is_finite()));
}

/// Truth: the FMU-state contract in the real world (issue 16): a plant flying IGRF-14 on the
/// IERS Earth with the unmodelled field and a J2 orbit, or SGP4 from the ISS TLE of Vallado's
/// verification set, restored from postcard bytes, passes `check_restored` and continues bit
/// for bit like the original.
#[test]
fn real_world_plants_restore_and_continue_bit_identically() {
    use adcs_plant::{OrbitModel, PlantField};
    let iss = (
        "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
        "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537",
    );
    let mut worlds = Vec::new();
    for model in [OrbitModel::J2, OrbitModel::Sgp4] {
        let mut p = PlantParams::default();
        p.field_model = PlantField::Igrf;
        p.world.earth_orientation = adcs_core::earth::EarthModel::Iers;
        p.world.field_unmodelled_sigma_t = 30e-9;
        p.world.orbit_model = model;
        if model == OrbitModel::Sgp4 {
            p.world.orbit_tle_line1 = iss.0.into();
            p.world.orbit_tle_line2 = iss.1.into();
            p.world.epoch_jd_utc = 2454732.5;
        }
        worlds.push(p);
    }
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(10.0, -5.0, 2.0), rw_torque_cmd_nm: 0.001 };
    for p in worlds {
        let mut plant = Plant::new(p.clone()).unwrap();
        for _ in 0..200 {
            plant.step(COMM_STEP_S, &cmd);
        }
        let bytes = postcard::to_stdvec(&plant).unwrap();
        let mut restored: Plant = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(restored.check_restored(&p, 0.0, plant.time_s()), Ok(()), "{:?}", p.world.orbit_model);
        for k in 0..300 {
            plant.step(COMM_STEP_S, &cmd);
            restored.step(COMM_STEP_S, &cmd);
            assert_eq!(bits(&restored.outputs()), bits(&plant.outputs()), "{:?} step {k}", p.world.orbit_model);
        }
        assert!(plant.failure().is_none());
    }
}
