//! Plant parameters: the default scenario of MISSION.md, and the checks that refuse a bad one.
//!
//! Every refusal is a [`ParamError`] that names the ICD variable, the value seen and what is
//! allowed, so an FMU can log it as it is.

use adcs_core::attitude::orthonormality_error;
use adcs_core::constants::{IGRF13_G10_NT, IGRF13_G11_NT, IGRF13_H11_NT, R_EARTH_M};
use adcs_core::earth::{EarthModel, EarthOrientation};
use adcs_core::igrf::{Igrf, MAX_DEGREE as IGRF_MAX_DEGREE, VALID_UNTIL_YEAR as IGRF_VALID_UNTIL_YEAR};
use adcs_core::time::{Epoch, DEFAULT_EPOCH_JD_UTC};
use adcs_core::unmodelled_field::UnmodelledField;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Largest relative asymmetry accepted in `J` (|J_ij − J_ji| ≤ tol · max|J_kl|): room for
/// values that went through a decimal print, nothing more. The plant uses (J + Jᵀ)/2.
pub const INERTIA_SYMMETRY_TOL: f64 = 1e-9;
/// Relative slack of the triangle inequality of principal moments (a flat plate, J₃ = J₁ + J₂,
/// is the limiting rigid body and is accepted).
pub const INERTIA_TRIANGLE_TOL: f64 = 1e-12;
/// Largest ‖A0 A0ᵀ − I‖_F and |det A0 − 1| accepted for `A0_BN`; the accepted matrix is then
/// orthonormalised to machine precision before it is used.
pub const A0_ORTHONORMALITY_TOL: f64 = 1e-9;

// Plausibility bounds (issue 15), the same as the `min`/`max` of the variable table
// (adcs_plant_model): far beyond any spacecraft, far below what would overflow the numerics.
/// Largest |element| of `J` [kg m²]: 100 × the ISS; the eigenvalue checks stay finite.
pub const MAX_INERTIA_KG_M2: f64 = 1e10;
/// Largest |ω₀| per axis [rad/s] (190 rpm, beyond any tip-off or spin-stabilised craft).
pub const MAX_OMEGA0_RAD_S: f64 = 20.0;
/// Largest ‖ω₀‖ · `h_max_internal` [rad]: the turn of one RK4 step. RK4 is stable up to
/// 2√2 rad per step on a pure rotation (50 rad/s at 0.1 s: NaN after three steps); 1 rad
/// keeps a margin of almost 3.
pub const MAX_TURN_PER_INTERNAL_STEP_RAD: f64 = 1.0;
/// Largest |m_res_B| per axis [A m²].
pub const MAX_RESIDUAL_DIPOLE_AM2: f64 = 1e3;
/// Largest |field_g10|, |field_g11|, |field_h11| [nT] (30 × the Earth's g10).
pub const MAX_FIELD_COEFFICIENT_NT: f64 = 1e6;
/// `h_max_internal` [s]: at least 1e-6 s (the work cap of one step, 1e6 internal steps, then
/// allows a communication step of 1 s), at most 100 s.
pub const H_MAX_INTERNAL_RANGE_S: (f64, f64) = (1e-6, 100.0);

/// Classical orbital elements at t = 0 (inertial frame N).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitElements {
    /// Semi-major axis [m] (`orbit_a`).
    pub a_m: f64,
    /// Eccentricity [1] (`orbit_e`).
    pub e: f64,
    /// Inclination [rad] (`orbit_i`).
    pub i_rad: f64,
    /// Right ascension of the ascending node [rad] (`orbit_raan`).
    pub raan_rad: f64,
    /// Argument of perigee [rad] (`orbit_argp`).
    pub argp_rad: f64,
    /// True anomaly at t = 0 [rad] (`orbit_nu0`).
    pub nu0_rad: f64,
}

/// The truth's field (`field_model`): the type the GNC's onboard copy shares.
pub use adcs_core::field::FieldChoice as PlantField;

/// How the orbit is propagated (`orbit_model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum OrbitModel {
    /// 0: Keplerian elements (the seed's).
    Kepler,
    /// 1: the elements at t = 0 as osculating, integrated with the J2 acceleration.
    J2,
    /// 2: SGP4 from the TLE `orbit_tle_line1`, `orbit_tle_line2`.
    Sgp4,
}

/// The calendar, the Earth and the orbit and field models of the world the plant flies
/// (issue 16); names of the ICD variables in brackets. The defaults are the seed's world
/// (Kepler, the seed's Earth, the tilted dipole) until the GNC carries the same models.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldParams {
    /// Julian date (UTC) of t = 0 (`epoch_jd`).
    pub epoch_jd_utc: f64,
    /// The seed's Earth or the IERS Earth (`earth_orientation`).
    pub earth_orientation: EarthModel,
    /// UT1 − UTC [s] (`dut1`).
    pub dut1_s: f64,
    /// Polar motion [rad] (`polar_x`, `polar_y`).
    pub polar_x_rad: f64,
    pub polar_y_rad: f64,
    /// IGRF degree, 1…13 (`field_degree`).
    pub field_degree: usize,
    /// Orbit propagation (`orbit_model`).
    pub orbit_model: OrbitModel,
    /// J2 of the J2 orbit [1] (`orbit_j2`).
    pub orbit_j2: f64,
    /// The TLE SGP4 flies (`orbit_tle_line1`, `orbit_tle_line2`; empty: none).
    pub orbit_tle_line1: String,
    pub orbit_tle_line2: String,
    /// Largest |TLE epoch − epoch_jd| accepted [d] (`orbit_tle_max_age`).
    pub orbit_tle_max_age_d: f64,
    /// The field no model has, 1σ per axis [T] and correlation time [s]
    /// (`field_unmodelled_sigma`, `field_unmodelled_tau`); 0 T: none.
    pub field_unmodelled_sigma_t: f64,
    pub field_unmodelled_tau_s: f64,
    /// Seed of the unmodelled field (`seed`).
    pub seed: u64,
}

impl Default for WorldParams {
    fn default() -> Self {
        WorldParams {
            epoch_jd_utc: DEFAULT_EPOCH_JD_UTC,
            earth_orientation: EarthModel::Iers,
            dut1_s: 0.0,
            polar_x_rad: 0.0,
            polar_y_rad: 0.0,
            field_degree: IGRF_MAX_DEGREE,
            orbit_model: OrbitModel::Kepler,
            orbit_j2: crate::orbit_j2::DEFAULT_J2,
            orbit_tle_line1: String::new(),
            orbit_tle_line2: String::new(),
            orbit_tle_max_age_d: crate::orbit_sgp4::DEFAULT_MAX_AGE_DAYS,
            field_unmodelled_sigma_t: adcs_core::unmodelled_field::DEFAULT_SIGMA_T,
            field_unmodelled_tau_s: adcs_core::unmodelled_field::DEFAULT_TAU_S,
            seed: 1,
        }
    }
}

impl WorldParams {
    /// The seed's world ([`PlantParams::seed_world`]): the seed's Earth, no unmodelled field,
    /// everything else the default.
    pub fn seed_world() -> Self {
        WorldParams { earth_orientation: EarthModel::Seed, field_unmodelled_sigma_t: 0.0, ..Default::default() }
    }

    /// The epoch (refused outside 1900–2100).
    pub fn epoch(&self) -> Result<Epoch, ParamError> {
        Epoch::from_jd_utc(self.epoch_jd_utc).map_err(|e| ParamError::new("epoch_jd", e))
    }

    /// The Earth orientation model of these parameters.
    pub fn earth(&self) -> Result<EarthOrientation, ParamError> {
        EarthOrientation::new(self.earth_orientation, self.epoch()?, self.dut1_s, self.polar_x_rad, self.polar_y_rad)
            .map_err(|e| ParamError::new("earth_orientation", e))
    }

    /// The unmodelled field of these parameters.
    pub fn unmodelled_field(&self) -> Result<UnmodelledField, ParamError> {
        UnmodelledField::new(self.field_unmodelled_sigma_t, self.field_unmodelled_tau_s, self.seed).map_err(|e| {
            let variable =
                if e.starts_with("field_unmodelled_tau") { "field_unmodelled_tau" } else { "field_unmodelled_sigma" };
            ParamError::new(variable, e)
        })
    }

    /// The IGRF coefficients at the epoch's date, to `field_degree`, and whether that date is
    /// beyond the model's definitive range (2030: a warning; refused after 2035).
    pub fn igrf(&self) -> Result<(Igrf, bool), ParamError> {
        if !(1..=IGRF_MAX_DEGREE).contains(&self.field_degree) {
            return Err(ParamError::new(
                "field_degree",
                format!("field_degree = {} refused: allowed are 1 to {IGRF_MAX_DEGREE}", self.field_degree),
            ));
        }
        let year = self.epoch()?.decimal_year(0.0);
        let igrf = Igrf::at_decimal_year(year, self.field_degree)
            .map_err(|e| ParamError::new("epoch_jd", format!("epoch_jd = {} refused: {e}", self.epoch_jd_utc)))?;
        Ok((igrf, year > IGRF_VALID_UNTIL_YEAR))
    }
}

/// Everything the plant needs to start; names of the ICD variables in brackets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// Inertia of the whole spacecraft about its centre of mass, the wheel included as if
    /// locked [kg m²] (`J`).
    pub inertia_b_kg_m2: Matrix3<f64>,
    /// Orbit at t = 0 (`orbit_a`, `orbit_e`, `orbit_i`, `orbit_raan`, `orbit_argp`, `orbit_nu0`).
    pub orbit: OrbitElements,
    /// Initial rate of B relative to N, body axes [rad/s] (`omega0_BN_B`).
    pub omega0_bn_b_rad_s: Vector3<f64>,
    /// Initial attitude, v_B = A0 v_N (`A0_BN`).
    pub a0_bn: Matrix3<f64>,
    /// Initial wheel momentum relative to the body, about +Z_B [N m s] (`h_rw0`).
    pub h_rw0_nms: f64,
    /// Residual spacecraft dipole, body axes [A m²] (`m_res_B`).
    pub m_res_b_am2: Vector3<f64>,
    /// Aligned (0) or tilted (1) dipole, or IGRF-14 (2) (`field_model`).
    pub field_model: PlantField,
    /// Degree-1 Gauss coefficients [nT] (`field_g10`, `field_g11`, `field_h11`).
    pub field_g10_nt: f64,
    pub field_g11_nt: f64,
    pub field_h11_nt: f64,
    /// Gravity-gradient torque on (`gravity_gradient`).
    pub gravity_gradient: bool,
    /// Residual-dipole torque on (`residual_dipole`).
    pub residual_dipole: bool,
    /// Per-axis magnetorquer saturation [A m²] (`mtq_max`).
    pub mtq_max_am2: f64,
    /// Wheel torque limit [N m] (`rw_torque_max`).
    pub rw_torque_max_nm: f64,
    /// Wheel momentum limit [N m s] (`rw_h_max`).
    pub rw_h_max_nms: f64,
    /// Wheel speed limit relative to the body [rad/s] (`rw_speed_max`).
    pub rw_speed_max_rad_s: f64,
    /// Wheel axial inertia [kg m²] (`rw_inertia`).
    pub rw_inertia_kg_m2: f64,
    /// Largest internal integration step [s] (`h_max_internal`).
    pub h_max_internal_s: f64,
    /// Calendar, Earth, orbit and field models (issue 16).
    pub world: WorldParams,
}

/// Default largest internal step [s]: one RK4 step per 0.1 s communication step (README,
/// "Integration and accuracy", for the measured drift).
pub const DEFAULT_H_MAX_INTERNAL_S: f64 = 0.1;

impl Default for PlantParams {
    /// The default scenario of MISSION.md.
    fn default() -> Self {
        PlantParams {
            inertia_b_kg_m2: Matrix3::from_diagonal(&Vector3::new(62.46, 81.04, 62.45)),
            orbit: OrbitElements {
                a_m: 6878.0e3,
                e: 0.02,
                i_rad: 40.0_f64.to_radians(),
                raan_rad: 0.0,
                argp_rad: 0.0,
                nu0_rad: 0.0,
            },
            omega0_bn_b_rad_s: Vector3::new(0.08, 0.08, 0.08),
            a0_bn: Matrix3::identity(),
            h_rw0_nms: 0.0,
            m_res_b_am2: Vector3::new(0.05, 0.05, 0.10),
            field_model: PlantField::Igrf,
            field_g10_nt: IGRF13_G10_NT,
            field_g11_nt: IGRF13_G11_NT,
            field_h11_nt: IGRF13_H11_NT,
            gravity_gradient: true,
            residual_dipole: true,
            mtq_max_am2: 30.0,
            rw_torque_max_nm: 26.5e-3,
            rw_h_max_nms: 18.0,
            rw_speed_max_rad_s: 4000.0 * 2.0 * std::f64::consts::PI / 60.0,
            rw_inertia_kg_m2: 0.04297,
            h_max_internal_s: DEFAULT_H_MAX_INTERNAL_S,
            world: WorldParams::default(),
        }
    }
}

impl PlantParams {
    /// The default scenario in the seed's world (MISSION.md "Physics and conventions", the
    /// defaults before issue 16; `master/systems/seed.toml`): the Kepler orbit, the seed's Earth
    /// (aligned with N at t = 0, uniform rotation about Z_N), the tilted IGRF-13 dipole, no
    /// unmodelled field.
    pub fn seed_world() -> Self {
        PlantParams { field_model: PlantField::Tilted, world: WorldParams::seed_world(), ..Default::default() }
    }
}

/// A refused parameter: `variable` is the ICD name, the message says the value seen and what
/// is allowed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    pub variable: String,
    pub message: String,
}

impl ParamError {
    fn new(variable: &str, message: String) -> Self {
        ParamError { variable: variable.to_string(), message }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParamError {}

fn fmt_mat(m: &Matrix3<f64>) -> String {
    let row = |i: usize| format!("[{}, {}, {}]", m[(i, 0)], m[(i, 1)], m[(i, 2)]);
    format!("[{}, {}, {}]", row(0), row(1), row(2))
}

fn check_finite_vec(variable: &str, v: &Vector3<f64>, unit: &str) -> Result<(), ParamError> {
    for (k, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(ParamError::new(
                variable,
                format!("{variable}[{}] = {x} {unit} refused: must be finite", k + 1),
            ));
        }
    }
    Ok(())
}

fn check_finite_mat(variable: &str, m: &Matrix3<f64>, unit: &str) -> Result<(), ParamError> {
    for i in 0..3 {
        for j in 0..3 {
            let x = m[(i, j)];
            if !x.is_finite() {
                return Err(ParamError::new(
                    variable,
                    format!("{variable}[{},{}] = {x}{unit} refused: every entry must be finite", i + 1, j + 1),
                ));
            }
        }
    }
    Ok(())
}

fn check_finite(variable: &str, x: f64, unit: &str) -> Result<(), ParamError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(variable, format!("{variable} = {x} {unit} refused: must be finite")))
    }
}

/// Refuses `x` outside [lo, hi] (NaN included), naming the variable, the value and the range.
fn check_range(variable: &str, x: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), ParamError> {
    if (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(ParamError::new(
            variable,
            format!("{variable} = {x:e} {unit} refused: allowed range is [{lo:e}, {hi:e}] {unit}"),
        ))
    }
}

fn check_range_vec(variable: &str, v: &Vector3<f64>, max_abs: f64, unit: &str) -> Result<(), ParamError> {
    for (k, x) in v.iter().enumerate() {
        check_range(&format!("{variable}[{}]", k + 1), *x, (-max_abs, max_abs), unit)?;
    }
    Ok(())
}

fn check_positive(variable: &str, x: f64, unit: &str) -> Result<(), ParamError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(variable, format!("{variable} = {x} {unit} refused: must be a finite value > 0")))
    }
}

/// Refuses an inertia that is not a rigid body's: non-finite, an element beyond
/// ±[`MAX_INERTIA_KG_M2`], asymmetric, not positive definite, or whose principal moments break
/// the triangle inequality. Overflow-safe: the bound is checked before any product of
/// elements (the eigenvalues of a matrix of elements ≤ 1e10 are finite; ±DBL_MAX made them
/// NaN, which every comparison let through).
pub fn validate_inertia(j: &Matrix3<f64>) -> Result<(), ParamError> {
    check_finite_mat("J", j, " kg m²")?;
    for i in 0..3 {
        for k in 0..3 {
            let r = (-MAX_INERTIA_KG_M2, MAX_INERTIA_KG_M2);
            check_range(&format!("J[{},{}]", i + 1, k + 1), j[(i, k)], r, "kg m²")
                .map_err(|e| ParamError::new("J", e.message))?;
        }
    }
    let scale = j.amax();
    for (r, c) in [(0, 1), (0, 2), (1, 2)] {
        if (j[(r, c)] - j[(c, r)]).abs() > INERTIA_SYMMETRY_TOL * scale {
            return Err(ParamError::new(
                "J",
                format!(
                    "J refused: not symmetric: J[{},{}] = {} but J[{},{}] = {} kg m²; a product of \
                     inertia must be given the same on both sides of the diagonal (relative \
                     tolerance {INERTIA_SYMMETRY_TOL:e})",
                    r + 1,
                    c + 1,
                    j[(r, c)],
                    c + 1,
                    r + 1,
                    j[(c, r)]
                ),
            ));
        }
    }
    let sym = 0.5 * (j + j.transpose());
    let mut moments: Vec<f64> = SymmetricEigen::new(sym).eigenvalues.iter().copied().collect();
    moments.sort_by(|a, b| a.total_cmp(b));
    let shown = format!("[{:.6}, {:.6}, {:.6}]", moments[0], moments[1], moments[2]);
    if moments[0] <= 0.0 {
        return Err(ParamError::new(
            "J",
            format!(
                "J = {} kg m² refused: not positive definite: principal moments {shown} kg m²; \
                 all must be > 0",
                fmt_mat(j)
            ),
        ));
    }
    if moments[0] + moments[1] < moments[2] * (1.0 - INERTIA_TRIANGLE_TOL) {
        return Err(ParamError::new(
            "J",
            format!(
                "J = {} kg m² refused: principal moments {shown} kg m² break the triangle \
                 inequality ({:.6} + {:.6} < {:.6}); no rigid body has them: each principal \
                 moment must be ≤ the sum of the other two",
                fmt_mat(j),
                moments[0],
                moments[1],
                moments[2]
            ),
        ));
    }
    Ok(())
}

/// Refuses an orbit that is not a closed orbit above the Earth's surface.
pub fn validate_orbit(o: &OrbitElements) -> Result<(), ParamError> {
    check_finite("orbit_a", o.a_m, "m")?;
    check_finite("orbit_e", o.e, "")?;
    check_finite("orbit_i", o.i_rad, "rad")?;
    check_finite("orbit_raan", o.raan_rad, "rad")?;
    check_finite("orbit_argp", o.argp_rad, "rad")?;
    check_finite("orbit_nu0", o.nu0_rad, "rad")?;
    if o.a_m <= 0.0 {
        return Err(ParamError::new(
            "orbit_a",
            format!("orbit_a = {} m refused: the semi-major axis of a closed orbit must be > 0", o.a_m),
        ));
    }
    if !(0.0..1.0).contains(&o.e) {
        return Err(ParamError::new(
            "orbit_e",
            format!("orbit_e = {} refused: the eccentricity of a closed orbit must be in [0, 1)", o.e),
        ));
    }
    if o.a_m <= R_EARTH_M {
        return Err(ParamError::new(
            "orbit_a",
            format!(
                "orbit_a = {} km refused: the whole orbit would be at or below the Earth's surface \
                 ({} km) whatever orbit_e; orbit_a must be > {} km",
                o.a_m / 1e3,
                R_EARTH_M / 1e3,
                R_EARTH_M / 1e3
            ),
        ));
    }
    let r_perigee_m = o.a_m * (1.0 - o.e);
    if r_perigee_m < R_EARTH_M {
        let e_max = 1.0 - R_EARTH_M / o.a_m;
        return Err(ParamError::new(
            "orbit_e",
            format!(
                "orbit_e = {} refused: perigee radius {:.1} km is below the Earth's surface ({} km); \
                 with orbit_a = {} km, orbit_e must be < {:.4}",
                o.e,
                r_perigee_m / 1e3,
                R_EARTH_M / 1e3,
                o.a_m / 1e3,
                e_max
            ),
        ));
    }
    Ok(())
}

/// Refuses an initial attitude that is not a proper rotation within [`A0_ORTHONORMALITY_TOL`].
pub fn validate_attitude(a: &Matrix3<f64>) -> Result<(), ParamError> {
    check_finite_mat("A0_BN", a, "")?;
    let err = orthonormality_error(a);
    if err > A0_ORTHONORMALITY_TOL {
        return Err(ParamError::new(
            "A0_BN",
            format!(
                "A0_BN = {} refused: not orthonormal: ‖A Aᵀ − I‖ = {err:.3e}, allowed ≤ \
                 {A0_ORTHONORMALITY_TOL:e}",
                fmt_mat(a)
            ),
        ));
    }
    let det = a.determinant();
    if (det - 1.0).abs() > A0_ORTHONORMALITY_TOL {
        return Err(ParamError::new(
            "A0_BN",
            format!(
                "A0_BN = {} refused: det = {det} (a reflection, not a rotation); a rotation has \
                 det = +1 (within {A0_ORTHONORMALITY_TOL:e})",
                fmt_mat(a)
            ),
        ));
    }
    Ok(())
}

impl PlantParams {
    /// The wheel momentum limit: min(rw_h_max, rw_inertia · rw_speed_max) [N m s].
    pub fn rw_h_limit_nms(&self) -> f64 {
        self.rw_h_max_nms.min(self.rw_inertia_kg_m2 * self.rw_speed_max_rad_s)
    }

    /// The calendar and models of the world: the epoch (1900–2100), the Earth orientation
    /// parameters, the IGRF degree and date when IGRF is flown, J2 in [0, `MAX_J2`]. (The orbit
    /// models' own checks, a J2 perigee below the surface or a malformed TLE, come when the
    /// plant builds them.)
    pub fn validate_world(&self) -> Result<(), ParamError> {
        let w = &self.world;
        w.earth()?;
        if self.field_model == PlantField::Igrf {
            w.igrf()?;
        }
        let j2_max = crate::orbit_j2::MAX_J2;
        check_range("orbit_j2", w.orbit_j2, (0.0, j2_max), "")?;
        check_range("orbit_tle_max_age", w.orbit_tle_max_age_d, (0.0, 36525.0), "d")?;
        w.unmodelled_field()?;
        Ok(())
    }

    /// Checks every parameter; the first refusal found is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        validate_inertia(&self.inertia_b_kg_m2)?;
        validate_orbit(&self.orbit)?;
        check_finite_vec("omega0_BN_B", &self.omega0_bn_b_rad_s, "rad/s")?;
        check_range_vec("omega0_BN_B", &self.omega0_bn_b_rad_s, MAX_OMEGA0_RAD_S, "rad/s")?;
        validate_attitude(&self.a0_bn)?;
        check_finite_vec("m_res_B", &self.m_res_b_am2, "A m²")?;
        check_range_vec("m_res_B", &self.m_res_b_am2, MAX_RESIDUAL_DIPOLE_AM2, "A m²")?;

        let field = (-MAX_FIELD_COEFFICIENT_NT, MAX_FIELD_COEFFICIENT_NT);
        check_finite("field_g10", self.field_g10_nt, "nT")?;
        check_finite("field_g11", self.field_g11_nt, "nT")?;
        check_finite("field_h11", self.field_h11_nt, "nT")?;
        check_range("field_g10", self.field_g10_nt, field, "nT")?;
        check_range("field_g11", self.field_g11_nt, field, "nT")?;
        check_range("field_h11", self.field_h11_nt, field, "nT")?;
        if self.field_g10_nt == 0.0 && self.field_g11_nt == 0.0 && self.field_h11_nt == 0.0 {
            return Err(ParamError::new(
                "field_g10",
                "field_g10, field_g11, field_h11 = 0, 0, 0 nT refused: the dipole needs at least \
                 one non-zero coefficient"
                    .to_string(),
            ));
        }

        check_positive("mtq_max", self.mtq_max_am2, "A m²")?;
        check_positive("rw_torque_max", self.rw_torque_max_nm, "N m")?;
        check_positive("rw_h_max", self.rw_h_max_nms, "N m s")?;
        check_positive("rw_speed_max", self.rw_speed_max_rad_s, "rad/s")?;
        check_positive("rw_inertia", self.rw_inertia_kg_m2, "kg m²")?;
        check_positive("h_max_internal", self.h_max_internal_s, "s")?;
        check_range("h_max_internal", self.h_max_internal_s, H_MAX_INTERNAL_RANGE_S, "s")?;
        let turn = self.omega0_bn_b_rad_s.norm() * self.h_max_internal_s;
        if turn > MAX_TURN_PER_INTERNAL_STEP_RAD {
            return Err(ParamError::new(
                "omega0_BN_B",
                format!(
                    "omega0_BN_B = [{}, {}, {}] rad/s refused: |omega0| = {:e} rad/s turns the body by {turn:e} rad \
                     in one internal step of h_max_internal = {:e} s; allowed: |omega0| · h_max_internal ≤ \
                     {MAX_TURN_PER_INTERNAL_STEP_RAD} rad (give a smaller h_max_internal)",
                    self.omega0_bn_b_rad_s.x,
                    self.omega0_bn_b_rad_s.y,
                    self.omega0_bn_b_rad_s.z,
                    self.omega0_bn_b_rad_s.norm(),
                    self.h_max_internal_s
                ),
            ));
        }

        check_finite("h_rw0", self.h_rw0_nms, "N m s")?;
        let h_limit = self.rw_h_limit_nms();
        if self.h_rw0_nms.abs() > h_limit {
            return Err(ParamError::new(
                "h_rw0",
                format!(
                    "h_rw0 = {} N m s refused: beyond the wheel's momentum limit ±{h_limit} N m s \
                     (min(rw_h_max = {}, rw_inertia · rw_speed_max = {}))",
                    self.h_rw0_nms,
                    self.rw_h_max_nms,
                    self.rw_inertia_kg_m2 * self.rw_speed_max_rad_s
                ),
            ));
        }
        self.validate_world()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(p: &PlantParams) -> ParamError {
        p.validate().expect_err("should be refused")
    }

    /// Truth: MISSION.md's scenario table.
    #[test]
    fn default_is_the_mission_scenario_and_valid() {
        let p = PlantParams::default();
        p.validate().unwrap();
        assert_eq!(p.inertia_b_kg_m2[(1, 1)], 81.04);
        // 4000 rpm · 0.04297 kg m² = 17.99923 N m s, just below rw_h_max = 18.
        assert!((p.rw_h_limit_nms() - 17.99923).abs() < 1e-5);
    }

    /// Truth: the message text the lead specified; perigee 6878·0.8 = 5502.4 km and
    /// 1 − 6378.137/6878 = 0.07268.
    #[test]
    fn seed_eccentricity_is_refused_with_the_perigee_message() {
        let mut p = PlantParams::default();
        p.orbit.e = 0.2;
        let err = refused(&p);
        assert_eq!(err.variable, "orbit_e");
        assert_eq!(
            err.to_string(),
            "orbit_e = 0.2 refused: perigee radius 5502.4 km is below the Earth's surface \
             (6378.137 km); with orbit_a = 6878 km, orbit_e must be < 0.0727"
        );
    }

    #[test]
    fn orbit_refusals() {
        for (e, var) in [(-0.1, "orbit_e"), (1.0, "orbit_e"), (1.5, "orbit_e"), (f64::NAN, "orbit_e")] {
            let mut p = PlantParams::default();
            p.orbit.e = e;
            assert_eq!(refused(&p).variable, var, "e = {e}");
        }
        for a in [0.0, -7e6, 6.0e6, f64::INFINITY] {
            let mut p = PlantParams::default();
            p.orbit.a_m = a;
            assert_eq!(refused(&p).variable, "orbit_a", "a = {a}");
        }
        let mut p = PlantParams::default();
        p.orbit.i_rad = f64::NAN;
        assert_eq!(refused(&p).variable, "orbit_i");
        // Just above the surface is fine.
        let mut p = PlantParams::default();
        p.orbit.e = 0.0726;
        p.validate().unwrap();
    }

    #[test]
    fn asymmetric_inertia_is_refused() {
        let mut p = PlantParams::default();
        p.inertia_b_kg_m2[(0, 1)] = 0.5;
        let err = refused(&p);
        assert_eq!(err.variable, "J");
        assert!(err.message.contains("not symmetric") && err.message.contains("J[1,2] = 0.5"), "{err}");
        // A symmetric product of inertia is fine.
        p.inertia_b_kg_m2[(1, 0)] = 0.5;
        p.validate().unwrap();
    }

    #[test]
    fn non_positive_definite_inertia_is_refused() {
        let mut p = PlantParams::default();
        p.inertia_b_kg_m2 = Matrix3::from_diagonal(&Vector3::new(10.0, -1.0, 10.0));
        let err = refused(&p);
        assert!(err.message.contains("not positive definite"), "{err}");
        // Symmetric with positive diagonal but indefinite: eigenvalues 70 ± 80.
        p.inertia_b_kg_m2 = Matrix3::new(70.0, 80.0, 0.0, 80.0, 70.0, 0.0, 0.0, 0.0, 70.0);
        assert!(refused(&p).message.contains("not positive definite"));
    }

    #[test]
    fn triangle_inequality_is_enforced() {
        let mut p = PlantParams::default();
        p.inertia_b_kg_m2 = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
        let err = refused(&p);
        assert_eq!(err.variable, "J");
        assert!(err.message.contains("triangle inequality"), "{err}");
        // The flat-plate limit J₃ = J₁ + J₂ is a rigid body.
        p.inertia_b_kg_m2 = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        p.validate().unwrap();
    }

    #[test]
    fn non_finite_values_are_refused() {
        let mut p = PlantParams::default();
        p.inertia_b_kg_m2[(2, 2)] = f64::NAN;
        let err = refused(&p);
        assert_eq!(err.variable, "J");
        assert!(err.message.contains("J[3,3] = NaN"), "{err}");

        let mut p = PlantParams::default();
        p.omega0_bn_b_rad_s.y = f64::INFINITY;
        assert_eq!(refused(&p).variable, "omega0_BN_B");
        let mut p = PlantParams::default();
        p.m_res_b_am2.z = f64::NAN;
        assert_eq!(refused(&p).variable, "m_res_B");
        let mut p = PlantParams::default();
        p.h_rw0_nms = f64::NAN;
        assert_eq!(refused(&p).variable, "h_rw0");
        let mut p = PlantParams::default();
        p.field_g11_nt = f64::NAN;
        assert_eq!(refused(&p).variable, "field_g11");
        let mut p = PlantParams::default();
        p.a0_bn[(0, 0)] = f64::NAN;
        assert_eq!(refused(&p).variable, "A0_BN");
    }

    #[test]
    fn non_orthonormal_or_reflected_attitude_is_refused() {
        let mut p = PlantParams::default();
        p.a0_bn[(0, 1)] = 1e-6;
        let err = refused(&p);
        assert_eq!(err.variable, "A0_BN");
        assert!(err.message.contains("not orthonormal"), "{err}");
        p.a0_bn = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        assert!(refused(&p).message.contains("det = -1"));
        // Within the tolerance is accepted.
        p.a0_bn = Matrix3::identity();
        p.a0_bn[(0, 1)] = 1e-11;
        p.validate().unwrap();
    }

    #[test]
    fn non_positive_limits_are_refused() {
        type Setter = fn(&mut PlantParams, f64);
        let cases: [(&str, Setter); 6] = [
            ("mtq_max", |p, x| p.mtq_max_am2 = x),
            ("rw_torque_max", |p, x| p.rw_torque_max_nm = x),
            ("rw_h_max", |p, x| p.rw_h_max_nms = x),
            ("rw_speed_max", |p, x| p.rw_speed_max_rad_s = x),
            ("rw_inertia", |p, x| p.rw_inertia_kg_m2 = x),
            ("h_max_internal", |p, x| p.h_max_internal_s = x),
        ];
        for (name, set) in cases {
            for x in [0.0, -1.0, f64::NAN, f64::INFINITY] {
                let mut p = PlantParams::default();
                set(&mut p, x);
                let err = refused(&p);
                assert_eq!(err.variable, name, "{name} = {x}");
                assert!(err.message.starts_with(&format!("{name} = {x}")), "{err}");
            }
        }
    }

    #[test]
    fn wheel_momentum_beyond_the_limit_is_refused() {
        let mut p = PlantParams::default();
        p.h_rw0_nms = -18.0; // above the 4000 rpm limit 17.99923
        assert_eq!(refused(&p).variable, "h_rw0");
        p.h_rw0_nms = -17.99;
        p.validate().unwrap();
    }

    /// Issue 15: values the old checks let through, each refused with its variable and range.
    #[test]
    fn implausible_values_are_refused_overflow_safe() {
        for x in [f64::MAX, -f64::MAX, 1e300, 1.1e10] {
            let mut p = PlantParams::default();
            p.inertia_b_kg_m2[(0, 0)] = x;
            let e = refused(&p);
            assert_eq!(e.variable, "J", "{x}");
            assert!(e.message.contains("J[1,1]") && e.message.contains("allowed range"), "{e}");
        }
        let mut p = PlantParams::default();
        p.omega0_bn_b_rad_s.y = 50.0;
        let e = refused(&p);
        assert_eq!(e.variable, "omega0_BN_B[2]");
        assert!(e.message.contains("5e1") && e.message.contains("[-2e1, 2e1]"), "{e}");
        // 15 rad/s is within the per-axis bound but turns 1.5 rad per internal step of 0.1 s
        let mut p = PlantParams::default();
        p.omega0_bn_b_rad_s = Vector3::new(0.0, 15.0, 0.0);
        let e = refused(&p);
        assert_eq!(e.variable, "omega0_BN_B");
        assert!(e.message.contains("h_max_internal") && e.message.contains("1.5e0 rad"), "{e}");
        p.h_max_internal_s = 0.05;
        p.validate().unwrap();
        let mut p = PlantParams::default();
        p.m_res_b_am2.x = 1e10;
        assert_eq!(refused(&p).variable, "m_res_B[1]");
        for name in ["field_g10", "field_g11", "field_h11"] {
            let mut p = PlantParams::default();
            match name {
                "field_g10" => p.field_g10_nt = -1e15,
                "field_g11" => p.field_g11_nt = 1e15,
                _ => p.field_h11_nt = 1e15,
            }
            assert_eq!(refused(&p).variable, name);
        }
        let mut p = PlantParams::default();
        p.h_max_internal_s = 1e-9;
        let e = refused(&p);
        assert_eq!(e.variable, "h_max_internal");
        assert!(e.message.contains("[1e-6, 1e2]"), "{e}");
        // the largest values of the bounds are accepted
        let mut p = PlantParams::default();
        p.inertia_b_kg_m2 = Matrix3::from_diagonal(&Vector3::new(1e10, 1e10, 1e10));
        p.m_res_b_am2 = Vector3::repeat(1e3);
        p.field_g10_nt = -1e6;
        p.validate().unwrap();
    }

    #[test]
    fn zero_dipole_is_refused() {
        let mut p = PlantParams::default();
        p.field_g10_nt = 0.0;
        p.field_g11_nt = 0.0;
        p.field_h11_nt = 0.0;
        assert_eq!(refused(&p).variable, "field_g10");
    }
}
