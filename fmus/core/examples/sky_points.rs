//! Sky and Earth-orientation values for tests/test_sky.py (checked there against ERFA and astropy).
//!
//! Reads lines `kind jd_utc args...` on stdin and prints one line of results per input line:
//! - `time jd_utc t_s dut1` -> `tt1 tt2 ut1_1 ut1_2 tai_minus_utc_s decimal_year`
//! - `c2t jd_utc t_s dut1 xp yp` -> the 9 elements of A_EN (row-major), IERS model, interpolated
//! - `c2t_full jd_utc t_s dut1 xp yp` -> the same from the full model at every call
//! - `sun jd_utc` / `moon jd_utc` -> `ux uy uz distance_m` (geocentric, GCRF)
//! - `illum x y z sx sy sz` -> illumination of a spacecraft at (x, y, z) by the Sun at (sx, sy, sz) [m]
//! - `bench` -> the cost per call of the public functions, in µs (run with --release)
//!
//! The epoch is `jd_utc` (UTC Julian date) and times are `t_s` seconds after it. A line that
//! cannot be evaluated prints `error <message>`.

use adcs_core::earth::{EarthModel, EarthOrientation, EarthOrientationCache};
use adcs_core::eclipse::illumination;
use adcs_core::ephemeris::{moon_r_n_m, sun_r_n_m, SunMoon};
use adcs_core::time::Epoch;
use adcs_core::Vector3;
use std::hint::black_box;
use std::io::{BufRead, Write};
use std::time::Instant;

fn nums(args: &[&str], n: usize) -> Result<Vec<f64>, String> {
    if args.len() != n {
        return Err(format!("expected {n} numbers, got {}", args.len()));
    }
    args.iter().map(|a| a.parse::<f64>().map_err(|e| format!("{a}: {e}"))).collect()
}

fn join(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(" ")
}

fn eval(line: &str) -> Result<String, String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let (kind, args) = words.split_first().ok_or("empty line")?;
    match *kind {
        "time" => {
            let a = nums(args, 3)?;
            let e = Epoch::from_jd_utc(a[0])?;
            let (tt, ut1) = (e.jd_tt(a[1]), e.jd_ut1(a[1], a[2]));
            Ok(join([tt.0, tt.1, ut1.0, ut1.1, e.tai_minus_utc_s(), e.decimal_year(a[1])]))
        }
        "c2t" | "c2t_full" => {
            let a = nums(args, 5)?;
            let eo = EarthOrientation::new(EarthModel::Iers, Epoch::from_jd_utc(a[0])?, a[2], a[3], a[4])?;
            let m =
                if *kind == "c2t" { eo.a_en(a[1], &mut EarthOrientationCache::default()) } else { eo.a_en_full(a[1]) };
            Ok(join(m.transpose().iter().copied()))
        }
        "sun" | "moon" => {
            let a = nums(args, 1)?;
            let jd_tt = Epoch::from_jd_utc(a[0])?.jd_tt(0.0);
            let r = if *kind == "sun" { sun_r_n_m(jd_tt) } else { moon_r_n_m(jd_tt) };
            let u = r.normalize();
            Ok(join([u.x, u.y, u.z, r.norm()]))
        }
        "illum" => {
            let a = nums(args, 6)?;
            Ok(join([illumination(&Vector3::new(a[0], a[1], a[2]), &Vector3::new(a[3], a[4], a[5]))]))
        }
        "bench" => Ok(bench()),
        other => Err(format!("unknown kind {other}")),
    }
}

/// Mean cost of `f` over `n` calls [µs].
fn time_us(n: usize, mut f: impl FnMut(usize)) -> f64 {
    let start = Instant::now();
    for i in 0..n {
        f(i);
    }
    start.elapsed().as_secs_f64() / n as f64 * 1e6
}

fn bench() -> String {
    let epoch = Epoch::default();
    let eo = EarthOrientation::new(EarthModel::Iers, epoch, 0.1, 1e-6, 1e-6).unwrap();
    let seed = EarthOrientation::seed();
    let mut cache = EarthOrientationCache::default();
    let mut out = Vec::new();
    // 0.1 s steps: one new node every 36 000 calls (amortized in this figure)
    let n = 2_000_000;
    let us = time_us(n, |i| {
        black_box(eo.a_en(black_box(i as f64 * 0.1), &mut cache));
    });
    out.push(format!("a_en_interpolated_us {us:.4}"));
    let us = time_us(200, |i| {
        black_box(eo.a_en(black_box(i as f64 * 3600.0), &mut EarthOrientationCache::default()));
    });
    out.push(format!("a_en_two_new_nodes_us {us:.2}"));
    let us = time_us(2000, |i| {
        black_box(eo.a_en_full(black_box(i as f64 * 10.0)));
    });
    out.push(format!("a_en_full_us {us:.2}"));
    let us = time_us(n, |i| {
        black_box(seed.a_en(black_box(i as f64 * 0.1), &mut cache));
    });
    out.push(format!("a_en_seed_us {us:.4}"));
    let jd = |i: usize| epoch.jd_tt(i as f64 * 0.5);
    let us = time_us(200_000, |i| {
        black_box(sun_r_n_m(black_box(jd(i))));
    });
    out.push(format!("sun_us {us:.3}"));
    let us = time_us(200_000, |i| {
        black_box(moon_r_n_m(black_box(jd(i))));
    });
    out.push(format!("moon_us {us:.3}"));
    let us = time_us(200_000, |i| {
        black_box(SunMoon::at(black_box(jd(i))));
    });
    out.push(format!("sun_moon_at_us {us:.3}"));
    let r_sun = sun_r_n_m(epoch.jd_tt(0.0));
    let s = -r_sun.normalize();
    let perp = s.cross(&Vector3::z()).normalize();
    let lit = perp * 7000e3;
    let us = time_us(n, |_| {
        black_box(illumination(black_box(&lit), black_box(&r_sun)));
    });
    out.push(format!("illumination_sunlit_us {us:.4}"));
    // in penumbra: at the shadow's edge, angle b from the anti-Sun direction
    let b = (6378.137e3_f64 / 7000e3).asin();
    let pen = (s * b.cos() + perp * b.sin()) * 7000e3;
    assert!(illumination(&pen, &r_sun) > 0.0 && illumination(&pen, &r_sun) < 1.0);
    let us = time_us(n, |_| {
        black_box(illumination(black_box(&pen), black_box(&r_sun)));
    });
    out.push(format!("illumination_penumbra_us {us:.4}"));
    let us = time_us(200_000, |i| {
        black_box(Epoch::from_jd_utc(black_box(2_461_034.5 + i as f64 * 1e-3)).unwrap());
    });
    out.push(format!("epoch_from_jd_utc_us {us:.3}"));
    let us = time_us(200_000, |i| {
        black_box(epoch.jd_ut1(black_box(i as f64), 0.1));
    });
    out.push(format!("jd_ut1_us {us:.3}"));
    let us = time_us(200_000, |i| {
        black_box(epoch.decimal_year(black_box(i as f64)));
    });
    out.push(format!("decimal_year_us {us:.3}"));
    out.join(" ")
}

fn main() {
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout());
    for line in stdin.lock().lines() {
        let line = line.expect("stdin");
        if line.trim().is_empty() {
            continue;
        }
        match eval(&line) {
            Ok(s) => writeln!(out, "{s}"),
            Err(e) => writeln!(out, "error {e}"),
        }
        .expect("stdout");
    }
}
