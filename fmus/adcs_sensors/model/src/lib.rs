//! `adcs_sensors` as an FMI 2.0 Co-Simulation model: the variable table (ICD.md, section
//! adcs_sensors) and the glue to the magnetometer and star tracker of the `adcs_sensors` crate.
//! The star catalogue is read at instantiation from the FMU's `resources/` folder.
//! The C symbols are exported by the cdylib `adcs_sensors_fmu` (`fmus/adcs_sensors/fmu`); this
//! rlib has none, so that other crates can link the model (e.g. fill `SensorParams` from named
//! values with `adcs_fmi2::params_from_named::<SensorsFmu>`).

// The table's min/max are literals (the macro takes no constants): π is written 3.141592653589793.
#![allow(clippy::approx_constant)]

use adcs_fmi2::prelude::*;
use adcs_sensors::{check_inputs, Catalogue, MagParams, Sensors, StarTrackerParams, CATALOGUE_RESOURCE_NAME};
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
    st_n: Int = "st_n", Output(s.stars().n as i32) min 0 max 4 depends ["A_BN"], "Number of valid stars, 0..4";
    st_s: RealMat<4, 3> = "st_s", Output(s.stars().s_b) unit "1" depends ["A_BN"],
        "Measured star directions, body axes; row k is star k (brightest first)";
    st_v: RealMat<4, 3> = "st_v", Output(s.stars().v_n) unit "1" depends ["A_BN"], "Catalogue directions of the same stars, inertial axes";
    st_id: IntVec<4> = "st_id", Output(s.stars().id) depends ["A_BN"], "Hipparcos catalogue number of each star (0 if none)";
    st_vmag: RealVec<4> = "st_vmag", Output(s.stars().vmag) unit "mag" depends ["A_BN"], "Visual magnitude of each star";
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
        "Star tracker mounting error, small rotation vector; boresight +Z_B when zero";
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

fn inputs(v: &Vars, values: &Values) -> Result<(Matrix3<f64>, Vector3<f64>), String> {
    let a = values.get(v.a_bn);
    let b = values.get(v.b_b);
    check_inputs(&a, &b)?;
    Ok((a, b))
}

impl Model for SensorsFmu {
    type Vars = Vars;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "adcs_sensors",
            description: "ADCS sensors: fluxgate magnetometer with its full error model, and a vector-mode star \
                          tracker over the Hipparcos bright stars (V <= 6.5) shipped in resources/",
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
        let (a, b) = inputs(v, values)?;
        s.initial_sample_at(t_start, &a, &b);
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
        let (a, b) = inputs(v, values)?;
        let s = self.sensors.as_mut().ok_or("the sensors are not initialised")?;
        s.advance(t, t + h, &a, &b);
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
