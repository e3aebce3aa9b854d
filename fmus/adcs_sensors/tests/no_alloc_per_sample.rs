//! No heap allocation per sample: a counting global allocator (this test binary only)
//! sees zero allocations on this thread across 10 000 communication steps of 0.1 s
//! (10 000 magnetometer samples, 5 000 star-tracker updates), for the seed's ideal tracker and
//! for the real head along an orbit (every status, the occultation scan, aberration, smear and
//! the q-method on the way). Truth: the allocator count.

use adcs_core::alloc_count::{allocations_on_this_thread, CountingAllocator};
use adcs_sensors::{Catalogue, MagParams, Sensors, StarGeometry, StarTrackerParams};
use nalgebra::Vector3;
use std::sync::Arc;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A circular 500 km orbit in the X–Y plane of N, 0.5 s per degree (not physical: fast, so that
/// 1000 s sweep the Earth through the view), the rate slowly rising to 3°/s (above the limit).
fn geometry(i: usize) -> StarGeometry {
    let a = (i as f64 * 0.1 * 2.0).to_radians();
    let r = 6878e3;
    StarGeometry {
        r_n_m: Vector3::new(r * a.cos(), r * a.sin(), 0.0),
        v_n_m_s: Vector3::new(-7600.0 * a.sin(), 7600.0 * a.cos(), 0.0),
        omega_bn_b_rad_s: Vector3::new(1.0, -0.5, 0.2).normalize() * (3f64.to_radians() * (i % 3000) as f64 / 3000.0),
        ..StarGeometry::default()
    }
}

#[test]
fn advance_does_not_allocate() {
    let cat = Arc::new(Catalogue::from_embedded_source().unwrap());
    for st in [StarTrackerParams::ideal(), StarTrackerParams::default()] {
        let ideal = st.ideal;
        let mut s = Sensors::new(MagParams::default(), st, 1, cat.clone()).unwrap();
        let b = Vector3::new(2e-5, -1.5e-5, 3e-5);
        let attitude = |i: usize| {
            adcs_core::attitude::dcm_from_rotation_vector(&(Vector3::new(0.3, -0.2, 0.5) * (i as f64 * 1e-3)))
        };
        s.initial_sample_with(0.0, &attitude(0), &b, &geometry(0));
        let before = allocations_on_this_thread();
        assert!(before > 0, "the counting allocator is not active");
        let mut statuses = [0usize; 7];
        for i in 0..10_000 {
            s.advance_with(i as f64 * 0.1, (i + 1) as f64 * 0.1, &attitude(i), &b, &geometry(i));
            statuses[s.stars().status as usize] += 1;
        }
        let after = allocations_on_this_thread();
        assert_eq!(after - before, 0, "allocations during 10 000 steps (ideal: {ideal})");
        assert_eq!((s.mag().seq, s.stars().seq), (10_001, 5_001));
        if !ideal {
            // the run went through tracking, Earth, rate and acquisition
            for code in [0, 2, 4, 5] {
                assert!(statuses[code] > 0, "status {code} never seen: {statuses:?}");
            }
        }
    }
}
