//! A GNC that rejects and recovers (issue #15): implausible inputs refused, the MEKF's
//! innovation gate, its health check (covariance symmetric positive definite, finite state)
//! with the restart from the q-method, no NaN in any output, and the start without stars an
//! event, not a warning.

mod sim;

use adcs_core::attitude::{dcm_from_rotation_vector, principal_angle};
use adcs_core::quaternion::Quat;
use adcs_gnc::mekf::{Mekf, VectorUpdate, MAX_RATE_RAD_S, NIS_GATE};
use adcs_gnc::{Gnc, GncOutputs, GncParams, Measurements, Mode};
use nalgebra::{Matrix3, Matrix6, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::{Loop, Scenario};

/// Every real output is finite.
fn finite(o: &GncOutputs) -> bool {
    o.m_cmd_b_am2.iter().all(|x| x.is_finite())
        && o.rw_torque_cmd_nm.is_finite()
        && o.a_bn_est.iter().all(|x| x.is_finite())
        && o.omega_bn_b_est_rad_s.iter().all(|x| x.is_finite())
        && o.a_bn_qm.iter().all(|x| x.is_finite())
        && o.p_diag.iter().all(|x| x.is_finite())
        && o.tau_demand_b_nm.iter().all(|x| x.is_finite())
        && o.bdot_gain_nms.is_finite()
}

/// The inputs of issue #15's "GNC, high" reproduction at step k (as the FMU glue makes them
/// from `st_seq` = `mag_seq` = k + 1: every sample new).
fn issue_meas(k: usize) -> Measurements {
    let stars = [Vector3::x(), Vector3::y(), Vector3::z(), Vector3::new(0.6, 0.8, 0.0)];
    Measurements {
        mag_b_t: Vector3::new(2e-5, -1e-5, 3e-5),
        mag_valid: true,
        mag_new: true,
        st_n: 4,
        st_s_b: stars,
        st_v_n: stars,
        st_new: true,
        h_rw_nms: if (50..=52).contains(&k) { 1e5 } else { 0.0 },
        ..Default::default()
    }
}

/// Truth: issue #15, "GNC, high" — the star vectors equal their catalogue vectors, so the
/// attitude is the identity. Before: after a 3-step tachometer glitch of 1e5 N m s the
/// estimate and P_diag were NaN for good, with no message. Now: the reading is refused (one
/// warning, at k = 50, naming h_rw), every output is finite at every step, and after 1000
/// steps the filter is initialised at the identity (< 1e-6 rad: exact stars, the mismatched
/// magnetometer weighs 1e-6 of them) with a positive P_diag. In the world of issue #15's
/// reproduction, the seed's (tilted dipole onboard, on the seed's Earth): the bound on the
/// magnetometer's pull is that world's (the default IGRF onboard field at the default position
/// differs from the fixed reading otherwise, 1.3e-6 rad).
#[test]
fn a_tachometer_glitch_does_not_poison_the_filter() {
    let seed_world = GncParams {
        field_model: adcs_gnc::GncField::Tilted,
        earth_orientation: adcs_core::earth::EarthModel::Seed,
        ..Default::default()
    };
    let mut g = Gnc::new(seed_world).unwrap();
    g.initialize(0.0, &Measurements { mag_b_t: Vector3::new(2e-5, -1e-5, 3e-5), ..Default::default() });
    let mut h_rw_warnings = vec![];
    for k in 0..1000 {
        let o = g.step(0.1 * k as f64, 0.1, &issue_meas(k)).clone();
        assert!(finite(&o), "k = {k}: {o:?}");
        for w in g.take_warnings() {
            if w.contains("h_rw") {
                h_rw_warnings.push((k, w));
            }
        }
    }
    let o = g.outputs();
    assert_eq!(h_rw_warnings.len(), 1, "{h_rw_warnings:?}");
    assert_eq!(h_rw_warnings[0].0, 50, "{h_rw_warnings:?}");
    assert!(h_rw_warnings[0].1.contains("refused"), "{h_rw_warnings:?}");
    assert!(o.qm_valid && o.mekf_initialised);
    assert!(principal_angle(&o.a_bn_est, &Matrix3::identity()) < 1e-6, "{:?}", o.a_bn_est);
    assert!(o.p_diag.iter().all(|p| *p > 0.0), "{:?}", o.p_diag);
}

/// Tolerances of "back within the converged accuracy": attitude error ≤ 0.01° and rate error
/// ≤ 1e-5 rad/s at every sample, MISSION.md's determination goals, which the converged filter
/// meets with a margin in fine pointing (p99.73 0.0019° and 2.9e-6 rad/s through the FMUs).
const ATT_TOL_RAD: f64 = 0.01 * std::f64::consts::PI / 180.0;
const RATE_TOL_RAD_S: f64 = 1e-5;
/// Time after a glitch ends within which the filter is back within these tolerances [s]:
/// a restart from the q-method (rate 0, `mekf_p0_rate` 0.2 rad/s) brings the rate error below
/// 1e-5 rad/s in ≈ 10 s of star sets at 5 Hz (the largest seen over the cases below is printed).
const RECOVERY_S: f64 = 60.0;
/// How long the tolerances are checked after `RECOVERY_S` [s].
const CHECK_S: f64 = 20.0;

/// A fine-pointing state of the closed loop of `sim/`: from 2° off the target at 1e-4 rad/s
/// per axis the MEKF converges, POINTING starts after the 30 s dwell (no dump: the wheel is
/// empty; no slew: 2° < `slew_angle`), and the loop runs to 300 s.
fn fine_pointing(sc: &Scenario) -> Loop<'_> {
    let mut lp = Loop::new(sc, GncParams::default());
    while lp.t() < 300.0 - 1e-9 {
        let (m, hd) = lp.actuate();
        lp.step(&m, hd, |_, _| {});
        lp.gnc.take_events();
        assert!(lp.gnc.take_warnings().is_empty());
    }
    assert_eq!(lp.out.mode, Mode::Pointing);
    let (att, rate) = lp.estimation_error();
    assert!(att < ATT_TOL_RAD && rate < RATE_TOL_RAD_S, "{att} rad, {rate} rad/s");
    lp
}

fn pointing_scenario() -> Scenario {
    Scenario {
        a0: dcm_from_rotation_vector(&(Vector3::new(1.0, -2.0, 0.5).normalize() * 2f64.to_radians())),
        omega0: Vector3::new(1e-4, -1e-4, 1e-4),
        seed: 15,
        ..Default::default()
    }
}

/// Runs `lp` for `duration` s with `glitch` applied to the measurements while `active(t)`;
/// every output must be finite. Returns the warnings and events given.
fn fly(lp: &mut Loop, duration: f64, glitch: &Glitch, active: impl Fn(f64) -> bool) -> (Vec<String>, Vec<String>) {
    let (mut warnings, mut events) = (vec![], vec![]);
    let t_end = lp.t() + duration - 1e-9;
    while lp.t() < t_end {
        let (m, hd) = lp.actuate();
        lp.step(&m, hd, |t, meas| {
            if active(t) {
                glitch.apply(meas);
            }
        });
        assert!(finite(&lp.out), "t = {}: {glitch:?}: {:?}", lp.t(), lp.out);
        warnings.extend(lp.gnc.take_warnings());
        events.extend(lp.gnc.take_events());
    }
    (warnings, events)
}

/// The latest time in `duration` s of flight at which the estimate is outside the
/// tolerances, or None.
fn last_outside(lp: &mut Loop, duration: f64, glitch: &Glitch) -> Option<f64> {
    let mut last = None;
    let t_end = lp.t() + duration - 1e-9;
    while lp.t() < t_end {
        fly(lp, 0.1, glitch, |_| false);
        let (att, rate) = lp.estimation_error();
        if !(lp.out.mekf_initialised && att <= ATT_TOL_RAD && rate <= RATE_TOL_RAD_S) {
            last = Some(lp.t());
        }
    }
    last
}

/// Truth: issue #15 ("the same in the closed loop with `mag_b[2]` held at −1 T") on the closed
/// loop of `sim/` in fine pointing: 10 s of a field of −1 T on Y. Before: the MEKF took a
/// "field" 3e4 times the Earth's, with σ = 1 µT / 1 T, into its update and its torque model
/// (30 A m² × 1 T), silently: after the 10 s the estimate was 77° and 6.9 rad/s off. Now: the sample is refused (one warning, |b| above 1e-3 T), every output is
/// finite, the filter never leaves its tolerances (attitude ≤ 0.01°, rate ≤ 1e-5 rad/s: the
/// magnetometer carries a millionth of the stars' information) and stays in POINTING.
#[test]
fn a_field_of_minus_one_tesla_is_refused() {
    let sc = pointing_scenario();
    let mut lp = fine_pointing(&sc);
    let t0 = lp.t();
    let glitch = Glitch::MagComponent(1, -1.0);
    let (w, _) = fly(&mut lp, 10.0, &glitch, |_| true);
    let mag: Vec<&String> = w.iter().filter(|w| w.contains("magnetometer")).collect();
    assert_eq!(mag.len(), 1, "{w:?}");
    assert!(mag[0].contains("|b| = 1.0000") && mag[0].contains("< 1e-3 T"), "{w:?}");
    assert_eq!(last_outside(&mut lp, 60.0, &glitch), None, "from t = {t0}");
    assert_eq!(lp.out.mode, Mode::Pointing);
}

/// One glitch of one input (`Glitch::apply` changes the measurements while it lasts).
#[derive(Clone, Copy, Debug)]
enum Glitch {
    /// `mag_b` × factor (1e-3 … 1e6: below the "no field" bound, plausible, above 1e-3 T).
    MagScale(f64),
    /// `mag_b[i]` held at a value [T].
    MagComponent(usize, f64),
    MagNan(usize),
    /// `mag_b` turned by a rotation vector [rad] (a direction error of the sensor).
    MagTurn(Vector3<f64>),
    MagInvalid,
    /// `st_n` at 0 or 1.
    FewStars(usize),
    /// Star `k` (4: all) of `st_s` (body) or `st_v` (catalogue) turned by a rotation vector.
    StarTurn {
        body: bool,
        k: usize,
        rv: Vector3<f64>,
    },
    /// Star `k` (4: all) of `st_s` or `st_v` × factor (not unit length).
    StarScale {
        body: bool,
        k: usize,
        f: f64,
    },
    StarNan {
        body: bool,
        k: usize,
    },
    /// The catalogue vectors of stars 0 and 1 swapped (a mis-identification).
    StarSwap,
    /// `h_rw` held at a value [N m s] (NaN, ±inf, 1e-2 … 1e6).
    Hrw(f64),
    /// `r_N` × factor (0: zero, NaN: NaN).
    RnScale(f64),
    /// `r_N` turned by a rotation vector [rad].
    RnTurn(Vector3<f64>),
}

impl Glitch {
    fn random(rng: &mut ChaCha8Rng) -> Glitch {
        let log_uniform = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| 10f64.powf(rng.random_range(lo..hi));
        let sign = |rng: &mut ChaCha8Rng| if rng.random::<bool>() { 1.0 } else { -1.0 };
        let turn = |rng: &mut ChaCha8Rng, lo: f64, hi: f64| {
            let axis = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
            axis * log_uniform(rng, lo, hi).min(std::f64::consts::PI)
        };
        let k = rng.random_range(0..5);
        let body = rng.random::<bool>();
        match rng.random_range(0..13) {
            0 => Glitch::MagScale(log_uniform(rng, -3.0, 6.0) * sign(rng)),
            1 => Glitch::MagComponent(rng.random_range(0..3), sign(rng) * log_uniform(rng, -5.0, 3.0)),
            2 => Glitch::MagNan(rng.random_range(0..3)),
            3 => Glitch::MagTurn(turn(rng, -2.0, 0.5)),
            4 => Glitch::MagInvalid,
            5 => Glitch::FewStars(rng.random_range(0..2)),
            6 | 7 => Glitch::StarTurn { body, k, rv: turn(rng, -5.0, 0.5) },
            8 => Glitch::StarScale { body, k, f: 1.0 + sign(rng) * log_uniform(rng, -3.0, 0.0) },
            9 => Glitch::StarNan { body, k },
            10 => Glitch::StarSwap,
            11 => Glitch::Hrw(match rng.random_range(0..4) {
                0 => f64::NAN,
                1 => sign(rng) * f64::INFINITY,
                _ => sign(rng) * log_uniform(rng, -2.0, 6.0),
            }),
            _ => match rng.random_range(0..4) {
                0 => Glitch::RnScale(f64::NAN),
                1 => Glitch::RnScale(0.0),
                2 => Glitch::RnScale(log_uniform(rng, -3.0, 3.0)),
                _ => Glitch::RnTurn(turn(rng, -3.0, 0.5)),
            },
        }
    }

    fn apply(&self, m: &mut Measurements) {
        let stars = |m: &mut Measurements, body: bool, k: usize, f: &dyn Fn(&Vector3<f64>) -> Vector3<f64>| {
            let v = if body { &mut m.st_s_b } else { &mut m.st_v_n };
            for (j, x) in v.iter_mut().enumerate() {
                if k == 4 || j == k {
                    *x = f(x);
                }
            }
        };
        match *self {
            Glitch::MagScale(f) => m.mag_b_t *= f,
            Glitch::MagComponent(i, x) => m.mag_b_t[i] = x,
            Glitch::MagNan(i) => m.mag_b_t[i] = f64::NAN,
            Glitch::MagTurn(rv) => m.mag_b_t = dcm_from_rotation_vector(&rv) * m.mag_b_t,
            Glitch::MagInvalid => m.mag_valid = false,
            Glitch::FewStars(n) => m.st_n = m.st_n.min(n),
            Glitch::StarTurn { body, k, rv } => stars(m, body, k, &|x| dcm_from_rotation_vector(&rv) * x),
            Glitch::StarScale { body, k, f } => stars(m, body, k, &|x| x * f),
            Glitch::StarNan { body, k } => stars(m, body, k, &|_| Vector3::repeat(f64::NAN)),
            Glitch::StarSwap => m.st_v_n.swap(0, 1),
            Glitch::Hrw(h) => m.h_rw_nms = h,
            Glitch::RnScale(f) => m.r_n_m *= f,
            Glitch::RnTurn(rv) => m.r_n_m = dcm_from_rotation_vector(&rv) * m.r_n_m,
        }
    }
}

/// Truth: the closed loop of `sim/` (its truth model, never seen by the GNC) in fine pointing.
/// 300 seeded cases, each one glitch of one input of a random kind, size and duration (0.1 to
/// 30 s; the kinds of `Glitch`: non-finite, implausible, plausible but wrong values, absent
/// samples), starting 0 to 2 s after the 300 s of `fine_pointing`. Every output is finite at
/// every step, and from `RECOVERY_S` = 60 s after the glitch ends, for `CHECK_S` = 20 s, the
/// filter is initialised and within its converged accuracy: attitude error ≤ 0.01°, rate
/// error ≤ 1e-5 rad/s at every sample (`ATT_TOL_RAD`, `RATE_TOL_RAD_S`).
#[test]
fn random_glitches_in_every_input_are_survived() {
    let sc = pointing_scenario();
    let base = fine_pointing(&sc);
    let mut rng = ChaCha8Rng::seed_from_u64(1515);
    let (mut worst_recovery, mut reinits, mut warned) = (0.0f64, 0, 0);
    for case in 0..300 {
        let glitch = Glitch::random(&mut rng);
        let start = base.t() + rng.random_range(0.0..2.0);
        let duration = rng.random_range(0.1..30.0);
        let end = start + duration;
        let mut lp = base.clone();
        let to_end = end - lp.t() + 0.1;
        let (w, e) = fly(&mut lp, to_end, &glitch, |t| t >= start && t < end);
        warned += usize::from(!w.is_empty());
        reinits += e.iter().filter(|e| e.contains("MEKF")).count();
        // the filter may take up to RECOVERY_S: record when it was last outside
        if let Some(t) = last_outside(&mut lp, RECOVERY_S, &glitch) {
            worst_recovery = worst_recovery.max(t - end);
        }
        let outside = last_outside(&mut lp, CHECK_S, &glitch);
        assert_eq!(outside, None, "case {case}: {glitch:?} from {start:.1} s for {duration:.1} s");
    }
    eprintln!(
        "300 glitches: recovery within {worst_recovery:.1} s of the glitch's end at worst, {warned} warned, \
         {reinits} MEKF (re)starts"
    );
}

/// A filter at the identity, at rest, with P = σ_a² I (attitude) and σ_w² I (rate).
fn filter(sigma_att: f64, sigma_rate: f64) -> Mekf {
    let mut f = Mekf::default();
    f.initialise(Quat::identity(), Vector3::zeros(), sigma_att, sigma_rate);
    f
}

/// Truth: the NIS by hand. At the identity with P_αα = σ_a² I, measuring v = x̂ as
/// s = R_z(θ) x̂ with noise σ: ŝ = x̂, y = (cos θ − 1, sin θ, 0), S = σ_a² (I − x̂x̂ᵀ) + σ² I,
/// so the in-plane NIS the gate tests is sin²θ / (σ_a² + σ²) and the full NIS adds
/// (1 − cos θ)² / σ². σ_a = σ = 1e-4 rad: the gate (1000) is at sin θ = √(1000 · 2e-8). At 0.9
/// of it the update is applied with the full NIS (1e-9 relative); at 1.1 of it rejected with
/// the in-plane NIS and the filter bit-identical; a NaN measurement skipped.
#[test]
fn the_innovation_gate_by_hand() {
    let (sa, s) = (1e-4, 1e-4);
    let plane = |th: f64| th.sin().powi(2) / (sa * sa + s * s);
    let full = |th: f64| plane(th) + (1.0 - th.cos()).powi(2) / (s * s);
    let theta_gate = (NIS_GATE * (sa * sa + s * s)).sqrt().asin();
    for (frac, applied) in [(0.9, true), (1.1, false)] {
        let th = frac * theta_gate;
        let mut f = filter(sa, 1e-4);
        let before = f.clone();
        let meas = Vector3::new(th.cos(), th.sin(), 0.0);
        let u = f.update_vector_gated(&meas, &Vector3::x(), s, NIS_GATE);
        let (VectorUpdate::Applied(nis) | VectorUpdate::Rejected(nis)) = u else { panic!("{u:?}") };
        let want = if applied { full(th) } else { plane(th) };
        assert!((nis - want).abs() < 1e-9 * want, "{nis} against {want}");
        assert_eq!(matches!(u, VectorUpdate::Applied(_)), applied, "{u:?}");
        if applied {
            assert!(f != before);
        } else {
            assert_eq!(f, before);
        }
    }
    let mut f = filter(sa, 1e-4);
    let u = f.update_vector_gated(&Vector3::repeat(f64::NAN), &Vector3::x(), s, NIS_GATE);
    assert_eq!(u, VectorUpdate::Skipped);
}

fn pointing_params() -> GncParams {
    // the hand-made measurements below have no field of the onboard model: keep it out
    GncParams { mekf_use_mag: false, ..Default::default() }
}

/// Exact measurements of a body at rest at attitude `a`: 4 stars near +Z_B, a field.
fn rest_meas(a: &Matrix3<f64>) -> Measurements {
    let s = [
        Vector3::new(0.1, 0.2, 1.0).normalize(),
        Vector3::new(-0.3, 0.1, 1.0).normalize(),
        Vector3::new(0.2, -0.35, 1.0).normalize(),
        Vector3::new(-0.1, -0.1, 1.0).normalize(),
    ];
    let mut m = Measurements {
        mag_b_t: Vector3::new(2e-5, -1e-5, 2.5e-5),
        mag_valid: true,
        mag_new: true,
        st_n: 4,
        st_new: true,
        ..Default::default()
    };
    for (k, s_k) in s.iter().enumerate() {
        m.st_v_n[k] = *s_k;
        m.st_s_b[k] = a * s_k;
    }
    m
}

/// A GNC after 20 s of exact stars of a body at rest at the identity (converged).
fn converged_at_rest() -> Gnc {
    let mut g = Gnc::new(pointing_params()).unwrap();
    g.initialize(0.0, &rest_meas(&Matrix3::identity()));
    for k in 0..200 {
        g.step(0.1 * k as f64, 0.1, &rest_meas(&Matrix3::identity()));
    }
    g.take_events();
    assert!(g.take_warnings().is_empty());
    g
}

/// Truth: exact stars of a body at rest at the identity, then (1) one star turned by 0.5°
/// (NIS ≈ 1e5, far above the gate): that star is rejected with one warning, the estimate stays
/// at the identity (< 1e-6 rad); (2) all four stars of a body suddenly 1° away (below
/// `mekf_reinit_angle`, 2.9°, so the q-method rule would not see it): each set rejected (one
/// warning), and at the third the filter restarts from the q-method (event), which gives the
/// new attitude exactly (< 1e-9 rad).
#[test]
fn the_gate_in_the_gnc_and_its_restart() {
    let mut g = converged_at_rest();
    let mut t = 20.0;
    let mut m = rest_meas(&Matrix3::identity());
    m.st_s_b[2] = dcm_from_rotation_vector(&Vector3::new(0.5f64.to_radians(), 0.0, 0.0)) * m.st_s_b[2];
    g.step(t - 0.1, 0.1, &m);
    let w = g.take_warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("1 of 4 star(s) rejected by the MEKF's innovation gate"), "{w:?}");
    assert!(principal_angle(&g.outputs().a_bn_est, &Matrix3::identity()) < 1e-6);
    g.step(t, 0.1, &rest_meas(&Matrix3::identity()));
    t += 0.1;
    assert!(g.take_warnings().is_empty());
    let a = dcm_from_rotation_vector(&Vector3::new(0.0, 1f64.to_radians(), 0.0));
    for k in 1..=3 {
        let o = g.step(t, 0.1, &rest_meas(&a)).clone();
        t += 0.1;
        let (w, e) = (g.take_warnings(), g.take_events());
        assert_eq!(w.len(), usize::from(k == 1), "{k}: {w:?}");
        assert_eq!(e.iter().any(|e| e.contains("innovation gate")), k == 3, "{k}: {e:?}");
        if k < 3 {
            assert!(principal_angle(&o.a_bn_est, &Matrix3::identity()) < 1e-6);
        } else {
            assert!(principal_angle(&o.a_bn_est, &a) < 1e-9);
        }
    }
}

/// Truth: `Mekf::health` by hand — the default start is healthy; P with a positive diagonal
/// but |P₀₁| > √(P₀₀P₁₁) (indefinite), a singular P (zero pivot), an asymmetric P, a negative
/// or NaN element, and a rate above `MAX_RATE_RAD_S` each fail with their reason.
#[test]
fn the_health_check_by_hand() {
    let f = filter(1e-2, 0.2);
    assert_eq!(f.health(), Ok(()));
    let with = |edit: &dyn Fn(&mut Matrix6<f64>)| {
        let mut g = f.clone();
        edit(&mut g.p);
        g.health()
    };
    let indefinite = with(&|p| {
        p[(0, 1)] = 2e-4;
        p[(1, 0)] = 2e-4;
    });
    assert!(indefinite.as_ref().unwrap_err().contains("positive definite"), "{indefinite:?}");
    let singular = with(&|p| {
        p[(0, 1)] = 1e-4;
        p[(1, 0)] = 1e-4;
    });
    assert!(singular.as_ref().unwrap_err().contains("positive definite"), "{singular:?}");
    let asym = with(&|p| p[(0, 1)] = 1e-6);
    assert!(asym.as_ref().unwrap_err().contains("symmetric"), "{asym:?}");
    let negative = with(&|p| p[(4, 4)] = -1e-3);
    assert!(negative.as_ref().unwrap_err().contains("not positive"), "{negative:?}");
    let nan = with(&|p| p[(2, 5)] = f64::NAN);
    assert!(nan.as_ref().unwrap_err().contains("not finite"), "{nan:?}");
    let mut fast = f.clone();
    fast.omega_bn_b = Vector3::new(0.0, 0.0, 1.01 * MAX_RATE_RAD_S);
    assert!(fast.health().unwrap_err().contains("rate"));
}

/// Truth: a restored state whose covariance is not positive definite (P₀₁ = 2√(P₀₀P₁₁), the
/// kind of state a forged checksum let through in issue #15) — at the next step the health
/// check after the propagation restarts the filter from the q-method of the previous step
/// (event naming the reason), every output finite, P_diag positive, the estimate at the
/// identity (< 1e-6 rad).
#[test]
fn a_covariance_not_positive_definite_restarts_the_filter() {
    let g = converged_at_rest();
    let p = g.mekf().p;
    let mut bytes = postcard::to_stdvec(&g).unwrap();
    let block: Vec<u8> = p.iter().flat_map(|x| x.to_le_bytes()).collect();
    let at = bytes.windows(block.len()).position(|w| w == block.as_slice()).expect("P in the state");
    let mut bad = p;
    bad[(0, 1)] = 2.0 * (p[(0, 0)] * p[(1, 1)]).sqrt();
    bad[(1, 0)] = bad[(0, 1)];
    let bad_block: Vec<u8> = bad.iter().flat_map(|x| x.to_le_bytes()).collect();
    bytes[at..at + block.len()].copy_from_slice(&bad_block);
    let mut g: Gnc = postcard::from_bytes(&bytes).unwrap();
    assert!(g.mekf().health().is_err());
    let o = g.step(20.0, 0.1, &rest_meas(&Matrix3::identity())).clone();
    let e = g.take_events();
    assert!(
        e.iter().any(|e| e.contains("MEKF re-initialised from the q-method of t = 20.000 s")
            && e.contains("not positive definite")
            && e.contains("after the propagation")),
        "{e:?}"
    );
    assert!(finite(&o) && o.mekf_initialised && o.p_diag.iter().all(|p| *p > 0.0), "{o:?}");
    assert!(principal_angle(&o.a_bn_est, &Matrix3::identity()) < 1e-6);
    assert_eq!(g.mekf().health(), Ok(()));
}

/// Truth: issue #15 (OMSimulator) — at the start no star and no valid magnetometer sample yet
/// is normal: logged as events ("0 valid star(s)", "mag_valid = false"), no warning, so that
/// fmi2ExitInitializationMode answers fmi2OK. Bad values at the start still warn (the NaN
/// stars of `gnc_api::bad_input_gives_safe_commands`), and so does a later loss of the stars.
#[test]
fn no_star_yet_at_the_start_is_an_event() {
    let mut g = Gnc::new(pointing_params()).unwrap();
    g.initialize(0.0, &Measurements::default());
    let (w, e) = (g.take_warnings(), g.take_events());
    assert!(w.is_empty(), "{w:?}");
    assert!(e.iter().any(|e| e.contains("0 valid star(s)") && e.contains("qm_valid = false")), "{e:?}");
    assert!(e.iter().any(|e| e.contains("mag_valid = false")), "{e:?}");
    // still absent: the same occurrence, nothing more
    g.step(0.0, 0.1, &Measurements::default());
    assert!(g.take_warnings().is_empty() && g.take_events().is_empty());
    // stars come, then go: a warning now
    g.step(0.1, 0.1, &rest_meas(&Matrix3::identity()));
    g.take_events();
    g.step(0.2, 0.1, &Measurements { st_n: 1, ..rest_meas(&Matrix3::identity()) });
    let w = g.take_warnings();
    assert!(w.len() == 1 && w[0].contains("1 valid star(s)"), "{w:?}");
}

/// Truth: a GNC restored from its own history is accepted; one with other parameters, at
/// another time, or with a covariance that is not positive definite (the forged state above) is
/// refused by `Gnc::check_restored`, which the FMU runs on fmi2SetFMUstate and
/// fmi2DeSerializeFMUstate (issue 15).
#[test]
fn a_restored_gnc_must_be_what_its_parameters_could_reach() {
    let g = converged_at_rest();
    let params = pointing_params();
    let t = 20.0;
    assert_eq!(g.check_restored(&params, t), Ok(()));
    let round_trip: Gnc = postcard::from_bytes(&postcard::to_stdvec(&g).unwrap()).unwrap();
    assert_eq!(round_trip.check_restored(&params, t), Ok(()));
    let other = GncParams { mtq_max_am2: 1.0, ..params.clone() };
    assert!(g.check_restored(&other, t).unwrap_err().contains("parameters or derived values differ"));
    assert!(g.check_restored(&params, t + 1.0).unwrap_err().contains("the GNC is at t = 20"));
    let mut bytes = postcard::to_stdvec(&g).unwrap();
    let p = g.mekf().p;
    let block: Vec<u8> = p.iter().flat_map(|x| x.to_le_bytes()).collect();
    let at = bytes.windows(block.len()).position(|w| w == block.as_slice()).expect("P in the state");
    bytes[at..at + 8].copy_from_slice(&(-1.0f64).to_le_bytes());
    let forged: Gnc = postcard::from_bytes(&bytes).unwrap();
    assert!(forged.check_restored(&params, t).unwrap_err().contains("MEKF"));
}
