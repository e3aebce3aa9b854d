//! Prints the torque-free accuracy figures quoted in the README ("Integration and accuracy"):
//! drift of |H|, H_N and E_kin, and the DCM orthonormality, over 3 orbits at a 0.1 s
//! communication step; then the same drift for classical RK4 at several steps, to show why the
//! plant uses RK4 at 0.1 s (and what RK6 would give).
//!
//! `cargo run --release -p adcs_plant --example accuracy_report`

#![allow(clippy::field_reassign_with_default)]

use adcs_core::attitude::orthonormality_error;
use adcs_plant::dynamics::{
    keep_orthonormal, BodyState, ExplicitRk, HeldInputs, MassProperties, RK4_CLASSIC, RK6_BUTCHER,
};
use adcs_plant::environment::EnvironmentModel;
use adcs_plant::torques::ExternalTorques;
use adcs_plant::{Plant, PlantCommand, PlantParams};
use nalgebra::Vector3;

const DURATION_S: f64 = 17_030.0;
const COMM_STEP_S: f64 = 0.1;

#[derive(Default, Debug)]
struct Drift {
    h_abs: f64,
    h_vec: f64,
    e: f64,
    ortho: f64,
    det: f64,
}

fn torque_free(omega0: Vector3<f64>) -> PlantParams {
    let mut p = PlantParams::default();
    p.gravity_gradient = false;
    p.residual_dipole = false;
    p.omega0_bn_b_rad_s = omega0;
    p
}

fn run_plant(p: PlantParams) -> (Drift, f64, u64) {
    let mut plant = Plant::new(p).unwrap();
    let o0 = plant.outputs();
    let (h0, e0) = (o0.h_total_n_nms, o0.e_kin_j);
    let mut d = Drift::default();
    let n = (DURATION_S / COMM_STEP_S).round() as usize;
    let start = std::time::Instant::now();
    for _ in 0..n {
        plant.step(COMM_STEP_S, &PlantCommand::default());
        let o = plant.outputs();
        d.h_abs = d.h_abs.max((o.h_total_n_nms.norm() - h0.norm()).abs() / h0.norm());
        d.h_vec = d.h_vec.max((o.h_total_n_nms - h0).norm() / h0.norm());
        d.e = d.e.max((o.e_kin_j - e0).abs() / e0);
        d.ortho = d.ortho.max(orthonormality_error(&o.a_bn));
        d.det = d.det.max((o.a_bn.determinant() - 1.0).abs());
    }
    (d, start.elapsed().as_secs_f64(), plant.orthonormalisation_count())
}

fn run_method<const S: usize, const K: usize>(m: &ExplicitRk<S, K>, h: f64, omega0: Vector3<f64>) -> Drift {
    let p = torque_free(omega0);
    let mass = MassProperties::new(&p.inertia_b_kg_m2, p.rw_inertia_kg_m2);
    let env = EnvironmentModel::new(&p).unwrap().at(0.0);
    let torques = ExternalTorques { gravity_gradient: false, residual_dipole_b_am2: None };
    let u = HeldInputs { torques: &torques, m_applied_b_am2: Vector3::zeros(), rw_torque_nm: 0.0 };
    let mut s = BodyState { a_bn: p.a0_bn, omega_bn_b_rad_s: omega0, h_rw_nms: 0.0 };
    let (h0, e0) = (mass.momentum_n_nms(&s), mass.kinetic_energy_j(&s));
    let mut d = Drift::default();
    let n = (DURATION_S / h).round() as usize;
    for _ in 0..n {
        s = m.step(&mass, &s, h, &[&env; K], &u);
        keep_orthonormal(&mut s.a_bn);
        let hn = mass.momentum_n_nms(&s);
        d.h_abs = d.h_abs.max((hn.norm() - h0.norm()).abs() / h0.norm());
        d.h_vec = d.h_vec.max((hn - h0).norm() / h0.norm());
        d.e = d.e.max((mass.kinetic_energy_j(&s) - e0).abs() / e0);
    }
    d
}

fn main() {
    let w = 0.08 * 3f64.sqrt();
    let cases = [
        ("default ω0 = [0.08, 0.08, 0.08]", Vector3::new(0.08, 0.08, 0.08)),
        ("near X (intermediate)", Vector3::new(w, 1e-3, 1e-3)),
        ("near Y (major)", Vector3::new(1e-3, w, 1e-3)),
        ("near Z (minor)", Vector3::new(1e-3, 1e-3, w)),
        ("fast tumble |ω| = 0.5 rad/s", Vector3::new(1.0, 1.0, 1.0) * (0.5 / 3f64.sqrt())),
    ];
    println!(
        "Plant (RK4, h_max_internal = {} s), torque-free, 0.1 s steps over {DURATION_S} s:",
        adcs_plant::DEFAULT_H_MAX_INTERNAL_S
    );
    println!(
        "{:34} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8} {:>7}",
        "case", "|H| rel", "H_N rel", "E rel", "‖AAᵀ−I‖", "|det−1|", "wall s", "ortho#"
    );
    for (name, w0) in cases {
        let (d, wall, northo) = run_plant(torque_free(w0));
        println!(
            "{name:34} {:10.2e} {:10.2e} {:10.2e} {:10.2e} {:10.2e} {wall:8.3} {northo:7}",
            d.h_abs, d.h_vec, d.e, d.ortho, d.det
        );
    }
    println!("\nSame case (default ω0), method and step compared (max relative drift over {DURATION_S} s):");
    println!("{:24} {:>8} {:>10} {:>10} {:>10}", "method", "h [s]", "|H| rel", "H_N rel", "E rel");
    for h in [0.2, 0.1, 0.05] {
        let d = run_method(&RK6_BUTCHER, h, cases[0].1);
        println!("{:24} {h:8} {:10.2e} {:10.2e} {:10.2e}", RK6_BUTCHER.name, d.h_abs, d.h_vec, d.e);
    }
    for h in [0.1, 0.05, 0.025, 0.0125] {
        let d = run_method(&RK4_CLASSIC, h, cases[0].1);
        println!("{:24} {h:8} {:10.2e} {:10.2e} {:10.2e}", RK4_CLASSIC.name, d.h_abs, d.h_vec, d.e);
    }

    // Whole default scenario (all torques, tilted field) with a constant command: wall time.
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(12.0, -7.5, 3.0), rw_torque_cmd_nm: 1e-3 };
    let start = std::time::Instant::now();
    for _ in 0..(DURATION_S / COMM_STEP_S).round() as usize {
        plant.step(COMM_STEP_S, &cmd);
        std::hint::black_box(plant.outputs());
    }
    println!("\nDefault scenario with torques, 170 300 steps + outputs: {:.3} s wall", start.elapsed().as_secs_f64());
}
