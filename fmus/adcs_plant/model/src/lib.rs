//! `adcs_plant` as an FMI 2.0 Co-Simulation model: the variable table (ICD.md, section
//! adcs_plant) and the glue from those variables to the physics of the `adcs_plant` crate.
//! The C symbols are exported by the cdylib `adcs_plant_fmu` (`fmus/adcs_plant/fmu`); this rlib
//! has none, so that other crates can link the model (e.g. fill `PlantParams` from named values
//! with `adcs_fmi2::params_from_named::<PlantFmu>`).

// The table's min/max are literals (the macro takes no constants): π is written 3.141592653589793.
#![allow(clippy::approx_constant)]

use adcs_core::earth::{EarthModel, EARTH_MODEL_CODES};
use adcs_fmi2::prelude::*;
use adcs_plant::orbit_sgp4::validate_line;
use adcs_plant::{OrbitModel, Plant, PlantCommand, PlantField, PlantOutputs, PlantParams};

variables! {
    /// Handles to every variable of the unit (ICD.md, section adcs_plant), in value-reference order.
    pub struct Vars;
    params p: PlantParams;
    outputs o: &PlantOutputs;

    m_cmd: RealVec<3> = "m_cmd", Input(start [0.0; 3]) unit "A.m2" min -1e8 max 1e8,
        "Commanded magnetorquer dipole, body axes (saturated per axis to mtq_max, so any finite value is harmless; \
         the bound only flags a wiring or unit error)";
    rw_torque_cmd: Real = "rw_torque_cmd", Input(start 0.0) unit "N.m" display "mN.m" min -1e4 max 1e4,
        "Commanded torque on the wheel about +Z_B (the body feels the opposite; clamped to rw_torque_max, the bound is 10 x its largest)";

    a_bn: RealMat<3, 3> = "A_BN", Output(o.a_bn) unit "1", "Attitude DCM, v_B = A_BN v_N";
    omega_bn_b: RealVec<3> = "omega_BN_B", Output(o.omega_bn_b_rad_s) unit "rad/s" display "deg/s",
        "Body rate relative to N, body axes";
    r_n: RealVec<3> = "r_N", Output(o.r_n_m) unit "m" display "km", "Position, inertial axes";
    v_n: RealVec<3> = "v_N", Output(o.v_n_m_s) unit "m/s", "Velocity, inertial axes";
    b_b: RealVec<3> = "b_B", Output(o.b_b_t) unit "T" display "nT", "True geomagnetic field, body axes";
    b_n: RealVec<3> = "b_N", Output(o.b_n_t) unit "T" display "nT", "True geomagnetic field, inertial axes";
    h_rw: Real = "h_rw", Output(o.h_rw_nms) unit "N.m.s", "Wheel angular momentum relative to the body, about +Z_B";
    m_applied: RealVec<3> = "m_applied", Output(o.m_applied_b_am2) unit "A.m2",
        "Magnetorquer dipole after per-axis saturation, body axes";
    rw_torque_applied: Real = "rw_torque_applied", Output(o.rw_torque_applied_nm) unit "N.m" display "mN.m",
        "Wheel torque after the torque, momentum and speed limits";
    tau_gg_b: RealVec<3> = "tau_gg_B", Output(o.tau_gg_b_nm) unit "N.m", "Gravity-gradient torque, body axes";
    tau_res_b: RealVec<3> = "tau_res_B", Output(o.tau_res_b_nm) unit "N.m", "Residual-dipole torque, body axes";
    tau_mtq_b: RealVec<3> = "tau_mtq_B", Output(o.tau_mtq_b_nm) unit "N.m", "Magnetorquer torque, body axes";
    h_n: RealVec<3> = "H_N", Output(o.h_total_n_nms) unit "N.m.s", "Total angular momentum (body + wheel), inertial axes";
    e_kin: Real = "E_kin", Output(o.e_kin_j) unit "J", "Rotational kinetic energy of body and wheel";

    j: RealMat<3, 3> = "J", Parameter(p.inertia_b_kg_m2) unit "kg.m2" min -1e10 max 1e10,
        "Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality \
         (|element| <= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)";
    orbit_a: Real = "orbit_a", Parameter(p.orbit.a_m) unit "m" display "km" min 6378137.0 max 1e9,
        "Semi-major axis (above the Earth radius; at most 1e6 km, beyond the Moon)";
    orbit_e: Real = "orbit_e", Parameter(p.orbit.e) unit "1" min 0.0,
        "Eccentricity; refused if not in [0, 1) or if the perigee is below the Earth's surface";
    orbit_i: Real = "orbit_i", Parameter(p.orbit.i_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "Inclination, 0 to pi";
    orbit_raan: Real = "orbit_raan", Parameter(p.orbit.raan_rad) unit "rad" display "deg" min -12.566370614359172 max 12.566370614359172,
        "Right ascension of the ascending node (within two turns either way: catches degrees given as radians)";
    orbit_argp: Real = "orbit_argp", Parameter(p.orbit.argp_rad) unit "rad" display "deg" min -12.566370614359172 max 12.566370614359172,
        "Argument of perigee (within two turns either way)";
    orbit_nu0: Real = "orbit_nu0", Parameter(p.orbit.nu0_rad) unit "rad" display "deg" min -12.566370614359172 max 12.566370614359172,
        "True anomaly at t = 0 (within two turns either way)";
    omega0_bn_b: RealVec<3> = "omega0_BN_B", Parameter(p.omega0_bn_b_rad_s) unit "rad/s" display "deg/s" min -20.0 max 20.0,
        "Initial body rate, body axes (per axis <= 20 rad/s, 190 rpm; and |omega0| h_max_internal <= 1 rad, \
         what one RK4 step follows)";
    a0_bn: RealMat<3, 3> = "A0_BN", Parameter(p.a0_bn) unit "1" min -1.1 max 1.1,
        "Initial attitude DCM; must be orthonormal with det +1";
    h_rw0: Real = "h_rw0", Parameter(p.h_rw0_nms) unit "N.m.s" min -1e4 max 1e4, "Initial wheel momentum (within the wheel's limit)";
    m_res_b: RealVec<3> = "m_res_B", Parameter(p.m_res_b_am2) unit "A.m2" min -1e3 max 1e3,
        "Residual spacecraft dipole, body axes (<= 1e3 A.m2 per axis: beyond any spacecraft's magnetorquers)";
    field_model: Int = "field_model", Parameter(p.field_model via field_model, start 2) min 0 max 2,
        "0: aligned dipole along -Z_N, not rotating; 1: tilted dipole fixed to the rotating Earth; \
         2: IGRF-14 to field_degree at the epoch's date, fixed to the Earth";
    field_g10: Real = "field_g10", Parameter(p.field_g10_nt) unit "nT" min -1e6 max 1e6,
        "Dipole Gauss coefficient g10 (IGRF-13, 2020; |value| <= 1e6 nT, 30 x the Earth's)";
    field_g11: Real = "field_g11", Parameter(p.field_g11_nt) unit "nT" min -1e6 max 1e6,
        "Dipole Gauss coefficient g11 (IGRF-13, 2020; |value| <= 1e6 nT)";
    field_h11: Real = "field_h11", Parameter(p.field_h11_nt) unit "nT" min -1e6 max 1e6,
        "Dipole Gauss coefficient h11 (IGRF-13, 2020; |value| <= 1e6 nT)";
    gravity_gradient: Bool = "gravity_gradient", Parameter(p.gravity_gradient), "Gravity-gradient torque on";
    residual_dipole: Bool = "residual_dipole", Parameter(p.residual_dipole), "Residual-dipole torque on";
    mtq_max: Real = "mtq_max", Parameter(p.mtq_max_am2) unit "A.m2" min 0.0 max 1e3,
        "Magnetorquer saturation, per axis (> 0; <= 1e3 A.m2, beyond any magnetorquer)";
    rw_torque_max: Real = "rw_torque_max", Parameter(p.rw_torque_max_nm) unit "N.m" display "mN.m" min 0.0 max 1e3,
        "Wheel torque limit (> 0; <= 1e3 N.m, a large CMG's)";
    rw_h_max: Real = "rw_h_max", Parameter(p.rw_h_max_nms) unit "N.m.s" min 0.0 max 1e4,
        "Wheel momentum limit (> 0; <= 1e4 N.m.s, twice an ISS CMG's)";
    rw_speed_max: Real = "rw_speed_max", Parameter(p.rw_speed_max_rad_s) unit "rad/s" display "rpm" min 0.0 max 1e4,
        "Wheel speed limit (> 0; <= 1e4 rad/s, 95 000 rpm)";
    rw_inertia: Real = "rw_inertia", Parameter(p.rw_inertia_kg_m2) unit "kg.m2" min 0.0 max 1e3,
        "Wheel inertia about its axis (> 0; <= 1e3 kg.m2)";
    h_max_internal: Real = "h_max_internal", Parameter(p.h_max_internal_s) unit "s" min 1e-6 max 100.0,
        "Largest internal integration step (>= 1e-6 s: a 1 s step then needs 1e6 RK4 steps, the most one step may take)";

    // the real world (issue 16): appended, so that the value references above stay as they were
    sun_n: RealVec<3> = "sun_N", Output(o.sun_n) unit "1",
        "Unit vector from the spacecraft to the Sun, inertial (Meeus' low-precision series, < 0.01 deg)";
    moon_n: RealVec<3> = "moon_N", Output(o.moon_n) unit "1",
        "Unit vector from the spacecraft to the Moon, inertial (Montenbruck & Gill's series, < 0.1 deg)";
    illumination: Real = "illumination", Output(o.illumination) unit "1",
        "1 in sunlight, 0 in umbra, the visible fraction of the solar disc in penumbra (conical shadow of a spherical Earth)";
    epoch_jd: Real = "epoch_jd", Parameter(p.world.epoch_jd_utc) unit "d" min 2415020.5 max 2488069.5,
        "Julian date (UTC) of t = 0 (1900-01-01 to 2100-01-01; IGRF-14: 1900 to 2035, a warning after 2030)";
    earth_orientation: Int = "earth_orientation", Parameter(p.world.earth_orientation via earth_orientation, start 1)
        min 0 max 1,
        "0: the seed's Earth (aligned with N at t = 0, uniform rotation about Z_N); 1: IERS (IAU 2006/2000A \
         precession-nutation, Earth rotation angle, polar motion)";
    dut1: Real = "dut1", Parameter(p.world.dut1_s) unit "s" min -1.0 max 1.0, "UT1 - UTC (IERS Earth)";
    polar_x: Real = "polar_x", Parameter(p.world.polar_x_rad) unit "rad" display "arcsec" min -1e-5 max 1e-5,
        "Polar motion x_p (IERS Earth)";
    polar_y: Real = "polar_y", Parameter(p.world.polar_y_rad) unit "rad" display "arcsec" min -1e-5 max 1e-5,
        "Polar motion y_p (IERS Earth)";
    field_degree: Int = "field_degree", Parameter(p.world.field_degree via field_degree, start 13) min 1 max 13,
        "IGRF degree, 1 to 13 (field_model = 2)";
    orbit_model: Int = "orbit_model", Parameter(p.world.orbit_model via orbit_model, start 0) min 0 max 2,
        "0: Kepler; 1: J2 (the elements at t = 0 osculating, integrated); 2: SGP4 from orbit_tle_line1/2";
    orbit_j2: Real = "orbit_j2", Parameter(p.world.orbit_j2) unit "1" min 0.0 max 1e-2,
        "J2 of the J2 orbit (orbit_model = 1)";
    orbit_tle_line1: Str = "orbit_tle_line1", Parameter(p.world.orbit_tle_line1),
        "Line 1 of the TLE flown by SGP4 (orbit_model = 2), 69 characters; empty: none";
    orbit_tle_line2: Str = "orbit_tle_line2", Parameter(p.world.orbit_tle_line2),
        "Line 2 of the TLE flown by SGP4 (orbit_model = 2), 69 characters; empty: none";
    orbit_tle_max_age: Real = "orbit_tle_max_age", Parameter(p.world.orbit_tle_max_age_d) unit "d" min 0.0 max 36525.0,
        "Largest |TLE epoch - epoch_jd| accepted (SGP4 degrades away from its epoch)";
    field_unmodelled_sigma: Real = "field_unmodelled_sigma", Parameter(p.world.field_unmodelled_sigma_t)
        unit "T" display "nT" min 0.0 max 1e-5,
        "The field no model has (crustal, external): 1 sigma per axis of a seeded Gauss-Markov process added to the \
         model's field; 0: none";
    field_unmodelled_tau: Real = "field_unmodelled_tau", Parameter(p.world.field_unmodelled_tau_s) unit "s" min 1.0 max 1e7,
        "Correlation time of the unmodelled field";
    seed: Int = "seed", Parameter(p.world.seed via seed_u64, start 1),
        "Seed of the unmodelled field; the same seed gives the same outputs bit for bit";
}

/// `field_model`: the field of each code.
const FIELD_MODELS: [(PlantField, &str); 3] = [
    (PlantField::Aligned, "aligned dipole along -Z_N"),
    (PlantField::Tilted, "tilted dipole on the rotating Earth"),
    (PlantField::Igrf, "IGRF-14"),
];

fn field_model(code: i32) -> Result<PlantField, String> {
    choose(code, &FIELD_MODELS)
}

fn earth_orientation(code: i32) -> Result<EarthModel, String> {
    choose(code, &EARTH_MODEL_CODES)
}

fn orbit_model(code: i32) -> Result<OrbitModel, String> {
    choose(code, &[(OrbitModel::Kepler, "Kepler"), (OrbitModel::J2, "J2"), (OrbitModel::Sgp4, "SGP4")])
}

/// `seed`: an FMI Integer; its 32 bits select the stream.
fn seed_u64(seed: i32) -> Result<u64, String> {
    Ok(seed as u32 as u64)
}

fn field_degree(degree: i32) -> Result<usize, String> {
    adcs_core::igrf::degree_from_code(degree)
}

/// A step that needs more internal steps than this is refused rather than computed for long:
/// one internal step costs 0.4-0.55 us on the reference machine (2 shared cores), so a step at
/// the cap takes about 0.5 s (issue 15: any one fmi2DoStep under ~1 s). With the smallest
/// `h_max_internal`, 1e-6 s, a communication step of 1 s is the longest accepted.
const MAX_SUBSTEPS_PER_STEP: f64 = 1e6;

/// The unit: the physics exists once the parameters are known (after initialisation).
pub struct PlantFmu {
    plant: Option<Plant>,
}

impl Model for PlantFmu {
    type Vars = Vars;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "adcs_plant",
            description:
                "Spacecraft ADCS plant: rigid body with one reaction wheel, DCM kinematics, Kepler, J2 or SGP4 \
                          orbit, dipole or IGRF-14 geomagnetic field, seed or IERS Earth, Sun, Moon and eclipse, \
                          gravity gradient, residual dipole, three magnetorquers",
            version: env!("CARGO_PKG_VERSION"),
            default_step_s: 0.1,
            default_stop_s: 17030.0,
        }
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(PlantFmu { plant: None })
    }

    fn setup(&mut self, v: &Vars, values: &mut Values, t_start: f64, log: &mut Log) -> Result<(), String> {
        let plant = Plant::new_at(v.read_params(values)?, t_start).map_err(|e| e.to_string())?;
        if plant.params().field_model == PlantField::Igrf {
            let year = plant.params().world.epoch().map_err(|e| e.to_string())?.decimal_year(t_start);
            if year > adcs_core::igrf::VALID_UNTIL_YEAR {
                log.warning(format!(
                    "epoch_jd = {}: the date {year:.2} is beyond IGRF-14's definitive range (to 2030); the secular \
                     variation is extrapolated (allowed to 2035)",
                    plant.params().world.epoch_jd_utc
                ));
            }
        }
        v.write_outputs(values, &plant.outputs());
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, _t: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        let plant = self.plant.as_mut().ok_or("the plant is not initialised")?;
        let substeps = h / plant.params().h_max_internal_s;
        if substeps > MAX_SUBSTEPS_PER_STEP {
            return Err(format!(
                "communicationStepSize = {h} s refused: it needs {substeps:.3e} internal steps of h_max_internal = {} s; \
                 at most {MAX_SUBSTEPS_PER_STEP:e} per step (use smaller steps or a larger h_max_internal)",
                plant.params().h_max_internal_s
            ));
        }
        let cmd = PlantCommand { m_cmd_b_am2: values.get(v.m_cmd), rw_torque_cmd_nm: values.get(v.rw_torque_cmd) };
        plant.step(h, &cmd);
        if let Some(why) = plant.failure() {
            return Err(format!("the orbit cannot be propagated: {why}"));
        }
        v.write_outputs(values, &plant.outputs());
        Ok(())
    }

    /// A TLE line is empty (no TLE) or a well-formed line of its number (length, columns,
    /// checksum); that the two lines belong together is checked when the plant is built.
    fn check_string(_v: &Vars, name: &str, value: &str) -> Result<(), String> {
        let line = match name {
            "orbit_tle_line1" => 1,
            "orbit_tle_line2" => 2,
            _ => return Ok(()),
        };
        if value.is_empty() {
            return Ok(());
        }
        validate_line(line, value)
    }

    fn save_state(&self) -> Result<Vec<u8>, String> {
        encode(&self.plant)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.plant = decode(bytes)?;
        Ok(())
    }

    /// The restored plant must be one its parameters could have become (`Plant::check_restored`).
    fn check_restored(&self, v: &Vars, values: &Values, t_start: f64, t: f64) -> Result<(), String> {
        let params = v.read_params(values)?;
        let plant = self.plant.as_ref().ok_or("the state holds no plant")?;
        plant.check_restored(&params, t_start, t)
    }
}

#[cfg(test)]
mod tests {
    /// Every field of the parameters has its row; a refused `field_model` code (read_params
    /// answers "field_model = 3 refused: " and the reason) lists the codes.
    #[test]
    fn the_table_fills_every_plant_parameter() {
        adcs_fmi2::check_table::<super::Vars>();
        let why = "allowed are 0 (aligned dipole along -Z_N), 1 (tilted dipole on the rotating Earth) and 2 (IGRF-14)";
        assert_eq!(super::field_model(3), Err(why.to_string()));
    }

    /// Named values fill the fields of their rows, through the row's conversion.
    #[test]
    fn named_values_fill_the_plant_parameters() {
        use adcs_fmi2::NamedValue::{Boolean, Integer, Real};
        let named = [
            ("orbit_e", Real(0.01)),
            ("J[2,3]", Real(0.5)),
            ("field_model", Integer(0)),
            ("residual_dipole", Boolean(false)),
        ];
        let p = adcs_fmi2::params_from_named::<super::PlantFmu>(&named);
        let mut want = super::PlantParams::default();
        want.orbit.e = 0.01;
        want.inertia_b_kg_m2[(1, 2)] = 0.5;
        want.field_model = super::PlantField::Aligned;
        want.residual_dipole = false;
        assert_eq!(p, Ok(want));
        let e = adcs_fmi2::params_from_named::<super::PlantFmu>(&[("orbit_e", Real(-0.1))]);
        assert_eq!(e, Err("\"orbit_e\" = -0.1 1 refused: allowed range is >= 0 1".to_string()));
    }
}
