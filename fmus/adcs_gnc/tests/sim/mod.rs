//! A simple truth model for closed-loop tests of the GNC (not the plant FMU): rigid body with
//! one wheel on +Z_B, DCM kinematics, Keplerian orbit, tilted dipole from adcs_core, gravity
//! gradient and residual dipole; a magnetometer with misalignment, scale, bias, white noise and
//! quantisation; a vector star tracker over a synthetic random catalogue (4 brightest stars in a
//! 60° cone around +Z_B, 10″). Truth only feeds the sensors and the metrics, never the GNC.
#![allow(dead_code)]

use adcs_core::attitude::{dcm_from_rotation_vector, orthonormalise_step, orthonormality_error, principal_angle, skew};
use adcs_core::constants::*;
use adcs_core::field::{DipoleField, FieldModel};
use adcs_core::stats::percentile;
use adcs_gnc::{Gnc, GncOutputs, GncParams, Measurements, Mode};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

pub struct Scenario {
    pub inertia: Matrix3<f64>,
    pub a_m: f64,
    pub e: f64,
    pub i_rad: f64,
    pub omega0: Vector3<f64>,
    pub m_res: Vector3<f64>,
    pub duration_s: f64,
    pub h_gnc_s: f64,
    pub seed: u64,
    /// Magnetometer errors: misalignment rotation vector [rad], scale errors, bias [T], white σ [T].
    pub mag_misalign: Vector3<f64>,
    pub mag_scale: Vector3<f64>,
    pub mag_bias: Vector3<f64>,
    pub mag_white: f64,
    pub st_sigma: f64,
    /// Stop once the GNC has been in POINTING this long (None: run to the end).
    pub stop_after_pointing_s: Option<f64>,
    /// Stop at the first time ‖ω‖ ≤ this (detumble-only studies).
    pub stop_at_rate: Option<f64>,
    /// Settling time after the handover before the pointing metrics are taken [s].
    pub settle_s: f64,
    /// Initial attitude A_BN.
    pub a0: Matrix3<f64>,
    /// Print a trace line every this many seconds.
    pub trace_every_s: Option<f64>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            inertia: Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45)),
            a_m: 6878e3,
            e: 0.02,
            i_rad: 40f64.to_radians(),
            omega0: Vector3::new(0.08, 0.08, 0.08),
            m_res: Vector3::new(0.05, 0.05, 0.10),
            duration_s: 3.0 * 5676.8,
            h_gnc_s: 0.1,
            seed: 1,
            mag_misalign: Vector3::new(0.3, -0.2, 0.4).map(|x: f64| x.to_radians()),
            mag_scale: Vector3::new(0.005, -0.003, 0.002),
            mag_bias: Vector3::new(50e-9, -80e-9, 30e-9),
            // 500 pT/√Hz sampled at 10 Hz: σ = ρ √(f_s/2)
            mag_white: 500e-12 * 5f64.sqrt(),
            st_sigma: 10.0 / 206264.806,
            stop_after_pointing_s: None,
            stop_at_rate: None,
            settle_s: 2000.0,
            a0: Matrix3::identity(),
            trace_every_s: None,
        }
    }
}

#[derive(Debug, Default, Clone)]
pub struct Metrics {
    pub detumble_time_s: f64,
    pub rate_5e3_time_s: f64,
    pub handover_time_s: f64,
    pub ape_p9973_deg: f64,
    pub rpe_p9973_deg_s: f64,
    pub ad_error_p9973_deg: f64,
    pub rate_error_p9973_rad_s: f64,
    pub ad_error_detumble_p9973_deg: f64,
    pub rw_h_max_abs_nms: f64,
    /// Wheel momentum at the handover [N m s].
    pub rw_h_at_handover_nms: f64,
    /// ‖J ω + h ẑ‖ (body + wheel angular momentum) at the handover [N m s].
    pub h_total_at_handover_nms: f64,
    /// Wheel momentum at the end of the run [N m s].
    pub rw_h_end_nms: f64,
    /// Last time after the handover with APE > 0.5°, relative to the handover [s] (0: none).
    pub ape_settle_s: f64,
    /// Fraction of steps with the wheel torque command at its limit.
    pub rw_torque_saturated_fraction: f64,
    /// Times the truth wheel sat at its momentum limit with the command pushing beyond.
    pub rw_momentum_limited_steps: usize,
    pub mtq_saturated_fraction: f64,
    pub pointing_samples: usize,
    pub events: Vec<String>,
}

/// The 99.73th percentile (type 7, `adcs_core::stats::percentile`, as the master's metrics);
/// NaN for no samples.
pub fn p9973(v: &[f64]) -> f64 {
    percentile(v, 0.9973).unwrap_or(f64::NAN)
}

fn kepler_position(a: f64, e: f64, i: f64, t: f64) -> Vector3<f64> {
    let n = (MU_EARTH_M3_S2 / (a * a * a)).sqrt();
    let m = n * t;
    let mut ecc = m;
    for _ in 0..20 {
        ecc -= (ecc - e * ecc.sin() - m) / (1.0 - e * ecc.cos());
    }
    let x = a * (ecc.cos() - e);
    let y = a * (1.0 - e * e).sqrt() * ecc.sin();
    Vector3::new(x, y * i.cos(), y * i.sin())
}

#[derive(Clone)]
pub struct Truth {
    pub a: Matrix3<f64>,
    pub w: Vector3<f64>,
    pub h: f64,
}

/// The synthetic star catalogue: 4500 random directions with magnitudes in [0, 6).
fn catalogue(rng: &mut ChaCha8Rng) -> Vec<(Vector3<f64>, f64)> {
    (0..4500)
        .map(|_| {
            let v: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(rng));
            (v.normalize(), rng.random::<f64>() * 6.0)
        })
        .collect()
}

/// The magnetometer and the star tracker of the truth model.
#[derive(Clone)]
struct Sensors<'a> {
    sc: &'a Scenario,
    field: DipoleField,
    cat: Vec<(Vector3<f64>, f64)>,
    cos_half_fov: f64,
    mag_mis: Matrix3<f64>,
}

impl Sensors<'_> {
    /// The measurements at `t`: a magnetometer sample and, if `st_new`, a star set.
    fn sense(&self, x: &Truth, t: f64, st_new: bool, rng: &mut ChaCha8Rng) -> Measurements {
        let sc = self.sc;
        let r_n = kepler_position(sc.a_m, sc.e, sc.i_rad, t);
        let b_b = x.a * self.field.b_n(&r_n, t);
        let mut b = self.mag_mis * b_b;
        b = b.component_mul(&(Vector3::repeat(1.0) + sc.mag_scale)) + sc.mag_bias;
        b += Vector3::from_fn(|_, _| StandardNormal.sample(rng)) * sc.mag_white;
        let q = 7.324e-9;
        b = b.map(|c| (c / q).round() * q);
        let mut m = Measurements {
            mag_b_t: b,
            mag_valid: true,
            mag_new: true,
            h_rw_nms: x.h,
            r_n_m: r_n,
            st_new,
            ..Default::default()
        };
        if st_new {
            self.stars(x, rng, &mut m);
        }
        m
    }

    /// The 4 brightest stars in the field of view around +Z_B, with noise ⟂ each direction.
    fn stars(&self, x: &Truth, rng: &mut ChaCha8Rng, m: &mut Measurements) {
        let bore = x.a.transpose() * Vector3::z();
        let mut best: [(f64, usize); 4] = [(f64::INFINITY, usize::MAX); 4];
        for (k, (v, mag)) in self.cat.iter().enumerate() {
            if v.dot(&bore) > self.cos_half_fov && *mag < best[3].0 {
                best[3] = (*mag, k);
                best.sort_by(|p, q| p.0.partial_cmp(&q.0).unwrap());
            }
        }
        let mut n = 0;
        for &(_, k) in best.iter() {
            if k == usize::MAX {
                continue;
            }
            let v = self.cat[k].0;
            let s = x.a * v;
            let e: Vector3<f64> = Vector3::from_fn(|_, _| StandardNormal.sample(rng));
            let perp = (e - s * s.dot(&e)) * self.sc.st_sigma;
            m.st_s_b[n] = (s + perp).normalize();
            m.st_v_n[n] = v;
            n += 1;
        }
        m.st_n = n;
    }

    /// The direction of the true field in B (for the trace).
    fn b_hat(&self, x: &Truth, t: f64) -> Vector3<f64> {
        let sc = self.sc;
        (x.a * self.field.b_n(&kepler_position(sc.a_m, sc.e, sc.i_rad, t), t)).normalize()
    }
}

/// RK4 sub-steps of the truth per GNC step.
const TRUTH_SUBSTEPS: usize = 2;

/// The rigid body with its wheel: the torques and the RK4 integration.
#[derive(Clone)]
struct Dynamics<'a> {
    sc: &'a Scenario,
    field: DipoleField,
    inertia: Matrix3<f64>,
    inertia_inv: Matrix3<f64>,
    /// The wheel's momentum limit [N m s].
    rw_hmax: f64,
}

impl Dynamics<'_> {
    /// (Ȧ, ω̇) at attitude `a`, rate `w`, wheel momentum `hw` and time `tt` under the dipole
    /// `m_app` and the wheel torque `hdot`.
    fn deriv(
        &self,
        a: &Matrix3<f64>,
        w: &Vector3<f64>,
        hw: f64,
        tt: f64,
        m_app: &Vector3<f64>,
        hdot: f64,
    ) -> (Matrix3<f64>, Vector3<f64>) {
        let (sc, inertia) = (self.sc, self.inertia);
        let r_n = kepler_position(sc.a_m, sc.e, sc.i_rad, tt);
        let b_b = a * self.field.b_n(&r_n, tt);
        let r = r_n.norm();
        let rb = a * (r_n / r);
        let dist = if std::env::var("NO_DIST").is_ok() { 0.0 } else { 1.0 };
        let tau = dist * 3.0 * MU_EARTH_M3_S2 / (r * r * r) * rb.cross(&(inertia * rb))
            + dist * sc.m_res.cross(&b_b)
            + m_app.cross(&b_b)
            - hdot * Vector3::z();
        let wd = self.inertia_inv * (tau - w.cross(&(inertia * w + hw * Vector3::z())));
        (-skew(w) * a, wd)
    }

    /// Integrates `x` over [t0, t0 + h] in `TRUTH_SUBSTEPS` RK4 sub-steps. The wheel torque
    /// `hdot` is set to 0 (for the rest of the step) once the wheel is at its momentum limit
    /// and `hdot` pushes beyond; returns how many sub-steps that happened in.
    fn advance(&self, x: &mut Truth, t0: f64, h: f64, m_app: &Vector3<f64>, mut hdot: f64) -> usize {
        let rw_hmax = self.rw_hmax;
        let mut limited = 0;
        let dt = h / TRUTH_SUBSTEPS as f64;
        for j in 0..TRUTH_SUBSTEPS {
            let t = t0 + j as f64 * dt;
            if (x.h >= rw_hmax && hdot > 0.0) || (x.h <= -rw_hmax && hdot < 0.0) {
                hdot = 0.0;
                limited += 1;
            }
            let deriv = |a: &Matrix3<f64>, w: &Vector3<f64>, hw: f64, tt: f64| self.deriv(a, w, hw, tt, m_app, hdot);
            let (k1a, k1w) = deriv(&x.a, &x.w, x.h, t);
            let (k2a, k2w) =
                deriv(&(x.a + 0.5 * dt * k1a), &(x.w + 0.5 * dt * k1w), x.h + 0.5 * dt * hdot, t + 0.5 * dt);
            let (k3a, k3w) =
                deriv(&(x.a + 0.5 * dt * k2a), &(x.w + 0.5 * dt * k2w), x.h + 0.5 * dt * hdot, t + 0.5 * dt);
            let (k4a, k4w) = deriv(&(x.a + dt * k3a), &(x.w + dt * k3w), x.h + dt * hdot, t + dt);
            x.a += dt / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
            x.w += dt / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
            x.h += dt * hdot;
            if orthonormality_error(&x.a) > 1e-12 {
                x.a = orthonormalise_step(&x.a);
            }
        }
        limited
    }
}

/// The metrics as the run goes, and the samples their percentiles are taken of.
struct Recorder<'a> {
    sc: &'a Scenario,
    inertia: Matrix3<f64>,
    target: Matrix3<f64>,
    met: Metrics,
    rw_sat_count: usize,
    sat_count: usize,
    steps: usize,
    ape: Vec<f64>,
    rpe: Vec<f64>,
    ad: Vec<f64>,
    re: Vec<f64>,
    ad_det: Vec<f64>,
}

impl<'a> Recorder<'a> {
    fn new(sc: &'a Scenario, inertia: Matrix3<f64>, target: Matrix3<f64>) -> Recorder<'a> {
        Recorder {
            sc,
            inertia,
            target,
            met: Metrics {
                detumble_time_s: f64::NAN,
                rate_5e3_time_s: f64::NAN,
                handover_time_s: f64::NAN,
                rw_h_at_handover_nms: f64::NAN,
                h_total_at_handover_nms: f64::NAN,
                ..Default::default()
            },
            rw_sat_count: 0,
            sat_count: 0,
            steps: 0,
            ape: vec![],
            rpe: vec![],
            ad: vec![],
            re: vec![],
            ad_det: vec![],
        }
    }

    /// The actuators: per-axis dipole clamp and wheel torque clamp (counting the saturated
    /// steps); returns the dipole and the wheel torque applied.
    fn actuate(&mut self, out: &GncOutputs, mtq_max: f64, rw_tmax: f64) -> (Vector3<f64>, f64) {
        let m_app = out.m_cmd_b_am2.map(|c| c.clamp(-mtq_max, mtq_max));
        if m_app.amax() >= mtq_max * 0.999 {
            self.sat_count += 1;
        }
        self.steps += 1;
        let hdot = out.rw_torque_cmd_nm.clamp(-rw_tmax, rw_tmax);
        if out.rw_torque_cmd_nm.abs() >= rw_tmax * 0.999 {
            self.rw_sat_count += 1;
        }
        (m_app, hdot)
    }

    /// The first times ‖ω‖ reaches 0.05 and 5e-3 rad/s at `t1`; true when the run stops here
    /// (`stop_at_rate`).
    fn rates(&mut self, t1: f64, wn: f64) -> bool {
        let (sc, met) = (self.sc, &mut self.met);
        if met.detumble_time_s.is_nan() && wn <= 0.05 {
            met.detumble_time_s = t1;
        }
        if met.rate_5e3_time_s.is_nan() && wn <= 5e-3 {
            met.rate_5e3_time_s = t1;
            if sc.stop_at_rate.is_some_and(|r| r >= 5e-3) {
                return true;
            }
        }
        sc.stop_at_rate.is_some_and(|r| wn <= r)
    }

    /// The handover, the wheel, the time to fine pointing and the estimation and pointing
    /// errors at `t1`, after the GNC answered `out`.
    fn after_step(&mut self, x: &Truth, out: &GncOutputs, t1: f64, wn: f64) {
        let (sc, inertia, target, met) = (self.sc, &self.inertia, &self.target, &mut self.met);
        if met.handover_time_s.is_nan() && out.mode == Mode::Pointing {
            met.handover_time_s = t1;
            met.rw_h_at_handover_nms = x.h;
            met.h_total_at_handover_nms = (inertia * x.w + x.h * Vector3::z()).norm();
        }
        met.rw_h_end_nms = x.h;
        met.rw_h_max_abs_nms = met.rw_h_max_abs_nms.max(x.h.abs());
        if !met.handover_time_s.is_nan() && principal_angle(&x.a, target).to_degrees() > 0.5 {
            met.ape_settle_s = t1 - met.handover_time_s;
        }
        if out.mekf_initialised {
            let e = principal_angle(&out.a_bn_est, &x.a).to_degrees();
            if out.mode == Mode::Detumble && t1 > 60.0 {
                self.ad_det.push(e);
            }
            if !met.handover_time_s.is_nan() && t1 > met.handover_time_s + sc.settle_s {
                self.ad.push(e);
                self.re.push((out.omega_bn_b_est_rad_s - x.w).norm());
                self.ape.push(principal_angle(&x.a, target).to_degrees());
                self.rpe.push(wn.to_degrees());
            }
        }
    }

    fn finish(self) -> Metrics {
        let mut met = self.met;
        met.pointing_samples = self.ape.len();
        met.ape_p9973_deg = p9973(&self.ape);
        met.rpe_p9973_deg_s = p9973(&self.rpe);
        met.ad_error_p9973_deg = p9973(&self.ad);
        met.rate_error_p9973_rad_s = p9973(&self.re);
        met.ad_error_detumble_p9973_deg = p9973(&self.ad_det);
        met.mtq_saturated_fraction = self.sat_count as f64 / self.steps.max(1) as f64;
        met.rw_torque_saturated_fraction = self.rw_sat_count as f64 / self.steps.max(1) as f64;
        met
    }
}

/// The two trace lines (`trace_every_s`) at `t1`.
fn trace(
    sensors: &Sensors,
    x: &Truth,
    out: &GncOutputs,
    t1: f64,
    wn: f64,
    inertia: &Matrix3<f64>,
    target: &Matrix3<f64>,
) {
    eprintln!(
        "t {:7.0} mode {:?} |w| {:.2e} w [{:+.1e} {:+.1e} {:+.1e}] ape {:7.3} deg |H| {:.3} h {:+.3} m [{:+5.1} {:+5.1} {:+5.1}] rw {:+.2e} tau [{:+.1e} {:+.1e} {:+.1e}] ad {:.1e}",
        t1, out.mode, wn, x.w.x, x.w.y, x.w.z, principal_angle(&x.a, target).to_degrees(),
        (inertia * x.w + x.h * Vector3::z()).norm(), x.h,
        out.m_cmd_b_am2.x, out.m_cmd_b_am2.y, out.m_cmd_b_am2.z, out.rw_torque_cmd_nm,
        out.tau_demand_b_nm.x, out.tau_demand_b_nm.y, out.tau_demand_b_nm.z,
        principal_angle(&out.a_bn_est, &x.a).to_degrees()
    );
    let th = adcs_gnc::pointing::attitude_error(&x.a, target);
    let b_hat = sensors.b_hat(x, t1);
    eprintln!(
        "      theta [{:+.2e} {:+.2e} {:+.2e}] bhat_meas [{:+.2} {:+.2} {:+.2}]",
        th.x, th.y, th.z, b_hat.x, b_hat.y, b_hat.z
    );
}

/// The closed loop as a state that steps: truth, sensors, the GNC and its latest outputs
/// (`Clone`: a run can be forked, e.g. to try glitches from one converged state).
#[derive(Clone)]
pub struct Loop<'a> {
    sensors: Sensors<'a>,
    dynamics: Dynamics<'a>,
    rng: ChaCha8Rng,
    pub gnc: Gnc,
    pub x: Truth,
    pub out: GncOutputs,
    /// Steps taken.
    pub k: usize,
}

impl<'a> Loop<'a> {
    /// Truth at `sc.a0`, `sc.omega0`, the GNC initialised with the measurements at t = 0.
    pub fn new(sc: &'a Scenario, params: GncParams) -> Loop<'a> {
        let mut rng = ChaCha8Rng::seed_from_u64(sc.seed);
        let field = DipoleField::igrf13_2020(FieldModel::Tilted);
        let sensors = Sensors {
            sc,
            field,
            cat: catalogue(&mut rng),
            cos_half_fov: 30f64.to_radians().cos(),
            mag_mis: dcm_from_rotation_vector(&sc.mag_misalign),
        };
        let inertia = sc.inertia;
        let dynamics =
            Dynamics { sc, field, inertia, inertia_inv: inertia.try_inverse().unwrap(), rw_hmax: params.rw_h_max_nms };
        let mut gnc = Gnc::new(params).expect("params");
        let x = Truth { a: sc.a0, w: sc.omega0, h: 0.0 };
        let out = gnc.initialize(0.0, &sensors.sense(&x, 0.0, true, &mut rng)).clone();
        Loop { sensors, dynamics, rng, gnc, x, out, k: 0 }
    }

    /// Time of the latest step's end [s].
    pub fn t(&self) -> f64 {
        self.k as f64 * self.dynamics.sc.h_gnc_s
    }

    /// One GNC step: the truth over [t, t + h] under the applied dipole and wheel torque (the
    /// momentum-limited sub-steps are returned), the sensors at t + h (a star set every other
    /// step), `glitch` may alter them, then the GNC.
    pub fn step(&mut self, m_app: &Vector3<f64>, hdot: f64, glitch: impl FnOnce(f64, &mut Measurements)) -> usize {
        let h = self.dynamics.sc.h_gnc_s;
        let t0 = self.k as f64 * h;
        let limited = self.dynamics.advance(&mut self.x, t0, h, m_app, hdot);
        let t1 = t0 + h;
        let st_new = (self.k + 1).is_multiple_of(2);
        let mut meas = self.sensors.sense(&self.x, t1, st_new, &mut self.rng);
        glitch(t1, &mut meas);
        self.out = self.gnc.step(t0, h, &meas).clone();
        self.k += 1;
        limited
    }

    /// The actuators without saturation counts: per-axis dipole clamp, wheel torque clamp.
    pub fn actuate(&self) -> (Vector3<f64>, f64) {
        let p = self.gnc.params();
        (
            self.out.m_cmd_b_am2.map(|c| c.clamp(-p.mtq_max_am2, p.mtq_max_am2)),
            self.out.rw_torque_cmd_nm.clamp(-p.rw_torque_max_nm, p.rw_torque_max_nm),
        )
    }

    /// The estimation errors of the latest outputs: attitude [rad] and rate [rad/s].
    pub fn estimation_error(&self) -> (f64, f64) {
        (principal_angle(&self.out.a_bn_est, &self.x.a), (self.out.omega_bn_b_est_rad_s - self.x.w).norm())
    }
}

/// The closed loop: truth, sensors, the GNC every `h_gnc_s` (truth in `TRUTH_SUBSTEPS` RK4
/// sub-steps), star sets every other step; the metrics of the run.
pub fn run(sc: &Scenario, params: GncParams) -> Metrics {
    let (mtq_max, rw_tmax) = (params.mtq_max_am2, params.rw_torque_max_nm);
    let target = params.a_target_bn;
    let inertia = sc.inertia;
    let mut lp = Loop::new(sc, params);
    let mut rec = Recorder::new(sc, inertia, target);

    let h = sc.h_gnc_s;
    let n_steps = (sc.duration_s / h).round() as usize;
    for k in 0..n_steps {
        let (m_app, hdot) = rec.actuate(&lp.out, mtq_max, rw_tmax);
        rec.met.rw_momentum_limited_steps += lp.step(&m_app, hdot, |_, _| {});
        let t1 = k as f64 * h + h;
        rec.met.events.extend(lp.gnc.take_events());

        let wn = lp.x.w.norm();
        if rec.rates(t1, wn) {
            break;
        }
        rec.after_step(&lp.x, &lp.out, t1, wn);
        if let Some(every) = sc.trace_every_s {
            if (k + 1) % ((every / h).round() as usize) == 0 {
                trace(&lp.sensors, &lp.x, &lp.out, t1, wn, &inertia, &target);
            }
        }
        if let Some(d) = sc.stop_after_pointing_s {
            if !rec.met.handover_time_s.is_nan() && t1 > rec.met.handover_time_s + d {
                break;
            }
        }
    }
    rec.finish()
}
