//! `adcs_plant` as an FMI 2.0 Co-Simulation unit: the variable table (ICD.md, section
//! adcs_plant) and the glue from those variables to the physics of the `adcs_plant` crate.

use adcs_core::field::FieldModel;
use adcs_fmi2::{
    decode, encode, export_fmi2, Attr, Bool, Causality::*, Declarations, InstantiateContext, Int, Log, Model,
    ModelInfo, Real, RealMat, RealVec, Values,
};
use adcs_plant::{OrbitElements, Plant, PlantCommand, PlantOutputs, PlantParams};

/// Handles to every variable of the unit.
pub struct Vars {
    m_cmd: RealVec<3>,
    rw_torque_cmd: Real,
    a_bn: RealMat<3, 3>,
    omega_bn_b: RealVec<3>,
    r_n: RealVec<3>,
    v_n: RealVec<3>,
    b_b: RealVec<3>,
    b_n: RealVec<3>,
    h_rw: Real,
    m_applied: RealVec<3>,
    rw_torque_applied: Real,
    tau_gg_b: RealVec<3>,
    tau_res_b: RealVec<3>,
    tau_mtq_b: RealVec<3>,
    h_n: RealVec<3>,
    e_kin: Real,
    j: RealMat<3, 3>,
    orbit_a: Real,
    orbit_e: Real,
    orbit_i: Real,
    orbit_raan: Real,
    orbit_argp: Real,
    orbit_nu0: Real,
    omega0_bn_b: RealVec<3>,
    a0_bn: RealMat<3, 3>,
    h_rw0: Real,
    m_res_b: RealVec<3>,
    field_model: Int,
    field_g10: Real,
    field_g11: Real,
    field_h11: Real,
    gravity_gradient: Bool,
    residual_dipole: Bool,
    mtq_max: Real,
    rw_torque_max: Real,
    rw_h_max: Real,
    rw_speed_max: Real,
    rw_inertia: Real,
    h_max_internal: Real,
}

/// A step that needs more internal steps than this is refused rather than computed for minutes.
const MAX_SUBSTEPS_PER_STEP: f64 = 1e8;

/// The unit: the physics exists once the parameters are known (after initialisation).
pub struct PlantFmu {
    plant: Option<Plant>,
}

fn arr3(v: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn write_outputs(v: &Vars, values: &mut Values, o: &PlantOutputs) {
    values.set_mat3(v.a_bn, &o.a_bn);
    values.set_vec3(v.omega_bn_b, &o.omega_bn_b_rad_s);
    values.set_vec3(v.r_n, &o.r_n_m);
    values.set_vec3(v.v_n, &o.v_n_m_s);
    values.set_vec3(v.b_b, &o.b_b_t);
    values.set_vec3(v.b_n, &o.b_n_t);
    values.set_real(v.h_rw, o.h_rw_nms);
    values.set_vec3(v.m_applied, &o.m_applied_b_am2);
    values.set_real(v.rw_torque_applied, o.rw_torque_applied_nm);
    values.set_vec3(v.tau_gg_b, &o.tau_gg_b_nm);
    values.set_vec3(v.tau_res_b, &o.tau_res_b_nm);
    values.set_vec3(v.tau_mtq_b, &o.tau_mtq_b_nm);
    values.set_vec3(v.h_n, &o.h_total_n_nms);
    values.set_real(v.e_kin, o.e_kin_j);
}

fn read_params(v: &Vars, values: &Values) -> Result<PlantParams, String> {
    let field_model = match values.int(v.field_model) {
        0 => FieldModel::Aligned,
        1 => FieldModel::Tilted,
        other => {
            return Err(format!(
                "field_model = {other} refused: allowed are 0 (aligned dipole along -Z_N) and 1 (tilted dipole on the rotating Earth)"
            ))
        }
    };
    Ok(PlantParams {
        inertia_b_kg_m2: values.mat3(v.j),
        orbit: OrbitElements {
            a_m: values.real(v.orbit_a),
            e: values.real(v.orbit_e),
            i_rad: values.real(v.orbit_i),
            raan_rad: values.real(v.orbit_raan),
            argp_rad: values.real(v.orbit_argp),
            nu0_rad: values.real(v.orbit_nu0),
        },
        omega0_bn_b_rad_s: values.vec3(v.omega0_bn_b),
        a0_bn: values.mat3(v.a0_bn),
        h_rw0_nms: values.real(v.h_rw0),
        m_res_b_am2: values.vec3(v.m_res_b),
        field_model,
        field_g10_nt: values.real(v.field_g10),
        field_g11_nt: values.real(v.field_g11),
        field_h11_nt: values.real(v.field_h11),
        gravity_gradient: values.bool(v.gravity_gradient),
        residual_dipole: values.bool(v.residual_dipole),
        mtq_max_am2: values.real(v.mtq_max),
        rw_torque_max_nm: values.real(v.rw_torque_max),
        rw_h_max_nms: values.real(v.rw_h_max),
        rw_speed_max_rad_s: values.real(v.rw_speed_max),
        rw_inertia_kg_m2: values.real(v.rw_inertia),
        h_max_internal_s: values.real(v.h_max_internal),
    })
}

impl Model for PlantFmu {
    type Vars = Vars;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "adcs_plant",
            description: "Spacecraft ADCS plant: rigid body with one reaction wheel, DCM kinematics, Keplerian orbit, \
                          dipole geomagnetic field, gravity gradient, residual dipole, three magnetorquers",
            version: env!("CARGO_PKG_VERSION"),
            default_step_s: 0.1,
            default_stop_s: 17030.0,
        }
    }

    fn declare(d: &mut Declarations) -> Vars {
        let p = PlantParams::default();
        let o = &p.orbit;
        let nm = Attr::unit("N.m");
        Vars {
            m_cmd: d.real_vec("m_cmd", Input, [0.0; 3], Attr::unit("A.m2"), "Commanded magnetorquer dipole, body axes"),
            rw_torque_cmd: d.real(
                "rw_torque_cmd",
                Input,
                0.0,
                nm.display("mN.m"),
                "Commanded torque on the wheel about +Z_B (the body feels the opposite)",
            ),
            a_bn: d.real_mat3("A_BN", Output, &p.a0_bn, Attr::unit("1"), "Attitude DCM, v_B = A_BN v_N"),
            omega_bn_b: d.real_vec(
                "omega_BN_B",
                Output,
                [0.0; 3],
                Attr::unit("rad/s").display("deg/s"),
                "Body rate relative to N, body axes",
            ),
            r_n: d.real_vec("r_N", Output, [0.0; 3], Attr::unit("m").display("km"), "Position, inertial axes"),
            v_n: d.real_vec("v_N", Output, [0.0; 3], Attr::unit("m/s"), "Velocity, inertial axes"),
            b_b: d.real_vec(
                "b_B",
                Output,
                [0.0; 3],
                Attr::unit("T").display("nT"),
                "True geomagnetic field, body axes",
            ),
            b_n: d.real_vec(
                "b_N",
                Output,
                [0.0; 3],
                Attr::unit("T").display("nT"),
                "True geomagnetic field, inertial axes",
            ),
            h_rw: d.real(
                "h_rw",
                Output,
                0.0,
                Attr::unit("N.m.s"),
                "Wheel angular momentum relative to the body, about +Z_B",
            ),
            m_applied: d.real_vec(
                "m_applied",
                Output,
                [0.0; 3],
                Attr::unit("A.m2"),
                "Magnetorquer dipole after per-axis saturation, body axes",
            ),
            rw_torque_applied: d.real(
                "rw_torque_applied",
                Output,
                0.0,
                nm.display("mN.m"),
                "Wheel torque after the torque, momentum and speed limits",
            ),
            tau_gg_b: d.real_vec("tau_gg_B", Output, [0.0; 3], nm, "Gravity-gradient torque, body axes"),
            tau_res_b: d.real_vec("tau_res_B", Output, [0.0; 3], nm, "Residual-dipole torque, body axes"),
            tau_mtq_b: d.real_vec("tau_mtq_B", Output, [0.0; 3], nm, "Magnetorquer torque, body axes"),
            h_n: d.real_vec(
                "H_N",
                Output,
                [0.0; 3],
                Attr::unit("N.m.s"),
                "Total angular momentum (body + wheel), inertial axes",
            ),
            e_kin: d.real("E_kin", Output, 0.0, Attr::unit("J"), "Rotational kinetic energy of body and wheel"),
            j: d.real_mat3(
                "J",
                Parameter,
                &p.inertia_b_kg_m2,
                Attr::unit("kg.m2"),
                "Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality",
            ),
            orbit_a: d.real("orbit_a", Parameter, o.a_m, Attr::unit("m").display("km").min(0.0), "Semi-major axis"),
            orbit_e: d.real(
                "orbit_e",
                Parameter,
                o.e,
                Attr::unit("1").min(0.0),
                "Eccentricity; refused if not in [0, 1) or if the perigee is below the Earth's surface",
            ),
            orbit_i: d.real("orbit_i", Parameter, o.i_rad, Attr::unit("rad").display("deg"), "Inclination"),
            orbit_raan: d.real(
                "orbit_raan",
                Parameter,
                o.raan_rad,
                Attr::unit("rad").display("deg"),
                "Right ascension of the ascending node",
            ),
            orbit_argp: d.real(
                "orbit_argp",
                Parameter,
                o.argp_rad,
                Attr::unit("rad").display("deg"),
                "Argument of perigee",
            ),
            orbit_nu0: d.real(
                "orbit_nu0",
                Parameter,
                o.nu0_rad,
                Attr::unit("rad").display("deg"),
                "True anomaly at t = 0",
            ),
            omega0_bn_b: d.real_vec(
                "omega0_BN_B",
                Parameter,
                arr3(&p.omega0_bn_b_rad_s),
                Attr::unit("rad/s").display("deg/s"),
                "Initial body rate, body axes",
            ),
            a0_bn: d.real_mat3(
                "A0_BN",
                Parameter,
                &p.a0_bn,
                Attr::unit("1"),
                "Initial attitude DCM; must be orthonormal with det +1",
            ),
            h_rw0: d.real("h_rw0", Parameter, p.h_rw0_nms, Attr::unit("N.m.s"), "Initial wheel momentum"),
            m_res_b: d.real_vec(
                "m_res_B",
                Parameter,
                arr3(&p.m_res_b_am2),
                Attr::unit("A.m2"),
                "Residual spacecraft dipole, body axes",
            ),
            field_model: d.int(
                "field_model",
                Parameter,
                1,
                Attr::default().range(0.0, 1.0),
                "0: aligned dipole along -Z_N, not rotating; 1: tilted dipole fixed to the rotating Earth",
            ),
            field_g10: d.real(
                "field_g10",
                Parameter,
                p.field_g10_nt,
                Attr::unit("nT"),
                "Dipole Gauss coefficient g10 (IGRF-13, 2020)",
            ),
            field_g11: d.real(
                "field_g11",
                Parameter,
                p.field_g11_nt,
                Attr::unit("nT"),
                "Dipole Gauss coefficient g11 (IGRF-13, 2020)",
            ),
            field_h11: d.real(
                "field_h11",
                Parameter,
                p.field_h11_nt,
                Attr::unit("nT"),
                "Dipole Gauss coefficient h11 (IGRF-13, 2020)",
            ),
            gravity_gradient: d.boolean(
                "gravity_gradient",
                Parameter,
                p.gravity_gradient,
                "Gravity-gradient torque on",
            ),
            residual_dipole: d.boolean("residual_dipole", Parameter, p.residual_dipole, "Residual-dipole torque on"),
            mtq_max: d.real(
                "mtq_max",
                Parameter,
                p.mtq_max_am2,
                Attr::unit("A.m2").min(0.0),
                "Magnetorquer saturation, per axis",
            ),
            rw_torque_max: d.real(
                "rw_torque_max",
                Parameter,
                p.rw_torque_max_nm,
                nm.display("mN.m").min(0.0),
                "Wheel torque limit",
            ),
            rw_h_max: d.real(
                "rw_h_max",
                Parameter,
                p.rw_h_max_nms,
                Attr::unit("N.m.s").min(0.0),
                "Wheel momentum limit",
            ),
            rw_speed_max: d.real(
                "rw_speed_max",
                Parameter,
                p.rw_speed_max_rad_s,
                Attr::unit("rad/s").display("rpm").min(0.0),
                "Wheel speed limit",
            ),
            rw_inertia: d.real(
                "rw_inertia",
                Parameter,
                p.rw_inertia_kg_m2,
                Attr::unit("kg.m2").min(0.0),
                "Wheel inertia about its axis",
            ),
            h_max_internal: d.real(
                "h_max_internal",
                Parameter,
                p.h_max_internal_s,
                Attr::unit("s").min(0.0),
                "Largest internal integration step",
            ),
        }
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(PlantFmu { plant: None })
    }

    fn setup(&mut self, v: &Vars, values: &mut Values, t_start: f64, _log: &mut Log) -> Result<(), String> {
        let params = read_params(v, values)?;
        let plant = Plant::new_at(params, t_start).map_err(|e| e.to_string())?;
        write_outputs(v, values, &plant.outputs());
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
        let cmd = PlantCommand { m_cmd_b_am2: values.vec3(v.m_cmd), rw_torque_cmd_nm: values.real(v.rw_torque_cmd) };
        plant.step(h, &cmd);
        write_outputs(v, values, &plant.outputs());
        Ok(())
    }

    fn save_state(&self) -> Result<Vec<u8>, String> {
        encode(&self.plant)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.plant = decode(bytes)?;
        Ok(())
    }
}

export_fmi2!(PlantFmu);
