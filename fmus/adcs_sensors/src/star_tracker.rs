//! Star tracker in vector mode over the real catalogue, with what a real head sees (issue 17):
//! occultation by the Earth and its atmosphere, Sun / Earth / Moon exclusion, a rate limit and
//! a smear that grows the noise, a re-acquisition time, the stellar aberration, and its own
//! quaternion (q-method). `st_ideal` = true gives the seed's ideal tracker, bit for bit.
//!
//! Pipeline of one update ([`StarTracker::measure`]):
//! 1. truth in: the tracker's true attitude `A_SN = A_SB A_BN`, with `A_SB = A_SM A_MB`: the
//!    nominal mount `A_MB` (the smallest rotation taking +Z_B to `st_boresight_B` onto +Z_M) and
//!    the misalignment `A_SM = exp(−[φ×])`; the true boresight is +Z_S.
//! 2. noise draws: 2 per slot, every update (the noise of an update never depends on history).
//! 3. conditions (real head only), in this priority: Sun in its cone (1), Earth's limb in its
//!    cone (2), Moon in its cone (3), rate across the boresight above `st_rate_max` (4).
//! 4. selection: the 4 brightest stars with V ≤ limit in the FOV cone (catalogue directions)
//!    whose line of sight misses the Earth and its atmosphere; fewer than 2: status 6.
//! 5. acquisition: the first output needs `N = st_acquisition_time / st_period` (rounded up)
//!    good updates before it (status 5 meanwhile); any outage starts the count again.
//! 6. errors: aberration of each star (velocity `v_N` + the Earth's), then a small random rotation
//!    orthogonal to it, larger along the star's smear; renormalised.
//! 7. outputs in body axes through the nominal mount `A_BM` (the flight software's map), the
//!    catalogue vectors, and the q-method quaternion of the output stars.
//!
//! A non-zero misalignment therefore both moves the FOV and rotates every reported vector by the
//! mounting error, as a real mis-mounted tracker does.
//!
//! The README (`fmus/adcs_sensors/README.md`) gives every equation, default and its source.

use crate::catalogue::{Catalogue, ConeCache, Star};
use crate::clock::SampleClock;
use crate::noise::{self, std_normal, Source};
use crate::tracker_geometry::{
    aberrate_with, limb_within, ray_blocked_by_sphere, EarthVelocityCache, StarGeometry, SPEED_OF_LIGHT_M_S,
};
use crate::ParamError;
use adcs_core::attitude::{dcm_from_rotation_vector, least_aligned_axis, skew};
use adcs_core::constants::R_EARTH_M;
use adcs_core::qmethod;
use adcs_core::time::{Epoch, DEFAULT_EPOCH_JD_UTC};
use nalgebra::{Matrix3, Vector3};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Number of star slots of the interface (`st_s[1..4, 1..3]`).
pub const MAX_STARS: usize = 4;
/// Largest per-star σ accepted [rad] (≈ 5.7°; the small-rotation model needs σ ≪ 1).
pub const MAX_SIGMA_RAD: f64 = 0.1;
/// Tolerance on `| |st_boresight_B| − 1 |`; the boresight is then normalised.
pub const BORESIGHT_UNIT_TOL: f64 = 1e-6;

/// `st_status` codes (ICD.md, "Additions: the real star tracker").
pub const STATUS_TRACKING: i32 = 0;
pub const STATUS_SUN: i32 = 1;
pub const STATUS_EARTH: i32 = 2;
pub const STATUS_MOON: i32 = 3;
pub const STATUS_RATE: i32 = 4;
pub const STATUS_ACQUIRING: i32 = 5;
pub const STATUS_FEW_STARS: i32 = 6;

/// Star tracker parameters, SI; the ICD names are in the doc comments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StarTrackerParams {
    /// `st_period` [s]. Default 0.2 s (5 Hz, ST200-like, MISSION.md).
    pub period_s: f64,
    /// `st_fov` [rad]: full cone angle. Default 60° (MISSION.md).
    pub fov_rad: f64,
    /// `st_sigma` [rad]: per-star noise at rest, 1σ per cross axis. Default 10″ (MISSION.md).
    pub sigma_rad: f64,
    /// `st_vmag_limit` [mag]: faintest star kept. Default 6.0 (MISSION.md).
    pub vmag_limit: f64,
    /// `st_misalignment[1..3]` [rad]: rotation vector φ of the tracker frame S relative to
    /// its nominal mount M, `A_SM = exp(−[φ×])`. Default 0.
    pub misalignment_rad: Vector3<f64>,
    /// `st_ideal`: the seed's ideal tracker (none of the effects of issue 17). Default false.
    pub ideal: bool,
    /// `st_boresight_B[1..3]`: nominal boresight in body axes, unit within
    /// [`BORESIGHT_UNIT_TOL`] (normalised). Default +Z_B.
    pub boresight_b: Vector3<f64>,
    /// `st_sun_exclusion` [rad]: no output with the Sun closer to the boresight. Default 40°.
    pub sun_exclusion_rad: f64,
    /// `st_earth_exclusion` [rad]: no output with the Earth's limb (with the atmosphere) closer
    /// to the boresight, or the boresight on the Earth. Default 25°.
    pub earth_exclusion_rad: f64,
    /// `st_moon_exclusion` [rad]: no output with the Moon closer to the boresight. Default 10°.
    pub moon_exclusion_rad: f64,
    /// `st_earth_atmosphere` [m]: height above the surface that still occults. Default 100 km.
    pub earth_atmosphere_m: f64,
    /// `st_rate_max` [rad/s]: no output above this rate across the boresight. Default 2°/s.
    pub rate_max_rad_s: f64,
    /// `st_exposure` [s]: exposure time, for the smear. Default 0.1 s.
    pub exposure_s: f64,
    /// `st_psf_width` [rad]: 1σ width of a star's image at rest (the smear's length scale).
    /// Default 60″.
    pub psf_width_rad: f64,
    /// `st_acquisition_time` [s]: good conditions needed before the first output after an
    /// outage and at the start. Default 2 s.
    pub acquisition_time_s: f64,
    /// `st_aberration`: measured directions carry the stellar aberration. Default true.
    pub aberration: bool,
    /// `epoch_jd` [d]: UTC Julian date of t = 0 (the sensors' copy of the plant's), for the
    /// Earth's orbital velocity. Default 2461034.5 (2025-12-25 00:00 UTC).
    pub epoch_jd_utc: f64,
}

impl Default for StarTrackerParams {
    fn default() -> Self {
        StarTrackerParams {
            period_s: 0.2,
            fov_rad: 60f64.to_radians(),
            sigma_rad: (10.0 / 3600.0f64).to_radians(),
            vmag_limit: 6.0,
            misalignment_rad: Vector3::zeros(),
            ideal: false,
            boresight_b: Vector3::z(),
            sun_exclusion_rad: 40f64.to_radians(),
            earth_exclusion_rad: 25f64.to_radians(),
            moon_exclusion_rad: 10f64.to_radians(),
            earth_atmosphere_m: 100e3,
            rate_max_rad_s: 2f64.to_radians(),
            exposure_s: 0.1,
            psf_width_rad: (60.0 / 3600.0f64).to_radians(),
            acquisition_time_s: 2.0,
            aberration: true,
            epoch_jd_utc: DEFAULT_EPOCH_JD_UTC,
        }
    }
}

impl StarTrackerParams {
    /// The seed's ideal tracker: the defaults with `st_ideal` = true.
    pub fn ideal() -> Self {
        StarTrackerParams { ideal: true, ..Default::default() }
    }

    /// Refuses any value the model cannot honour, naming the ICD variable.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        let pi = std::f64::consts::PI;
        let fail = |v: &str, x: f64, allowed: &str| Err(ParamError::new(v, x, allowed));
        if !(p.period_s.is_finite() && p.period_s >= 1e-6 && p.period_s <= 1e6) {
            return fail("st_period", p.period_s, "finite, 1e-6 s ≤ period ≤ 1e6 s");
        }
        if !(p.fov_rad.is_finite() && p.fov_rad > 0.0 && p.fov_rad <= pi) {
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
            if !(v.is_finite() && v.abs() <= pi) {
                return fail(&format!("st_misalignment[{}]", i + 1), v, "finite, |value| ≤ π rad");
            }
        }
        for i in 0..3 {
            let v = p.boresight_b[i];
            if !(v.is_finite() && v.abs() <= 1.0 + BORESIGHT_UNIT_TOL) {
                return fail(&format!("st_boresight_B[{}]", i + 1), v, "finite, |value| ≤ 1 (a unit vector)");
            }
        }
        let norm = p.boresight_b.norm();
        if (norm - 1.0).abs() > BORESIGHT_UNIT_TOL {
            return Err(ParamError {
                variable: "st_boresight_B".into(),
                value: format!("[{}, {}, {}] (norm {norm})", p.boresight_b.x, p.boresight_b.y, p.boresight_b.z),
                message: format!("allowed: a unit vector, norm 1 ± {BORESIGHT_UNIT_TOL:e} (it is then normalised)"),
            });
        }
        for (name, x) in [
            ("st_sun_exclusion", p.sun_exclusion_rad),
            ("st_earth_exclusion", p.earth_exclusion_rad),
            ("st_moon_exclusion", p.moon_exclusion_rad),
        ] {
            if !(x.is_finite() && (0.0..=pi).contains(&x)) {
                return fail(name, x, "finite, 0 ≤ half-angle ≤ π rad (0: no exclusion)");
            }
        }
        if !(p.earth_atmosphere_m.is_finite() && (0.0..=1e6).contains(&p.earth_atmosphere_m)) {
            return fail("st_earth_atmosphere", p.earth_atmosphere_m, "finite, 0 ≤ height ≤ 1e6 m");
        }
        if !(p.rate_max_rad_s.is_finite() && p.rate_max_rad_s > 0.0 && p.rate_max_rad_s <= 100.0) {
            return fail("st_rate_max", p.rate_max_rad_s, "finite, 0 < rate ≤ 100 rad/s");
        }
        if !(p.exposure_s.is_finite() && (0.0..=10.0).contains(&p.exposure_s)) {
            return fail("st_exposure", p.exposure_s, "finite, 0 ≤ exposure ≤ 10 s");
        }
        if !(p.psf_width_rad.is_finite() && p.psf_width_rad > 0.0 && p.psf_width_rad <= 0.1) {
            return fail("st_psf_width", p.psf_width_rad, "finite, 0 < width ≤ 0.1 rad");
        }
        if !(p.acquisition_time_s.is_finite() && (0.0..=1e6).contains(&p.acquisition_time_s)) {
            return fail("st_acquisition_time", p.acquisition_time_s, "finite, 0 ≤ time ≤ 1e6 s");
        }
        Epoch::from_jd_utc(p.epoch_jd_utc).map_err(|e| ParamError {
            variable: "epoch_jd".into(),
            value: format!("{}", p.epoch_jd_utc),
            message: e,
        })?;
        Ok(())
    }

    /// Updates of good conditions needed before the first output: `st_acquisition_time /
    /// st_period` rounded up, a quotient within 1e-9 of an integer counting as that integer
    /// (2 s / 0.2 s = 10 updates).
    pub fn acquisition_updates(&self) -> u64 {
        let q = self.acquisition_time_s / self.period_s;
        let r = q.round();
        let n = if (q - r).abs() <= 1e-9 * r.max(1.0) { r } else { q.ceil() };
        n.min(u64::MAX as f64) as u64
    }
}

/// The latest star tracker update, held between updates. Unused slots are zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StarOutput {
    /// `st_n`: valid stars, 0..4 (slots 0..n, brightest first); 0 whenever `status` ≠ 0.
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
    /// `st_status`: [`STATUS_TRACKING`] … [`STATUS_FEW_STARS`].
    pub status: i32,
    /// `st_q[1..4]`: q-method quaternion of the output stars, scalar last, q₄ ≥ 0,
    /// A(q) = A_BN as measured; the identity [0, 0, 0, 1] when not valid.
    pub q: [f64; 4],
    /// `st_q_valid`.
    pub q_valid: bool,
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
            status: STATUS_FEW_STARS,
            q: [0.0, 0.0, 0.0, 1.0],
            q_valid: false,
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

/// The per-star noise of a smeared star image, 1σ (along the smear, across it) [rad]: with the
/// smear length `L = |ω × s| T_exp` and the image width at rest `w`, the image's second moment
/// along the smear grows to `w_L² = w² + L²/12` (a uniform streak convolved with the image), and
/// the centroid error of a background-limited image of widths (a, b) scales as `a^{3/2} b^{1/2}`
/// along a and `a^{1/2} b^{3/2}` across it (Cramér–Rao bound of a Gaussian image in white
/// background noise). Hence, with `g = 1 + L²/(12 w²)`:
/// `σ_along = σ₀ g^{3/4}`, `σ_across = σ₀ g^{1/4}`.
#[inline]
pub fn smeared_sigmas(sigma0: f64, smear_len_rad: f64, psf_width_rad: f64) -> (f64, f64) {
    let x = smear_len_rad / psf_width_rad;
    let g = 1.0 + x * x / 12.0;
    let g4 = g.sqrt().sqrt();
    (sigma0 * g4 * g4 * g4, sigma0 * g4)
}

/// Perturbs the unit vector `s` (tracker axes) whose image moves at the angular velocity
/// `smear = ω_S × s` (rad/s, ⟂ s) over the exposure `t_exp`: σ_along (w₁) along the smear,
/// σ_across (w₂) across it ([`smeared_sigmas`]); without smear, [`perturb_direction`].
#[inline]
pub fn perturb_smeared(
    s: &Vector3<f64>,
    smear: &Vector3<f64>,
    sigma0: f64,
    t_exp: f64,
    psf_width_rad: f64,
    w1: f64,
    w2: f64,
) -> Vector3<f64> {
    let rate = smear.norm();
    let len = rate * t_exp;
    if sigma0 == 0.0 || len == 0.0 {
        return perturb_direction(s, sigma0, w1, w2);
    }
    let (sa, sc) = smeared_sigmas(sigma0, len, psf_width_rad);
    let e_along = smear * (1.0 / rate);
    let e_across = s.cross(&e_along);
    let p = s + sa * w1 * e_along + sc * w2 * e_across;
    p * (1.0 / p.norm())
}

/// The nominal mount `A_MB`: the smallest rotation taking the unit vector `b` (body axes) onto
/// +Z_M, i.e. `A_MB b = ẑ` (for `b = −Z_B`, a half turn about X_B). `None` for `b = +Z_B`
/// exactly (the identity, skipped so that the default mount changes no bit).
pub fn nominal_mount(b: &Vector3<f64>) -> Option<Matrix3<f64>> {
    let b = b.normalize();
    if b == Vector3::z() {
        return None;
    }
    let z = Vector3::z();
    let k = z.cross(&b);
    let s2 = k.norm_squared();
    let c = z.dot(&b);
    // A_BM = R with R ẑ = b (Rodrigues about k = ẑ × b); A_MB = Rᵀ
    let r = if s2 < 1e-24 {
        if c > 0.0 {
            Matrix3::identity()
        } else {
            Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))
        }
    } else {
        let kx = skew(&k);
        Matrix3::identity() + kx + kx * kx * ((1.0 - c) / s2)
    };
    Some(r.transpose())
}

/// What follows from the parameters once (cosines of the cones, the acquisition count, the epoch).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Derived {
    /// `A_MB`, the nominal mount; `None` for the identity.
    a_mb: Option<Matrix3<f64>>,
    cos_sun: f64,
    cos_moon: f64,
    cos_earth: f64,
    sin_earth: f64,
    /// `st_rate_max²`.
    rate_max_sq: f64,
    r_occult_m: f64,
    acquisition_updates: u64,
    epoch: Epoch,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StarTracker {
    params: StarTrackerParams,
    /// `A_SB = A_SM A_MB`, the true mounting.
    a_sb: Matrix3<f64>,
    derived: Derived,
    clock: SampleClock,
    rng: ChaCha8Rng,
    out: StarOutput,
    /// Consecutive updates of good conditions (no exclusion, rate below the limit, ≥ 2 stars)
    /// up to this one; 0 after an outage (real head only).
    good_updates: u64,
    /// The stars around the last boresight ([`Catalogue::brightest_in_cone_cached`]); a pure
    /// cache, not part of the state.
    #[serde(skip)]
    cone_cache: ConeCache,
    /// The Earth's orbital velocity on its time grid; a pure cache, not part of the state.
    #[serde(skip)]
    earth_velocity: EarthVelocityCache,
}

impl StarTracker {
    pub fn new(params: StarTrackerParams, seed: u64) -> Result<Self, ParamError> {
        params.validate()?;
        let a_sm = dcm_from_rotation_vector(&params.misalignment_rad);
        let a_mb = nominal_mount(&params.boresight_b);
        let derived = Derived {
            a_mb,
            cos_sun: params.sun_exclusion_rad.cos(),
            cos_moon: params.moon_exclusion_rad.cos(),
            cos_earth: params.earth_exclusion_rad.cos(),
            sin_earth: params.earth_exclusion_rad.sin(),
            rate_max_sq: params.rate_max_rad_s * params.rate_max_rad_s,
            r_occult_m: R_EARTH_M + params.earth_atmosphere_m,
            acquisition_updates: params.acquisition_updates(),
            epoch: Epoch::from_jd_utc(params.epoch_jd_utc).map_err(|e| ParamError {
                variable: "epoch_jd".into(),
                value: format!("{}", params.epoch_jd_utc),
                message: e,
            })?,
        };
        let mut t = StarTracker {
            a_sb: match &a_mb {
                Some(m) => a_sm * m,
                None => a_sm,
            },
            derived,
            clock: SampleClock::new(params.period_s),
            rng: noise::stream(seed, Source::StarTrackerNoise),
            out: StarOutput::default(),
            good_updates: 0,
            params,
            cone_cache: ConeCache::default(),
            earth_velocity: EarthVelocityCache::default(),
        };
        t.out = t.empty_output(0);
        Ok(t)
    }

    /// The output before the first update: no stars, status 5 (acquiring) for the real head,
    /// 6 (no stars) for the ideal one.
    fn empty_output(&self, seq: i32) -> StarOutput {
        let status = if self.params.ideal { STATUS_FEW_STARS } else { STATUS_ACQUIRING };
        StarOutput { seq, status, ..StarOutput::default() }
    }

    /// Re-seeds the noise stream and clears the output; update 0 will be at `t_start_s`.
    pub fn restart(&mut self, seed: u64, t_start_s: f64) {
        self.rng = noise::stream(seed, Source::StarTrackerNoise);
        self.clock.restart(t_start_s);
        self.good_updates = 0;
        self.out = self.empty_output(0);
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

    /// `A_SB`, the true mounting (nominal mount and misalignment).
    pub fn a_sb(&self) -> &Matrix3<f64> {
        &self.a_sb
    }

    /// Refuses a restored star tracker that `fresh` (built from its parameters and restarted at
    /// the start time) could not have become by communication point `t`: other parameters or
    /// mounting, a clock that is not its own ([`SampleClock::check_restored`]), more than 4
    /// stars, a status out of 0…6 or one that does not go with the stars held, a count of good
    /// updates larger than the updates taken (or any, for the ideal head), a quaternion that is
    /// not a unit one (or not the identity when flagged invalid).
    pub fn check_restored(&self, fresh: &StarTracker, t: f64) -> Result<(), String> {
        if self.params != fresh.params || self.a_sb != fresh.a_sb || self.derived != fresh.derived {
            return Err("the star tracker's parameters or mounting differ from those of its parameters".into());
        }
        self.clock.check_restored(&fresh.clock, t, "star tracker")?;
        let o = &self.out;
        if o.n > 4 {
            return Err(format!("the star tracker holds {} stars, at most 4", o.n));
        }
        if !(STATUS_TRACKING..=STATUS_FEW_STARS).contains(&o.status) {
            return Err(format!("the star tracker's status is {}, allowed 0 to 6", o.status));
        }
        if o.status != STATUS_TRACKING && o.n != 0 {
            return Err(format!(
                "the star tracker holds {} stars with status {}: st_n is 0 unless tracking",
                o.n, o.status
            ));
        }
        let taken = self.clock.next_index();
        if self.params.ideal {
            if self.good_updates != 0 || (o.status != STATUS_TRACKING && o.status != STATUS_FEW_STARS) {
                return Err(format!(
                    "the ideal star tracker holds status {} and {} good updates (it has only 0 and 6, and no count)",
                    o.status, self.good_updates
                ));
            }
        } else {
            if self.good_updates > taken {
                return Err(format!(
                    "the star tracker counts {} good updates after {taken} updates",
                    self.good_updates
                ));
            }
            if o.status == STATUS_TRACKING && (o.n < 2 || self.good_updates <= self.derived.acquisition_updates) {
                return Err(format!(
                    "the star tracker tracks with {} stars after {} good updates (at least 2 stars after more than {})",
                    o.n, self.good_updates, self.derived.acquisition_updates
                ));
            }
        }
        let qn = o.q.iter().map(|x| x * x).sum::<f64>().sqrt();
        if o.q_valid && !(qn - 1.0).abs().le(&1e-9) || !o.q_valid && o.q != [0.0, 0.0, 0.0, 1.0] {
            return Err(format!(
                "the star tracker's quaternion [{}, {}, {}, {}] (valid: {}) is not a unit one, or not the identity when invalid",
                o.q[0], o.q[1], o.q[2], o.q[3], o.q_valid
            ));
        }
        Ok(())
    }

    /// Takes every update due at communication point `t` with the true attitude `a_bn` and the
    /// geometry `geom` (held over the step); each update at its own sample instant.
    #[inline]
    pub fn advance_to(&mut self, t: f64, a_bn: &Matrix3<f64>, geom: &StarGeometry, catalogue: &Catalogue) {
        while let Some(k) = self.clock.take_due(t) {
            let t_k = self.clock.time_of(k);
            self.measure(a_bn, geom, t_k, catalogue, Selection::Cached);
        }
    }

    /// One update at time `t_s` (seconds since the epoch), now, whatever the clock says (the
    /// benchmark's and tests' entry point; [`StarTracker::advance_to`] is the timed one).
    /// Consumes the same draws either way.
    pub fn measure(
        &mut self,
        a_bn: &Matrix3<f64>,
        geom: &StarGeometry,
        t_s: f64,
        catalogue: &Catalogue,
        selection: Selection,
    ) {
        if self.params.ideal {
            self.measure_ideal(a_bn, catalogue, selection);
        } else {
            self.measure_real(a_bn, geom, t_s, catalogue, selection);
        }
        self.solve_quaternion();
    }

    /// The 2·[`MAX_STARS`] standard normal draws of one update (none when σ = 0).
    #[inline]
    fn draws(&mut self) -> [f64; 2 * MAX_STARS] {
        let mut w = [0.0f64; 2 * MAX_STARS];
        if self.params.sigma_rad != 0.0 {
            for x in w.iter_mut() {
                *x = std_normal(&mut self.rng);
            }
        }
        w
    }

    /// Maps a tracker-axes vector to body axes through the nominal mount (`A_BM = A_MBᵀ`).
    #[inline]
    fn to_body(&self, s_s: &Vector3<f64>) -> Vector3<f64> {
        match &self.derived.a_mb {
            Some(a_mb) => a_mb.tr_mul(s_s),
            None => *s_s,
        }
    }

    /// Output slot `slot`: the measured direction `s_s` (tracker axes) in body axes, and the
    /// star's catalogue direction, number and magnitude.
    #[inline]
    fn put_star(&mut self, slot: usize, star: &Star, s_s: &Vector3<f64>) {
        self.out.s_b[slot] = self.to_body(s_s);
        self.out.v_n[slot] = star.v_n;
        self.out.id[slot] = star.id;
        self.out.vmag[slot] = star.vmag;
    }

    /// The seed's ideal tracker (`st_ideal` = true): the 4 brightest in the FOV, isotropic noise.
    fn measure_ideal(&mut self, a_bn: &Matrix3<f64>, catalogue: &Catalogue, selection: Selection) {
        let p = &self.params;
        // 1. truth in: the tracker's true attitude and boresight (+Z_S) in N
        let a_sn = self.a_sb * a_bn;
        let boresight_n = Vector3::new(a_sn[(2, 0)], a_sn[(2, 1)], a_sn[(2, 2)]);
        // 2. selection: the 4 brightest with V ≤ limit inside the FOV cone
        let mut picked = [0usize; MAX_STARS];
        let half_fov = 0.5 * p.fov_rad;
        let vmag_limit = p.vmag_limit;
        let n = self.brightest(catalogue, &boresight_n, half_fov, vmag_limit, selection, &mut picked);
        // 3. errors: a fixed number of draws per update (2 per slot)
        let w = self.draws();
        // 4. outputs, body axes through the nominal mount; unused slots zero
        let sigma = self.params.sigma_rad;
        let seq = self.out.seq.wrapping_add(1);
        self.out = StarOutput {
            n,
            seq,
            status: if n >= 1 { STATUS_TRACKING } else { STATUS_FEW_STARS },
            ..StarOutput::default()
        };
        for (slot, &k) in picked[..n].iter().enumerate() {
            let star = &catalogue.stars()[k];
            let s_s = a_sn * star.v_n;
            let s_s = perturb_direction(&s_s, sigma, w[2 * slot], w[2 * slot + 1]);
            self.put_star(slot, star, &s_s);
        }
    }

    /// The 4 brightest stars of the cone by the chosen path.
    #[inline]
    fn brightest(
        &mut self,
        catalogue: &Catalogue,
        centre_n: &Vector3<f64>,
        half_angle: f64,
        vmag_limit: f64,
        selection: Selection,
        picked: &mut [usize; MAX_STARS],
    ) -> usize {
        match selection {
            Selection::Cached => {
                catalogue.brightest_in_cone_cached(&mut self.cone_cache, centre_n, half_angle, vmag_limit, picked)
            }
            Selection::Indexed => catalogue.brightest_in_cone(centre_n, half_angle, vmag_limit, picked),
            Selection::BruteForce => catalogue.brightest_in_cone_brute_force(centre_n, half_angle, vmag_limit, picked),
        }
    }

    /// The exclusion and rate conditions, in their priority: Sun (1), Earth (2), Moon (3),
    /// rate (4); 0 when none holds. The Sun and the Moon blind only when in sight (a line of sight
    /// through the Earth, without the atmosphere, hides them).
    #[inline]
    pub fn conditions(&self, boresight_n: &Vector3<f64>, geom: &StarGeometry) -> i32 {
        self.conditions_with(boresight_n, geom, &(self.a_sb * geom.omega_bn_b_rad_s))
    }

    /// [`StarTracker::conditions`] with the rate in tracker axes `w_s = A_SB ω` given.
    #[inline]
    fn conditions_with(&self, boresight_n: &Vector3<f64>, geom: &StarGeometry, w_s: &Vector3<f64>) -> i32 {
        let d = &self.derived;
        let r = &geom.r_n_m;
        let b = boresight_n;
        let in_cone = |u: &Vector3<f64>, cos_half: f64| b.x * u.x + b.y * u.y + b.z * u.z > cos_half;
        if in_cone(&geom.sun_n, d.cos_sun) && !ray_blocked_by_sphere(r, &geom.sun_n, R_EARTH_M) {
            return STATUS_SUN;
        }
        if limb_within(b, r, d.r_occult_m, self.params.earth_exclusion_rad, d.cos_earth, d.sin_earth) {
            return STATUS_EARTH;
        }
        if in_cone(&geom.moon_n, d.cos_moon) && !ray_blocked_by_sphere(r, &geom.moon_n, R_EARTH_M) {
            return STATUS_MOON;
        }
        // the rate across the boresight +Z_S: the X, Y components of ω in tracker axes
        if w_s.x * w_s.x + w_s.y * w_s.y > self.derived.rate_max_sq {
            return STATUS_RATE;
        }
        STATUS_TRACKING
    }

    /// The 4 brightest stars of the FOV whose line of sight from `r_n` misses the Earth and its
    /// atmosphere: the 4 brightest of the cone, and only if one of them is hidden, a scan of the
    /// cone with the occultation test.
    fn visible_brightest(
        &mut self,
        catalogue: &Catalogue,
        boresight_n: &Vector3<f64>,
        r_n: &Vector3<f64>,
        selection: Selection,
        picked: &mut [usize; MAX_STARS],
    ) -> usize {
        let p = &self.params;
        let (half_fov, vmag_limit, r_occ) = (0.5 * p.fov_rad, p.vmag_limit, self.derived.r_occult_m);
        let n = self.brightest(catalogue, boresight_n, half_fov, vmag_limit, selection, picked);
        let stars = catalogue.stars();
        if picked[..n].iter().all(|&k| !ray_blocked_by_sphere(r_n, &stars[k].v_n, r_occ)) {
            return n;
        }
        let visible = |s: &Star| !ray_blocked_by_sphere(r_n, &s.v_n, r_occ);
        match selection {
            Selection::BruteForce => {
                catalogue.brightest_in_cone_where_brute_force(boresight_n, half_fov, vmag_limit, picked, visible)
            }
            _ => catalogue.brightest_in_cone_where(boresight_n, half_fov, vmag_limit, picked, visible),
        }
    }

    /// The real head (`st_ideal` = false): the pipeline of the module documentation.
    fn measure_real(
        &mut self,
        a_bn: &Matrix3<f64>,
        geom: &StarGeometry,
        t_s: f64,
        catalogue: &Catalogue,
        selection: Selection,
    ) {
        // 1. truth in
        let a_sn = self.a_sb * a_bn;
        let boresight_n = Vector3::new(a_sn[(2, 0)], a_sn[(2, 1)], a_sn[(2, 2)]);
        // 2. draws: every update, whatever the status
        let w = self.draws();
        // 3. exclusions and rate
        let omega_s = self.a_sb * geom.omega_bn_b_rad_s;
        let mut status = self.conditions_with(&boresight_n, geom, &omega_s);
        // 4. selection: visible stars; fewer than 2 is an outage
        let mut picked = [0usize; MAX_STARS];
        let mut n = 0;
        if status == STATUS_TRACKING {
            n = self.visible_brightest(catalogue, &boresight_n, &geom.r_n_m, selection, &mut picked);
            if n < 2 {
                status = STATUS_FEW_STARS;
            }
        }
        // 5. acquisition, counted in updates
        if status == STATUS_TRACKING {
            self.good_updates = self.good_updates.saturating_add(1);
            if self.good_updates <= self.derived.acquisition_updates {
                status = STATUS_ACQUIRING;
            }
        } else {
            self.good_updates = 0;
        }
        let seq = self.out.seq.wrapping_add(1);
        self.out = StarOutput { seq, status, ..StarOutput::default() };
        if status != STATUS_TRACKING {
            return;
        }
        // 6. errors: aberration, then the smeared noise
        let p = &self.params;
        let beta = if p.aberration {
            (geom.v_n_m_s + self.earth_velocity.at(&self.derived.epoch, t_s)) / SPEED_OF_LIGHT_M_S
        } else {
            Vector3::zeros()
        };
        let inv_gamma = (1.0 - beta.norm_squared()).sqrt();
        let k_ab = 1.0 / (1.0 + inv_gamma);
        let (sigma, t_exp, psf) = (p.sigma_rad, p.exposure_s, p.psf_width_rad);
        let aberration = p.aberration;
        // 7. outputs
        self.out.n = n;
        for (slot, &k) in picked[..n].iter().enumerate() {
            let star = &catalogue.stars()[k];
            let u_n = if aberration { aberrate_with(&star.v_n, &beta, inv_gamma, k_ab) } else { star.v_n };
            let s_s = a_sn * u_n;
            let smear = omega_s.cross(&s_s);
            let s_s = perturb_smeared(&s_s, &smear, sigma, t_exp, psf, w[2 * slot], w[2 * slot + 1]);
            self.put_star(slot, star, &s_s);
        }
    }

    /// `st_q`: Davenport's q-method (`adcs_core::qmethod`, equal weights) on the output pairs
    /// (st_s, st_v); valid with ≥ 2 non-parallel stars, otherwise the identity.
    fn solve_quaternion(&mut self) {
        let o = &mut self.out;
        let sol = if o.n >= 2 {
            qmethod::solve_quaternion(&o.s_b[..o.n], &o.v_n[..o.n], &[1.0; MAX_STARS][..o.n])
        } else {
            None
        };
        match sol {
            Some(q) => {
                o.q = [q.0[0], q.0[1], q.0[2], q.0[3]];
                o.q_valid = true;
            }
            None => {
                o.q = [0.0, 0.0, 0.0, 1.0];
                o.q_valid = false;
            }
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
        let p = StarTrackerParams::ideal();
        let sigma = p.sigma_rad;
        let mut st = StarTracker::new(p.clone(), 99).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut comps, mut angles) = (Vec::new(), Vec::new());
        let mut in_fov = Vec::new();
        for _ in 0..3000 {
            let a_bn = random_attitude(&mut rng);
            st.measure(&a_bn, &StarGeometry::default(), 0.0, &cat, Selection::Indexed);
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
        let p = StarTrackerParams { sigma_rad: 0.0, ..StarTrackerParams::ideal() };
        let mut st = StarTracker::new(p, 1).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..200 {
            let a_bn = random_attitude(&mut rng);
            st.measure(&a_bn, &StarGeometry::default(), 0.0, &cat, Selection::Indexed);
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
        let p = StarTrackerParams { sigma_rad: 0.0, misalignment_rad: phi, ..StarTrackerParams::ideal() };
        let a_sb = dcm_from_rotation_vector(&phi);
        let mut st = StarTracker::new(p.clone(), 1).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200 {
            let a_bn = random_attitude(&mut rng);
            st.measure(&a_bn, &StarGeometry::default(), 0.0, &cat, Selection::Indexed);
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
        let p = StarTrackerParams { vmag_limit: -2.0, ..StarTrackerParams::ideal() };
        let mut st = StarTracker::new(p, 1).unwrap();
        st.measure(&Matrix3::identity(), &StarGeometry::default(), 0.0, &cat, Selection::Indexed);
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
            (StarTrackerParams { period_s: -0.2, ..StarTrackerParams::ideal() }, "st_period"),
            (StarTrackerParams { fov_rad: 0.0, ..StarTrackerParams::ideal() }, "st_fov"),
            (StarTrackerParams { sigma_rad: f64::NAN, ..StarTrackerParams::ideal() }, "st_sigma"),
            (StarTrackerParams { vmag_limit: f64::INFINITY, ..StarTrackerParams::ideal() }, "st_vmag_limit"),
            (
                StarTrackerParams { misalignment_rad: Vector3::new(0.0, 0.0, 4.0), ..StarTrackerParams::ideal() },
                "st_misalignment[3]",
            ),
        ] {
            assert_eq!(p.validate().unwrap_err().variable, var);
        }
        assert!(StarTrackerParams::ideal().validate().is_ok());
    }

    /// The new parameters refuse what the model cannot honour, naming the variable, the value
    /// and what is allowed; `epoch_jd` through adcs_core's `Epoch` (the plant's rule).
    #[test]
    fn bad_real_head_parameters_are_refused() {
        let d = StarTrackerParams::default;
        for (p, var) in [
            (StarTrackerParams { boresight_b: Vector3::new(0.0, 0.0, 1.1), ..d() }, "st_boresight_B[3]"),
            (StarTrackerParams { boresight_b: Vector3::new(0.5, 0.0, 0.5), ..d() }, "st_boresight_B"),
            (StarTrackerParams { boresight_b: Vector3::new(f64::NAN, 0.0, 1.0), ..d() }, "st_boresight_B[1]"),
            (StarTrackerParams { sun_exclusion_rad: -0.1, ..d() }, "st_sun_exclusion"),
            (StarTrackerParams { earth_exclusion_rad: 4.0, ..d() }, "st_earth_exclusion"),
            (StarTrackerParams { moon_exclusion_rad: f64::NAN, ..d() }, "st_moon_exclusion"),
            (StarTrackerParams { earth_atmosphere_m: -1.0, ..d() }, "st_earth_atmosphere"),
            (StarTrackerParams { rate_max_rad_s: 0.0, ..d() }, "st_rate_max"),
            (StarTrackerParams { exposure_s: -0.1, ..d() }, "st_exposure"),
            (StarTrackerParams { psf_width_rad: 0.0, ..d() }, "st_psf_width"),
            (StarTrackerParams { acquisition_time_s: f64::INFINITY, ..d() }, "st_acquisition_time"),
            (StarTrackerParams { epoch_jd_utc: 2_400_000.5, ..d() }, "epoch_jd"),
            (StarTrackerParams { epoch_jd_utc: 2_488_069.5, ..d() }, "epoch_jd"),
        ] {
            let e = p.validate().unwrap_err();
            assert_eq!(e.variable, var);
            assert!(e.to_string().contains("allowed") || e.to_string().contains("must be"), "{e}");
        }
        let e = StarTrackerParams { boresight_b: Vector3::new(0.5, 0.0, 0.5), ..d() }.validate().unwrap_err();
        assert!(e.to_string().contains("norm 0.7071") && e.to_string().contains("1 ± 1e-6"), "{e}");
        // a boresight within the tolerance is accepted (and normalised)
        assert!(StarTrackerParams { boresight_b: Vector3::new(0.0, 0.0, 1.0 + 5e-7), ..d() }.validate().is_ok());
    }

    /// Truth: arithmetic. 2 s / 0.2 s = 10 updates (the quotient 9.999999999999998 counts as 10),
    /// 0.5 s / 0.2 s = 3 (rounded up), 0 s = 0.
    #[test]
    fn acquisition_updates_round_up() {
        let n = |t: f64, p: f64| {
            StarTrackerParams { acquisition_time_s: t, period_s: p, ..Default::default() }.acquisition_updates()
        };
        assert_eq!((n(2.0, 0.2), n(0.5, 0.2), n(0.0, 0.2), n(0.6, 0.2), n(1.0, 0.1)), (10, 3, 0, 3, 10));
    }

    /// A geometry where the default head tracks at A_BN = I (boresight +Z_N): the spacecraft over
    /// the north pole (the Earth behind), the Sun and the Moon away from the pole.
    fn clear_sky() -> StarGeometry {
        StarGeometry {
            r_n_m: Vector3::new(0.0, 0.0, 7000e3),
            sun_n: Vector3::x(),
            moon_n: Vector3::y(),
            ..StarGeometry::default()
        }
    }

    /// Truth: the rule, counted in updates. At the start N = 10 updates of status 5, the
    /// 11th tracks (t = 2.0 s at 5 Hz); a rate above st_rate_max gives status 4 and st_n = 0, and
    /// after it the head again needs 10 updates; every status ≠ 0 holds no star and no quaternion.
    #[test]
    fn acquisition_after_start_and_after_a_rate_outage() {
        let cat = catalogue();
        let mut st = StarTracker::new(StarTrackerParams::default(), 3).unwrap();
        let g = clear_sky();
        let fast = StarGeometry { omega_bn_b_rad_s: Vector3::new(0.0, 2.01f64.to_radians(), 0.0), ..g };
        let mut statuses = Vec::new();
        for k in 0..40 {
            let geom = if (20..23).contains(&k) { &fast } else { &g };
            st.measure(&Matrix3::identity(), geom, k as f64 * 0.2, &cat, Selection::Cached);
            let o = st.output();
            statuses.push(o.status);
            if o.status != STATUS_TRACKING {
                assert_eq!((o.n, o.q_valid, o.q), (0, false, [0.0, 0.0, 0.0, 1.0]));
            } else {
                assert_eq!(o.n, 4);
                assert!(o.q_valid);
            }
        }
        let mut expected = vec![5; 10];
        expected.extend([0; 10]);
        expected.extend([4; 3]);
        expected.extend([5; 10]);
        expected.extend([0; 7]);
        assert_eq!(statuses, expected);
        // the roll rate about the boresight is no rate across it
        let roll = StarGeometry { omega_bn_b_rad_s: Vector3::new(0.0, 0.0, 0.5), ..g };
        st.measure(&Matrix3::identity(), &roll, 8.0, &cat, Selection::Cached);
        assert_eq!(st.output().status, STATUS_TRACKING);
    }

    /// Truth: the priority of the ICD (Sun, Earth, Moon, rate) with several conditions at once,
    /// and the rule that a Sun or a Moon behind the Earth does not blind.
    #[test]
    fn status_priority() {
        let st = StarTracker::new(StarTrackerParams::default(), 3).unwrap();
        let b = Vector3::z();
        let g = clear_sky();
        let fast = Vector3::new(0.1, 0.0, 0.0);
        let near_pole = Vector3::new(0.1, 0.0, 1.0).normalize(); // 5.7° from the boresight
        assert_eq!(st.conditions(&b, &g), STATUS_TRACKING);
        let all = StarGeometry { sun_n: near_pole, moon_n: near_pole, omega_bn_b_rad_s: fast, ..g };
        assert_eq!(st.conditions(&b, &all), STATUS_SUN);
        // the spacecraft over the north pole: the Earth at the nadir, the boresight at the zenith
        // (90° + 68° from the limb): the Earth does not exclude, the Sun still does
        let over = StarGeometry { r_n_m: Vector3::new(0.0, 0.0, 7000e3), ..all };
        assert_eq!(st.conditions(&b, &over), STATUS_SUN);
        // boresight on the horizon: the Earth's limb within 25°
        let horizon = StarGeometry { r_n_m: Vector3::new(7000e3, 0.0, 0.0), ..all };
        assert_eq!(st.conditions(&b, &horizon), STATUS_SUN);
        let horizon_no_sun = StarGeometry { sun_n: Vector3::x(), ..horizon };
        assert_eq!(st.conditions(&b, &horizon_no_sun), STATUS_EARTH);
        let moon_rate = StarGeometry { sun_n: Vector3::x(), ..g };
        let moon_rate = StarGeometry { moon_n: near_pole, ..moon_rate };
        let moon_rate = StarGeometry { omega_bn_b_rad_s: fast, ..moon_rate };
        assert_eq!(st.conditions(&b, &moon_rate), STATUS_MOON);
        let rate = StarGeometry { moon_n: Vector3::y(), ..moon_rate };
        assert_eq!(st.conditions(&b, &rate), STATUS_RATE);
        // a Sun behind the Earth, 10° from the boresight, does not blind: the spacecraft at
        // 7000 km on −X (the Earth's disc 65.7° in radius around +X, 67.7° with the atmosphere),
        // the Sun 60° from +X, the boresight 70° from it (off the disc; the Earth's exclusion off)
        let no_earth =
            StarTracker::new(StarTrackerParams { earth_exclusion_rad: 0.0, ..Default::default() }, 3).unwrap();
        let sun = Vector3::new(60f64.to_radians().cos(), 60f64.to_radians().sin(), 0.0);
        let behind = StarGeometry { r_n_m: Vector3::new(-7000e3, 0.0, 0.0), sun_n: sun, ..g };
        let bore = Vector3::new(70f64.to_radians().cos(), 70f64.to_radians().sin(), 0.0);
        assert!(ray_blocked_by_sphere(&behind.r_n_m, &sun, R_EARTH_M));
        assert_eq!(no_earth.conditions(&bore, &behind), STATUS_TRACKING);
        let in_sight = StarGeometry { r_n_m: Vector3::new(7000e3, 0.0, 0.0), ..behind };
        assert_eq!(no_earth.conditions(&bore, &in_sight), STATUS_SUN);
    }

    /// The real head with every effect switched off (no exclusion, no atmosphere, spacecraft
    /// 1e12 m away so that the Earth hides no star, at rest, no aberration, no acquisition time)
    /// gives the ideal head's outputs bit for bit whenever it tracks (truth: the ideal head).
    #[test]
    fn real_head_with_its_effects_off_is_the_ideal_one() {
        let cat = catalogue();
        let off = StarTrackerParams {
            sun_exclusion_rad: 0.0,
            earth_exclusion_rad: 0.0,
            moon_exclusion_rad: 0.0,
            earth_atmosphere_m: 0.0,
            aberration: false,
            acquisition_time_s: 0.0,
            ..Default::default()
        };
        let mut real = StarTracker::new(off, 4).unwrap();
        let mut ideal = StarTracker::new(StarTrackerParams::ideal(), 4).unwrap();
        let g = StarGeometry { r_n_m: Vector3::new(1e12, 0.0, 0.0), ..StarGeometry::default() };
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut tracked = 0;
        for k in 0..2000 {
            let a = random_attitude(&mut rng);
            real.measure(&a, &g, k as f64, &cat, Selection::Cached);
            ideal.measure(&a, &g, k as f64, &cat, Selection::Cached);
            if ideal.output().n >= 2 {
                assert_eq!(real.output(), ideal.output());
                tracked += 1;
            } else {
                assert_eq!(real.output().status, STATUS_FEW_STARS);
            }
        }
        assert!(tracked > 1900);
    }

    /// Truth: the nominal mount takes the boresight onto +Z_M (1e-15) by the smallest rotation
    /// (the angle between them), for general, axis and opposite directions; a tracker mounted on
    /// +X_B sees at A_BN = I the stars around +X_N, which the brute force finds around A_SBᵀ ẑ.
    #[test]
    fn nominal_mount_and_boresight() {
        for b in [
            Vector3::x(),
            -Vector3::z(),
            Vector3::new(0.3, -0.4, 0.5).normalize(),
            Vector3::new(1e-9, 0.0, -1.0).normalize(),
        ] {
            let a_mb = nominal_mount(&b).unwrap();
            assert!((a_mb * b - Vector3::z()).amax() < 1e-15, "{b}");
            assert!((a_mb * a_mb.transpose() - Matrix3::identity()).amax() < 1e-15);
            assert!((a_mb.determinant() - 1.0).abs() < 1e-15);
            if b.z > -0.99 {
                let angle = adcs_core::attitude::principal_angle_of(&a_mb);
                assert!((angle - b.z.acos()).abs() < 1e-12);
            }
        }
        assert!(nominal_mount(&Vector3::z()).is_none());
        let cat = catalogue();
        let p = StarTrackerParams { boresight_b: Vector3::x(), sigma_rad: 0.0, ..StarTrackerParams::ideal() };
        let mut st = StarTracker::new(p.clone(), 1).unwrap();
        st.measure(&Matrix3::identity(), &StarGeometry::default(), 0.0, &cat, Selection::Indexed);
        let mut b4 = [0usize; 4];
        let nb = cat.brightest_in_cone_brute_force(&Vector3::x(), 0.5 * p.fov_rad, p.vmag_limit, &mut b4);
        let o = st.output();
        assert_eq!(o.n, nb);
        for k in 0..o.n {
            assert_eq!(o.id[k], cat.stars()[b4[k]].id);
            assert!((o.s_b[k] - o.v_n[k]).amax() < 1e-15); // A_BN = I: body = inertial
        }
    }

    /// Truth: the model's equations, σ_along = σ₀ g^{3/4}, σ_across = σ₀ g^{1/4},
    /// g = 1 + L²/(12 w²); at rest both σ₀.
    #[test]
    fn smear_model_values() {
        let (a, c) = smeared_sigmas(1.0, 0.0, 1.0);
        assert_eq!((a, c), (1.0, 1.0));
        let (a, c) = smeared_sigmas(2.0, 6.0, 1.0); // g = 4
        assert!((a - 2.0 * 4f64.powf(0.75)).abs() < 1e-14 && (c - 2.0 * 4f64.powf(0.25)).abs() < 1e-14);
    }

    /// Truth: issue 15's rule: a restored tracker its parameters could not have reached is
    /// refused (a forged status, count of good updates, stars with a status, quaternion).
    #[test]
    fn forged_real_head_states_are_refused() {
        let cat = catalogue();
        let mut st = StarTracker::new(StarTrackerParams::default(), 3).unwrap();
        let g = clear_sky();
        st.restart(3, 0.0);
        for _ in 0..15 {
            st.advance_to(st.clock().time_of(st.clock().next_index()), &Matrix3::identity(), &g, &cat);
        }
        let t = st.clock().time_of(st.clock().next_index() - 1);
        let mut fresh = StarTracker::new(StarTrackerParams::default(), 3).unwrap();
        fresh.restart(3, 0.0);
        assert_eq!(st.output().status, STATUS_TRACKING);
        assert_eq!(st.check_restored(&fresh, t), Ok(()));
        let mut f = st.clone();
        f.out.status = 7;
        assert!(f.check_restored(&fresh, t).unwrap_err().contains("status is 7"));
        let mut f = st.clone();
        f.out.status = STATUS_EARTH;
        assert!(f.check_restored(&fresh, t).unwrap_err().contains("st_n is 0 unless tracking"));
        let mut f = st.clone();
        f.good_updates = 100;
        assert!(f.check_restored(&fresh, t).unwrap_err().contains("good updates after"));
        let mut f = st.clone();
        f.good_updates = 5;
        assert!(f.check_restored(&fresh, t).unwrap_err().contains("tracks with"));
        let mut f = st.clone();
        f.out.q = [0.1, 0.0, 0.0, 1.0];
        assert!(f.check_restored(&fresh, t).unwrap_err().contains("quaternion"));
        let other = StarTracker::new(StarTrackerParams { rate_max_rad_s: 0.1, ..Default::default() }, 3).unwrap();
        assert!(st.check_restored(&other, t).unwrap_err().contains("parameters"));
    }
}
