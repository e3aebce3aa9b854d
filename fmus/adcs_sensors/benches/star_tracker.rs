//! Cost of one star-tracker update with the sky index against the brute-force scan, of the ideal
//! and the real head while tracking, of the bare "4 brightest in a 30° cone" query both ways, and
//! of one 0.1 s `Sensors::advance` (ideal and real).
//! Run: `cargo bench -p adcs_sensors --bench star_tracker`.

use adcs_core::quaternion::Quat;
use adcs_sensors::star_tracker::{perturb_direction, Selection};
use adcs_sensors::{
    noise, Catalogue, ConeCache, MagParams, Sensors, StarGeometry, StarOutput, StarTracker, StarTrackerParams,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Matrix3, Vector3, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::sync::Arc;

fn attitudes(n: usize) -> Vec<Matrix3<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..n)
        .map(|_| {
            let q = Vector4::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            Quat(q).normalized().to_dcm()
        })
        .collect()
}

/// 1024 attitudes along a slew about a fixed axis, `step_deg` apart.
fn slew(step_deg: f64) -> Vec<Matrix3<f64>> {
    (0..1024)
        .map(|k| {
            adcs_core::attitude::dcm_from_rotation_vector(
                &(Vector3::new(0.6, -0.5, 0.62).normalize() * (step_deg * k as f64).to_radians()),
            )
        })
        .collect()
}

/// Today's update, the tracker before issue 17 (`StarTracker::measure` at 04182e6), copied from
/// public pieces so that the ratio of the new heads to it is measured in one run: cone cache →
/// the 4 brightest → 8 draws → isotropic perturbation → outputs (no status, no quaternion).
struct TodayTracker {
    a_sb: Matrix3<f64>,
    rng: ChaCha8Rng,
    cache: ConeCache,
    out: StarOutput,
}

impl TodayTracker {
    fn new(seed: u64) -> Self {
        let p = StarTrackerParams::ideal();
        TodayTracker {
            a_sb: adcs_core::attitude::dcm_from_rotation_vector(&p.misalignment_rad),
            rng: noise::stream(seed, noise::Source::StarTrackerNoise),
            cache: ConeCache::default(),
            out: StarOutput::default(),
        }
    }

    fn measure(&mut self, a_bn: &Matrix3<f64>, catalogue: &Catalogue) {
        let (half_fov, vmag_limit, sigma) = (30f64.to_radians(), 6.0, (10.0 / 3600.0f64).to_radians());
        let a_sn = self.a_sb * a_bn;
        let boresight_n = Vector3::new(a_sn[(2, 0)], a_sn[(2, 1)], a_sn[(2, 2)]);
        let mut picked = [0usize; 4];
        let n = catalogue.brightest_in_cone_cached(&mut self.cache, &boresight_n, half_fov, vmag_limit, &mut picked);
        let mut w = [0.0f64; 8];
        for x in w.iter_mut() {
            *x = noise::std_normal(&mut self.rng);
        }
        let seq = self.out.seq.wrapping_add(1);
        self.out = StarOutput { n, seq, ..StarOutput::default() };
        for (slot, &k) in picked[..n].iter().enumerate() {
            let star = &catalogue.stars()[k];
            let s_s = a_sn * star.v_n;
            self.out.s_b[slot] = perturb_direction(&s_s, sigma, w[2 * slot], w[2 * slot + 1]);
            self.out.v_n[slot] = star.v_n;
            self.out.id[slot] = star.id;
            self.out.vmag[slot] = star.vmag;
        }
    }
}

fn bench(c: &mut Criterion) {
    let cat = Arc::new(Catalogue::from_embedded_source().unwrap());
    let atts = attitudes(1024);
    star_tracker_update(c, &cat, &atts);
    brightest4_in_30deg_cone(c, &cat, &atts);
    magnetometer_sample(c);
    sensors_advance(c, &cat);
}

/// One star-tracker update of the seed's ideal head at random attitudes, indexed and brute force,
/// and indexed while tracking; then the ideal and the real head while tracking through the cone
/// cache (the FMU's path), in one run so that their ratio is measured under the same load.
fn star_tracker_update(c: &mut Criterion, cat: &Catalogue, atts: &[Matrix3<f64>]) {
    let mut group = c.benchmark_group("star_tracker_update");
    let g0 = StarGeometry::default();
    for (name, sel) in [("indexed", Selection::Indexed), ("brute_force", Selection::BruteForce)] {
        let mut st = StarTracker::new(StarTrackerParams::ideal(), 7).unwrap();
        let mut k = 0usize;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                st.measure(black_box(&atts[k]), &g0, 0.0, cat, sel);
                black_box(st.output().n)
            })
        });
    }
    // Tracking: consecutive updates at neighbouring attitudes (a 1°/s slew sampled at
    // 5 Hz), as in a simulation, where the index cells stay in cache.
    let slew = slew(0.2);
    let mut st = StarTracker::new(StarTrackerParams::ideal(), 7).unwrap();
    let mut k = 0usize;
    group.bench_function("indexed_tracking", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            st.measure(black_box(&slew[k]), &g0, 0.0, cat, Selection::Indexed);
            black_box(st.output().n)
        })
    });
    // The FMU's path (cone cache), ideal and real. The real head: at 1°/s about the slew axis
    // (smear), aberration on, with its exclusions off so that every update outputs its stars (the
    // dearest path: occultation tests, the filtered scan when the Earth hides a star of the 4,
    // aberration, smear, q-method); and with the default exclusions (the statuses of the slew).
    let rate = Vector3::new(0.6, -0.5, 0.62).normalize() * 1f64.to_radians();
    let g_slew = StarGeometry { omega_bn_b_rad_s: rate, ..StarGeometry::default() };
    let no_exclusion = StarTrackerParams {
        sun_exclusion_rad: 0.0,
        earth_exclusion_rad: 0.0,
        moon_exclusion_rad: 0.0,
        ..StarTrackerParams::default()
    };
    // A clear sky: over the north pole, the boresight circling 20° from +Z_N at 1°/s (0.2° per
    // update), the Sun and the Moon on the equator: the real head tracks at every update (the
    // path of every tracking update in a mission: conditions, the 4 brightest and their
    // occultation tests, aberration, smear, q-method), as the ideal head does.
    let tilt = adcs_core::attitude::dcm_from_rotation_vector(&Vector3::new(20f64.to_radians(), 0.0, 0.0));
    let circle: Vec<Matrix3<f64>> = (0..1024)
        .map(|k| tilt * adcs_core::attitude::dcm_from_rotation_vector(&(Vector3::z() * (0.2 * k as f64).to_radians())))
        .collect();
    let g_clear = StarGeometry {
        r_n_m: Vector3::new(0.0, 0.0, 7000e3),
        sun_n: Vector3::x(),
        moon_n: -Vector3::x(),
        omega_bn_b_rad_s: Vector3::new(0.0, 0.34, 0.94).normalize() * 1f64.to_radians(),
        ..StarGeometry::default()
    };
    for (name, atts) in [("today_cached_tracking", &slew), ("today_cached_tracking_clear_sky", &circle)] {
        let mut st = TodayTracker::new(7);
        let mut k = 0usize;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                st.measure(black_box(&atts[k]), cat);
                black_box(st.out.n)
            })
        });
    }
    for (name, params, atts, g) in [
        ("ideal_cached_tracking", StarTrackerParams::ideal(), &slew, &g_slew),
        ("real_cached_tracking_no_exclusion", no_exclusion, &slew, &g_slew),
        ("real_cached_tracking", StarTrackerParams::default(), &slew, &g_slew),
        ("ideal_cached_tracking_clear_sky", StarTrackerParams::ideal(), &circle, &g_clear),
        ("real_cached_tracking_clear_sky", StarTrackerParams::default(), &circle, &g_clear),
    ] {
        let mut st = StarTracker::new(params, 7).unwrap();
        let mut k = 0usize;
        let mut t = 0.0;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) & 1023;
                t += 0.2;
                st.measure(black_box(&atts[k]), g, t, cat, Selection::Cached);
                black_box(st.output().n)
            })
        });
        if name.ends_with("clear_sky") {
            assert_eq!(st.output().n, 4, "{name}: status {}", st.output().status);
        }
    }
    group.finish();
}

/// The bare "4 brightest in a 30° cone" query, indexed and brute force.
fn brightest4_in_30deg_cone(c: &mut Criterion, cat: &Catalogue, atts: &[Matrix3<f64>]) {
    let mut group = c.benchmark_group("brightest4_in_30deg_cone");
    let bores: Vec<Vector3<f64>> = atts.iter().map(|a| a.row(2).transpose()).collect();
    let r = 30f64.to_radians();
    let mut k = 0usize;
    group.bench_function("indexed", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            let mut out = [0usize; 4];
            black_box(cat.brightest_in_cone(black_box(&bores[k]), r, 6.0, &mut out))
        })
    });
    group.bench_function("brute_force", |b| {
        b.iter(|| {
            k = (k + 1) & 1023;
            let mut out = [0usize; 4];
            black_box(cat.brightest_in_cone_brute_force(black_box(&bores[k]), r, 6.0, &mut out))
        })
    });
    group.finish();
}

/// One magnetometer sample with the default error sources (13 Gauss–Markov processes per axis
/// for the pink noise).
fn magnetometer_sample(c: &mut Criterion) {
    let mut mag = adcs_sensors::Magnetometer::new(MagParams::default(), 3).unwrap();
    let b_mag = Vector3::new(2e-5, -1.5e-5, 3e-5);
    let mut j = 0u64;
    c.bench_function("magnetometer_sample", |b| {
        b.iter(|| {
            j += 1;
            mag.advance_to(j as f64 * 0.1, black_box(&b_mag));
            black_box(mag.output().seq)
        })
    });
}

/// One 0.1 s communication step with the default sensors: 1 magnetometer sample and, every
/// other step, 1 star-tracker update, along a 1°/s slew; the ideal head and the real one.
fn sensors_advance(c: &mut Criterion, cat: &Arc<Catalogue>) {
    let slew = slew(0.1);
    let b_b = Vector3::new(2e-5, -1.5e-5, 3e-5);
    let rate = Vector3::new(0.6, -0.5, 0.62).normalize() * 1f64.to_radians();
    let g = StarGeometry { omega_bn_b_rad_s: rate, ..StarGeometry::default() };
    for (name, st) in [
        ("sensors_advance_0.1s", StarTrackerParams::ideal()),
        ("sensors_advance_0.1s_real", StarTrackerParams::default()),
    ] {
        let mut s = Sensors::new(MagParams::default(), st, 3, cat.clone()).unwrap();
        s.initial_sample_with(0.0, &slew[0], &b_b, &g);
        let mut i = 0u64;
        c.bench_function(name, |b| {
            b.iter(|| {
                let t0 = i as f64 * 0.1;
                i += 1;
                let t1 = i as f64 * 0.1;
                s.advance_with(t0, t1, &slew[(i & 1023) as usize], &b_b, &g);
                black_box(s.mag().seq)
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
