//! Sensors of the ADCS: a three-axis magnetometer with its full error model and a star
//! tracker in vector mode over a real bright-star catalogue (Hipparcos, V ≤ 6.5).
//! Nothing in this crate knows about FMI; `fmus/adcs_sensors/model` (the variable table) is the glue.
//!
//! - [`magnetometer`]: `b_meas = Q(sat(S_nl(S_asym(S(M_orth M_mis b_true))) + bias(t) + n(t)))`.
//! - [`star_tracker`]: the 4 brightest catalogue stars in the FOV, 10″ noise, 5 Hz; the real head's
//!   occultation, exclusions, rate limit and smear, acquisition, aberration and quaternion.
//! - [`tracker_geometry`]: the tracker's geometry inputs and tests (Earth, Sun, Moon, aberration).
//! - [`catalogue`], [`sky_index`]: the catalogue resource and its grid index.
//! - [`noise`]: one seeded ChaCha8 stream per error source; white, random-walk, 1/f noise.
//! - [`clock`]: sample instants `t_start + k·T` in integer ticks.
//! - [`analysis`]: overlapping Allan deviation and Welch PSD, shared with the FMU tests.
//!
//! Frames and conventions are those of `adcs_core` (MISSION.md): `v_B = A_BN v_N`.

#![forbid(unsafe_code)]

pub mod analysis;
pub mod catalogue;
pub mod clock;
pub mod magnetometer;
pub mod noise;
pub mod sky_index;
pub mod star_tracker;
pub mod tracker_geometry;

pub use catalogue::{Catalogue, ConeCache, Star, CATALOGUE_RESOURCE_NAME};
pub use magnetometer::{MagOutput, MagParams, Magnetometer};
pub use star_tracker::{StarOutput, StarTracker, StarTrackerParams, MAX_STARS};
pub use tracker_geometry::{check_geometry, StarGeometry};

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// A refused parameter: the ICD variable name, the value seen and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    /// ICD name, structured and 1-based for arrays (`mag_scale[2]`).
    pub variable: String,
    /// The value seen, as text.
    pub value: String,
    /// What is allowed.
    pub message: String,
}

impl ParamError {
    pub fn new(variable: &str, value: f64, allowed: &str) -> Self {
        ParamError { variable: variable.to_string(), value: format!("{value}"), message: format!("allowed: {allowed}") }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {} = {} is refused; {}", self.variable, self.value, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Tolerance of [`check_inputs`] on ‖A Aᵀ − I‖_F and |det A − 1|.
pub const INPUT_ROTATION_TOL: f64 = 1e-6;

/// Checks the truth inputs: `A_BN` finite, orthonormal and proper (within
/// [`INPUT_ROTATION_TOL`]), `b_B` finite. The message names the input, the value and the limit.
pub fn check_inputs(a_bn: &Matrix3<f64>, b_b: &Vector3<f64>) -> Result<(), String> {
    // every step: one pass over the 12 values; only a refusal looks for the first bad one
    if !a_bn.as_slice().iter().chain(b_b.as_slice()).all(|x| x.is_finite()) {
        for r in 0..3 {
            for c in 0..3 {
                let v = a_bn[(r, c)];
                if !v.is_finite() {
                    return Err(format!("input A_BN[{},{}] = {v} is not finite", r + 1, c + 1));
                }
            }
        }
        for i in 0..3 {
            if !b_b[i].is_finite() {
                return Err(format!("input b_B[{}] = {} is not finite", i + 1, b_b[i]));
            }
        }
    }
    // (the square root of the six-entry form: the same value to rounding, cheaper per step)
    let orth = adcs_core::attitude::orthonormality_error_sq(a_bn).sqrt();
    let det = a_bn.determinant();
    if orth > INPUT_ROTATION_TOL || (det - 1.0).abs() > INPUT_ROTATION_TOL {
        return Err(format!(
            "input A_BN is not a rotation matrix: ‖A Aᵀ − I‖ = {orth:.3e} (allowed ≤ {INPUT_ROTATION_TOL:e}), \
             det A = {det:.12} (allowed 1 ± {INPUT_ROTATION_TOL:e})"
        ));
    }
    Ok(())
}

/// Writes the catalogue resource (format in [`catalogue`]) from the committed Hipparcos
/// extract compiled into this crate, reads it back to check it, and returns the star
/// count. Needs nothing but this crate: no network, no system package.
pub fn write_catalogue_resource(out: &Path) -> Result<usize, String> {
    let cat = Catalogue::from_embedded_source()?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(out, cat.to_bytes()).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    let back = Catalogue::load(out)?;
    if back.len() != cat.len() {
        return Err(format!("{}: read back {} stars, wrote {}", out.display(), back.len(), cat.len()));
    }
    Ok(back.len())
}

/// Both sensors, their seeded streams and clocks, and the shared catalogue.
///
/// Between samples the outputs hold. `advance` takes every sample instant in
/// `(t_from, t_to]` with the inputs it is given (the co-simulation zero-order hold), so the
/// outputs and the noise do not depend on the communication step: stepping at 0.1 s,
/// 0.05 s or any variable step gives the same samples for the same inputs.
#[derive(Clone, Serialize, Deserialize)]
pub struct Sensors {
    seed: u64,
    mag: Magnetometer,
    st: StarTracker,
    #[serde(skip)]
    catalogue: Arc<Catalogue>,
}

impl fmt::Debug for Sensors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Sensors")
            .field("seed", &self.seed)
            .field("mag", &self.mag)
            .field("st", &self.st)
            .field("catalogue_stars", &self.catalogue.len())
            .finish()
    }
}

impl Sensors {
    /// Validates the parameters (and `st_vmag_limit` against the catalogue's completeness
    /// limit) and builds both sensors, seeded with `seed`.
    pub fn new(
        mag: MagParams,
        st: StarTrackerParams,
        seed: u64,
        catalogue: Arc<Catalogue>,
    ) -> Result<Sensors, ParamError> {
        mag.validate()?;
        st.validate()?;
        if catalogue.is_empty() {
            return Err(ParamError {
                variable: "star catalogue".into(),
                value: "0 stars".into(),
                message: "a catalogue with stars is required (load the resource file)".into(),
            });
        }
        if st.vmag_limit > catalogue.vmag_limit() {
            return Err(ParamError::new(
                "st_vmag_limit",
                st.vmag_limit,
                &format!(
                    "≤ {} mag, the faintest magnitude the shipped catalogue is complete to",
                    catalogue.vmag_limit()
                ),
            ));
        }
        Ok(Sensors { seed, mag: Magnetometer::new(mag, seed)?, st: StarTracker::new(st, seed)?, catalogue })
    }

    /// Back to the state `new` gave: streams re-seeded, no sample taken, outputs cleared.
    pub fn reset(&mut self) {
        self.mag.restart(self.seed, 0.0);
        self.st.restart(self.seed, 0.0);
    }

    /// The sample at t = 0: re-seeds every stream, takes sample 0 of both sensors.
    pub fn initial_sample(&mut self, a_bn: &Matrix3<f64>, b_b_t: &Vector3<f64>) {
        self.initial_sample_at(0.0, a_bn, b_b_t);
    }

    /// The sample at `t_start_s` (FMI start time): re-seeds every stream and takes sample
    /// 0 of both sensors; later samples are at `t_start_s + k·period`.
    pub fn initial_sample_at(&mut self, t_start_s: f64, a_bn: &Matrix3<f64>, b_b_t: &Vector3<f64>) {
        self.initial_sample_with(t_start_s, a_bn, b_b_t, &StarGeometry::default());
    }

    /// [`Sensors::initial_sample_at`] with the star tracker's geometry inputs.
    pub fn initial_sample_with(
        &mut self,
        t_start_s: f64,
        a_bn: &Matrix3<f64>,
        b_b_t: &Vector3<f64>,
        geom: &StarGeometry,
    ) {
        self.mag.restart(self.seed, t_start_s);
        self.st.restart(self.seed, t_start_s);
        self.advance_with(t_start_s, t_start_s, a_bn, b_b_t, geom);
    }

    /// Takes every sample instant up to `t_to` not taken yet (normally those in
    /// `(t_from, t_to]`) with the given inputs, and holds the outputs in between.
    /// A `t_to` that is not finite takes nothing. Cost is proportional to the number of
    /// sample instants; no allocation (the star tracker's cone cache allocates once, at the
    /// first update, which the initial sample takes).
    /// The star tracker's geometry is the unconnected default ([`StarGeometry::default`]):
    /// use [`Sensors::advance_with`] for the real head.
    #[inline]
    pub fn advance(&mut self, t_from: f64, t_to: f64, a_bn: &Matrix3<f64>, b_b_t: &Vector3<f64>) {
        self.advance_with(t_from, t_to, a_bn, b_b_t, &StarGeometry::default());
    }

    /// [`Sensors::advance`] with the star tracker's geometry inputs (held over the step).
    #[inline]
    pub fn advance_with(
        &mut self,
        _t_from: f64,
        t_to: f64,
        a_bn: &Matrix3<f64>,
        b_b_t: &Vector3<f64>,
        geom: &StarGeometry,
    ) {
        self.mag.advance_to(t_to, b_b_t);
        self.st.advance_to(t_to, a_bn, geom, &self.catalogue);
    }

    /// Refuses restored sensors (an FMU state) that these parameters, started at `t_start_s`,
    /// could not have become by communication point `t_s` (issue 15: a state altered with its
    /// checksum redone must not be run; a sample clock moved back would take every sample since
    /// in one step). The noise states are the streams' own and are not checked; the export
    /// layer's output guard refuses a step whose output they make non-finite.
    pub fn check_restored(
        &self,
        mag: MagParams,
        st: StarTrackerParams,
        seed: u64,
        t_start_s: f64,
        t_s: f64,
    ) -> Result<(), String> {
        if self.seed != seed {
            return Err(format!("the sensors' seed {} is not the parameter seed = {seed}", self.seed));
        }
        let mut fresh = Sensors::new(mag, st, seed, self.catalogue.clone()).map_err(|e| e.to_string())?;
        fresh.mag.restart(seed, t_start_s);
        fresh.st.restart(seed, t_start_s);
        self.mag.check_restored(&fresh.mag, t_s)?;
        self.st.check_restored(&fresh.st, t_s)
    }

    pub fn mag(&self) -> &MagOutput {
        self.mag.output()
    }

    pub fn stars(&self) -> &StarOutput {
        self.st.output()
    }

    pub fn magnetometer(&self) -> &Magnetometer {
        &self.mag
    }

    pub fn star_tracker(&self) -> &StarTracker {
        &self.st
    }

    pub fn seed(&self) -> u64 {
        self.seed
    }

    pub fn catalogue(&self) -> &Arc<Catalogue> {
        &self.catalogue
    }

    /// Re-attaches the catalogue after deserialisation (it is not part of the state).
    pub fn attach_catalogue(&mut self, catalogue: Arc<Catalogue>) {
        self.catalogue = catalogue;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use adcs_core::attitude::dcm_from_rotation_vector;
    use std::sync::OnceLock;

    fn catalogue() -> Arc<Catalogue> {
        static CAT: OnceLock<Arc<Catalogue>> = OnceLock::new();
        CAT.get_or_init(|| Arc::new(Catalogue::from_embedded_source().unwrap())).clone()
    }

    /// The seed's sensors: the ideal star tracker (the tests of the real head are in star_tracker.rs).
    fn sensors(seed: u64) -> Sensors {
        Sensors::new(MagParams::default(), StarTrackerParams::ideal(), seed, catalogue()).unwrap()
    }

    /// Slowly tumbling truth, a function of time.
    fn truth(t: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let a = dcm_from_rotation_vector(&(Vector3::new(0.01, -0.02, 0.015) * t));
        (a, Vector3::new(2e-5 * (1e-3 * t).cos(), -1.5e-5, 3e-5 * (1e-3 * t).sin()))
    }

    #[derive(Debug, PartialEq)]
    struct Snapshot {
        mag: [u64; 3],
        mag_seq: i32,
        st: Vec<u64>,
        st_seq: i32,
        ids: [i32; 4],
    }

    fn snap(s: &Sensors) -> Snapshot {
        let m = s.mag();
        let o = s.stars();
        Snapshot {
            mag: [m.b_b_t.x.to_bits(), m.b_b_t.y.to_bits(), m.b_b_t.z.to_bits()],
            mag_seq: m.seq,
            st: o.s_b.iter().flat_map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>()).collect(),
            st_seq: o.seq,
            ids: o.id,
        }
    }

    /// Steps through `times` (starting at 0) with inputs held from each step's start and
    /// returns a snapshot at each communication point.
    fn run(seed: u64, times: &[f64], inputs: impl Fn(f64) -> (Matrix3<f64>, Vector3<f64>)) -> Vec<(f64, Snapshot)> {
        let mut s = sensors(seed);
        let (a0, b0) = inputs(0.0);
        s.initial_sample(&a0, &b0);
        let mut out = vec![(0.0, snap(&s))];
        for w in times.windows(2) {
            let (a, b) = inputs(w[0]);
            s.advance(w[0], w[1], &a, &b);
            out.push((w[1], snap(&s)));
        }
        out
    }

    fn grid(step: f64, t_end: f64) -> Vec<f64> {
        let n = (t_end / step).round() as usize;
        (0..=n).map(|i| i as f64 * step).collect()
    }

    /// 5 Hz / 10 Hz hold. Truth: integer arithmetic: at a communication point t the
    /// counters are ⌊t/T⌋ + 1, and the outputs change exactly when the counter does.
    /// With inputs constant over each 0.1 s interval, stepping at 0.1 s, at 0.05 s and at
    /// variable steps (including 1e-16 s slivers and a float-summed clock) gives
    /// bit-identical outputs at the common points.
    #[test]
    fn hold_is_exact_for_any_step() {
        let t_end = 20.0;
        let held = |t: f64| truth((t * 10.0 + 1e-9).floor() / 10.0);
        let coarse = run(3, &grid(0.1, t_end), held);
        let fine = run(3, &grid(0.05, t_end), held);
        let mut variable = vec![0.0];
        // steps ≤ 0.1 s (so each step holds the inputs the 0.1 s grid holds), with slivers
        let mut rng_steps = [0.013, 0.1, 0.037, 1e-16, 0.05, 0.0999999999999, 1e-16, 0.071].iter().cycle();
        while *variable.last().unwrap() < t_end {
            let t = (variable.last().unwrap() + rng_steps.next().unwrap()).min(t_end);
            variable.push(t);
        }
        // the summed clock: the master adds 0.1 each step
        let mut summed = vec![0.0f64];
        for _ in 0..200 {
            summed.push(summed.last().unwrap() + 0.1);
        }
        let var = run(3, &variable, held);
        let sum = run(3, &summed, held);
        for (t, s) in coarse.iter().chain(&fine).chain(&var).chain(&sum) {
            let k_mag = (t / 0.1 + 1e-6).floor() as i32 + 1;
            let k_st = (t / 0.2 + 1e-6).floor() as i32 + 1;
            assert_eq!((s.mag_seq, s.st_seq), (k_mag, k_st), "t = {t:.17}");
        }
        fn at(v: &[(f64, Snapshot)], t: f64) -> &Snapshot {
            &v.iter().rev().find(|(tt, _)| (tt - t).abs() < 1e-9).unwrap().1
        }
        for i in 0..=200 {
            let t = i as f64 * 0.1;
            assert_eq!(at(&coarse, t), at(&fine, t), "0.05 s vs 0.1 s at t = {t}");
            assert_eq!(at(&coarse, t), at(&sum, t), "summed clock at t = {t}");
            if var.iter().any(|(tt, _)| (tt - t).abs() < 1e-9) {
                assert_eq!(at(&coarse, t), at(&var, t), "variable steps at t = {t}");
            }
        }
        // The star output holds between updates: at 0.05 s steps it changes only when
        // st_seq does.
        for w in fine.windows(2) {
            if w[0].1.st_seq == w[1].1.st_seq {
                assert_eq!((&w[0].1.st, w[0].1.ids), (&w[1].1.st, w[1].1.ids));
            }
            if w[0].1.mag_seq == w[1].1.mag_seq {
                assert_eq!(w[0].1.mag, w[1].1.mag);
            }
        }
    }

    /// One big step takes every instant: advancing 0 → 10 s at once equals 100 steps of
    /// 0.1 s with the same (constant) inputs, bit for bit; counters 101 and 51.
    #[test]
    fn one_long_step_equals_many_short_ones() {
        let (a, b) = truth(1.0);
        let mut s1 = sensors(8);
        s1.initial_sample(&a, &b);
        s1.advance(0.0, 10.0, &a, &b);
        let long = run(8, &grid(0.1, 10.0), |_| (a, b));
        assert_eq!(snap(&s1), long.last().unwrap().1);
        assert_eq!((s1.mag().seq, s1.stars().seq), (101, 51));
    }

    /// Same seed ⇒ bit-identical outputs; another seed ⇒ different noise (every star
    /// update differs; the magnetometer, whose 1.1 nT noise is below its 7.3 nT step, often
    /// quantises to the same code, but differs at every sample without quantisation); `reset` and
    /// `initial_sample` restart the streams (truth: determinism of ChaCha8).
    #[test]
    fn seeds_and_reset() {
        let times = grid(0.1, 5.0);
        let a = run(42, &times, truth);
        let b = run(42, &times, truth);
        let c = run(43, &times, truth);
        assert_eq!(a, b);
        assert!(a.iter().zip(&c).skip(1).all(|(x, y)| x.1.st != y.1.st));
        let mag_differs = a.iter().zip(&c).filter(|(x, y)| x.1.mag != y.1.mag).count();
        assert!(mag_differs > 0, "{mag_differs} of {}", a.len());
        let unquantised = |seed| {
            let p = MagParams { resolution_t: 0.0, ..Default::default() };
            let mut s = Sensors::new(p, StarTrackerParams::ideal(), seed, catalogue()).unwrap();
            let (a0, b0) = truth(0.0);
            s.initial_sample(&a0, &b0);
            (0..50)
                .map(|i| {
                    s.advance(i as f64 * 0.1, (i + 1) as f64 * 0.1, &a0, &b0);
                    s.mag().b_b_t
                })
                .collect::<Vec<_>>()
        };
        let (u, v) = (unquantised(42), unquantised(43));
        assert!(u.iter().zip(&v).all(|(x, y)| (0..3).all(|i| x[i] != y[i])));
        let mut s = sensors(42);
        let (a0, b0) = truth(0.0);
        s.initial_sample(&a0, &b0);
        for w in times.windows(2) {
            let (a, b) = truth(w[0]);
            s.advance(w[0], w[1], &a, &b);
        }
        s.reset();
        assert_eq!((s.mag().seq, s.mag().valid, s.stars().n), (0, false, 0));
        s.initial_sample(&a0, &b0);
        assert_eq!(snap(&s), a[0].1);
    }

    /// Truth: the sensors' own history is accepted (started at 0 s and at 1.7e9 s, epoch
    /// seconds); other parameters, another seed or another start time are refused (issue 15:
    /// a forged state; the clocks' own checks are tested in clock.rs).
    #[test]
    fn restored_sensors_must_be_what_their_parameters_could_reach() {
        for t0 in [0.0, 1.7e9] {
            let mut s = sensors(5);
            let (a0, b0) = truth(0.0);
            s.initial_sample_at(t0, &a0, &b0);
            let mut t = t0;
            let (mag, st) = (MagParams::default(), StarTrackerParams::ideal());
            assert_eq!(s.check_restored(mag.clone(), st.clone(), 5, t0, t), Ok(()));
            for i in 0..37 {
                let (a, b) = truth(i as f64 * 0.1);
                s.advance(t, t0 + (i + 1) as f64 * 0.1, &a, &b);
                t = t0 + (i + 1) as f64 * 0.1;
                assert_eq!(s.check_restored(mag.clone(), st.clone(), 5, t0, t), Ok(()), "t0 = {t0}, step {i}");
            }
            let e = s.check_restored(mag.clone(), st.clone(), 6, t0, t).unwrap_err();
            assert!(e.contains("seed"), "{e}");
            let other = MagParams { period_s: 0.2, ..mag.clone() };
            let e = s.check_restored(other, st.clone(), 5, t0, t).unwrap_err();
            assert!(e.contains("magnetometer's parameters"), "{e}");
            let other = StarTrackerParams { sigma_rad: 1e-4, ..st.clone() };
            let e = s.check_restored(mag.clone(), other, 5, t0, t).unwrap_err();
            assert!(e.contains("star tracker's parameters"), "{e}");
            let e = s.check_restored(mag.clone(), st.clone(), 5, t0 - 1e5, t).unwrap_err();
            assert!(e.contains("clock"), "{e}");
            let e = s.check_restored(mag, st, 5, t0, t + 100.0).unwrap_err();
            assert!(e.contains("not the first after"), "{e}");
        }
    }

    /// State save/restore (the FMU's get/set/serialize state): a copy deserialised from JSON
    /// or postcard, with the catalogue re-attached, continues bit-identically.
    #[test]
    fn serialised_state_continues_identically() {
        let mut s = sensors(5);
        let (a0, b0) = truth(0.0);
        s.initial_sample(&a0, &b0);
        for i in 0..37 {
            let (a, b) = truth(i as f64 * 0.1);
            s.advance(i as f64 * 0.1, (i + 1) as f64 * 0.1, &a, &b);
        }
        let json = serde_json::to_string(&s).unwrap();
        let mut copy: Sensors = serde_json::from_str(&json).unwrap();
        copy.attach_catalogue(catalogue());
        let bytes = postcard::to_stdvec(&s).unwrap();
        let mut copy2: Sensors = postcard::from_bytes(&bytes).unwrap();
        copy2.attach_catalogue(catalogue());
        for i in 37..80 {
            let (a, b) = truth(i as f64 * 0.1);
            s.advance(i as f64 * 0.1, (i + 1) as f64 * 0.1, &a, &b);
            copy.advance(i as f64 * 0.1, (i + 1) as f64 * 0.1, &a, &b);
            copy2.advance(i as f64 * 0.1, (i + 1) as f64 * 0.1, &a, &b);
            assert_eq!(snap(&s), snap(&copy));
            assert_eq!(snap(&s), snap(&copy2));
        }
        // Instances on different threads never share state: the type can move between threads.
        fn send_sync<T: Send + Sync>() {}
        send_sync::<Sensors>();
    }

    /// The real head along a fast, unphysical orbit (the Earth sweeping through the view, the
    /// rate rising above the limit): its statuses 0, 2, 4 and 5 all occur in 2000 steps.
    fn real_geometry(i: usize) -> StarGeometry {
        let a = (i as f64 * 0.4).to_radians();
        StarGeometry {
            r_n_m: Vector3::new(6878e3 * a.cos(), 6878e3 * a.sin(), 0.0),
            v_n_m_s: Vector3::new(-7600.0 * a.sin(), 7600.0 * a.cos(), 0.0),
            omega_bn_b_rad_s: Vector3::new(1.0, -0.5, 0.2).normalize() * (3f64.to_radians() * (i % 600) as f64 / 600.0),
            ..StarGeometry::default()
        }
    }

    /// The real head's state (acquisition count, status, quaternion; the cone and Earth-velocity
    /// caches are not part of it) through JSON and postcard continues bit-identically, and every
    /// state along its history passes `check_restored` (truth: issue 15's rule, a state its
    /// parameters reached is accepted).
    #[test]
    fn real_head_state_restores_and_continues_identically() {
        let st = StarTrackerParams::default();
        let mut s = Sensors::new(MagParams::default(), st.clone(), 5, catalogue()).unwrap();
        let (a0, b0) = truth(0.0);
        s.initial_sample_with(0.0, &a0, &b0, &real_geometry(0));
        let mut seen = [0usize; 7];
        let mut copies: Vec<Sensors> = Vec::new();
        for i in 0..2000 {
            let (a, b) = truth(i as f64 * 0.1);
            let t = (i + 1) as f64 * 0.1;
            s.advance_with(i as f64 * 0.1, t, &a, &b, &real_geometry(i));
            seen[s.stars().status as usize] += 1;
            assert_eq!(s.check_restored(MagParams::default(), st.clone(), 5, 0.0, t), Ok(()), "step {i}");
            for (j, c) in copies.iter_mut().enumerate() {
                c.advance_with(i as f64 * 0.1, t, &a, &b, &real_geometry(i));
                assert_eq!(snap(c), snap(&s), "copy {j} ({}) at step {i}", ["JSON", "postcard"][j % 2]);
                assert_eq!(c.stars(), s.stars());
            }
            if i % 250 == 0 {
                let json = serde_json::to_string(&s).unwrap();
                let mut c: Sensors = serde_json::from_str(&json).unwrap();
                c.attach_catalogue(catalogue());
                copies.push(c);
                let mut c: Sensors = postcard::from_bytes(&postcard::to_stdvec(&s).unwrap()).unwrap();
                c.attach_catalogue(catalogue());
                copies.push(c);
            }
        }
        for code in [0, 2, 4, 5] {
            assert!(seen[code] > 0, "status {code} never seen: {seen:?}");
        }
    }

    /// The truth inputs the glue must refuse, with messages naming the input and limit.
    #[test]
    fn check_inputs_refuses_bad_truth() {
        let b = Vector3::new(1e-5, 0.0, 0.0);
        assert!(check_inputs(&Matrix3::identity(), &b).is_ok());
        let mut a = Matrix3::identity();
        a[(1, 2)] = f64::NAN;
        assert!(check_inputs(&a, &b).unwrap_err().contains("A_BN[2,3] = NaN"));
        let e = check_inputs(&(Matrix3::identity() * 1.01), &b).unwrap_err();
        assert!(e.contains("not a rotation") && e.contains("allowed"), "{e}");
        let reflection = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        assert!(check_inputs(&reflection, &b).unwrap_err().contains("det"));
        assert!(check_inputs(&Matrix3::identity(), &Vector3::new(0.0, f64::INFINITY, 0.0))
            .unwrap_err()
            .contains("b_B[2] = inf"));
    }

    /// Construction refuses bad parameters, an empty catalogue, and a magnitude limit
    /// fainter than the catalogue is complete to.
    #[test]
    fn construction_refusals() {
        let e = Sensors::new(MagParams { period_s: -1.0, ..Default::default() }, Default::default(), 1, catalogue())
            .unwrap_err();
        assert_eq!(e.variable, "mag_period");
        let e = Sensors::new(
            Default::default(),
            StarTrackerParams { vmag_limit: 7.0, ..Default::default() },
            1,
            catalogue(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("st_vmag_limit = 7") && e.to_string().contains("6.5"), "{e}");
        let e = Sensors::new(Default::default(), Default::default(), 1, Arc::new(Catalogue::default())).unwrap_err();
        assert!(e.to_string().contains("catalogue"));
    }

    /// Packaging path: the resource written from the embedded extract loads back with
    /// all 8867 stars (truth: the committed CSV).
    #[test]
    fn resource_is_written_and_loads() {
        let dir = std::env::temp_dir().join(format!("adcs_sensors_res_{}", std::process::id()));
        let path = dir.join("resources").join(CATALOGUE_RESOURCE_NAME);
        assert_eq!(write_catalogue_resource(&path).unwrap(), 8867);
        let cat = Catalogue::load(&path).unwrap();
        assert_eq!(cat.len(), 8867);
        assert!(cat.source().contains("Hipparcos"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
