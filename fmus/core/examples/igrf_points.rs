//! IGRF-14 at given points, for tests/test_igrf.py (comparison with ppigrf).
//!
//! Reads lines `decimal_year r_m colat_rad lon_rad degree` (geocentric spherical, r in metres) on
//! stdin and prints `B_r B_theta B_phi` [nT] (17 significant digits) per line, from
//! `adcs_core::igrf`. An invalid line stops the program with its reason (exit status 1).
//!
//! `--bench [calls]`: times `calls` (default 1e6) evaluations at degree 13 instead, and counts
//! the heap allocations made during them (must be 0).
//!
//! `cargo run --release -q -p adcs_core --example igrf_points [-- --bench]`

use adcs_core::igrf::Igrf;
use std::alloc::{GlobalAlloc, Layout, System};
use std::io::{BufRead, BufWriter, Write};
use std::sync::atomic::{AtomicU64, Ordering};

/// The system allocator, counting allocations (for `--bench`).
struct Counting;
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn parse_line(line: &str) -> Result<(f64, f64, f64, f64, usize), String> {
    let w: Vec<&str> = line.split_whitespace().collect();
    if w.len() != 5 {
        return Err(format!("expected 5 fields (decimal_year r_m colat_rad lon_rad degree), got {}", w.len()));
    }
    let f = |s: &str| s.parse::<f64>().map_err(|e| format!("{s:?}: {e}"));
    let degree = w[4].parse::<usize>().map_err(|e| format!("degree {:?}: {e}", w[4]))?;
    Ok((f(w[0])?, f(w[1])?, f(w[2])?, f(w[3])?, degree))
}

fn bench(calls: usize) {
    let model = Igrf::at_decimal_year(2024.5, 13).expect("a valid date");
    // points on a 7000 km sphere, spread over latitude and longitude
    let points: Vec<(f64, f64, f64)> =
        (0..1000).map(|i| (7000e3, std::f64::consts::PI * (i as f64 + 0.5) / 1000.0, 0.7 * i as f64)).collect();
    let mut sum = 0.0;
    model.field_spherical(7000e3, 1.0, 1.0); // first use: the table is parsed here
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let start = std::time::Instant::now();
    for i in 0..calls {
        let (r, t, p) = points[i % points.len()];
        let b = model.field_spherical(std::hint::black_box(r), std::hint::black_box(t), p);
        sum += b[0] + b[1] + b[2];
    }
    let elapsed = start.elapsed();
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    std::hint::black_box(sum);
    println!(
        "{calls} calls of field_spherical at degree 13: {:.1} ns per call; {allocations} heap allocations",
        elapsed.as_secs_f64() / calls as f64 * 1e9
    );
    if allocations != 0 {
        std::process::exit(1);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--bench") {
        let calls = args.get(1).map_or(Ok(1_000_000), |s| s.parse::<usize>());
        match calls {
            Ok(calls) if calls > 0 => bench(calls),
            _ => {
                eprintln!("--bench takes a positive number of calls");
                std::process::exit(2);
            }
        }
        return;
    }
    let stdin = std::io::stdin();
    let mut out = BufWriter::new(std::io::stdout().lock());
    // consecutive lines of the same date and degree share their coefficients
    let mut cached: Option<Igrf> = None;
    for (i, line) in stdin.lock().lines().enumerate() {
        let line = line.expect("stdin readable");
        if line.trim().is_empty() {
            continue;
        }
        let result = parse_line(&line).and_then(|(year, r_m, colat_rad, lon_rad, degree)| {
            let model = match cached.take() {
                Some(m) if m.decimal_year() == year && m.degree() == degree => m,
                _ => Igrf::at_decimal_year(year, degree)?,
            };
            let b = model.field_spherical(r_m, colat_rad, lon_rad);
            cached = Some(model);
            Ok(b)
        });
        match result {
            Ok([b_r, b_t, b_p]) => writeln!(out, "{b_r:.16e} {b_t:.16e} {b_p:.16e}").expect("stdout writable"),
            Err(e) => {
                out.flush().ok();
                eprintln!("igrf_points: line {}: {e}", i + 1);
                std::process::exit(1);
            }
        }
    }
    out.flush().expect("stdout writable");
}
