//! The part of the geomagnetic field the main-field model leaves out (issue 16): a seeded,
//! slowly varying random field in N that the plant adds to its true field.
//!
//! # What it stands for, and what it does not
//!
//! A magnetometer in orbit measures more than the IGRF main field (degree ≤ 13): the crustal
//! (lithospheric) field of the higher degrees and the external fields of the magnetospheric and
//! ionospheric currents, together some tens of nT in LEO on a quiet day (more in the auroral
//! zones and in storms). This module does not model their physics. It gives the plant a random
//! field of the right size and time scale, per inertial axis of N:
//!
//! * `field_unmodelled_sigma` σ \[T\]: the standard deviation per axis (default
//!   [`DEFAULT_SIGMA_T`] = 30 nT), allowed in [0, [`SIGMA_MAX_T`]] = [0, 10 µT];
//! * `field_unmodelled_tau` τ \[s\]: the correlation time (default [`DEFAULT_TAU_S`] = 600 s),
//!   allowed in [[`TAU_MIN_S`], [`TAU_MAX_S`]] = [1 s, 1e7 s];
//! * the plant's `seed`: the same (σ, τ, seed) give the same field, bit for bit.
//!
//! Not modelled: any spatial structure. The crustal field is a function of position (fixed in
//! E), the external fields of position, local time and activity; the spacecraft sees them as a
//! function of time only because it moves through them. Here the field is a stationary
//! temporal process instead: τ stands for the time the spacecraft takes to cross a feature.
//! At 7.5 km/s the default 600 s are 4500 km along the track, the size of the large-scale
//! external structures; the crustal anomalies are smaller (wavelengths ≤ 2900 km for the
//! degrees ≥ 14 that IGRF leaves out), for which a τ of a few minutes suits better. So the
//! field does not repeat when the orbit passes over the same place, does not depend on the
//! altitude, is not divergence-free as a function of position, and is isotropic in N (real
//! external fields are not). It is a disturbance of the right magnitude and time scale for the
//! attitude determination and the magnetic control, not a map of the field.
//!
//! # The process
//!
//! Each axis is an independent first-order Gauss–Markov (Ornstein–Uhlenbeck) process
//!
//! ```text
//! dx/dt = −x/τ + σ √(2/τ) η(t)              (η white, unit two-sided density)
//! E[x(t)] = 0,   E[x(t) x(t+s)] = σ² exp(−|s|/τ),
//! S(f) = 4 σ² τ / (1 + (2π f τ)²)            (one-sided PSD, T²/Hz; corner 1/(2πτ))
//! ```
//!
//! sampled exactly on a fixed grid of nodes t_k = k Δt, k = 0, 1, 2, …, anchored at t = 0:
//!
//! ```text
//! x_0     = σ w_0                            (the stationary distribution N(0, σ²))
//! x_{k+1} = φ x_k + σ √(1 − φ²) w_{k+1},     φ = exp(−Δt/τ)
//! ```
//!
//! with w_k standard normal, independent per axis and node. This is the exact discretisation
//! (no Euler error): the node values have exactly the covariance σ² φ^|j−k|, from the first node
//! on (the process starts stationary). √(1 − φ²) is computed as √(−expm1(−2Δt/τ)), exact also
//! for Δt ≪ τ.
//!
//! **Grid step** ([`grid_step_s`]): Δt = τ/20, but at least [`DT_MIN_S`] = 1 s and at most
//! [`DT_MAX_S`] = 60 s. Twenty nodes per τ resolve the correlation (the node Nyquist
//! frequency 1/(2Δt) = 10/τ is 20π ≈ 63 times the corner 1/(2πτ)); the floor of 1 s bounds the
//! cost (a cold start at t costs t/Δt nodes, see below); the ceiling of 60 s keeps the field a
//! smooth curve on the time scale of the orbit and of the attitude control whatever τ (with
//! τ = 1e7 s the field is a near-constant offset, drawn anew for every seed).
//!
//! **Between nodes** the field is the linear interpolation of the two nodes around t, so it is
//! continuous in t; its derivative is piecewise constant, of the order of σ √(2/(τ Δt))
//! (0.3 nT/s with the defaults) and changing at every node. The consequences for the
//! statistics:
//!
//! * the (time-averaged) spectrum is the node sequence's, periodic in f with period 1/Δt (the
//!   GM spectrum aliased), times the hat function's sinc⁴(f Δt): the GM's up to well above its
//!   corner (−1.8 dB at 1/(4Δt) = 5/τ, where the GM spectrum is already 30 dB below its
//!   plateau), and above ~1/(2Δt) an envelope falling as f⁻⁴ instead of the GM's f⁻²: little
//!   content on time scales shorter than Δt (harmless for a slow field error);
//! * the variance dips between the nodes: at the fraction a of a step it is
//!   σ² [(1 − a)² + a² + 2a(1 − a) φ], least at a = ½, σ² (1 + φ)/2: 0.9756 σ² with
//!   Δt = τ/20 (σ 1.2 % low); with τ < 20 s the floor of 1 s makes Δt/τ larger and the dip
//!   deeper (τ = 1 s: 0.68 σ² at the midpoints).
//!
//! **Before t = 0** (a startTime before the epoch) the field holds its value of t = 0: a process
//! drawn away from t = 0 on the negative side would restart on every node of a run going
//! forward towards 0. Not modelled there. A non-finite t, or t beyond [`T_MAX_S`] = 1e9 s (ten
//! times the FMUs' limit on |t|), gives NaN rather than an endless walk.
//!
//! # Generator, determinism and state
//!
//! The draws come from `ChaCha8Rng::seed_from_u64(seed ^ `[`STREAM_KEY`]`)` (stream 0), in the
//! order node 0, 1, 2, … and x, y, z within a node, each a `rand_distr::StandardNormal` draw.
//! ChaCha8 and `seed_from_u64` (PCG32 filling the key) are specified bit for bit by their
//! algorithms, and the ziggurat of `StandardNormal` is value-stable within rand_distr 0.5
//! (pinned by Cargo.lock). It uses arithmetic and tables only, except `exp` in its rare wedge
//! tests (an outcome could change only if a test lands within an ulp of the bound) and `ln` in
//! its tail beyond 3.65 (≈ 2.6e-4 of the draws): their last bit is the platform's libm's, as
//! is that of φ. So the bits are the same for a given build on a given platform (the FMU's
//! guarantee); across platforms they can differ in rare last bits.
//! The key differs from the one the sensors derive from the same seed (`seed_from_u64(seed)`,
//! streams 1–4), and even for the seed that gives the same key the stream differs, so the plant's
//! field is independent of the sensors' noise whatever seeds the user gives them.
//!
//! [`UnmodelledField::b_n_t`]`(t)` is a function of (σ, τ, seed, t) only, whatever the sequence
//! of calls: the state is the window of the two nodes k, k+1 around the last t and the
//! generator after node k+1. A call within or after the window walks forward node by node
//! (the nodes passed over are drawn, not stored: no history, no allocation); a call before
//! node k restarts from node 0 and walks up again, which gives the same bits at the cost of a
//! cold start (the plant only goes forward; a restored FMU state carries its window and
//! generator). The struct serialises (serde, the generator with rand_chacha's `serde`
//! feature) so that an FMU state restores it bit for bit; [`UnmodelledField::same_model`] and
//! [`UnmodelledField::check_state`] are the plant's checks of a restored state.
//!
//! With σ = 0 the field is exactly zero, and neither the constructor nor a call draws from the
//! generator (nothing to pay for a world without it).
//!
//! # Cost (release, measured on the shared 2-core machine, ±50 % with its load)
//!
//! A call within the current window: a division, a floor and an interpolation, ~10 ns (σ = 0:
//! a comparison). Each node passed: three normal draws and three multiply-adds, 22–27 ns. So a
//! run with 0.1 s communication steps and the defaults (Δt = 30 s) pays a node every 300
//! calls (12 ns per call on average), and a cold start (or a call behind the window) at t
//! costs t/Δt nodes: ~65 µs per day of t at Δt = 30 s (75 ms at the FMUs' limit of 1e8 s),
//! ~2.3 ms per day at Δt = 1 s (τ ≤ 20 s; 2.7 s at 1e8 s).

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// Default σ per axis (`field_unmodelled_sigma`) \[T\]: 30 nT, a quiet day in LEO.
pub const DEFAULT_SIGMA_T: f64 = 30e-9;
/// Default correlation time (`field_unmodelled_tau`) \[s\].
pub const DEFAULT_TAU_S: f64 = 600.0;
/// Largest σ accepted \[T\] (10 µT, a large fraction of the 20–50 µT main field in LEO: beyond
/// any real residual).
pub const SIGMA_MAX_T: f64 = 1e-5;
/// Smallest correlation time accepted \[s\].
pub const TAU_MIN_S: f64 = 1.0;
/// Largest correlation time accepted \[s\] (~116 days: a constant offset over any run).
pub const TAU_MAX_S: f64 = 1e7;
/// Nodes per correlation time, before the bounds [`DT_MIN_S`], [`DT_MAX_S`].
pub const NODES_PER_TAU: f64 = 20.0;
/// Smallest grid step \[s\].
pub const DT_MIN_S: f64 = 1.0;
/// Largest grid step \[s\].
pub const DT_MAX_S: f64 = 60.0;
/// Latest time evaluated \[s\]; later (and non-finite) times give NaN.
pub const T_MAX_S: f64 = 1e9;
/// XORed into the seed to make this generator's key ("UNMODFLD" in ASCII).
pub const STREAM_KEY: u64 = 0x554E_4D4F_4446_4C44;

/// The grid step Δt \[s\] for the correlation time `tau_s`: τ/20 within [1 s, 60 s].
pub fn grid_step_s(tau_s: f64) -> f64 {
    (tau_s / NODES_PER_TAU).clamp(DT_MIN_S, DT_MAX_S)
}

/// The unmodelled field in N: three independent stationary Gauss–Markov processes, exactly
/// discretised on the grid t_k = k Δt and interpolated linearly (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnmodelledField {
    sigma_t: f64,
    tau_s: f64,
    seed: u64,
    /// Grid step Δt \[s\].
    dt_s: f64,
    /// φ = exp(−Δt/τ).
    phi: f64,
    /// σ √(1 − φ²) \[T\], the standard deviation of a node's innovation.
    drive_t: f64,
    /// Index k of the window's first node.
    node: u64,
    /// The field at node k \[T\].
    b_lo_n_t: Vector3<f64>,
    /// The field at node k + 1 \[T\].
    b_hi_n_t: Vector3<f64>,
    /// The generator after the draws of node k + 1 (untouched with σ = 0).
    rng: ChaCha8Rng,
}

impl UnmodelledField {
    /// The field of σ = `sigma_t` \[T\] per axis, correlation time `tau_s` \[s\] and the plant's
    /// `seed`, with its window at nodes 0 and 1. Refuses σ outside [0, 1e-5] T and τ outside
    /// [1, 1e7] s (or not finite), the message naming the parameter.
    pub fn new(sigma_t: f64, tau_s: f64, seed: u64) -> Result<Self, String> {
        if !(sigma_t.is_finite() && (0.0..=SIGMA_MAX_T).contains(&sigma_t)) {
            return Err(format!(
                "field_unmodelled_sigma = {sigma_t:e} T refused: must be finite, in [0, {SIGMA_MAX_T:e}] T"
            ));
        }
        if !(tau_s.is_finite() && (TAU_MIN_S..=TAU_MAX_S).contains(&tau_s)) {
            return Err(format!(
                "field_unmodelled_tau = {tau_s:e} s refused: must be finite, in [{TAU_MIN_S:e}, {TAU_MAX_S:e}] s"
            ));
        }
        let dt_s = grid_step_s(tau_s);
        let mut field = UnmodelledField {
            sigma_t,
            tau_s,
            seed,
            dt_s,
            phi: (-dt_s / tau_s).exp(),
            drive_t: sigma_t * (-(-2.0 * dt_s / tau_s).exp_m1()).sqrt(),
            node: 0,
            b_lo_n_t: Vector3::zeros(),
            b_hi_n_t: Vector3::zeros(),
            rng: generator(seed),
        };
        if sigma_t != 0.0 {
            field.restart();
        }
        Ok(field)
    }

    /// σ per axis \[T\].
    pub fn sigma_t(&self) -> f64 {
        self.sigma_t
    }

    /// Correlation time τ \[s\].
    pub fn tau_s(&self) -> f64 {
        self.tau_s
    }

    /// The seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Grid step Δt \[s\].
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// φ = exp(−Δt/τ), the correlation of successive nodes.
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// Index k of the first node of the current window [k, k+1].
    pub fn node_index(&self) -> u64 {
        self.node
    }

    /// The field in N at `t_s` \[s since the epoch\] \[T\]: the linear interpolation of the nodes
    /// around t, a function of (σ, τ, seed, t) only. t < 0 gives the value of t = 0; a
    /// non-finite t or t > [`T_MAX_S`] gives NaN. Zero with σ = 0. Walks forward node by node
    /// from the current window, or from node 0 if t lies before it; never allocates.
    pub fn b_n_t(&mut self, t_s: f64) -> Vector3<f64> {
        if self.sigma_t == 0.0 {
            return Vector3::zeros();
        }
        if !(t_s.is_finite() && t_s <= T_MAX_S) {
            return Vector3::repeat(f64::NAN);
        }
        let s = t_s.max(0.0) / self.dt_s;
        let k_f = s.floor();
        // exact: the fractional part of a float is representable
        let frac = s - k_f;
        let k = k_f as u64;
        if k < self.node {
            self.restart();
        }
        while self.node < k {
            self.advance();
        }
        self.b_lo_n_t + (self.b_hi_n_t - self.b_lo_n_t) * frac
    }

    /// True if `other` has the same model (σ, τ, seed and grid step), whatever window each has
    /// reached.
    pub fn same_model(&self, other: &Self) -> bool {
        self.sigma_t == other.sigma_t && self.tau_s == other.tau_s && self.seed == other.seed && self.dt_s == other.dt_s
    }

    /// Checks a restored state: valid parameters with the derived constants (Δt, φ, σ√(1−φ²))
    /// they give, a generator with this seed's key and stream, finite node values, a node index
    /// within [`T_MAX_S`] and a generator that has made at least the draws of nodes 0 to k+1;
    /// with σ = 0, window 0, zero nodes and an untouched generator.
    pub fn check_state(&self) -> Result<(), String> {
        let fresh = Self::new(self.sigma_t, self.tau_s, self.seed)
            .map_err(|e| format!("the unmodelled field's state is inconsistent: {e}"))?;
        let bits = |a: f64, b: f64| a.to_bits() == b.to_bits();
        if !(bits(self.dt_s, fresh.dt_s) && bits(self.phi, fresh.phi) && bits(self.drive_t, fresh.drive_t)) {
            return Err(format!(
                "the unmodelled field's state is inconsistent: its grid constants (dt = {} s, phi = {}, drive = {:e} T) \
                 are not the ones sigma = {:e} T and tau = {} s give",
                self.dt_s, self.phi, self.drive_t, self.sigma_t, self.tau_s
            ));
        }
        if self.rng.get_seed() != fresh.rng.get_seed() || self.rng.get_stream() != fresh.rng.get_stream() {
            return Err(format!(
                "the unmodelled field's state is inconsistent: its generator is not the one of seed = {}",
                self.seed
            ));
        }
        if self.sigma_t == 0.0 {
            if self.node != 0 || self.b_lo_n_t != Vector3::zeros() || self.b_hi_n_t != Vector3::zeros() {
                return Err("the unmodelled field's state is inconsistent: sigma = 0 with a non-zero field".into());
            }
            if self.rng != fresh.rng {
                return Err("the unmodelled field's state is inconsistent: sigma = 0 with a used generator".into());
            }
            return Ok(());
        }
        if !(self.b_lo_n_t.iter().chain(self.b_hi_n_t.iter()).all(|v| v.is_finite())) {
            return Err(format!(
                "the unmodelled field's state is inconsistent: non-finite node values {:?}, {:?} T",
                self.b_lo_n_t.as_slice(),
                self.b_hi_n_t.as_slice()
            ));
        }
        if self.node as f64 * self.dt_s > T_MAX_S {
            return Err(format!(
                "the unmodelled field's state is inconsistent: node {} (t = {:e} s) lies beyond {T_MAX_S:e} s",
                self.node,
                self.node as f64 * self.dt_s
            ));
        }
        // every normal draw takes at least one u64 (two 32-bit words); nodes 0..=k+1 need 3(k+2)
        let min_words = 6 * (u128::from(self.node) + 2);
        if self.rng.get_word_pos() < min_words {
            return Err(format!(
                "the unmodelled field's state is inconsistent: its generator ({} words) is behind its node {} \
                 (at least {min_words} words)",
                self.rng.get_word_pos(),
                self.node
            ));
        }
        Ok(())
    }

    /// Back to the window at nodes 0 and 1, the generator re-seeded (σ > 0 only).
    fn restart(&mut self) {
        self.rng = generator(self.seed);
        self.b_lo_n_t = self.draw3() * self.sigma_t;
        self.b_hi_n_t = self.next_node(self.b_lo_n_t);
        self.node = 0;
    }

    /// Moves the window one node forward (draws node k + 2).
    fn advance(&mut self) {
        let next = self.next_node(self.b_hi_n_t);
        self.b_lo_n_t = self.b_hi_n_t;
        self.b_hi_n_t = next;
        self.node += 1;
    }

    /// x_{k+1} = φ x_k + σ √(1 − φ²) w.
    fn next_node(&mut self, x: Vector3<f64>) -> Vector3<f64> {
        let w = self.draw3();
        x * self.phi + w * self.drive_t
    }

    /// Three standard normal draws, in the order x, y, z.
    fn draw3(&mut self) -> Vector3<f64> {
        let x: f64 = self.rng.sample(StandardNormal);
        let y: f64 = self.rng.sample(StandardNormal);
        let z: f64 = self.rng.sample(StandardNormal);
        Vector3::new(x, y, z)
    }
}

/// The generator of the unmodelled field for `seed`, before any draw.
fn generator(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ STREAM_KEY)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_field(seed: u64) -> UnmodelledField {
        UnmodelledField::new(DEFAULT_SIGMA_T, DEFAULT_TAU_S, seed).unwrap()
    }

    /// The value at t of a fresh instance: the reference "function of t only".
    fn fresh_value(seed: u64, t: f64) -> Vector3<f64> {
        default_field(seed).b_n_t(t)
    }

    fn same_bits(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
        a.iter().zip(b.iter()).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// Truth: the grid rule Δt = τ/20 within [1, 60] s and φ = exp(−Δt/τ) (module docs).
    #[test]
    fn grid_step_follows_the_rule() {
        assert_eq!(grid_step_s(600.0), 30.0);
        assert_eq!(grid_step_s(400.0), 20.0);
        assert_eq!(grid_step_s(10.0), 1.0);
        assert_eq!(grid_step_s(1.0), 1.0);
        assert_eq!(grid_step_s(1200.0), 60.0);
        assert_eq!(grid_step_s(1e7), 60.0);
        let f = default_field(1);
        assert_eq!(f.dt_s(), 30.0);
        assert_eq!(f.phi(), (-0.05f64).exp());
    }

    /// Truth: the analytic stationary AR(1) that the exact discretisation of a first-order
    /// Gauss–Markov process is (variance σ², autocorrelation φ^j at lag j nodes, e^−1 at lag
    /// τ = 20 nodes), zero mean, independent axes.
    ///
    /// Tolerances, from the estimators' standard deviations for an AR(1) of N = 1e6 nodes with
    /// φ = e^−0.05 (Bartlett): sample variance, relative sd √(2(1+φ²)/(N(1−φ²))) = 0.63 %, so
    /// 3 % is 4.7 sd (and the bias from the estimated mean, −(1+φ)/(N(1−φ)) = −4e-5, is
    /// negligible); lag-1 autocorrelation, sd √((1−φ²)/N) = 3.1e-4, bound 0.01 = 32 sd; lag-20
    /// autocorrelation, sd √([(1+φ²)(1−φ⁴⁰)/(1−φ²) − 40 φ⁴⁰]/N) = 3.4e-3, bound 0.03 = 8.7 sd;
    /// mean, sd σ √((1+φ)/(N(1−φ))) = 0.0063 σ, bound 0.03 σ = 4.7 sd; cross-correlation of
    /// two axes, sd √((1+φ²)/(N(1−φ²))) = 4.5e-3, bound 0.03 = 6.7 sd. The seed is fixed, so
    /// the test is deterministic; these bounds say it would pass for almost any seed.
    #[test]
    fn node_statistics_match_the_gauss_markov_process() {
        const N: usize = 1_000_000;
        let mut f = default_field(20_240_616);
        let dt = f.dt_s();
        let phi = f.phi();
        let lag_tau = (DEFAULT_TAU_S / dt).round() as usize;
        assert_eq!(lag_tau, 20);
        let x: Vec<Vector3<f64>> = (0..N).map(|k| f.b_n_t(k as f64 * dt)).collect();
        let sigma2 = DEFAULT_SIGMA_T * DEFAULT_SIGMA_T;
        let mean: Vector3<f64> = x.iter().sum::<Vector3<f64>>() / N as f64;
        let cov = |i: usize, j: usize, lag: usize| -> f64 {
            (0..N - lag).map(|k| (x[k][i] - mean[i]) * (x[k + lag][j] - mean[j])).sum::<f64>() / N as f64
        };
        for axis in 0..3 {
            let c0 = cov(axis, axis, 0);
            let r1 = cov(axis, axis, 1) / c0;
            let r_tau = cov(axis, axis, lag_tau) / c0;
            println!("axis {axis}: var/sigma^2 = {:.5}, r1 = {r1:.5} (phi {phi:.5}), r_tau = {r_tau:.5}", c0 / sigma2);
            assert!((c0 / sigma2 - 1.0).abs() < 0.03, "axis {axis}: variance {c0:e} against {sigma2:e}");
            assert!((r1 - phi).abs() < 0.01, "axis {axis}: lag-1 autocorrelation {r1} against {phi}");
            assert!((r_tau - (-1.0f64).exp()).abs() < 0.03, "axis {axis}: autocorrelation at tau {r_tau}");
            assert!(mean[axis].abs() < 0.03 * DEFAULT_SIGMA_T, "axis {axis}: mean {:e}", mean[axis]);
        }
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let r = cov(i, j, 0) / (cov(i, i, 0) * cov(j, j, 0)).sqrt();
            assert!(r.abs() < 0.03, "axes {i}, {j}: cross-correlation {r}");
        }
    }

    /// Truth: the stationary start, over many seeds: node 0 is N(0, σ²) and node 20 correlates
    /// with it by φ²⁰ = e^−1 (AR(1) from its stationary distribution). 40 000 seeds × 3 axes:
    /// variance relative sd √(2/1.2e5) = 0.41 %, bound 3 % (7 sd); correlation sd
    /// (1 − e^−2)/√1.2e5 = 2.5e-3, bound 0.03 (12 sd).
    #[test]
    fn the_process_starts_stationary() {
        let seeds = 40_000u64;
        let (mut s00, mut s0t, mut stt) = (0.0, 0.0, 0.0);
        for seed in 0..seeds {
            let mut f = default_field(seed);
            let b0 = f.b_n_t(0.0) / DEFAULT_SIGMA_T;
            let bt = f.b_n_t(DEFAULT_TAU_S) / DEFAULT_SIGMA_T;
            s00 += b0.norm_squared();
            s0t += b0.dot(&bt);
            stt += bt.norm_squared();
        }
        let n = 3.0 * seeds as f64;
        assert!((s00 / n - 1.0).abs() < 0.03, "variance at t = 0: {}", s00 / n);
        assert!((stt / n - 1.0).abs() < 0.03, "variance at t = tau: {}", stt / n);
        let r = s0t / (s00 * stt).sqrt();
        assert!((r - (-1.0f64).exp()).abs() < 0.03, "correlation of t = 0 and t = tau: {r}");
    }

    /// Truth: linear interpolation between the nodes (module docs), continuity at a node, and
    /// the hold before t = 0 and NaN beyond the domain (documented behaviour).
    #[test]
    fn interpolates_linearly_between_nodes() {
        let mut f = default_field(3);
        let dt = f.dt_s();
        let lo = f.b_n_t(5.0 * dt);
        let hi = f.b_n_t(6.0 * dt);
        let mut g = default_field(3);
        let quarter = g.b_n_t(5.25 * dt);
        let expected = lo * 0.75 + hi * 0.25;
        assert!((quarter - expected).amax() < 1e-12 * DEFAULT_SIGMA_T, "{quarter:?} against {expected:?}");
        let just_before = g.b_n_t(6.0 * dt - 1e-9);
        assert!((just_before - hi).amax() < 1e-9 * DEFAULT_SIGMA_T);
        assert!(same_bits(&g.b_n_t(6.0 * dt), &hi));
        assert!(lo != hi);
        let b0 = fresh_value(3, 0.0);
        assert!(same_bits(&g.b_n_t(-100.0), &b0));
        assert!(same_bits(&g.b_n_t(-0.0), &b0));
        for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 2.0 * T_MAX_S] {
            assert!(g.b_n_t(t).iter().all(|v| v.is_nan()), "t = {t}");
        }
        // and the instance is still good afterwards
        assert!(same_bits(&g.b_n_t(5.25 * dt), &quarter));
    }

    /// Truth: determinism by construction (the value at t is a function of seed, σ, τ and t):
    /// a fresh instance per time is the reference; walks with 0.1 s and 7.3 s steps and jumps
    /// back and forth give the same bits. Another seed gives another field.
    #[test]
    fn same_seed_same_bits_whatever_the_calls() {
        let seed = 42;
        let mut fine = default_field(seed);
        for i in 0..=6000 {
            let t = i as f64 * 0.1;
            assert!(same_bits(&fine.b_n_t(t), &fresh_value(seed, t)), "0.1 s walk, t = {t}");
        }
        let mut coarse = default_field(seed);
        for j in 0..=1000 {
            let t = j as f64 * 7.3;
            assert!(same_bits(&coarse.b_n_t(t), &fresh_value(seed, t)), "7.3 s walk, t = {t}");
        }
        let mut jumps = default_field(seed);
        for t in [2500.3, 17.0, 0.0, 1234.5, 1234.5, 60.0, 7299.9, 30.0, 29.999_999, 29.999_999, 5e4, 0.1, 90.0] {
            assert!(same_bits(&jumps.b_n_t(t), &fresh_value(seed, t)), "jumps, t = {t}");
        }
        let mut other = default_field(seed + 1);
        let mut same = default_field(seed);
        for t in [0.0, 100.0, 3000.0] {
            let (a, b) = (same.b_n_t(t), other.b_n_t(t));
            assert!(a.iter().zip(b.iter()).all(|(x, y)| x != y), "seeds {seed} and {} at t = {t}", seed + 1);
        }
        assert!(default_field(u64::MAX).b_n_t(1e4).iter().all(|v| v.is_finite()));
    }

    /// Truth: serde with postcard stores every field bit for bit (f64 as its 8 bytes, the
    /// generator as key, stream and word position), so a restored state equals the original and
    /// continues with the same bits; check_state accepts it and refuses corrupted states.
    #[test]
    fn a_serde_round_trip_continues_bit_for_bit() {
        let mut f = default_field(7);
        f.b_n_t(12_345.6);
        let bytes = postcard::to_allocvec(&f).unwrap();
        let mut g: UnmodelledField = postcard::from_bytes(&bytes).unwrap();
        assert_eq!(g, f);
        assert!(g.same_model(&f) && g.same_model(&default_field(7)));
        g.check_state().unwrap();
        for i in 0..2000 {
            let t = 12_345.6 + i as f64 * 1.7;
            assert!(same_bits(&f.b_n_t(t), &g.b_n_t(t)), "t = {t}");
        }
        assert!(!f.same_model(&default_field(8)));
        assert!(!f.same_model(&UnmodelledField::new(DEFAULT_SIGMA_T, 601.0, 7).unwrap()));
        assert!(!f.same_model(&UnmodelledField::new(2e-8, DEFAULT_TAU_S, 7).unwrap()));

        let mut bad = f.clone();
        bad.b_hi_n_t[1] = f64::NAN;
        assert!(bad.check_state().unwrap_err().contains("non-finite"));
        let mut bad = f.clone();
        bad.node += 1_000_000;
        assert!(bad.check_state().unwrap_err().contains("behind its node"));
        let mut bad = f.clone();
        bad.seed += 1;
        assert!(bad.check_state().unwrap_err().contains("seed = 8"));
        let mut bad = f.clone();
        bad.phi = 0.5;
        assert!(bad.check_state().unwrap_err().contains("grid constants"));
        let mut bad = f.clone();
        bad.tau_s = 0.5;
        assert!(bad.check_state().unwrap_err().contains("field_unmodelled_tau"));
        let mut bad = f.clone();
        bad.node = u64::MAX / 8;
        assert!(bad.check_state().unwrap_err().contains("beyond"));
    }

    /// Truth: the specification, σ = 0 is exactly zero and the generator is never drawn from
    /// (the state stays the fresh one, word position 0).
    #[test]
    fn zero_sigma_gives_zeros_and_draws_nothing() {
        let mut f = UnmodelledField::new(0.0, DEFAULT_TAU_S, 9).unwrap();
        let fresh = f.clone();
        for t in [0.0, 0.1, 29.9, 30.0, 1e4, 1e8, -5.0, f64::NAN] {
            let b = f.b_n_t(t);
            assert!(b.iter().all(|v| v.to_bits() == 0), "t = {t}: {b:?}");
        }
        assert_eq!(f, fresh);
        assert_eq!(f.rng.get_word_pos(), 0);
        f.check_state().unwrap();
        let mut bad = f.clone();
        bad.b_lo_n_t[0] = 1e-9;
        assert!(bad.check_state().is_err());
    }

    /// Truth: the allowed ranges, σ ∈ [0, 1e-5] T and τ ∈ [1, 1e7] s, finite; the message names
    /// the parameter and the value.
    #[test]
    fn out_of_range_parameters_are_refused() {
        for sigma in [-1e-9, 1.1e-5, f64::NAN, f64::INFINITY] {
            let e = UnmodelledField::new(sigma, DEFAULT_TAU_S, 1).unwrap_err();
            assert!(e.starts_with("field_unmodelled_sigma = ") && e.contains("refused"), "{e}");
        }
        for tau in [0.999, 1.1e7, 0.0, -600.0, f64::NAN, f64::INFINITY] {
            let e = UnmodelledField::new(DEFAULT_SIGMA_T, tau, 1).unwrap_err();
            assert!(e.starts_with("field_unmodelled_tau = ") && e.contains("refused"), "{e}");
        }
        for (sigma, tau) in [(0.0, 1.0), (SIGMA_MAX_T, TAU_MAX_S), (SIGMA_MAX_T, TAU_MIN_S)] {
            let mut f = UnmodelledField::new(sigma, tau, 1).unwrap();
            f.check_state().unwrap();
            assert!(f.b_n_t(1e5).iter().all(|v| v.is_finite()));
            f.check_state().unwrap();
        }
        assert!(UnmodelledField::new(-1e-9, DEFAULT_TAU_S, 1).unwrap_err().contains("-1e-9"));
    }
}
