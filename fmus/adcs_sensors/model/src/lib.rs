//! `adcs_sensors` as an FMI 2.0 Co-Simulation model: the variable table (ICD.md, section
//! adcs_sensors) and the glue to the magnetometer and star tracker of the `adcs_sensors` crate.
//! The star catalogue is read at instantiation from the FMU's `resources/` folder.
//! The C symbols are exported by the cdylib `adcs_sensors_fmu` (`fmus/adcs_sensors/fmu`); this
//! rlib has none, so that other crates can link the model (e.g. fill `SensorParams` from named
//! values with `adcs_fmi2::params_from_named::<SensorsFmu>`).

// The table's min/max are literals (the macro takes no constants): π is written 3.141592653589793.
#![allow(clippy::approx_constant)]

use adcs_fmi2::prelude::*;
use adcs_sensors::tracker_geometry::{DEFAULT_MOON_N, DEFAULT_R_N_M, DEFAULT_SUN_N, DEFAULT_V_N_M_S};
use adcs_sensors::{
    check_geometry, check_inputs, Catalogue, MagParams, Sensors, StarGeometry, StarTrackerParams,
    CATALOGUE_RESOURCE_NAME,
};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use std::sync::Arc;

/// What the sensors are built from: the parameters of both sensors and the seed of their streams.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SensorParams {
    pub mag: MagParams,
    pub st: StarTrackerParams,
    pub seed: u64,
}

impl Default for SensorParams {
    /// The sensors' defaults, and seed 1 (the start of `seed`).
    fn default() -> Self {
        SensorParams { mag: MagParams::default(), st: StarTrackerParams::default(), seed: 1 }
    }
}

variables! {
    /// Handles to every variable of the unit (ICD.md, section adcs_sensors), in value-reference order.
    pub struct Vars;
    params p: SensorParams;
    outputs s: &Sensors;

    a_bn: RealMat<3, 3> = "A_BN", Input(start Matrix3::identity()) unit "1" min -1.1 max 1.1,
        "True attitude from the plant, v_B = A_BN v_N (a rotation: |element| <= 1)";
    b_b: RealVec<3> = "b_B", Input(start B_B_DEFAULT_T) unit "T" display "nT" min -1e-2 max 1e-2,
        "True geomagnetic field from the plant, body axes (|value| <= 1e-2 T, 150 x the Earth's at its surface)";

    mag_b: RealVec<3> = "mag_b", Output(s.mag().b_b_t) unit "T" display "nT" depends ["b_B"],
        "Measured magnetic field, body axes (held between samples)";
    mag_valid: Bool = "mag_valid", Output(s.mag().valid), "A magnetometer sample is present";
    mag_seq: Int = "mag_seq", Output(s.mag().seq),
        "Magnetometer sample counter: +1 at each new sample (lets an importer tell new samples from held ones)";
    st_n: Int = "st_n", Output(s.stars().n as i32) min 0 max 4 depends ["A_BN", "r_N", "omega_BN_B", "sun_N", "moon_N"], "Number of valid stars, 0..4";
    st_s: RealMat<4, 3> = "st_s", Output(s.stars().s_b) unit "1" depends ["A_BN", "r_N", "v_N", "omega_BN_B", "sun_N", "moon_N"],
        "Measured star directions, body axes; row k is star k (brightest first)";
    st_v: RealMat<4, 3> = "st_v", Output(s.stars().v_n) unit "1" depends ["A_BN", "r_N", "omega_BN_B", "sun_N", "moon_N"], "Catalogue directions of the same stars, inertial axes";
    st_id: IntVec<4> = "st_id", Output(s.stars().id) depends ["A_BN", "r_N", "omega_BN_B", "sun_N", "moon_N"], "Hipparcos catalogue number of each star (0 if none)";
    st_vmag: RealVec<4> = "st_vmag", Output(s.stars().vmag) unit "mag" depends ["A_BN", "r_N", "omega_BN_B", "sun_N", "moon_N"], "Visual magnitude of each star";
    st_seq: Int = "st_seq", Output(s.stars().seq), "Star tracker update counter: +1 at each new update";

    seed: Int = "seed", Parameter(p.seed via seed_streams, start 1),
        "Random seed; the same seed gives the same outputs bit for bit";
    mag_period: Real = "mag_period", Parameter(p.mag.period_s) unit "s" min 1e-6 max 1e6, "Magnetometer sample period";
    mag_noise_density: Real = "mag_noise_density", Parameter(p.mag.noise_density_t_rt_hz)
        unit "T/rtHz" display "pT/rtHz" min 0.0 max 1e-6,
        "White-noise density, one-sided (<= 1 uT/rtHz, 2000 x the datasheet's)";
    mag_resolution: Real = "mag_resolution", Parameter(p.mag.resolution_t) unit "T" display "nT" min 0.0 max 1e-2,
        "Quantisation step (0: no quantisation; otherwise >= 1e-12 T, so that b/step stays finite, and < mag_range)";
    mag_range: Real = "mag_range", Parameter(p.mag.range_t) unit "T" display "nT" min 1e-7 max 1e-2,
        "Per-axis saturation (full scale; 100 nT to 1e-2 T: the non-linearity term (b/range)^2 stays finite)";
    mag_misalignment: RealVec<3> = "mag_misalignment", Parameter(p.mag.misalignment_rad) unit "rad" display "deg" min -3.141592653589793 max 3.141592653589793,
        "Sensor mounting misalignment, small rotation vector of the sensor frame relative to B";
    mag_nonorthogonality: RealVec<3> = "mag_nonorthogonality", Parameter(p.mag.nonorthogonality_rad)
        unit "rad" display "deg" min -0.1 max 0.1, "Non-orthogonality angles of the axis pairs xy, yz, zx (small angles)";
    mag_scale: RealVec<3> = "mag_scale", Parameter(p.mag.scale) unit "1" min -0.5 max 0.5, "Scale-factor error per axis (gain 1 + s)";
    mag_scale_asymmetry: RealVec<3> = "mag_scale_asymmetry", Parameter(p.mag.scale_asymmetry) unit "1" min -0.5 max 0.5,
        "Scale-factor asymmetry per axis, (K+ - K-)/K";
    mag_scale_nonlinearity: RealVec<3> = "mag_scale_nonlinearity", Parameter(p.mag.scale_nonlinearity) unit "1" min -0.5 max 0.5,
        "Scale-factor non-linearity per axis, error at full scale as a fraction of full scale";
    mag_bias0: RealVec<3> = "mag_bias0", Parameter(p.mag.bias0_t) unit "T" display "nT" min -1e-2 max 1e-2, "Initial bias per axis (|value| <= mag_range)";
    mag_bias_random_walk: Real = "mag_bias_random_walk", Parameter(p.mag.bias_random_walk_t_rt_s)
        unit "T/rts" display "nT/rts" min 0.0 max 1e-6,
        "Bias random-walk coefficient (<= 1 uT/rts, 5e4 x the default: the bias stays finite over any run)";
    mag_pink_noise: Real = "mag_pink_noise", Parameter(p.mag.pink_noise_t) unit "T" display "nT" min 0.0 max 1e-6,
        "Pink (1/f) noise coefficient h, one-sided PSD h^2/f (<= 1 uT, 1e4 x the default)";
    st_period: Real = "st_period", Parameter(p.st.period_s) unit "s" min 1e-6 max 1e6, "Star tracker update period";
    st_fov: Real = "st_fov", Parameter(p.st.fov_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "Field of view, full cone angle (> 0, <= pi)";
    st_sigma: Real = "st_sigma", Parameter(p.st.sigma_rad) unit "rad" display "arcsec" min 0.0 max 0.1,
        "Per-star noise, 1 sigma per cross axis (<= 0.1 rad: the small-rotation model)";
    st_vmag_limit: Real = "st_vmag_limit", Parameter(p.st.vmag_limit) unit "mag" min -30.0 max 30.0, "Faintest star kept";
    st_misalignment: RealVec<3> = "st_misalignment", Parameter(p.st.misalignment_rad) unit "rad" display "deg" min -3.141592653589793 max 3.141592653589793,
        "Star tracker mounting error: rotation vector of the tracker frame relative to its nominal mount (the \
         boresight st_boresight_B when zero)";

    // the real star tracker (issue 17): appended, so that the value references above stay as they were
    r_n: RealVec<3> = "r_N", Input(start DEFAULT_R_N_M) unit "m" display "km" min -1e10 max 1e10,
        "Position from the plant, inertial (|r_N| above the Earth's surface, 6378.137 km; unconnected: the default \
         orbit's initial position)";
    v_n: RealVec<3> = "v_N", Input(start DEFAULT_V_N_M_S) unit "m/s" min -1.12e5 max 1.12e5,
        "Velocity from the plant, inertial, for the aberration (|v_N| < 1.12e5 m/s; unconnected: the default orbit's \
         initial velocity)";
    omega_bn_b: RealVec<3> = "omega_BN_B", Input(start [0.0; 3]) unit "rad/s" display "deg/s" min -1e3 max 1e3,
        "Body rate relative to N from the plant, body axes, for the rate limit and the smear (unconnected: 0)";
    sun_n: RealVec<3> = "sun_N", Input(start DEFAULT_SUN_N) unit "1" min -1.1 max 1.1,
        "Unit vector from the spacecraft to the Sun, inertial (|sun_N| = 1 within 1e-6; unconnected: the plant's at \
         t = 0 of the default mission)";
    moon_n: RealVec<3> = "moon_N", Input(start DEFAULT_MOON_N) unit "1" min -1.1 max 1.1,
        "Unit vector from the spacecraft to the Moon, inertial (|moon_N| = 1 within 1e-6; unconnected: the plant's at \
         t = 0 of the default mission)";

    st_status: Int = "st_status", Output(s.stars().status) min 0 max 6 depends ["A_BN", "r_N", "omega_BN_B", "sun_N", "moon_N"],
        "Star tracker status: 0 tracking, 1 Sun in its exclusion cone, 2 Earth, 3 Moon, 4 rate too high, 5 acquiring, \
         6 fewer than 2 stars (the first that holds, in this order); st_n = 0 unless 0. st_ideal: 0 with a star, 6 without";
    st_q: RealVec<4> = "st_q", Output(s.stars().q) unit "1" depends ["A_BN", "r_N", "v_N", "omega_BN_B", "sun_N", "moon_N"],
        "Star tracker attitude quaternion, scalar last (q = [e sin(a/2), cos(a/2)], q4 >= 0), A(q) = (q4^2 - |q13|^2) I \
         - 2 q4 [q13 x] + 2 q13 q13^T = A_BN as the tracker measures it (v_B = A(q) v_N; q-method of the stars output, \
         st_s against st_v, equal weights); [0, 0, 0, 1] when st_q_valid is false";
    st_q_valid: Bool = "st_q_valid", Output(s.stars().q_valid) depends ["A_BN", "r_N", "omega_BN_B", "sun_N", "moon_N"],
        "st_q holds a solution (at least 2 non-parallel stars output)";

    epoch_jd: Real = "epoch_jd", Parameter(p.st.epoch_jd_utc) unit "d" min 2415020.5 max 2488069.5,
        "Julian date (UTC) of t = 0, as the plant's (1900-01-01 to before 2100-01-01): the Earth's orbital velocity \
         for the aberration";
    st_ideal: Bool = "st_ideal", Parameter(p.st.ideal),
        "true: the seed's ideal tracker (no occultation, exclusion, rate limit, smear, acquisition or aberration), \
         bit for bit as before";
    st_boresight_b: RealVec<3> = "st_boresight_B", Parameter(p.st.boresight_b) unit "1" min -1.000001 max 1.000001,
        "Nominal boresight, body axes (a unit vector within 1e-6, normalised); the nominal mount is the smallest \
         rotation taking +Z_B to it";
    st_sun_exclusion: Real = "st_sun_exclusion", Parameter(p.st.sun_exclusion_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "No output with the Sun (in sight: not behind the Earth) closer than this to the boresight";
    st_earth_exclusion: Real = "st_earth_exclusion", Parameter(p.st.earth_exclusion_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "No output with the Earth's limb (with st_earth_atmosphere) closer than this to the boresight, or the \
         boresight on the Earth";
    st_moon_exclusion: Real = "st_moon_exclusion", Parameter(p.st.moon_exclusion_rad) unit "rad" display "deg" min 0.0 max 3.141592653589793,
        "No output with the Moon (in sight) closer than this to the boresight";
    st_earth_atmosphere: Real = "st_earth_atmosphere", Parameter(p.st.earth_atmosphere_m) unit "m" display "km" min 0.0 max 1e6,
        "Height above the surface (R = 6378.137 km) that still occults a star and bounds the Earth's limb";
    st_rate_max: Real = "st_rate_max", Parameter(p.st.rate_max_rad_s) unit "rad/s" display "deg/s" min 0.0 max 100.0,
        "No output above this rate across the boresight (> 0)";
    st_exposure: Real = "st_exposure", Parameter(p.st.exposure_s) unit "s" min 0.0 max 10.0,
        "Exposure time: the smear of a star image is |omega x s| times it";
    st_psf_width: Real = "st_psf_width", Parameter(p.st.psf_width_rad) unit "rad" display "arcsec" min 0.0 max 0.1,
        "1 sigma width of a star image at rest (> 0): the smear's scale, sigma_along = st_sigma g^(3/4), \
         sigma_across = st_sigma g^(1/4), g = 1 + L^2/(12 w^2)";
    st_acquisition_time: Real = "st_acquisition_time", Parameter(p.st.acquisition_time_s) unit "s" min 0.0 max 1e6,
        "Good conditions needed before the first output at the start and after any outage (counted in updates: \
         st_acquisition_time / st_period, rounded up)";
    st_aberration: Bool = "st_aberration", Parameter(p.st.aberration),
        "st_s carries the stellar aberration of v_N plus the Earth's orbital velocity (st_v stays the catalogue's)";
}

/// `seed`: an FMI Integer; its 32 bits select the streams.
fn seed_streams(seed: i32) -> Result<u64, String> {
    Ok(seed as u32 as u64)
}

/// The unit: the catalogue is loaded at instantiation, the sensors are built at initialisation.
pub struct SensorsFmu {
    catalogue: Arc<Catalogue>,
    sensors: Option<Sensors>,
}

/// A step that spans more samples than this is refused rather than computed for minutes.
const MAX_SAMPLES_PER_STEP: f64 = 1e7;

/// Default truth inputs, used when nothing is connected: a level attitude and a typical LEO field.
const B_B_DEFAULT_T: [f64; 3] = [2.0e-5, -1.0e-5, 3.0e-5];

fn inputs(v: &Vars, values: &Values) -> Result<(Matrix3<f64>, Vector3<f64>, StarGeometry), String> {
    let a = values.get(v.a_bn);
    let b = values.get(v.b_b);
    check_inputs(&a, &b)?;
    let g = StarGeometry {
        r_n_m: values.get(v.r_n),
        v_n_m_s: values.get(v.v_n),
        omega_bn_b_rad_s: values.get(v.omega_bn_b),
        sun_n: values.get(v.sun_n),
        moon_n: values.get(v.moon_n),
    };
    check_geometry(&g)?;
    Ok((a, b, g))
}

impl Model for SensorsFmu {
    type Vars = Vars;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "adcs_sensors",
            description: "ADCS sensors: fluxgate magnetometer with its full error model, and a vector-mode star \
                          tracker over the Hipparcos bright stars (V <= 6.5) shipped in resources/, with a real head's Earth/Sun/Moon \
                          exclusion, occultation, rate limit, acquisition, aberration and quaternion output (st_ideal: the seed's)",
            version: env!("CARGO_PKG_VERSION"),
            default_step_s: 0.1,
            default_stop_s: 17030.0,
        }
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let dir = ctx.resource_dir.as_ref().ok_or_else(|| {
            format!(
                "fmuResourceLocation = \"{}\" refused: the star catalogue is read from the FMU's resources/ folder, \
                 a file: URI of that folder is required",
                ctx.resource_location
            )
        })?;
        let path = dir.join(CATALOGUE_RESOURCE_NAME);
        let catalogue = Catalogue::load(&path).map_err(|e| {
            format!("star catalogue refused (fmuResourceLocation = \"{}\"): {e}", ctx.resource_location)
        })?;
        Ok(SensorsFmu { catalogue: Arc::new(catalogue), sensors: None })
    }

    fn setup(&mut self, v: &Vars, values: &mut Values, t_start: f64, _log: &mut Log) -> Result<(), String> {
        let SensorParams { mag, st, seed } = v.read_params(values)?;
        let mut s = Sensors::new(mag, st, seed, self.catalogue.clone()).map_err(|e| e.to_string())?;
        let (a, b, g) = inputs(v, values)?;
        s.initial_sample_with(t_start, &a, &b, &g);
        v.write_outputs(values, &s);
        self.sensors = Some(s);
        Ok(())
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        let shortest = f64::min(values.get(v.mag_period), values.get(v.st_period));
        if h / shortest > MAX_SAMPLES_PER_STEP {
            return Err(format!(
                "communicationStepSize = {h} s refused: it spans {:.3e} samples of the {shortest} s sample period; \
                 at most {MAX_SAMPLES_PER_STEP:e} samples per step (use smaller steps)",
                h / shortest
            ));
        }
        let (a, b, g) = inputs(v, values)?;
        let s = self.sensors.as_mut().ok_or("the sensors are not initialised")?;
        s.advance_with(t, t + h, &a, &b, &g);
        v.write_outputs(values, s);
        Ok(())
    }

    fn save_state(&self) -> Result<Vec<u8>, String> {
        encode(&self.sensors)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut s: Option<Sensors> = decode(bytes)?;
        if let Some(s) = s.as_mut() {
            s.attach_catalogue(self.catalogue.clone());
        }
        self.sensors = s;
        Ok(())
    }

    /// The restored sensors must be what their parameters could have become (`Sensors::check_restored`).
    fn check_restored(&self, v: &Vars, values: &Values, t_start: f64, t: f64) -> Result<(), String> {
        let SensorParams { mag, st, seed } = v.read_params(values)?;
        let s = self.sensors.as_ref().ok_or("the state holds no sensors")?;
        s.check_restored(mag, st, seed, t_start, t)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_table_fills_every_sensor_parameter() {
        adcs_fmi2::check_table::<super::Vars>();
    }

    /// The seed is the 32 bits of the Integer `seed`, as the FMU takes it; an input fills nothing.
    #[test]
    fn named_values_fill_the_sensor_parameters() {
        use adcs_fmi2::NamedValue::{Integer, Real};
        let p = adcs_fmi2::params_from_named::<super::SensorsFmu>(&[("seed", Integer(-1)), ("st_fov", Real(0.3))]);
        let p = p.unwrap();
        assert_eq!((p.seed, p.st.fov_rad), (u32::MAX as u64, 0.3));
        let e = adcs_fmi2::params_from_named::<super::SensorsFmu>(&[("b_B[1]", Real(0.0))]);
        assert_eq!(e, Err("\"b_B[1]\" = 0 refused: it has causality input; only parameters can be given".to_string()));
    }
}
