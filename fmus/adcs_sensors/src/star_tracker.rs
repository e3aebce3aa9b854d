//! Star tracker in vector mode over the real catalogue.
//!
//! Pipeline of one update ([`StarTracker::measure`]): truth in (A_BN) → tracker attitude
//! through the mounting misalignment (`A_SN = A_SB A_BN`, `A_SB = exp(−[φ×])`) → stars with
//! V ≤ limit inside the FOV cone around the true boresight +Z_S, through the sky index →
//! the 4 brightest → each perturbed by a small random rotation orthogonal to it (σ per
//! axis) and renormalised → reported in body axes through the *nominal* mounting
//! (boresight +Z_B, i.e. S ≡ B), which is how flight software maps tracker vectors.
//! A non-zero misalignment therefore both moves the FOV and rotates every reported vector
//! by the mounting error, as a real mis-mounted tracker does.

use crate::catalogue::{Catalogue, ConeCache};
use crate::clock::SampleClock;
use crate::noise::{self, std_normal, Source};
use crate::ParamError;
use adcs_core::attitude::{dcm_from_rotation_vector, least_aligned_axis};
use nalgebra::{Matrix3, Vector3};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Number of star slots of the interface (`st_s[1..4, 1..3]`).
pub const MAX_STARS: usize = 4;
/// Largest per-star σ accepted [rad] (≈ 5.7°; the small-rotation model needs σ ≪ 1).
pub const MAX_SIGMA_RAD: f64 = 0.1;

/// Star tracker parameters, SI; the ICD names are in the doc comments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StarTrackerParams {
    /// `st_period` [s]. Default 0.2 s (5 Hz, ST200-like, MISSION.md).
    pub period_s: f64,
    /// `st_fov` [rad]: full cone angle. Default 60° (MISSION.md).
    pub fov_rad: f64,
    /// `st_sigma` [rad]: per-star noise, 1σ per cross axis. Default 10″ (MISSION.md).
    pub sigma_rad: f64,
    /// `st_vmag_limit` [mag]: faintest star kept. Default 6.0 (MISSION.md).
    pub vmag_limit: f64,
    /// `st_misalignment[1..3]` [rad]: rotation vector φ of the tracker frame S relative to
    /// its nominal mount, `A_SB = exp(−[φ×])`. Default 0 (boresight +Z_B).
    pub misalignment_rad: Vector3<f64>,
}

impl Default for StarTrackerParams {
    fn default() -> Self {
        StarTrackerParams {
            period_s: 0.2,
            fov_rad: 60f64.to_radians(),
            sigma_rad: (10.0 / 3600.0f64).to_radians(),
            vmag_limit: 6.0,
            misalignment_rad: Vector3::zeros(),
        }
    }
}

impl StarTrackerParams {
    /// Refuses any value the model cannot honour, naming the ICD variable.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        let fail = |v: &str, x: f64, allowed: &str| Err(ParamError::new(v, x, allowed));
        if !(p.period_s.is_finite() && p.period_s >= 1e-6 && p.period_s <= 1e6) {
            return fail("st_period", p.period_s, "finite, 1e-6 s ≤ period ≤ 1e6 s");
        }
        if !(p.fov_rad.is_finite() && p.fov_rad > 0.0 && p.fov_rad <= std::f64::consts::PI) {
            return fail("st_fov", p.fov_rad, "finite, 0 < full cone angle ≤ π rad");
        }
        if !(p.sigma_rad.is_finite() && p.sigma_rad >= 0.0 && p.sigma_rad <= MAX_SIGMA_RAD) {
            return fail("st_sigma", p.sigma_rad, &format!("finite, 0 ≤ σ ≤ {MAX_SIGMA_RAD} rad"));
        }
        if !(-30.0..=30.0).contains(&p.vmag_limit) {
            return fail(
                "st_vmag_limit",
                p.vmag_limit,
                "finite, -30 ≤ V ≤ 30 (brighter than the Sun to far fainter than the catalogue)",
            );
        }
        for i in 0..3 {
            let v = p.misalignment_rad[i];
            if !(v.is_finite() && v.abs() <= std::f64::consts::PI) {
                return fail(&format!("st_misalignment[{}]", i + 1), v, "finite, |value| ≤ π rad");
            }
        }
        Ok(())
    }
}

/// The latest star tracker update, held between updates. Unused slots are zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StarOutput {
    /// `st_n`: valid stars, 0..4 (slots 0..n, brightest first).
    pub n: usize,
    /// `st_s[k, 1..3]`: measured unit vectors, body axes.
    pub s_b: [Vector3<f64>; MAX_STARS],
    /// `st_v[k, 1..3]`: catalogue unit vectors of the same stars, inertial axes.
    pub v_n: [Vector3<f64>; MAX_STARS],
    /// `st_id[k]`: catalogue number (Hipparcos HIP).
    pub id: [i32; MAX_STARS],
    /// `st_vmag[k]` [mag].
    pub vmag: [f64; MAX_STARS],
    /// Update counter: 1 after the first update, +1 per update (wraps at i32::MAX).
    pub seq: i32,
}

impl Default for StarOutput {
    fn default() -> Self {
        StarOutput {
            n: 0,
            s_b: [Vector3::zeros(); MAX_STARS],
            v_n: [Vector3::zeros(); MAX_STARS],
            id: [0; MAX_STARS],
            vmag: [0.0; MAX_STARS],
            seq: 0,
        }
    }
}

/// How the FOV stars are found: through the tracker's cone cache over the sky index (the
/// timed updates), the sky index alone, or a scan (tests, benchmark). All three give the same stars.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    Cached,
    Indexed,
    BruteForce,
}

/// Perturbs the unit vector `s` by the small rotation `σ (w₁ e₁ + w₂ e₂)` about axes
/// orthogonal to it and renormalises: `s' = (s + σ(w₁ e₁ + w₂ e₂)) / ‖…‖`, with (e₁, e₂, s)
/// a right-handed orthonormal triad built from the coordinate axis least aligned with s.
#[inline]
pub fn perturb_direction(s: &Vector3<f64>, sigma: f64, w1: f64, w2: f64) -> Vector3<f64> {
    if sigma == 0.0 {
        return *s;
    }
    let helper = least_aligned_axis(s);
    let e1 = helper.cross(s).normalize();
    let e2 = s.cross(&e1);
    (s + sigma * (w1 * e1 + w2 * e2)).normalize()
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StarTracker {
    params: StarTrackerParams,
    /// `A_SB`, the true mounting.
    a_sb: Matrix3<f64>,
    clock: SampleClock,
    rng: ChaCha8Rng,
    out: StarOutput,
    /// The stars around the last boresight ([`Catalogue::brightest_in_cone_cached`]); a pure
    /// cache, not part of the state.
    #[serde(skip)]
    cone_cache: ConeCache,
}

impl StarTracker {
    pub fn new(params: StarTrackerParams, seed: u64) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(StarTracker {
            a_sb: dcm_from_rotation_vector(&params.misalignment_rad),
            clock: SampleClock::new(params.period_s),
            rng: noise::stream(seed, Source::StarTrackerNoise),
            out: StarOutput::default(),
            params,
            cone_cache: ConeCache::default(),
        })
    }

    /// Re-seeds the noise stream and clears the output; update 0 will be at `t_start_s`.
    pub fn restart(&mut self, seed: u64, t_start_s: f64) {
        self.rng = noise::stream(seed, Source::StarTrackerNoise);
        self.clock.restart(t_start_s);
        self.out = StarOutput::default();
    }

    pub fn params(&self) -> &StarTrackerParams {
        &self.params
    }

    pub fn output(&self) -> &StarOutput {
        &self.out
    }

    pub fn clock(&self) -> &SampleClock {
        &self.clock
    }

    /// Refuses a restored star tracker that `fresh` (built from its parameters and restarted at
    /// the start time) could not have become by communication point `t`: other parameters or
    /// mounting, a clock that is not its own ([`SampleClock::check_restored`]), more than 4
    /// stars.
    pub fn check_restored(&self, fresh: &StarTracker, t: f64) -> Result<(), String> {
        if self.params != fresh.params || self.a_sb != fresh.a_sb {
            return Err("the star tracker's parameters or mounting differ from those of its parameters".into());
        }
        self.clock.check_restored(&fresh.clock, t, "star tracker")?;
        if self.out.n > 4 {
            return Err(format!("the star tracker holds {} stars, at most 4", self.out.n));
        }
        Ok(())
    }

    /// Takes every update due at communication point `t` with the true attitude `a_bn`.
    #[inline]
    pub fn advance_to(&mut self, t: f64, a_bn: &Matrix3<f64>, catalogue: &Catalogue) {
        while self.clock.take_due(t).is_some() {
            self.measure(a_bn, catalogue, Selection::Cached);
        }
    }

    /// One update, now, whatever the clock says (the benchmark's and tests' entry point;
    /// [`StarTracker::advance_to`] is the timed one). Consumes the same draws either way.
    pub fn measure(&mut self, a_bn: &Matrix3<f64>, catalogue: &Catalogue, selection: Selection) {
        let p = &self.params;
        // 1. truth in: the tracker's true attitude and boresight (+Z_S) in N
        let a_sn = self.a_sb * a_bn;
        let boresight_n = Vector3::new(a_sn[(2, 0)], a_sn[(2, 1)], a_sn[(2, 2)]);
        // 2. selection: the 4 brightest with V ≤ limit inside the FOV cone
        let mut picked = [0usize; MAX_STARS];
        let half_fov = 0.5 * p.fov_rad;
        let n = match selection {
            Selection::Cached => catalogue.brightest_in_cone_cached(
                &mut self.cone_cache,
                &boresight_n,
                half_fov,
                p.vmag_limit,
                &mut picked,
            ),
            Selection::Indexed => catalogue.brightest_in_cone(&boresight_n, half_fov, p.vmag_limit, &mut picked),
            Selection::BruteForce => {
                catalogue.brightest_in_cone_brute_force(&boresight_n, half_fov, p.vmag_limit, &mut picked)
            }
        };
        // 3. errors: a fixed number of draws per update (2 per slot), so the noise of an
        //    update does not depend on how many stars earlier updates saw
        let mut w = [0.0f64; 2 * MAX_STARS];
        if p.sigma_rad != 0.0 {
            for x in w.iter_mut() {
                *x = std_normal(&mut self.rng);
            }
        }
        // 4. outputs, body axes through the nominal mount (S ≡ B); unused slots zero
        let seq = self.out.seq.wrapping_add(1);
        self.out = StarOutput { n, seq, ..StarOutput::default() };
        for (slot, &k) in picked[..n].iter().enumerate() {
            let star = &catalogue.stars()[k];
            let s_s = a_sn * star.v_n;
            self.out.s_b[slot] = perturb_direction(&s_s, p.sigma_rad, w[2 * slot], w[2 * slot + 1]);
            self.out.v_n[slot] = star.v_n;
            self.out.id[slot] = star.id;
            self.out.vmag[slot] = star.vmag;
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // slot k of several parallel arrays
mod tests {
    use super::*;
    use adcs_core::quaternion::Quat;
    use nalgebra::Vector4;
    use rand::SeedableRng;

    fn catalogue() -> Catalogue {
        Catalogue::from_embedded_source().unwrap()
    }

    fn random_attitude(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
        let q = Vector4::new(std_normal(rng), std_normal(rng), std_normal(rng), std_normal(rng));
        Quat(q).normalized().to_dcm()
    }

    fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        a.cross(b).norm().atan2(a.dot(b))
    }

    /// For 3000 random attitudes (truth: brute-force scan of all 8867 stars):
    /// reported stars are catalogue stars (id, V, st_v equal to the catalogue's, bit for
    /// bit), inside the FOV (angle to +Z_B ≤ 30°), the 4 brightest in it, in order;
    /// n = min(4, stars in FOV); st_s is a unit vector (1e-15); unused slots are zero.
    /// Error statistics (σ = 10″, 1σ per axis, N ≈ 12 000 stars): each cross-axis component
    /// of st_s − A_BN st_v has σ within 3 % (relative standard error 0.65 %), mean within
    /// 4 standard errors of 0; the angle has mean σ√(π/2) within 3 % (Rayleigh) and is
    /// below 6σ (a 6σ Rayleigh excursion has probability e⁻¹⁸ ≈ 1.5e-8 per star).
    #[test]
    fn selection_and_noise_over_random_attitudes() {
        let cat = catalogue();
        let p = StarTrackerParams::default();
        let sigma = p.sigma_rad;
        let mut st = StarTracker::new(p.clone(), 99).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut comps, mut angles) = (Vec::new(), Vec::new());
        let mut in_fov = Vec::new();
        for _ in 0..3000 {
            let a_bn = random_attitude(&mut rng);
            st.measure(&a_bn, &cat, Selection::Indexed);
            let out = st.output().clone();
            let bore_n = a_bn.transpose() * Vector3::z();
            cat.cone_query_brute_force(&bore_n, 0.5 * p.fov_rad, &mut in_fov);
            let mut cands: Vec<&crate::catalogue::Star> =
                in_fov.iter().map(|&k| &cat.stars()[k]).filter(|s| s.vmag <= p.vmag_limit).collect();
            cands.sort_by(|a, b| a.vmag.total_cmp(&b.vmag).then(a.id.cmp(&b.id)));
            assert_eq!(out.n, cands.len().min(4));
            for k in 0..out.n {
                assert_eq!(out.id[k], cands[k].id);
                let star = cat.by_id(out.id[k]).unwrap();
                assert_eq!(out.v_n[k], star.v_n);
                assert_eq!(out.vmag[k], star.vmag);
                assert!(angle(&(a_bn * out.v_n[k]), &Vector3::z()) <= 0.5 * p.fov_rad + 1e-12);
                assert!((out.s_b[k].norm() - 1.0).abs() < 1e-15);
                let truth = a_bn * out.v_n[k];
                let err = out.s_b[k] - truth;
                // components in a triad orthogonal to the truth
                let e1 = truth.cross(&Vector3::new(0.3, -0.5, 0.8).normalize()).normalize();
                let e2 = truth.cross(&e1);
                comps.push(err.dot(&e1));
                comps.push(err.dot(&e2));
                angles.push(angle(&out.s_b[k], &truth));
            }
            for k in out.n..MAX_STARS {
                assert_eq!(
                    (out.s_b[k], out.v_n[k], out.id[k], out.vmag[k]),
                    (Vector3::zeros(), Vector3::zeros(), 0, 0.0)
                );
            }
        }
        let n = comps.len() as f64;
        let mean = comps.iter().sum::<f64>() / n;
        let sd = (comps.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        assert!((sd / sigma - 1.0).abs() < 0.03, "per-axis σ = {}″", sd.to_degrees() * 3600.0);
        assert!(mean.abs() < 4.0 * sigma / n.sqrt());
        let mean_angle = angles.iter().sum::<f64>() / angles.len() as f64;
        assert!((mean_angle / (sigma * (std::f64::consts::PI / 2.0).sqrt()) - 1.0).abs() < 0.03);
        assert!(angles.iter().all(|&a| a < 6.0 * sigma));
        assert!(angles.len() > 11_000, "only {} stars", angles.len());
    }

    /// With σ = 0, st_s = A_BN st_v (1e-15, the rounding of a 3×3 product).
    #[test]
    fn noiseless_vectors_are_exact() {
        let cat = catalogue();
        let p = StarTrackerParams { sigma_rad: 0.0, ..Default::default() };
        let mut st = StarTracker::new(p, 1).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..200 {
            let a_bn = random_attitude(&mut rng);
            st.measure(&a_bn, &cat, Selection::Indexed);
            let o = st.output();
            for k in 0..o.n {
                assert!((o.s_b[k] - a_bn * o.v_n[k]).amax() < 1e-15);
            }
        }
    }

    /// Mounting misalignment φ (σ = 0): the FOV is centred on the true boresight
    /// (A_SB A_BN)ᵀ ẑ in N, and every vector is rotated by the mounting:
    /// st_s = A_SB A_BN st_v (1e-15); the brute-force selection around that boresight agrees.
    #[test]
    fn misalignment_moves_fov_and_rotates_vectors() {
        let cat = catalogue();
        let phi = Vector3::new(0.02, -0.01, 0.03);
        let p = StarTrackerParams { sigma_rad: 0.0, misalignment_rad: phi, ..Default::default() };
        let a_sb = dcm_from_rotation_vector(&phi);
        let mut st = StarTracker::new(p.clone(), 1).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200 {
            let a_bn = random_attitude(&mut rng);
            st.measure(&a_bn, &cat, Selection::Indexed);
            let o = st.output().clone();
            let mut b = [0usize; 4];
            let bore_n = (a_sb * a_bn).transpose() * Vector3::z();
            let nb = cat.brightest_in_cone_brute_force(&bore_n, 0.5 * p.fov_rad, p.vmag_limit, &mut b);
            assert_eq!(o.n, nb);
            for k in 0..o.n {
                assert_eq!(o.id[k], cat.stars()[b[k]].id);
                assert!((o.s_b[k] - a_sb * a_bn * o.v_n[k]).amax() < 1e-15);
            }
        }
    }

    /// No star bright enough ⇒ st_n = 0, all slots zero, and the update still counts.
    #[test]
    fn no_star_bright_enough() {
        let cat = catalogue();
        let p = StarTrackerParams { vmag_limit: -2.0, ..Default::default() };
        let mut st = StarTracker::new(p, 1).unwrap();
        st.measure(&Matrix3::identity(), &cat, Selection::Indexed);
        assert_eq!(*st.output(), StarOutput { seq: 1, ..StarOutput::default() });
    }

    /// Truth: construction; the perturbation is orthogonal to first order (the angle is
    /// atan(σ‖w‖)) and keeps a unit vector (1e-15) for axis-aligned and general directions.
    #[test]
    fn perturbation_is_a_small_orthogonal_rotation() {
        for s in [Vector3::x(), -Vector3::z(), Vector3::new(1.0, 2.0, -3.0).normalize()] {
            let sp = perturb_direction(&s, 1e-4, 0.6, -0.8);
            assert!((sp.norm() - 1.0).abs() < 1e-15);
            assert!((angle(&s, &sp) - (1e-4f64).atan()).abs() < 1e-15);
        }
    }

    #[test]
    fn bad_parameters_are_refused() {
        for (p, var) in [
            (StarTrackerParams { period_s: -0.2, ..Default::default() }, "st_period"),
            (StarTrackerParams { fov_rad: 0.0, ..Default::default() }, "st_fov"),
            (StarTrackerParams { sigma_rad: f64::NAN, ..Default::default() }, "st_sigma"),
            (StarTrackerParams { vmag_limit: f64::INFINITY, ..Default::default() }, "st_vmag_limit"),
            (
                StarTrackerParams { misalignment_rad: Vector3::new(0.0, 0.0, 4.0), ..Default::default() },
                "st_misalignment[3]",
            ),
        ] {
            assert_eq!(p.validate().unwrap_err().variable, var);
        }
        assert!(StarTrackerParams::default().validate().is_ok());
    }
}
