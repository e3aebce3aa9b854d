//! What a real star tracker's view depends on besides its attitude: the spacecraft's position,
//! velocity and rate, the Sun and the Moon (the inputs `r_N`, `v_N`, `omega_BN_B`, `sun_N`,
//! `moon_N`), and the geometric tests the tracker makes with them: a line of sight through the
//! Earth (occultation), the angle from the boresight to the Earth's limb, the stellar aberration,
//! and the Earth's orbital velocity from the Sun ephemeris.
//!
//! Every test is written once here, in the arithmetic order the brute-force tests repeat
//! (`tests/test_star_tracker_real.py`), so that a test of the same geometry takes the same decision.

use adcs_core::constants::R_EARTH_M;
use adcs_core::ephemeris::sun_r_n_m;
use adcs_core::time::Epoch;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Speed of light in vacuum [m/s] (exact, SI).
pub const SPEED_OF_LIGHT_M_S: f64 = 299_792_458.0;
/// Tolerance on `| |u| − 1 |` of the unit-vector inputs `sun_N`, `moon_N`.
pub const UNIT_INPUT_TOL: f64 = 1e-6;
/// Largest `|v_N|` accepted [m/s]: 10× the escape speed at the surface; far above any Earth
/// orbit, and β = v/c stays ≪ 1.
pub const MAX_SPEED_M_S: f64 = 1.12e5;

/// Default `r_N` [m]: the default orbit's initial position (a = 6878 km, e = 0.02, i = 40°,
/// Ω = ω = ν₀ = 0: perigee on +X_N), as the plant gives it at t = 0.
pub const DEFAULT_R_N_M: [f64; 3] = [6_740_440.0, 0.0, 0.0];
/// Default `v_N` [m/s]: the default orbit's initial velocity, as the plant gives it at t = 0.
pub const DEFAULT_V_N_M_S: [f64; 3] = [0.0, 5949.477366838472, 4992.204264211737];
/// Default `sun_N`: the plant's at t = 0 of the default mission (epoch 2025-12-25 00:00 UTC).
pub const DEFAULT_SUN_N: [f64; 3] = [0.0536591863892843, -0.9161836205607944, -0.39715017956958615];
/// Default `moon_N`: the plant's at t = 0 of the default mission.
pub const DEFAULT_MOON_N: [f64; 3] = [0.8524657409777702, -0.47197868326981424, -0.22480721295837805];

/// The geometry inputs of one tracker update (inertial N = GCRF axes; the rate in body axes).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StarGeometry {
    /// `r_N` [m]: position of the spacecraft, geocentric.
    pub r_n_m: Vector3<f64>,
    /// `v_N` [m/s]: velocity of the spacecraft relative to the Earth's centre.
    pub v_n_m_s: Vector3<f64>,
    /// `omega_BN_B` [rad/s]: body rate relative to N, body axes.
    pub omega_bn_b_rad_s: Vector3<f64>,
    /// `sun_N`: unit vector from the spacecraft to the Sun.
    pub sun_n: Vector3<f64>,
    /// `moon_N`: unit vector from the spacecraft to the Moon.
    pub moon_n: Vector3<f64>,
}

impl Default for StarGeometry {
    /// The unconnected inputs: the default mission's state at t = 0, at rest (ω = 0).
    fn default() -> Self {
        StarGeometry {
            r_n_m: Vector3::from(DEFAULT_R_N_M),
            v_n_m_s: Vector3::from(DEFAULT_V_N_M_S),
            omega_bn_b_rad_s: Vector3::zeros(),
            sun_n: Vector3::from(DEFAULT_SUN_N),
            moon_n: Vector3::from(DEFAULT_MOON_N),
        }
    }
}

/// Refuses geometry inputs the tracker cannot use: any value not finite; `|r_N|` not above the
/// Earth's surface (R = 6378.137 km); `|v_N|` ≥ [`MAX_SPEED_M_S`]; `sun_N` or `moon_N` not a unit
/// vector within [`UNIT_INPUT_TOL`]. The message names the input, the value and what is allowed.
pub fn check_geometry(g: &StarGeometry) -> Result<(), String> {
    let named: [(&str, &Vector3<f64>); 5] = [
        ("r_N", &g.r_n_m),
        ("v_N", &g.v_n_m_s),
        ("omega_BN_B", &g.omega_bn_b_rad_s),
        ("sun_N", &g.sun_n),
        ("moon_N", &g.moon_n),
    ];
    for (name, v) in named {
        for i in 0..3 {
            if !v[i].is_finite() {
                return Err(format!("input {name}[{}] = {} is not finite", i + 1, v[i]));
            }
        }
    }
    let r = g.r_n_m.norm();
    if r <= R_EARTH_M {
        return Err(format!(
            "input r_N = [{}, {}, {}] m refused: |r_N| = {r} m is not above the Earth's surface (allowed: |r_N| > {R_EARTH_M} m)",
            g.r_n_m.x, g.r_n_m.y, g.r_n_m.z
        ));
    }
    let v = g.v_n_m_s.norm();
    if v >= MAX_SPEED_M_S {
        return Err(format!("input v_N refused: |v_N| = {v} m/s (allowed: < {MAX_SPEED_M_S} m/s)"));
    }
    for (name, u) in [("sun_N", &g.sun_n), ("moon_N", &g.moon_n)] {
        let n = u.norm();
        if (n - 1.0).abs() > UNIT_INPUT_TOL {
            return Err(format!(
                "input {name} = [{}, {}, {}] refused: |{name}| = {n}, a unit vector is required (allowed: 1 ± {UNIT_INPUT_TOL:e})",
                u.x, u.y, u.z
            ));
        }
    }
    Ok(())
}

/// Whether the ray from `r` (geocentric) along the unit vector `u` passes within `radius` of the
/// Earth's centre: `|r|² ≤ R²`, or `r·u < 0` and `|r|² − (r·u)² < R²` (the closest approach lies
/// ahead and inside). A ray that grazes the sphere exactly is not blocked.
#[inline]
pub fn ray_blocked_by_sphere(r: &Vector3<f64>, u: &Vector3<f64>, radius: f64) -> bool {
    let r2 = r.x * r.x + r.y * r.y + r.z * r.z;
    let rr = radius * radius;
    if r2 <= rr {
        return true;
    }
    let ru = r.x * u.x + r.y * u.y + r.z * u.z;
    ru < 0.0 && r2 - ru * ru < rr
}

/// Angle from the unit vector `b` to the limb of the sphere of `radius` seen from `r`:
/// `∠(b, −r̂) − asin(R/|r|)`, with the angle from `atan2(|b × n̂|, b·n̂)`. Negative when `b` points
/// at the disc; `−π` from inside the sphere (the sphere fills the sky).
#[inline]
pub fn angle_to_limb(b: &Vector3<f64>, r: &Vector3<f64>, radius: f64) -> f64 {
    let rn = r.norm();
    if rn <= radius {
        return -std::f64::consts::PI;
    }
    let nadir = -r / rn;
    b.cross(&nadir).norm().atan2(b.dot(&nadir)) - (radius / rn).asin()
}

/// Whether the limb of the sphere of `radius` seen from `r` is closer than `margin` to the unit
/// vector `b` (or `b` points at the disc): `angle_to_limb(b, r, radius) < margin`, decided
/// without a transcendental function: with `sin ρ = R/|r|`, the condition is
/// `∠(b, n̂) < ρ + margin`, i.e. `b·n̂ > cos(ρ + margin)` when `ρ + margin < π` (always otherwise),
/// `cos(ρ + m) = cos ρ cos m − sin ρ sin m`. `cos_margin`, `sin_margin` are those of `margin`
/// (in [0, π]). From inside the sphere: always.
#[inline]
pub fn limb_within(
    b: &Vector3<f64>,
    r: &Vector3<f64>,
    radius: f64,
    margin: f64,
    cos_margin: f64,
    sin_margin: f64,
) -> bool {
    let r2 = r.x * r.x + r.y * r.y + r.z * r.z;
    if r2 <= radius * radius {
        return true;
    }
    let rn = r2.sqrt();
    let sin_rho = radius / rn;
    let cos_rho = (1.0 - sin_rho * sin_rho).sqrt();
    // ρ + margin ≥ π ⇔ margin ≥ π − ρ ⇔ cos margin ≤ −cos ρ (both angles in [0, π])
    if margin > 0.0 && cos_margin <= -cos_rho {
        return true;
    }
    let cos_limit = cos_rho * cos_margin - sin_rho * sin_margin;
    -(b.x * r.x + b.y * r.y + b.z * r.z) / rn > cos_limit
}

/// The apparent direction of a star of (unit) catalogue direction `u` for an observer of velocity
/// `β = v/c` relative to the frame of the catalogue (special relativity, the aberration of SOFA's
/// `iauAb` without its light-deflection term):
/// `u' ∝ u/γ + (1 + (u·β)/(1 + 1/γ)) β`, normalised, with `1/γ = √(1 − β²)`.
#[inline]
pub fn aberrate(u: &Vector3<f64>, beta: &Vector3<f64>) -> Vector3<f64> {
    let inv_gamma = (1.0 - beta.norm_squared()).sqrt();
    aberrate_with(u, beta, inv_gamma, 1.0 / (1.0 + inv_gamma))
}

/// [`aberrate`] with `1/γ` and `1/(1 + 1/γ)` of the velocity given (once per update for all
/// stars). The expression is a unit vector divided by `1 + u·β` (exact in special relativity),
/// so the division replaces a normalisation.
#[inline]
pub fn aberrate_with(u: &Vector3<f64>, beta: &Vector3<f64>, inv_gamma: f64, k: f64) -> Vector3<f64> {
    let ub = u.dot(beta);
    (u * inv_gamma + beta * (1.0 + ub * k)) * (1.0 / (1.0 + ub))
}

/// Half the span of the central difference of the Sun's position that gives the Earth's
/// velocity [s]: the truncation error ∝ (n h)² ≈ 5e-7 relative (n = 2π/year), and the rounding
/// of 1.5e11 m positions ≈ 1e-9 m/s.
pub const EARTH_VELOCITY_HALF_SPAN_S: f64 = 3600.0;
/// The Earth's velocity is evaluated on this grid of times and held in between [s]: in 30 s it
/// turns by 6e-6 rad, 0.18 m/s of its 30 km/s, 1e-4″ of aberration.
pub const EARTH_VELOCITY_GRID_S: f64 = 60.0;

/// The Earth's heliocentric velocity in N [m/s] at `t_s` seconds after `epoch`: minus the time
/// derivative of the geocentric Sun of the ephemeris (Meeus' series, which includes the Earth's
/// motion about the Earth–Moon barycentre), by a central difference over ±[`EARTH_VELOCITY_HALF_SPAN_S`].
pub fn earth_velocity_n_m_s(epoch: &Epoch, t_s: f64) -> Vector3<f64> {
    let h = EARTH_VELOCITY_HALF_SPAN_S;
    let ahead = sun_r_n_m(epoch.jd_tt(t_s + h));
    let behind = sun_r_n_m(epoch.jd_tt(t_s - h));
    -(ahead - behind) / (2.0 * h)
}

/// The Earth's velocity on the grid of [`EARTH_VELOCITY_GRID_S`]: a pure function of the time
/// (`earth_velocity_n_m_s` at the nearest grid instant), remembered for the grid instant last
/// asked for. A cache only: dropping it (a restored state) gives the same values.
#[derive(Clone, Debug, Default)]
pub struct EarthVelocityCache {
    key: Option<i64>,
    value: Vector3<f64>,
}

impl EarthVelocityCache {
    pub fn at(&mut self, epoch: &Epoch, t_s: f64) -> Vector3<f64> {
        let k = (t_s / EARTH_VELOCITY_GRID_S).round() as i64;
        if self.key != Some(k) {
            self.value = earth_velocity_n_m_s(epoch, k as f64 * EARTH_VELOCITY_GRID_S);
            self.key = Some(k);
        }
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the construction of the ray test (closest approach ahead of the spacecraft).
    #[test]
    fn ray_test_by_construction() {
        let r = Vector3::new(7000e3, 0.0, 0.0);
        assert!(ray_blocked_by_sphere(&r, &-Vector3::x(), R_EARTH_M));
        assert!(!ray_blocked_by_sphere(&r, &Vector3::x(), R_EARTH_M));
        assert!(!ray_blocked_by_sphere(&r, &Vector3::y(), R_EARTH_M));
        // the tangent ray is asin(R/|r|) from the nadir: just inside / just outside
        let rho = (R_EARTH_M / 7000e3).asin();
        let just_in = Vector3::new(-(rho - 1e-9).cos(), (rho - 1e-9).sin(), 0.0);
        let just_out = Vector3::new(-(rho + 1e-9).cos(), (rho + 1e-9).sin(), 0.0);
        assert!(ray_blocked_by_sphere(&r, &just_in, R_EARTH_M));
        assert!(!ray_blocked_by_sphere(&r, &just_out, R_EARTH_M));
        assert!(ray_blocked_by_sphere(&Vector3::new(6400e3, 0.0, 0.0), &Vector3::x(), 6478e3));
    }

    /// Truth: geometry. At 7000 km the Earth's disc has radius asin(R/r); a boresight at zenith
    /// is π − that from the limb, at nadir −that.
    #[test]
    fn limb_angle_by_construction() {
        let r = Vector3::new(0.0, 0.0, 7000e3);
        let rho = (R_EARTH_M / 7000e3).asin();
        assert!((angle_to_limb(&Vector3::z(), &r, R_EARTH_M) - (std::f64::consts::PI - rho)).abs() < 1e-15);
        assert!((angle_to_limb(&-Vector3::z(), &r, R_EARTH_M) + rho).abs() < 1e-15);
        assert!((angle_to_limb(&Vector3::x(), &r, R_EARTH_M) - (std::f64::consts::FRAC_PI_2 - rho)).abs() < 1e-15);
    }

    /// Truth: the first-order aberration δ = β sin θ towards the apex (Bradley), to β²: for
    /// β = 1e-4 and θ = 90°, 1e-4 rad; a star at the apex does not move.
    #[test]
    fn aberration_first_order() {
        let beta = Vector3::new(1e-4, 0.0, 0.0);
        let u = aberrate(&Vector3::y(), &beta);
        assert!((u.x.atan2(u.y) - 1e-4).abs() < 1e-12);
        assert!((aberrate(&Vector3::x(), &beta) - Vector3::x()).norm() < 1e-16);
        assert_eq!(aberrate(&Vector3::z(), &Vector3::zeros()), Vector3::z());
        // the result is a unit vector (1e-15) for any direction, at 20 times the LEO speed
        let beta = Vector3::new(0.3, -0.7, 0.2) * 2e-3;
        for u in [Vector3::x(), -Vector3::y(), Vector3::new(1.0, 2.0, -2.0).normalize(), -beta.normalize()] {
            assert!((aberrate(&u, &beta).norm() - 1.0).abs() < 1e-15);
        }
    }

    /// Truth: `angle_to_limb(..) < margin` (the atan2 form) for 200 000 random geometries with
    /// the decision more than 1e-12 rad from the threshold; from inside the sphere: always.
    #[test]
    fn limb_within_is_the_angle_test() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let unit = |rng: &mut rand_chacha::ChaCha8Rng| {
            Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize()
        };
        let radius = R_EARTH_M + 100e3;
        let mut checked = 0;
        for k in 0..200_000 {
            let r = unit(&mut rng) * rng.random_range(6.5e6..5e7);
            let b = unit(&mut rng);
            let margin = if k % 10 == 0 { 0.0 } else { rng.random_range(0.0..std::f64::consts::PI) };
            let angle = angle_to_limb(&b, &r, radius);
            if (angle - margin).abs() < 1e-12 {
                continue;
            }
            checked += 1;
            assert_eq!(
                limb_within(&b, &r, radius, margin, margin.cos(), margin.sin()),
                angle < margin,
                "{r} {b} {margin}"
            );
        }
        assert!(checked > 199_000);
        assert!(limb_within(&Vector3::z(), &Vector3::new(6.4e6, 0.0, 0.0), radius, 0.0, 1.0, 0.0));
    }

    /// Truth: the Earth's mean orbital speed 2π AU / sidereal year ≈ 29.78 km/s, within the
    /// eccentricity (±1.7 %), perpendicular to the Sun direction within e = 0.0167 rad.
    #[test]
    fn earth_velocity_is_the_orbital_one() {
        let epoch = Epoch::from_jd_utc(2461034.5).unwrap();
        for day in [0.0, 91.0, 182.0, 273.0] {
            let t = day * 86400.0;
            let v = earth_velocity_n_m_s(&epoch, t);
            assert!((v.norm() / 29_785.0 - 1.0).abs() < 0.018, "{}", v.norm());
            let sun = sun_r_n_m(epoch.jd_tt(t)).normalize();
            assert!(v.normalize().dot(&sun).abs() < 0.0175);
        }
    }
}
