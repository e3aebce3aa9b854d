//! `Plant::step` and `Plant::outputs` never touch the heap (the brief's performance rule):
//! a counting global allocator sees zero allocations on this thread during 10 000 steps.

#![allow(clippy::field_reassign_with_default)]

use adcs_core::alloc_count::{allocations_on_this_thread, CountingAllocator};
use adcs_plant::{Plant, PlantCommand, PlantParams};
use nalgebra::Vector3;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Truth: the allocator's own count. Tolerance: exactly zero.
#[test]
fn step_and_outputs_do_not_allocate() {
    let mut p = PlantParams::default();
    p.h_rw0_nms = 17.9; // include the wheel-limit split
    let mut plant = Plant::new(p).unwrap();
    let cmd = PlantCommand { m_cmd_b_am2: Vector3::new(40.0, -3.0, 2.0), rw_torque_cmd_nm: 0.02 };
    let before = allocations_on_this_thread();
    let mut sink = 0.0;
    for k in 0..10_000 {
        plant.step(if k % 3 == 0 { 0.1 } else { 0.37 }, &cmd);
        sink += plant.outputs().e_kin_j;
    }
    let after = allocations_on_this_thread();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "heap allocations during step()/outputs()");
}
