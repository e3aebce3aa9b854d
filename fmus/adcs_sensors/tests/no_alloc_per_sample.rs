//! No heap allocation per sample: a counting global allocator (this test binary only)
//! sees zero allocations on this thread across 10 000 communication steps of 0.1 s
//! (10 000 magnetometer samples, 5 000 star-tracker updates). Truth: the allocator count.

use adcs_core::alloc_count::{allocations_on_this_thread, CountingAllocator};
use adcs_sensors::{Catalogue, MagParams, Sensors, StarTrackerParams};
use nalgebra::Vector3;
use std::sync::Arc;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn advance_does_not_allocate() {
    let cat = Arc::new(Catalogue::from_embedded_source().unwrap());
    let mut s = Sensors::new(MagParams::default(), StarTrackerParams::default(), 1, cat).unwrap();
    let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
    let attitude =
        |i: usize| adcs_core::attitude::dcm_from_rotation_vector(&(Vector3::new(0.3, -0.2, 0.5) * (i as f64 * 1e-3)));
    s.initial_sample(&attitude(0), &b);
    let before = allocations_on_this_thread();
    assert!(before > 0, "the counting allocator is not active");
    for i in 0..10_000 {
        s.advance(i as f64 * 0.1, (i + 1) as f64 * 0.1, &attitude(i), &b);
    }
    let after = allocations_on_this_thread();
    assert_eq!(after - before, 0, "allocations during 10 000 steps");
    assert_eq!((s.mag().seq, s.stars().seq), (10_001, 5_001));
}
