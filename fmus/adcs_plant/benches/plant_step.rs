//! Cost of one 0.1 s plant step (the default communication step), release build.
//!
//! `cargo bench -p adcs_plant --bench plant_step`

#![allow(clippy::field_reassign_with_default)]

use adcs_plant::{Plant, PlantCommand, PlantParams};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;

fn bench_step(c: &mut Criterion) {
    // Mission-like: default scenario (tilted field, gravity gradient, residual dipole), with a
    // magnetorquer and a wheel command, so every torque reads the environment at every stage.
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(12.0, -7.5, 3.0), rw_torque_cmd_nm: 1e-3 };
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    c.bench_function("plant_step_0.1s_default_scenario", |b| {
        b.iter(|| {
            plant.step(black_box(0.1), black_box(&cmd));
            black_box(plant.outputs().omega_bn_b_rad_s)
        })
    });

    // Torque-free: no environment inside the step (evaluated once at its end for the outputs).
    let mut p = PlantParams::default();
    p.gravity_gradient = false;
    p.residual_dipole = false;
    let mut plant = Plant::new(p).unwrap();
    let zero = PlantCommand::default();
    c.bench_function("plant_step_0.1s_torque_free", |b| {
        b.iter(|| {
            plant.step(black_box(0.1), black_box(&zero));
            black_box(plant.outputs().omega_bn_b_rad_s)
        })
    });

    // The outputs alone (what the glue calls after each step).
    let plant = Plant::new(PlantParams::default()).unwrap();
    c.bench_function("plant_outputs", |b| b.iter(|| black_box(black_box(&plant).outputs())));
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
