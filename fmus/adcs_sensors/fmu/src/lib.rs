//! `adcs_sensors` as an FMI 2.0 Co-Simulation unit: the variable table (ICD.md, section
//! adcs_sensors) and the glue to the magnetometer and star tracker of the `adcs_sensors` crate.
//! The star catalogue is read at instantiation from the FMU's `resources/` folder.

use adcs_fmi2::{
    decode, encode, export_fmi2, Attr, Bool, Causality::*, Declarations, InstantiateContext, Int, IntVec, Log, Model,
    ModelInfo, Real, RealMat, RealVec, Values,
};
use adcs_sensors::{
    check_inputs, Catalogue, MagParams, Sensors, StarTrackerParams, CATALOGUE_RESOURCE_NAME, MAX_STARS,
};
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

/// Handles to every variable of the unit.
pub struct Vars {
    a_bn: RealMat<3, 3>,
    b_b: RealVec<3>,
    mag_b: RealVec<3>,
    mag_valid: Bool,
    mag_seq: Int,
    st_n: Int,
    st_s: RealMat<4, 3>,
    st_v: RealMat<4, 3>,
    st_id: IntVec<4>,
    st_vmag: RealVec<4>,
    st_seq: Int,
    seed: Int,
    mag_period: Real,
    mag_noise_density: Real,
    mag_resolution: Real,
    mag_range: Real,
    mag_misalignment: RealVec<3>,
    mag_nonorthogonality: RealVec<3>,
    mag_scale: RealVec<3>,
    mag_scale_asymmetry: RealVec<3>,
    mag_scale_nonlinearity: RealVec<3>,
    mag_bias0: RealVec<3>,
    mag_bias_random_walk: Real,
    mag_pink_noise: Real,
    st_period: Real,
    st_fov: Real,
    st_sigma: Real,
    st_vmag_limit: Real,
    st_misalignment: RealVec<3>,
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

fn arr3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn read_params(v: &Vars, values: &Values) -> (MagParams, StarTrackerParams, u64) {
    let mag = MagParams {
        period_s: values.real(v.mag_period),
        noise_density_t_rt_hz: values.real(v.mag_noise_density),
        resolution_t: values.real(v.mag_resolution),
        range_t: values.real(v.mag_range),
        misalignment_rad: values.vec3(v.mag_misalignment),
        nonorthogonality_rad: values.vec3(v.mag_nonorthogonality),
        scale: values.vec3(v.mag_scale),
        scale_asymmetry: values.vec3(v.mag_scale_asymmetry),
        scale_nonlinearity: values.vec3(v.mag_scale_nonlinearity),
        bias0_t: values.vec3(v.mag_bias0),
        bias_random_walk_t_rt_s: values.real(v.mag_bias_random_walk),
        pink_noise_t: values.real(v.mag_pink_noise),
    };
    let st = StarTrackerParams {
        period_s: values.real(v.st_period),
        fov_rad: values.real(v.st_fov),
        sigma_rad: values.real(v.st_sigma),
        vmag_limit: values.real(v.st_vmag_limit),
        misalignment_rad: values.vec3(v.st_misalignment),
    };
    // The seed is an FMI Integer; its 32 bits select the streams.
    (mag, st, values.int(v.seed) as u32 as u64)
}

fn inputs(v: &Vars, values: &Values) -> Result<(Matrix3<f64>, Vector3<f64>), String> {
    let a = values.mat3(v.a_bn);
    let b = values.vec3(v.b_b);
    check_inputs(&a, &b)?;
    Ok((a, b))
}

fn write_outputs(v: &Vars, values: &mut Values, s: &Sensors) {
    let m = s.mag();
    values.set_vec3(v.mag_b, &m.b_b_t);
    values.set_bool(v.mag_valid, m.valid);
    values.set_int(v.mag_seq, m.seq);
    let st = s.stars();
    values.set_int(v.st_n, st.n as i32);
    for k in 0..MAX_STARS {
        values.set_row3(v.st_s, k, &st.s_b[k]);
        values.set_row3(v.st_v, k, &st.v_n[k]);
        values.set_int_at(v.st_id, k, st.id[k]);
        values.real[v.st_vmag.0 + k] = st.vmag[k];
    }
    values.set_int(v.st_seq, st.seq);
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

    fn declare(d: &mut Declarations) -> Vars {
        let m = MagParams::default();
        let s = StarTrackerParams::default();
        let rad = Attr::unit("rad").display("deg");
        let one = Attr::unit("1");
        let tesla = Attr::unit("T").display("nT");
        Vars {
            a_bn: d.real_mat3("A_BN", Input, &Matrix3::identity(), one, "True attitude from the plant, v_B = A_BN v_N"),
            b_b: d.real_vec("b_B", Input, B_B_DEFAULT_T, tesla, "True geomagnetic field from the plant, body axes"),
            mag_b: d.real_vec(
                "mag_b",
                Output,
                [0.0; 3],
                tesla,
                "Measured magnetic field, body axes (held between samples)",
            ),
            mag_valid: d.boolean("mag_valid", Output, false, "A magnetometer sample is present"),
            mag_seq: d.int(
                "mag_seq",
                Output,
                0,
                Attr::default(),
                "Magnetometer sample counter: +1 at each new sample (lets an importer tell new samples from held ones)",
            ),
            st_n: d.int("st_n", Output, 0, Attr::default().range(0.0, 4.0), "Number of valid stars, 0..4"),
            st_s: d.real_mat::<4, 3>(
                "st_s",
                Output,
                &[],
                one,
                "Measured star directions, body axes; row k is star k (brightest first)",
            ),
            st_v: d.real_mat::<4, 3>("st_v", Output, &[], one, "Catalogue directions of the same stars, inertial axes"),
            st_id: d.int_vec::<4>(
                "st_id",
                Output,
                0,
                Attr::default(),
                "Hipparcos catalogue number of each star (0 if none)",
            ),
            st_vmag: d.real_vec("st_vmag", Output, [0.0; 4], Attr::unit("mag"), "Visual magnitude of each star"),
            st_seq: d.int("st_seq", Output, 0, Attr::default(), "Star tracker update counter: +1 at each new update"),
            seed: d.int(
                "seed",
                Parameter,
                1,
                Attr::default(),
                "Random seed; the same seed gives the same outputs bit for bit",
            ),
            mag_period: d.real(
                "mag_period",
                Parameter,
                m.period_s,
                Attr::unit("s").min(0.0),
                "Magnetometer sample period",
            ),
            mag_noise_density: d.real(
                "mag_noise_density",
                Parameter,
                m.noise_density_t_rt_hz,
                Attr::unit("T/rtHz").display("pT/rtHz").min(0.0),
                "White-noise density, one-sided",
            ),
            mag_resolution: d.real(
                "mag_resolution",
                Parameter,
                m.resolution_t,
                tesla.min(0.0),
                "Quantisation step (0: no quantisation)",
            ),
            mag_range: d.real("mag_range", Parameter, m.range_t, tesla.min(0.0), "Per-axis saturation (full scale)"),
            mag_misalignment: d.real_vec(
                "mag_misalignment",
                Parameter,
                arr3(&m.misalignment_rad),
                rad,
                "Sensor mounting misalignment, small rotation vector of the sensor frame relative to B",
            ),
            mag_nonorthogonality: d.real_vec(
                "mag_nonorthogonality",
                Parameter,
                arr3(&m.nonorthogonality_rad),
                rad,
                "Non-orthogonality angles of the axis pairs xy, yz, zx",
            ),
            mag_scale: d.real_vec(
                "mag_scale",
                Parameter,
                arr3(&m.scale),
                one,
                "Scale-factor error per axis (gain 1 + s)",
            ),
            mag_scale_asymmetry: d.real_vec(
                "mag_scale_asymmetry",
                Parameter,
                arr3(&m.scale_asymmetry),
                one,
                "Scale-factor asymmetry per axis, (K+ - K-)/K",
            ),
            mag_scale_nonlinearity: d.real_vec(
                "mag_scale_nonlinearity",
                Parameter,
                arr3(&m.scale_nonlinearity),
                one,
                "Scale-factor non-linearity per axis, error at full scale as a fraction of full scale",
            ),
            mag_bias0: d.real_vec("mag_bias0", Parameter, arr3(&m.bias0_t), tesla, "Initial bias per axis"),
            mag_bias_random_walk: d.real(
                "mag_bias_random_walk",
                Parameter,
                m.bias_random_walk_t_rt_s,
                Attr::unit("T/rts").display("nT/rts").min(0.0),
                "Bias random-walk coefficient",
            ),
            mag_pink_noise: d.real(
                "mag_pink_noise",
                Parameter,
                m.pink_noise_t,
                tesla.min(0.0),
                "Pink (1/f) noise coefficient h, one-sided PSD h^2/f",
            ),
            st_period: d.real(
                "st_period",
                Parameter,
                s.period_s,
                Attr::unit("s").min(0.0),
                "Star tracker update period",
            ),
            st_fov: d.real("st_fov", Parameter, s.fov_rad, rad.min(0.0), "Field of view, full cone angle"),
            st_sigma: d.real(
                "st_sigma",
                Parameter,
                s.sigma_rad,
                Attr::unit("rad").display("arcsec").min(0.0),
                "Per-star noise, 1 sigma per cross axis",
            ),
            st_vmag_limit: d.real("st_vmag_limit", Parameter, s.vmag_limit, Attr::unit("mag"), "Faintest star kept"),
            st_misalignment: d.real_vec(
                "st_misalignment",
                Parameter,
                arr3(&s.misalignment_rad),
                rad,
                "Star tracker mounting error, small rotation vector; boresight +Z_B when zero",
            ),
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
        let (mag, st, seed) = read_params(v, values);
        let mut s = Sensors::new(mag, st, seed, self.catalogue.clone()).map_err(|e| e.to_string())?;
        let (a, b) = inputs(v, values)?;
        s.initial_sample_at(t_start, &a, &b);
        write_outputs(v, values, &s);
        self.sensors = Some(s);
        Ok(())
    }

    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        let shortest = values.real(v.mag_period).min(values.real(v.st_period));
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
        write_outputs(v, values, s);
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
}

export_fmi2!(SensorsFmu);
