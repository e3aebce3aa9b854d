//! The mission figures of a run (ICD.md "Mission figures"), computed from the truth the run
//! recorded, and the requirements and goals of MISSION.md checked against them.
//!
//! Definitions (all stated in the report too). Times are counted from the run's start (its
//! first sample, the scenario's `start_time_s`), so that they compare with limits in orbits
//! whatever the start time:
//! - `detumble_time_s`: first sample with the true ‖ω‖ ≤ `detumble_rate_rad_s` (0.05 rad/s).
//! - `handover_time_s`: first sample where the GNC's `mode` is POINTING (2).
//! - The evaluation window: every sample with t ≥ handover + `settling_time_s`. Without a
//!   handover, or with no sample in the window, the pointing figures are `None` and their
//!   requirements fail.
//! - `ape_p9973_deg`: principal angle between the true A_BN and the target A_BN_target.
//! - `rpe_p9973_deg_s`: the true ‖ω‖ in deg/s.
//! - `ad_error_p9973_deg`: principal angle between the GNC's A_BN_est and the true A_BN.
//! - `rate_error_p9973_rad_s`: ‖ω_est − ω_true‖.
//! - "3σ" = the 99.73th percentile of the window's samples, [`percentile`] (linear
//!   interpolation between closest ranks, Hyndman & Fan type 7, numpy's default).
//! - `rw_h_max_abs_nms`: max |h_rw| over the whole run; the wheel counts as saturated when it
//!   reaches its momentum limit (within [`SATURATION_REL_TOL`]).
//! - `mtq_saturated_fraction`: fraction of all samples in which at least one applied dipole
//!   is at its limit (within [`SATURATION_REL_TOL`]).
//! - `tracker_status_fraction`: the star tracker's availability (issue 17), the fraction of all
//!   samples in each `st_status` code 0..6 ([`TRACKER_STATUS_NAMES`]), when the system has a
//!   tracker component (`[metrics] tracker`, default `sensors`) with that output.
//!
//! Principal angle: θ of R = A₁A₂ᵀ from atan2(‖vee(R − Rᵀ)‖/2, (tr R − 1)/2), which keeps full
//! relative precision near 0 (where arccos of the trace loses half the digits) and near π.

use adcs_core::attitude::principal_angle;
use nalgebra::Matrix3;
use serde::Serialize;

/// A 3×3 matrix, row-major: `m[3 * (row) + col]`.
pub type Mat3 = [f64; 9];

/// The identity [`Mat3`].
pub const IDENTITY: Mat3 = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];

/// The percentile that "3σ" stands for.
pub const P_3SIGMA: f64 = 0.9973;

/// A value within this fraction of its limit counts as at the limit (saturated).
pub const SATURATION_REL_TOL: f64 = 1e-6;

/// Principal rotation angle between two DCMs [rad], robust near 0 and π: the units' own
/// [`adcs_core::attitude::principal_angle`] of the row-major matrices.
pub fn principal_angle_rad(a1: &Mat3, a2: &Mat3) -> f64 {
    principal_angle(&Matrix3::from_row_slice(a1), &Matrix3::from_row_slice(a2))
}

/// The type-7 percentile of the project ([`adcs_core::stats::percentile`]).
pub use adcs_core::stats::percentile;

/// One instant of the truth and the GNC's view, as the master samples it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    /// Plant: `A_BN`, `omega_BN_B`, `h_rw`, `m_applied`, `rw_torque_applied`.
    pub a_bn: Mat3,
    pub omega_bn_b_rad_s: [f64; 3],
    pub h_rw_nms: f64,
    pub m_applied_am2: [f64; 3],
    pub rw_torque_applied_nm: f64,
    /// GNC: `A_BN_est`, `omega_BN_B_est`, `mode`.
    pub a_bn_est: Mat3,
    pub omega_bn_b_est_rad_s: [f64; 3],
    pub mode: i32,
    /// Star tracker: `st_status`, when the system has a tracker with one.
    pub tracker_status: Option<i32>,
}

/// The star tracker's `st_status` codes (ICD "Additions: the real star tracker"), by code.
pub const TRACKER_STATUS_NAMES: [&str; 7] =
    ["tracking", "Sun in the exclusion cone", "Earth", "Moon", "rate too high", "acquiring", "fewer than 2 stars"];

/// The time series the figures and the plots are made of (one entry per [`Sample`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    pub t_s: Vec<f64>,
    /// True ‖ω‖ [rad/s].
    pub omega_norm_rad_s: Vec<f64>,
    /// Principal angle true vs target [deg].
    pub ape_deg: Vec<f64>,
    /// Principal angle estimate vs true [deg].
    pub ad_error_deg: Vec<f64>,
    /// ‖ω_est − ω_true‖ [rad/s].
    pub rate_error_rad_s: Vec<f64>,
    pub mode: Vec<i32>,
    pub h_rw_nms: Vec<f64>,
    pub m_applied_am2: [Vec<f64>; 3],
    pub rw_torque_applied_nm: Vec<f64>,
    /// The star tracker's `st_status` (empty when the system has no tracker).
    pub tracker_status: Vec<i32>,
}

fn norm3(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl Trajectory {
    /// Time of the first sample, the run's start [s] (0 when empty).
    pub fn start_s(&self) -> f64 {
        self.t_s.first().copied().unwrap_or(0.0)
    }

    /// Appends a sample; `target` is the target A_BN.
    pub fn push(&mut self, s: &Sample, target: &Mat3) {
        self.t_s.push(s.t_s);
        self.omega_norm_rad_s.push(norm3(&s.omega_bn_b_rad_s));
        self.ape_deg.push(principal_angle_rad(&s.a_bn, target).to_degrees());
        self.ad_error_deg.push(principal_angle_rad(&s.a_bn_est, &s.a_bn).to_degrees());
        let de = [
            s.omega_bn_b_est_rad_s[0] - s.omega_bn_b_rad_s[0],
            s.omega_bn_b_est_rad_s[1] - s.omega_bn_b_rad_s[1],
            s.omega_bn_b_est_rad_s[2] - s.omega_bn_b_rad_s[2],
        ];
        self.rate_error_rad_s.push(norm3(&de));
        self.mode.push(s.mode);
        self.h_rw_nms.push(s.h_rw_nms);
        for i in 0..3 {
            self.m_applied_am2[i].push(s.m_applied_am2[i]);
        }
        self.rw_torque_applied_nm.push(s.rw_torque_applied_nm);
        if let Some(st) = s.tracker_status {
            self.tracker_status.push(st);
        }
    }

    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// What the figures depend on besides the trajectory.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MetricSettings {
    /// Time after the handover before the pointing figures are evaluated [s].
    pub settling_time_s: f64,
    /// Detumbling threshold on the true ‖ω‖ [rad/s].
    pub detumble_rate_rad_s: f64,
    /// The GNC's handover threshold, drawn on the plots [rad/s].
    pub handover_rate_rad_s: f64,
    /// The `mode` value of POINTING.
    pub pointing_mode: i32,
    /// Orbital period, for the limits in orbits [s].
    pub orbit_period_s: f64,
    /// Magnetorquer limit per axis [A m²].
    pub mtq_max_am2: f64,
    /// Wheel momentum limit, min(rw_h_max, rw_inertia · rw_speed_max) [N m s].
    pub rw_h_limit_nms: f64,
}

/// The figures of one run (`None`: not reached, or no sample to evaluate).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figures {
    /// The run's start (its first sample) [s]; the times below are counted from it.
    pub start_time_s: f64,
    pub detumble_time_s: Option<f64>,
    pub handover_time_s: Option<f64>,
    pub ape_p9973_deg: Option<f64>,
    pub rpe_p9973_deg_s: Option<f64>,
    pub ad_error_p9973_deg: Option<f64>,
    pub rate_error_p9973_rad_s: Option<f64>,
    pub ape_max_deg: Option<f64>,
    pub rpe_max_deg_s: Option<f64>,
    pub ad_error_max_deg: Option<f64>,
    pub rate_error_max_rad_s: Option<f64>,
    pub rw_h_max_abs_nms: Option<f64>,
    pub mtq_saturated_fraction: Option<f64>,
    /// Start of the evaluation window, handover + settling [s].
    pub window_start_s: Option<f64>,
    pub window_samples: usize,
    /// Fraction of the window's samples in POINTING (below 1 if the GNC fell back).
    pub window_pointing_fraction: Option<f64>,
    /// Why the pointing figures are missing, if they are.
    pub window_note: Option<String>,
    /// After the handover, the first time from which the APE stays below the requirement's
    /// 5° until the end of the run: where the acquisition slew ends. A window that starts
    /// before it includes the slew (the settling time is too short for the run).
    pub ape_settled_time_s: Option<f64>,
    /// Fraction of all samples in each star tracker status 0..6 ([`TRACKER_STATUS_NAMES`]);
    /// `None` without a tracker. A code outside 0..6 is counted nowhere (the fractions then
    /// sum to less than 1).
    pub tracker_status_fraction: Option<[f64; 7]>,
}

/// APE limit of the seed requirement [deg] (also the threshold of `ape_settled_time_s`).
pub const APE_REQUIREMENT_DEG: f64 = 5.0;

/// The evaluation window: the handover time, the window's start (handover + settling) and
/// the indices of the samples in it.
pub fn evaluation_window(tr: &Trajectory, s: &MetricSettings) -> (Option<f64>, Option<f64>, Vec<usize>) {
    let n = tr.len();
    let start = tr.start_s();
    let handover_time_s = (0..n).find(|&k| tr.mode[k] == s.pointing_mode).map(|k| tr.t_s[k] - start);
    let window_start_s = handover_time_s.map(|t| t + s.settling_time_s);
    let window: Vec<usize> = match window_start_s {
        Some(t0) => (0..n).filter(|&k| tr.t_s[k] - start >= t0).collect(),
        None => Vec::new(),
    };
    (handover_time_s, window_start_s, window)
}

/// The samples the four 3σ figures are taken over, in the window's order and in the figures'
/// units, exactly as [`compute`] takes them: APE [deg], RPE [deg/s], determination error
/// [deg], rate estimation error [rad/s]. A Monte Carlo campaign pools these over its runs.
pub fn window_samples(tr: &Trajectory, window: &[usize]) -> [Vec<f64>; 4] {
    let pick = |v: &Vec<f64>, scale: f64| -> Vec<f64> { window.iter().map(|&k| v[k] * scale).collect() };
    [
        pick(&tr.ape_deg, 1.0),
        pick(&tr.omega_norm_rad_s, 180.0 / std::f64::consts::PI),
        pick(&tr.ad_error_deg, 1.0),
        pick(&tr.rate_error_rad_s, 1.0),
    ]
}

/// Computes the figures (see the module documentation for the definitions).
pub fn compute(tr: &Trajectory, s: &MetricSettings) -> Figures {
    let n = tr.len();
    let start = tr.start_s();
    let detumble_time_s = (0..n).find(|&k| tr.omega_norm_rad_s[k] <= s.detumble_rate_rad_s).map(|k| tr.t_s[k] - start);
    let (handover_time_s, window_start_s, window) = evaluation_window(tr, s);
    let end = tr.t_s.last().map_or(0.0, |t| t - start);
    let window_note = match (handover_time_s, window_start_s) {
        (None, _) => Some(format!("no handover to POINTING within the run (0 to {end} s)")),
        (Some(_), Some(t0)) if window.is_empty() => {
            Some(format!("the run ends at {end} s, before handover + settling = {t0} s"))
        }
        _ => None,
    };
    let [ape, rpe, ad, re] = window_samples(tr, &window);
    let p = |v: &[f64]| percentile(v, P_3SIGMA);
    let max = |v: &[f64]| v.iter().copied().reduce(f64::max);
    let pointing = window.iter().filter(|&&k| tr.mode[k] == s.pointing_mode).count();
    let at_limit = |x: f64, lim: f64| x.abs() >= lim * (1.0 - SATURATION_REL_TOL);
    let saturated = (0..n).filter(|&k| (0..3).any(|i| at_limit(tr.m_applied_am2[i][k], s.mtq_max_am2))).count();
    let ape_settled_time_s = handover_time_s.and_then(|th| {
        let mut first = None;
        for k in (0..n).rev() {
            let t = tr.t_s[k] - start;
            if t < th || tr.ape_deg[k].is_nan() || tr.ape_deg[k] >= APE_REQUIREMENT_DEG {
                break;
            }
            first = Some(t);
        }
        first
    });
    Figures {
        start_time_s: start,
        ape_settled_time_s,
        detumble_time_s,
        handover_time_s,
        ape_p9973_deg: p(&ape),
        rpe_p9973_deg_s: p(&rpe),
        ad_error_p9973_deg: p(&ad),
        rate_error_p9973_rad_s: p(&re),
        ape_max_deg: max(&ape),
        rpe_max_deg_s: max(&rpe),
        ad_error_max_deg: max(&ad),
        rate_error_max_rad_s: max(&re),
        rw_h_max_abs_nms: tr.h_rw_nms.iter().map(|h| h.abs()).reduce(f64::max),
        mtq_saturated_fraction: (n > 0).then(|| saturated as f64 / n as f64),
        window_start_s,
        window_samples: window.len(),
        window_pointing_fraction: (!window.is_empty()).then(|| pointing as f64 / window.len() as f64),
        window_note,
        tracker_status_fraction: tracker_status_fraction(&tr.tracker_status),
    }
}

/// Fraction of `status` samples in each code 0..6 (`None` when empty).
pub fn tracker_status_fraction(status: &[i32]) -> Option<[f64; 7]> {
    if status.is_empty() {
        return None;
    }
    let mut count = [0usize; 7];
    for &s in status {
        if let Some(c) = usize::try_from(s).ok().and_then(|k| count.get_mut(k)) {
            *c += 1;
        }
    }
    Some(count.map(|c| c as f64 / status.len() as f64))
}

/// Orbital period of a two-body orbit of semi-major axis `a_m` [s].
pub fn orbit_period_s(a_m: f64) -> f64 {
    const MU_EARTH_M3_S2: f64 = 3.986004418e14;
    2.0 * std::f64::consts::PI * (a_m.powi(3) / MU_EARTH_M3_S2).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::{goals, requirements, Check, Figure};

    /// Rotation about a unit axis by `angle` (Rodrigues), row-major.
    fn rot(axis: [f64; 3], angle: f64) -> Mat3 {
        let n = norm3(&axis);
        let (x, y, z) = (axis[0] / n, axis[1] / n, axis[2] / n);
        let (s, c) = angle.sin_cos();
        let v = 1.0 - c;
        [
            c + x * x * v,
            x * y * v - z * s,
            x * z * v + y * s,
            y * x * v + z * s,
            c + y * y * v,
            y * z * v - x * s,
            z * x * v - y * s,
            z * y * v + x * s,
            c + z * z * v,
        ]
    }

    fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
        let mut m = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                m[3 * i + j] = (0..3).map(|k| a[3 * i + k] * b[3 * k + j]).sum();
            }
        }
        m
    }

    /// Truth: a rotation by θ about any axis, applied to any attitude, is θ away (1e-15 rad
    /// relative near 0, where arccos of the trace would give 0 or 1.5e-8 for θ = 1e-9).
    #[test]
    fn principal_angle_known_rotations() {
        let base = rot([0.3, -0.5, 0.8], 1.2);
        for &theta in &[0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.1, 1.0, 2.0, 3.0, std::f64::consts::PI - 1e-6] {
            for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 2.0, -3.0]] {
                let a = mul(&rot(axis, theta), &base);
                let got = principal_angle_rad(&a, &base);
                assert!((got - theta).abs() <= 1e-15 + 1e-12 * theta, "θ = {theta}: {got}");
                let sym = principal_angle_rad(&base, &a);
                assert!((sym - got).abs() <= 1e-15 + 1e-12 * theta);
            }
        }
        assert_eq!(principal_angle_rad(&IDENTITY, &IDENTITY), 0.0);
    }

    /// Truth: numpy.percentile (type 7) by hand: [1..=100] median 50.5; 0..=10000 at 0.9973 is
    /// 9973 exactly; a two-point interpolation; empty → None; NaN propagates.
    #[test]
    fn percentile_type7() {
        let x: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(percentile(&x, 0.5), Some(50.5));
        assert_eq!(percentile(&x, 0.0), Some(1.0));
        assert_eq!(percentile(&x, 1.0), Some(100.0));
        let y: Vec<f64> = (0..=10000).rev().map(f64::from).collect();
        assert!((percentile(&y, P_3SIGMA).unwrap() - 9973.0).abs() < 1e-9);
        // numpy.percentile([0, 10], 99.73) = 9.973
        assert!((percentile(&[10.0, 0.0], P_3SIGMA).unwrap() - 9.973).abs() < 1e-12);
        assert_eq!(percentile(&[4.0], P_3SIGMA), Some(4.0));
        assert_eq!(percentile(&[], 0.5), None);
        assert!(percentile(&[1.0, f64::NAN], 0.5).unwrap().is_nan());
    }

    fn settings() -> MetricSettings {
        MetricSettings {
            settling_time_s: 100.0,
            detumble_rate_rad_s: 0.05,
            handover_rate_rad_s: 5e-3,
            pointing_mode: 2,
            orbit_period_s: 1000.0,
            mtq_max_am2: 30.0,
            rw_h_limit_nms: 18.0,
        }
    }

    /// A synthetic run at 1 s: ‖ω‖ = 0.1 e^{−t/80} about X (so ‖ω‖ ≤ 0.05 first at
    /// t = ⌈80 ln 2⌉ = 56 s); mode 2 from t = 500 s; attitude error about Z of
    /// θ(t) = 1e-3 · (t mod 10) deg vs the target; estimate 0.002° off about Y; rate estimate
    /// off by [3e-6, 4e-6, 0] (norm 5e-6); wheel momentum 10 sin(t/50); magnetorquer X at
    /// its 30 A m² limit for t < 100 s.
    fn synthetic(n: usize) -> Trajectory {
        let mut tr = Trajectory::default();
        for k in 0..n {
            let t = k as f64;
            let w = 0.1 * (-t / 80.0).exp();
            let a = rot([0.0, 0.0, 1.0], (1e-3 * (t % 10.0)).to_radians());
            let est = mul(&rot([0.0, 1.0, 0.0], 0.002_f64.to_radians()), &a);
            let s = Sample {
                t_s: t,
                a_bn: a,
                omega_bn_b_rad_s: [w, 0.0, 0.0],
                h_rw_nms: 10.0 * (t / 50.0).sin(),
                m_applied_am2: [if t < 100.0 { -30.0 } else { 1.0 }, 0.0, 0.0],
                rw_torque_applied_nm: 0.0,
                a_bn_est: est,
                omega_bn_b_est_rad_s: [w + 3e-6, 4e-6, 0.0],
                mode: if t >= 500.0 { 2 } else { 1 },
                tracker_status: None,
            };
            tr.push(&s, &IDENTITY);
        }
        tr
    }

    #[test]
    fn figures_of_a_synthetic_run() {
        let tr = synthetic(2000);
        let f = compute(&tr, &settings());
        assert_eq!(f.detumble_time_s, Some(56.0)); // 80 ln 2 = 55.45
        assert_eq!(f.handover_time_s, Some(500.0));
        assert_eq!(f.window_start_s, Some(600.0));
        assert_eq!(f.window_samples, 1400);
        assert_eq!(f.window_pointing_fraction, Some(1.0));
        assert_eq!(f.ape_settled_time_s, Some(500.0), "APE < 5° from the handover on");
        // APE: θ = 1e-3 · (0..9) deg, 140 of each value in the window; the 99.73th percentile
        // of 1400 samples: h = 1399 · 0.9973 = 1395.22, both ranks in the top group: 9e-3.
        assert!((f.ape_p9973_deg.unwrap() - 9e-3).abs() < 1e-12, "{f:?}");
        assert!((f.ad_error_p9973_deg.unwrap() - 0.002).abs() < 1e-10);
        assert!((f.rate_error_p9973_rad_s.unwrap() - 5e-6).abs() < 1e-15);
        // RPE: the window's rates 0.1 e^{-t/80}, t = 600..1999, in deg/s
        let rpe: Vec<f64> = (600..2000).map(|t| (0.1 * (-(t as f64) / 80.0).exp()).to_degrees()).collect();
        assert!((f.rpe_p9973_deg_s.unwrap() - percentile(&rpe, P_3SIGMA).unwrap()).abs() < 1e-15);
        assert!(f.rpe_p9973_deg_s.unwrap() < f.rpe_max_deg_s.unwrap());
        assert!((f.rw_h_max_abs_nms.unwrap() - 10.0).abs() < 1e-3);
        assert_eq!(f.mtq_saturated_fraction, Some(100.0 / 2000.0));
        let req = requirements(&f, &settings());
        assert!(req.iter().all(|c| c.pass), "{req:?}");
        let goals = goals(&f, &settings());
        // the rate error passes 1e-5, the detumbling 0.9 orbit = 900 s, the handover 1750 s
        assert!(goals.iter().all(|c| c.pass), "{goals:?}");
    }

    /// Truth: the same run started at t = 86 400 s (a scenario's `start_time_s`) has the same
    /// figures, its times counted from its start, and passes the same requirements and goals
    /// (before, a detumbling at 56 s after the start counted as 86 456 s, beyond 3 orbits).
    #[test]
    fn figures_count_from_the_start() {
        let base = synthetic(2000);
        let shift = 86_400.0;
        let mut tr = base.clone();
        tr.t_s.iter_mut().for_each(|t| *t += shift);
        let (f0, f) = (compute(&base, &settings()), compute(&tr, &settings()));
        assert_eq!(f.start_time_s, shift);
        assert_eq!(Figures { start_time_s: 0.0, ..f.clone() }, f0);
        let pass = |c: &[Check]| c.iter().map(|c| c.pass).collect::<Vec<_>>();
        assert_eq!(pass(&requirements(&f, &settings())), pass(&requirements(&f0, &settings())));
        assert_eq!(pass(&goals(&f, &settings())), pass(&goals(&f0, &settings())));
    }

    /// Truth: counting by hand: 10 samples with codes 0 (5), 2 (3), 5 (1) and 9 (outside the
    /// ICD's codes, counted nowhere) give 0.5, 0.3, 0.1; no tracker gives `None`.
    #[test]
    fn tracker_status_fractions_count_each_code() {
        let f = tracker_status_fraction(&[0, 0, 2, 2, 0, 5, 2, 0, 0, 9]).unwrap();
        assert_eq!(f, [0.5, 0.0, 0.3, 0.0, 0.0, 0.1, 0.0]);
        assert_eq!(tracker_status_fraction(&[]), None);
        assert_eq!(compute(&synthetic(600), &settings()).tracker_status_fraction, None);
    }

    /// Truth: a run without handover fails the pointing requirements with a note, and keeps
    /// the detumbling figure; a run ending before handover + settling says so.
    #[test]
    fn honest_without_handover() {
        let mut tr = synthetic(400);
        let f = compute(&tr, &settings());
        assert_eq!(f.handover_time_s, None);
        assert_eq!(f.ape_p9973_deg, None);
        assert!(f.window_note.as_deref().unwrap().contains("no handover"));
        let req = requirements(&f, &settings());
        let ape = req.iter().find(|c| c.figure == Figure::Ape).unwrap();
        assert!(!ape.pass && ape.note.as_deref().unwrap().contains("no handover"));
        assert!(req.iter().find(|c| c.figure == Figure::DetumbleTime).unwrap().pass);

        tr = synthetic(550);
        let f = compute(&tr, &settings());
        assert_eq!(f.handover_time_s, Some(500.0));
        assert_eq!(f.window_samples, 0);
        assert!(f.window_note.as_deref().unwrap().contains("before handover + settling"), "{f:?}");
        assert!(requirements(&f, &settings()).iter().filter(|c| !c.pass).count() == 3);
    }

    /// Truth: a rate that never falls below the threshold, a saturated wheel and a NaN error
    /// all fail.
    #[test]
    fn failures_are_reported() {
        let mut tr = Trajectory::default();
        for k in 0..10 {
            let s = Sample {
                t_s: k as f64,
                a_bn: IDENTITY,
                omega_bn_b_rad_s: [0.1, 0.0, 0.0],
                h_rw_nms: if k == 5 { -18.0 } else { 0.0 },
                m_applied_am2: [0.0; 3],
                rw_torque_applied_nm: 0.0,
                a_bn_est: IDENTITY,
                omega_bn_b_est_rad_s: [f64::NAN, 0.0, 0.0],
                mode: 2,
                tracker_status: None,
            };
            tr.push(&s, &IDENTITY);
        }
        let mut st = settings();
        st.settling_time_s = 0.0;
        let f = compute(&tr, &st);
        assert_eq!(f.detumble_time_s, None);
        let req = requirements(&f, &st);
        assert!(!req[0].pass);
        let rw = req.iter().find(|c| c.figure == Figure::RwHMaxAbs).unwrap();
        assert_eq!(rw.value, Some(18.0));
        assert!(!rw.pass);
        assert!(f.rate_error_p9973_rad_s.unwrap().is_nan());
        let g = goals(&f, &st);
        let re = g.iter().find(|c| c.figure == Figure::RateError).unwrap();
        assert!(!re.pass && re.note.as_deref().unwrap().contains("NaN"));
    }

    /// Truth: Kepler's third law for a = 6878 km: T = 5676.98 s (MISSION.md rounds to 5676.8).
    #[test]
    fn orbit_period() {
        let t = orbit_period_s(6878e3);
        assert!((t - 5677.0).abs() < 0.5, "{t}");
    }
}
