//! Three-axis fluxgate magnetometer error model.
//!
//! `b_meas = Q(sat(S_nl(S_asym(S(M_orth M_mis b_true))) + bias(t) + n_white(t) + n_pink(t)))`
//!
//! read as a pipeline in [`Magnetometer::measure`]: truth in → geometry (misalignment,
//! non-orthogonality) → scale-factor chain (scale, asymmetry, non-linearity) → additive
//! errors (bias random walk, white noise, pink noise) → range saturation → quantisation.
//! Each stage is a small pure function, tested alone; the README gives the equations.

use crate::clock::SampleClock;
use crate::noise::{self, PinkNoise3, RandomWalk3, Source, WhiteNoise3};
use crate::ParamError;
use adcs_core::attitude::dcm_from_rotation_vector;
use adcs_core::constants::NT;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Largest |angle| accepted for each non-orthogonality angle [rad] (≈ 5.7°, well above
/// the datasheet's 1°); the axis construction needs the angles small.
pub const MAX_NONORTHOGONALITY_RAD: f64 = 0.1;
/// Largest |value| of a scale-factor error, asymmetry or non-linearity coefficient.
pub const MAX_SCALE_ERROR: f64 = 0.5;
// Plausibility bounds (issue 15), the same as the `min`/`max` of the variable table
// (adcs_sensors_model): far beyond any magnetometer, far below what overflows.
/// Largest white-noise density [T/√Hz] (2000 × the datasheet's 500 pT/√Hz).
pub const MAX_NOISE_DENSITY_T_RT_HZ: f64 = 1e-6;
/// Smallest non-zero quantisation step [T]: b/step stays finite (5e-324 gave ±inf).
pub const MIN_RESOLUTION_T: f64 = 1e-12;
/// Range of `mag_range` [T]: 100 nT to 10 mT; (b/range)² of the non-linearity stays finite.
pub const RANGE_BOUNDS_T: (f64, f64) = (1e-7, 1e-2);
/// Largest bias random-walk coefficient [T/√s] (5e4 × the default; DBL_MAX gave NaN).
pub const MAX_BIAS_RANDOM_WALK_T_RT_S: f64 = 1e-6;
/// Largest pink-noise coefficient [T] (1e4 × the default; DBL_MAX gave NaN at once).
pub const MAX_PINK_NOISE_T: f64 = 1e-6;

/// Magnetometer parameters, SI. The ICD name of each is in its doc comment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MagParams {
    /// `mag_period` [s]: sample period. Default 0.1 s (10 Hz, datasheet).
    pub period_s: f64,
    /// `mag_noise_density` [T/√Hz]: one-sided white-noise density. Default 500 pT/√Hz (datasheet).
    pub noise_density_t_rt_hz: f64,
    /// `mag_resolution` [T]: quantisation step, 0 = none. Default 7.324 nT (datasheet; = 2·60 000 nT / 2¹⁴).
    pub resolution_t: f64,
    /// `mag_range` [T]: per-axis saturation (full scale). Default 60 000 nT (datasheet).
    pub range_t: f64,
    /// `mag_misalignment[1..3]` [rad]: rotation vector φ of the sensor frame S relative to
    /// B, `A_SB = exp(−[φ×])`. Default [0.1°, −0.1°, 0.1°] (assumed mounting accuracy).
    pub misalignment_rad: Vector3<f64>,
    /// `mag_nonorthogonality[1..3]` [rad]: [α_xy, α_yz, α_zx], the angle by which each pair of
    /// sensing axes falls short of 90°. Default [0.5°, −0.5°, 0.5°] (inside the datasheet's < ±1°).
    pub nonorthogonality_rad: Vector3<f64>,
    /// `mag_scale[1..3]` [1]: scale-factor error s (gain 1 + s; 0 = perfect).
    /// Default [+0.5 %, −0.3 %, +0.2 %] (assumed, uncalibrated fluxgate).
    pub scale: Vector3<f64>,
    /// `mag_scale_asymmetry[1..3]` [1]: a = (K₊ − K₋)/K̄ (IEEE Std 528), gains 1 ± a/2 for
    /// positive / negative input. Default [0.1 %, −0.1 %, 0.1 %] (assumed).
    pub scale_asymmetry: Vector3<f64>,
    /// `mag_scale_nonlinearity[1..3]` [1]: k in `y = x (1 + k (x/range)²)`, the output error at
    /// full scale as a fraction of full scale. Default 0.015 % (assumed, typical fluxgate linearity).
    pub scale_nonlinearity: Vector3<f64>,
    /// `mag_bias0[1..3]` [T]: bias at t = t_start. Default [50, −30, 20] nT (assumed residual offset).
    pub bias0_t: Vector3<f64>,
    /// `mag_bias_random_walk` [T/√s]: bias random-walk coefficient q. Default 0.02 nT/√s
    /// (assumed: 2.6 nT 1σ drift over the 3-orbit scenario).
    pub bias_random_walk_t_rt_s: f64,
    /// `mag_pink_noise` [T]: 1/f coefficient h, one-sided PSD `h²/f`; its Allan flicker floor
    /// is `h √(2 ln 2)`. Default 0.1 nT (assumed: 1/f meets the white density at 0.04 Hz).
    pub pink_noise_t: f64,
}

impl Default for MagParams {
    fn default() -> Self {
        let deg = 1f64.to_radians();
        MagParams {
            period_s: 0.1,
            noise_density_t_rt_hz: 500e-12,
            resolution_t: 7.324 * NT,
            range_t: 60_000.0 * NT,
            misalignment_rad: Vector3::new(0.1, -0.1, 0.1) * deg,
            nonorthogonality_rad: Vector3::new(0.5, -0.5, 0.5) * deg,
            scale: Vector3::new(5e-3, -3e-3, 2e-3),
            scale_asymmetry: Vector3::new(1e-3, -1e-3, 1e-3),
            scale_nonlinearity: Vector3::repeat(1.5e-4),
            bias0_t: Vector3::new(50.0, -30.0, 20.0) * NT,
            bias_random_walk_t_rt_s: 0.02 * NT,
            pink_noise_t: 0.1 * NT,
        }
    }
}

fn check(ok: bool, variable: &str, value: f64, allowed: &str) -> Result<(), ParamError> {
    if ok {
        Ok(())
    } else {
        Err(ParamError::new(variable, value, allowed))
    }
}

fn check3(v: &Vector3<f64>, name: &str, max_abs: f64, unit: &str) -> Result<(), ParamError> {
    for i in 0..3 {
        check(
            v[i].is_finite() && v[i].abs() <= max_abs,
            &format!("{name}[{}]", i + 1),
            v[i],
            &format!("finite, |value| ≤ {max_abs}{unit}"),
        )?;
    }
    Ok(())
}

impl MagParams {
    /// A perfect magnetometer: every error source off, default period and range,
    /// no quantisation. Switch single sources on to study them.
    pub fn ideal() -> Self {
        MagParams {
            resolution_t: 0.0,
            misalignment_rad: Vector3::zeros(),
            nonorthogonality_rad: Vector3::zeros(),
            scale: Vector3::zeros(),
            scale_asymmetry: Vector3::zeros(),
            scale_nonlinearity: Vector3::zeros(),
            bias0_t: Vector3::zeros(),
            noise_density_t_rt_hz: 0.0,
            bias_random_walk_t_rt_s: 0.0,
            pink_noise_t: 0.0,
            ..MagParams::default()
        }
    }

    /// Refuses any value the model cannot honour, naming the ICD variable.
    pub fn validate(&self) -> Result<(), ParamError> {
        check(
            self.period_s.is_finite() && self.period_s >= 1e-6 && self.period_s <= 1e6,
            "mag_period",
            self.period_s,
            "finite, 1e-6 s ≤ period ≤ 1e6 s",
        )?;
        check(
            (0.0..=MAX_NOISE_DENSITY_T_RT_HZ).contains(&self.noise_density_t_rt_hz),
            "mag_noise_density",
            self.noise_density_t_rt_hz,
            &format!("finite, 0 ≤ density ≤ {MAX_NOISE_DENSITY_T_RT_HZ:e} T/√Hz"),
        )?;
        let (range_lo, range_hi) = RANGE_BOUNDS_T;
        check(
            (range_lo..=range_hi).contains(&self.range_t),
            "mag_range",
            self.range_t,
            &format!("finite, {range_lo:e} T ≤ range ≤ {range_hi:e} T"),
        )?;
        check(
            (self.resolution_t == 0.0 || self.resolution_t >= MIN_RESOLUTION_T) && self.resolution_t < self.range_t,
            "mag_resolution",
            self.resolution_t,
            &format!("0 (off), or {MIN_RESOLUTION_T:e} T ≤ resolution < mag_range = {} T", self.range_t),
        )?;
        check3(&self.misalignment_rad, "mag_misalignment", std::f64::consts::PI, " rad")?;
        check3(&self.nonorthogonality_rad, "mag_nonorthogonality", MAX_NONORTHOGONALITY_RAD, " rad")?;
        check3(&self.scale, "mag_scale", MAX_SCALE_ERROR, "")?;
        check3(&self.scale_asymmetry, "mag_scale_asymmetry", MAX_SCALE_ERROR, "")?;
        check3(&self.scale_nonlinearity, "mag_scale_nonlinearity", MAX_SCALE_ERROR, "")?;
        check3(&self.bias0_t, "mag_bias0", self.range_t, " T (mag_range)")?;
        check(
            (0.0..=MAX_BIAS_RANDOM_WALK_T_RT_S).contains(&self.bias_random_walk_t_rt_s),
            "mag_bias_random_walk",
            self.bias_random_walk_t_rt_s,
            &format!("finite, 0 ≤ q ≤ {MAX_BIAS_RANDOM_WALK_T_RT_S:e} T/√s"),
        )?;
        check(
            (0.0..=MAX_PINK_NOISE_T).contains(&self.pink_noise_t),
            "mag_pink_noise",
            self.pink_noise_t,
            &format!("finite, 0 ≤ h ≤ {MAX_PINK_NOISE_T:e} T"),
        )?;
        Ok(())
    }

    /// The white-noise σ per sample [T]: `D √(f_s/2)`.
    pub fn white_sigma_t(&self) -> f64 {
        WhiteNoise3::sigma_from_density(self.noise_density_t_rt_hz, self.period_s)
    }
}

/// The latest magnetometer sample, held between samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MagOutput {
    /// `mag_b[1..3]` [T]: measured field, sensor axes reported as body axes.
    pub b_b_t: Vector3<f64>,
    /// `mag_valid`: a sample has been taken.
    pub valid: bool,
    /// Sample counter: 1 after the first sample, +1 per sample (wraps at i32::MAX).
    pub seq: i32,
}

impl Default for MagOutput {
    fn default() -> Self {
        MagOutput { b_b_t: Vector3::zeros(), valid: false, seq: 0 }
    }
}

/// `M_orth`: rows are the unit sensing axes in an orthogonal sensor frame.
/// e_x = x̂; e_y in the x–y plane with angle(e_x, e_y) = 90° − α_xy; e_z with
/// angle(e_y, e_z) = 90° − α_yz and angle(e_z, e_x) = 90° − α_zx, exactly.
pub fn nonorthogonality_matrix(alpha: &Vector3<f64>) -> Matrix3<f64> {
    let (s_xy, c_xy) = alpha[0].sin_cos();
    let s_yz = alpha[1].sin();
    let s_zx = alpha[2].sin();
    let zx = s_zx;
    let zy = (s_yz - s_xy * s_zx) / c_xy;
    let zz = (1.0 - zx * zx - zy * zy).sqrt();
    Matrix3::new(1.0, 0.0, 0.0, s_xy, c_xy, 0.0, zx, zy, zz)
}

/// `S_nl(S_asym(S(x)))`, axis by axis.
#[inline]
pub fn scale_factor_chain(x: &Vector3<f64>, p: &MagParams) -> Vector3<f64> {
    Vector3::from_fn(|i, _| {
        let y = (1.0 + p.scale[i]) * x[i];
        let half_a = 0.5 * p.scale_asymmetry[i];
        let z = if y >= 0.0 { (1.0 + half_a) * y } else { (1.0 - half_a) * y };
        let u = z / p.range_t;
        z * (1.0 + p.scale_nonlinearity[i] * u * u)
    })
}

/// Per-axis clamp to ±range.
#[inline]
pub fn saturate(x: &Vector3<f64>, range: f64) -> Vector3<f64> {
    x.map(|v| v.clamp(-range, range))
}

/// Mid-tread quantiser, `r · round(x/r)` (half away from zero); identity for r = 0.
#[inline]
pub fn quantise(x: &Vector3<f64>, resolution: f64) -> Vector3<f64> {
    if resolution == 0.0 {
        *x
    } else {
        x.map(|v| resolution * (v / resolution).round())
    }
}

/// The magnetometer: parameters, precomputed geometry, noise states, clock and output.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Magnetometer {
    params: MagParams,
    /// `M_orth · M_mis` (`M_mis = A_SB`).
    geometry: Matrix3<f64>,
    clock: SampleClock,
    white: WhiteNoise3,
    bias: RandomWalk3,
    pink: PinkNoise3,
    out: MagOutput,
}

impl Magnetometer {
    pub fn new(params: MagParams, seed: u64) -> Result<Self, ParamError> {
        params.validate()?;
        let geometry =
            nonorthogonality_matrix(&params.nonorthogonality_rad) * dcm_from_rotation_vector(&params.misalignment_rad);
        let mut m = Magnetometer {
            clock: SampleClock::new(params.period_s),
            white: WhiteNoise3::new(0.0, noise::stream(seed, Source::MagWhiteNoise)),
            bias: RandomWalk3::new(Vector3::zeros(), 0.0, 1.0, noise::stream(seed, Source::MagBiasRandomWalk)),
            pink: PinkNoise3::new(0.0, 1.0, noise::stream(seed, Source::MagPinkNoise)),
            out: MagOutput::default(),
            geometry,
            params,
        };
        m.restart(seed, 0.0);
        Ok(m)
    }

    /// Re-seeds every stream and clears the output; sample 0 will be at `t_start_s`.
    pub fn restart(&mut self, seed: u64, t_start_s: f64) {
        let p = &self.params;
        self.white = WhiteNoise3::new(p.white_sigma_t(), noise::stream(seed, Source::MagWhiteNoise));
        self.bias = RandomWalk3::new(
            p.bias0_t,
            p.bias_random_walk_t_rt_s,
            p.period_s,
            noise::stream(seed, Source::MagBiasRandomWalk),
        );
        self.pink = PinkNoise3::new(p.pink_noise_t, p.period_s, noise::stream(seed, Source::MagPinkNoise));
        self.clock.restart(t_start_s);
        self.out = MagOutput::default();
    }

    pub fn params(&self) -> &MagParams {
        &self.params
    }

    pub fn output(&self) -> &MagOutput {
        &self.out
    }

    pub fn clock(&self) -> &SampleClock {
        &self.clock
    }

    /// Refuses a restored magnetometer that `fresh` (built from its parameters and restarted at
    /// the start time) could not have become by communication point `t`: other parameters or
    /// mounting geometry, a clock that is not its own ([`SampleClock::check_restored`]), an output
    /// that is not finite.
    pub fn check_restored(&self, fresh: &Magnetometer, t: f64) -> Result<(), String> {
        if self.params != fresh.params || self.geometry != fresh.geometry {
            return Err("the magnetometer's parameters or geometry differ from those of its parameters".into());
        }
        self.clock.check_restored(&fresh.clock, t, "magnetometer")?;
        if !self.out.b_b_t.iter().all(|x| x.is_finite()) {
            return Err("the magnetometer's output is not finite".into());
        }
        Ok(())
    }

    /// Takes every sample due at communication point `t` with the true field `b_b_t`.
    #[inline]
    pub fn advance_to(&mut self, t: f64, b_b_t: &Vector3<f64>) {
        while let Some(k) = self.clock.take_due(t) {
            self.out.b_b_t = self.measure(k, b_b_t);
            self.out.valid = true;
            self.out.seq = self.out.seq.wrapping_add(1);
        }
    }

    /// One sample, index `k`: the pipeline truth → errors → saturation → quantisation.
    #[inline]
    fn measure(&mut self, k: u64, b_true_b: &Vector3<f64>) -> Vector3<f64> {
        let p = &self.params;
        // 1. truth in sensor axes: misalignment, then non-orthogonal sensing axes
        let b_axes = self.geometry * b_true_b;
        // 2. scale factor, asymmetry, non-linearity
        let b_scaled = scale_factor_chain(&b_axes, p);
        // 3. additive errors: bias (random walk from bias0), white and pink noise
        let bias = if k == 0 { *self.bias.value() } else { *self.bias.step() };
        let pink = if k == 0 { self.pink.value() } else { self.pink.step() };
        let white = self.white.draw();
        let b_noisy = b_scaled + bias + (white + pink);
        // 4. range saturation, 5. quantisation
        quantise(&saturate(&b_noisy, p.range_t), p.resolution_t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{log_log_slope, overlapping_allan_deviation, welch_psd};

    const B: Vector3<f64> = Vector3::new(21_000e-9, -14_000e-9, 35_000e-9);

    fn run(params: MagParams, seed: u64, n: usize, b: impl Fn(usize) -> Vector3<f64>) -> Vec<Vector3<f64>> {
        let period = params.period_s;
        let mut m = Magnetometer::new(params, seed).unwrap();
        (0..n)
            .map(|k| {
                m.advance_to(k as f64 * period, &b(k));
                m.output().b_b_t
            })
            .collect()
    }

    fn single(params: MagParams, b: &Vector3<f64>) -> Vector3<f64> {
        run(params, 1, 1, |_| *b)[0]
    }

    /// Truth: definition; all sources off ⇒ the truth, bit for bit.
    #[test]
    fn ideal_sensor_returns_truth() {
        for v in run(MagParams::ideal(), 3, 100, |k| B * (1.0 + k as f64 * 1e-3)).iter().enumerate() {
            assert_eq!(*v.1, B * (1.0 + v.0 as f64 * 1e-3));
        }
    }

    /// Signature of mag_bias0: a constant offset (tolerance: f64 rounding of |b| ≤ 2e-4 T, 1e-19 T).
    #[test]
    fn bias0_alone_is_a_constant_offset() {
        let p = MagParams { bias0_t: Vector3::new(50e-9, -30e-9, 20e-9), ..MagParams::ideal() };
        for (k, y) in run(p, 1, 50, |k| B * (k as f64 / 30.0)).iter().enumerate() {
            assert!((y - B * (k as f64 / 30.0) - Vector3::new(50e-9, -30e-9, 20e-9)).amax() < 1e-19);
        }
    }

    /// Signature of mag_scale: output proportional to input, gain 1 + s per axis (1e-15 relative).
    #[test]
    fn scale_alone_is_proportional() {
        let s = Vector3::new(5e-3, -3e-3, 2e-3);
        let p = MagParams { scale: s, ..MagParams::ideal() };
        for b in [B, -B * 0.3, B * 1.5] {
            let y = single(p.clone(), &b);
            for i in 0..3 {
                assert!((y[i] / b[i] - (1.0 + s[i])).abs() < 1e-15);
            }
        }
    }

    /// Signature of mag_scale_asymmetry: gains 1 + a/2 and 1 − a/2 for ±b, so
    /// (K₊ − K₋)/K̄ = a (IEEE Std 528 definition; tolerance 1e-14).
    #[test]
    fn asymmetry_differs_for_plus_and_minus() {
        let a = Vector3::new(2e-3, -1e-3, 4e-3);
        let p = MagParams { scale_asymmetry: a, ..MagParams::ideal() };
        let positive = B.abs();
        let yp = single(p.clone(), &positive);
        let ym = single(p, &-positive);
        for i in 0..3 {
            let kp = yp[i] / positive[i];
            let km = ym[i] / -positive[i];
            assert!(((kp - km) / (0.5 * (kp + km)) - a[i]).abs() < 1e-14);
        }
    }

    /// Signature of mag_scale_nonlinearity: error k·x³/R², odd and cubic (doubling x
    /// multiplies it by 8; at half scale it is k·R/8, so k·R at full scale before saturation).
    /// Tolerance 1e-6 on the ratio (the error is a difference of nearly equal numbers),
    /// 1e-10 relative at half scale.
    #[test]
    fn nonlinearity_is_cubic() {
        let k = 1.5e-4;
        let p = MagParams { scale_nonlinearity: Vector3::repeat(k), ..MagParams::ideal() };
        let r = p.range_t;
        let b1 = Vector3::new(10_000e-9, -20_000e-9, 25_000e-9);
        let e1 = single(p.clone(), &b1) - b1;
        let e2 = single(p.clone(), &(2.0 * b1)) - 2.0 * b1;
        for i in 0..3 {
            assert!((e2[i] / e1[i] - 8.0).abs() < 1e-6, "axis {i}: ratio {}", e2[i] / e1[i]);
        }
        let half = Vector3::repeat(0.5 * r);
        let eh = single(p, &half) - half;
        assert!((eh.x / (k * r / 8.0) - 1.0).abs() < 1e-10);
    }

    /// Signature of mag_misalignment: a rotation (norm kept, angle |φ|, output A_SB b).
    /// Truth: adcs_core::dcm_from_rotation_vector (Rodrigues). Tolerance 1e-15 relative.
    #[test]
    fn misalignment_is_a_rotation() {
        let phi = Vector3::new(0.3, -0.2, 0.1f64).map(f64::to_radians);
        let p = MagParams { misalignment_rad: phi, ..MagParams::ideal() };
        let y = single(p, &B);
        assert!((y.norm() / B.norm() - 1.0).abs() < 1e-15);
        assert!((y - dcm_from_rotation_vector(&phi) * B).amax() < 1e-20);
        let angle = y.cross(&B).norm().atan2(y.dot(&B));
        assert!(angle <= phi.norm() + 1e-12);
    }

    /// Signature of mag_nonorthogonality: probing with unit fields recovers M_orth, whose
    /// rows are unit vectors whose pairwise dot products are sin α_xy, sin α_yz, sin α_zx.
    /// Truth: the definition in the README. Tolerance 1e-15.
    #[test]
    fn nonorthogonality_sets_axis_pair_angles() {
        let alpha = Vector3::new(0.5, -0.7, 0.9f64).map(f64::to_radians);
        let p = MagParams { nonorthogonality_rad: alpha, ..MagParams::ideal() };
        let unit = 10_000e-9;
        let cols: Vec<Vector3<f64>> =
            [Vector3::x(), Vector3::y(), Vector3::z()].iter().map(|e| single(p.clone(), &(e * unit)) / unit).collect();
        let m = Matrix3::from_columns(&cols);
        let rows: Vec<Vector3<f64>> = (0..3).map(|i| m.row(i).transpose()).collect();
        for r in &rows {
            assert!((r.norm() - 1.0).abs() < 1e-15);
        }
        assert!((rows[0].dot(&rows[1]) - alpha[0].sin()).abs() < 1e-15);
        assert!((rows[1].dot(&rows[2]) - alpha[1].sin()).abs() < 1e-15);
        assert!((rows[2].dot(&rows[0]) - alpha[2].sin()).abs() < 1e-15);
    }

    /// Quantisation: every output is an integer multiple of the resolution and within
    /// half a step of the input (tolerance 1e-9 of a step for the multiple check).
    #[test]
    fn quantisation_on_the_grid() {
        let r = 7.324e-9;
        let p = MagParams { resolution_t: r, ..MagParams::ideal() };
        for (k, y) in run(p, 1, 2000, |k| B * (0.2 + k as f64 * 3.77e-4)).iter().enumerate() {
            let b = B * (0.2 + k as f64 * 3.77e-4);
            for i in 0..3 {
                let n = y[i] / r;
                assert!((n - n.round()).abs() < 1e-9, "not on the grid: {}", y[i]);
                assert!((y[i] - b[i]).abs() <= 0.5 * r * (1.0 + 1e-12));
            }
        }
    }

    /// Saturation: each axis clamps at ±range, the others pass; after quantisation the
    /// output is within half a step of ±range (datasheet: ±60 000 nT, 7.324 nT).
    #[test]
    fn saturation_at_range() {
        let p = MagParams::ideal();
        let r = p.range_t;
        let y = single(p, &Vector3::new(80_000e-9, -1e-3, 30_000e-9));
        assert_eq!(y, Vector3::new(r, -r, 30_000e-9));
        let q = MagParams { resolution_t: 7.324e-9, ..MagParams::ideal() };
        let y = single(q, &Vector3::new(1.0, -1.0, 0.0));
        assert!((y.x - r).abs() <= 0.5 * 7.324e-9 && (y.y + r).abs() <= 0.5 * 7.324e-9);
    }

    /// White noise: σ = D √(f_s/2) = 1.118 nT for the datasheet's 500 pT/√Hz at 10 Hz;
    /// sample σ within 2 % (N = 3·20 000, relative standard error 0.3 %), mean within
    /// 4 standard errors of 0, lag-1 autocorrelation |ρ₁| < 0.02 (4/√N).
    #[test]
    fn white_noise_sigma_matches_density() {
        let p = MagParams { noise_density_t_rt_hz: 500e-12, ..MagParams::ideal() };
        let sigma = 500e-12 * 5f64.sqrt();
        let e: Vec<Vector3<f64>> = run(p, 9, 20_000, |_| B).iter().map(|y| y - B).collect();
        for i in 0..3 {
            let x: Vec<f64> = e.iter().map(|v| v[i]).collect();
            let n = x.len() as f64;
            let mean = x.iter().sum::<f64>() / n;
            let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!((sd / sigma - 1.0).abs() < 0.02, "axis {i}: σ = {sd}");
            assert!(mean.abs() < 4.0 * sigma / n.sqrt());
            let rho1 = x.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / (n * sd * sd);
            assert!(rho1.abs() < 0.02, "axis {i}: ρ₁ = {rho1}");
        }
    }

    /// Bias random walk: increments are white with σ = q √T (2 %), the bias starts at
    /// bias0, and the spread over independent seeds grows as q √t (15 %, 200 seeds).
    #[test]
    fn bias_random_walk_signature() {
        let q = 0.05e-9;
        let p = MagParams { bias_random_walk_t_rt_s: q, bias0_t: Vector3::new(1e-8, 0.0, 0.0), ..MagParams::ideal() };
        let e: Vec<Vector3<f64>> = run(p.clone(), 4, 20_001, |_| B).iter().map(|y| y - B).collect();
        assert!((e[0] - Vector3::new(1e-8, 0.0, 0.0)).amax() < 1e-19);
        let inc: Vec<f64> = e.windows(2).flat_map(|w| (w[1] - w[0]).iter().copied().collect::<Vec<_>>()).collect();
        let sd = (inc.iter().map(|v| v * v).sum::<f64>() / inc.len() as f64).sqrt();
        assert!((sd / (q * 0.1f64.sqrt()) - 1.0).abs() < 0.02, "increment σ = {sd}");
        let finals: Vec<f64> = (0..200).map(|s| (run(p.clone(), 100 + s, 1001, |_| B)[1000] - B).y).collect();
        let spread = (finals.iter().map(|v| v * v).sum::<f64>() / 200.0).sqrt();
        let expect = q * 100f64.sqrt();
        assert!((spread / expect - 1.0).abs() < 0.15, "spread {spread} vs {expect}");
    }

    /// Pink noise: Welch PSD (2¹⁶-sample Hann segments, 50 % overlap, 2²⁰ samples) has a
    /// log-log slope of −1 ± 0.1 over 1e-3…1 Hz and S·f/h² within 25 % of 1 at 0.01 Hz and
    /// 0.1 Hz (truth: the design PSD h²/f; ~30 averaged segments ⇒ ±20 % scatter per bin,
    /// averaged over a third of a decade). Its Allan deviation is flat (flicker floor
    /// h √(2 ln 2), ±10 %) from 1 s to 100 s, unlike white noise relabelled (slope −1/2).
    #[test]
    fn pink_noise_is_one_over_f() {
        let h = 1e-9;
        let p = MagParams { pink_noise_t: h, ..MagParams::ideal() };
        let n = 1 << 20;
        let x: Vec<f64> = run(p, 21, n, |_| B).iter().map(|y| (y - B).x).collect();
        let (f, s) = welch_psd(&x, 0.1, 1 << 16);
        let band: Vec<(f64, f64)> =
            f.iter().zip(&s).filter(|(f, _)| **f >= 1e-3 && **f <= 1.0).map(|(a, b)| (*a, *b)).collect();
        let slope = log_log_slope(&band);
        assert!((slope + 1.0).abs() < 0.1, "PSD slope {slope}");
        for f0 in [0.01, 0.1] {
            let near: Vec<f64> = f
                .iter()
                .zip(&s)
                .filter(|(f, _)| **f >= f0 / 1.2 && **f <= f0 * 1.2)
                .map(|(f, s)| s * f / (h * h))
                .collect();
            let mean = near.iter().sum::<f64>() / near.len() as f64;
            assert!((mean - 1.0).abs() < 0.25, "S·f/h² at {f0} Hz = {mean}");
        }
        let floor = h * (2.0 * 2f64.ln()).sqrt();
        for pt in overlapping_allan_deviation(&x, 0.1, &[10, 100, 1000]) {
            assert!((pt.adev / floor - 1.0).abs() < 0.1, "τ = {} s: ADEV {} vs floor {floor}", pt.tau_s, pt.adev);
        }
    }

    /// Allan deviation of the error with the default sources (quantisation off, see the
    /// README): slope −1/2 ± 0.06 over τ = 0.1…1 s with level D/√(2τ) within 10 % at
    /// τ = 0.1 s (truth: white noise, σ_A² = D²/(2τ), IEEE Std 952); a rising branch at
    /// long τ: ADEV(3000 s) > 2 × ADEV(30 s) (expected ≈ 4.3: random walk q √(τ/3) ≈ 0.63 nT
    /// vs ≈ 0.15 nT near the floor) and the slope over 300…3000 s is > +0.2 (≈ +0.44 expected;
    /// the margin covers the scatter of ADEV at τ = 3000 s from 10⁶ samples, ≈ ±25 %).
    #[test]
    fn allan_deviation_slopes() {
        let p = MagParams { resolution_t: 0.0, ..MagParams::default() };
        let d = p.noise_density_t_rt_hz;
        let n = 1_000_000;
        let e: Vec<Vector3<f64>> = run(p, 2024, n, |_| B).iter().map(|y| y - B).collect();
        for axis in 0..3 {
            let x: Vec<f64> = e.iter().map(|v| v[axis]).collect();
            let pts = overlapping_allan_deviation(&x, 0.1, &[1, 2, 4, 10, 300, 3_000, 30_000]);
            let short: Vec<(f64, f64)> = pts[..4].iter().map(|p| (p.tau_s, p.adev)).collect();
            let slope = log_log_slope(&short);
            assert!((slope + 0.5).abs() < 0.06, "axis {axis}: short-τ slope {slope}");
            assert!((pts[0].adev / (d / (2.0 * 0.1f64).sqrt()) - 1.0).abs() < 0.1);
            assert!(pts[6].adev > 2.0 * pts[4].adev, "axis {axis}: {:?}", pts);
            let long = log_log_slope(&[(pts[5].tau_s, pts[5].adev), (pts[6].tau_s, pts[6].adev)]);
            assert!(long > 0.2, "axis {axis}: long-τ slope {long}");
        }
    }

    /// Stream independence: switching pink noise off leaves white noise and bias walk
    /// unchanged, so (white+walk+pink) − (white+walk) equals the pink-only error
    /// (tolerance: f64 rounding of sums of ~4e-5 T, 1e-19 T).
    #[test]
    fn switching_a_source_off_leaves_the_others() {
        let base = MagParams { noise_density_t_rt_hz: 500e-12, bias_random_walk_t_rt_s: 0.05e-9, ..MagParams::ideal() };
        let with_pink = MagParams { pink_noise_t: 0.3e-9, ..base.clone() };
        let pink_only = MagParams { pink_noise_t: 0.3e-9, ..MagParams::ideal() };
        let a = run(base, 77, 500, |_| B);
        let b = run(with_pink, 77, 500, |_| B);
        let c = run(pink_only, 77, 500, |_| B);
        for k in 0..500 {
            assert!(((b[k] - a[k]) - (c[k] - B)).amax() < 1e-19, "sample {k}");
        }
    }

    /// Refusals name the ICD variable, the value and what is allowed.
    #[test]
    fn bad_parameters_are_refused() {
        let e = MagParams { period_s: -0.1, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_period");
        let text = e.to_string();
        assert!(text.contains("mag_period") && text.contains("-0.1") && text.contains("1e-6 s ≤ period"), "{text}");
        let e = MagParams { scale: Vector3::new(0.0, f64::NAN, 0.0), ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_scale[2]");
        let e = MagParams { resolution_t: 1.0, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_resolution");
        assert!(MagParams::default().validate().is_ok());
        assert!(MagParams::ideal().validate().is_ok());
        // issue 15: values that gave ±inf or NaN outputs
        let e = MagParams { resolution_t: 5e-324, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_resolution");
        assert!(e.to_string().contains("1e-12 T ≤ resolution"), "{e}");
        assert!(MagParams { resolution_t: 1e-12, ..MagParams::default() }.validate().is_ok());
        let e = MagParams { pink_noise_t: f64::MAX, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_pink_noise");
        let e = MagParams { bias_random_walk_t_rt_s: f64::MAX, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_bias_random_walk");
        let e = MagParams { noise_density_t_rt_hz: 1e-3, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_noise_density");
        let e = MagParams { range_t: 1e-300, resolution_t: 0.0, ..MagParams::default() }.validate().unwrap_err();
        assert_eq!(e.variable, "mag_range");
    }
}
