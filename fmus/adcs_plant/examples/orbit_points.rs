//! Orbit points for the Python cross-checks (`tests/test_orbits.py`): reads commands on stdin,
//! one a line, and prints each result line with 17 significant digits, then `end`.
//!
//! ```text
//! j2 a_m e i_rad raan_rad argp_rad nu0_rad j2 t1_s t2_s ...     -> "t rx ry rz vx vy vz" (N, m, m/s)
//! sgp4_teme LINE1 | LINE2 | min1 min2 ...                       -> "min rx ry rz vx vy vz" (TEME)
//! sgp4_gcrf epoch_jd max_age_days | LINE1 | LINE2 | t1_s ...    -> "t rx ry rz vx vy vz" (GCRF)
//! teme2gcrf utc1 utc2 rx ry rz                                  -> "rx ry rz" (exact M, GCRF)
//! bench                                                         -> cost per call [ns]
//! ```
//!
//! A refusal prints `error MESSAGE`; an SGP4 failure at one time prints `t error MESSAGE`.
//! `cargo run --release -q -p adcs_plant --example orbit_points < commands`

use adcs_core::constants::R_EARTH_M;
use adcs_plant::orbit_j2::J2Orbit;
use adcs_plant::orbit_sgp4::{teme_to_gcrf_matrix, Sgp4Orbit, DEFAULT_EPOCH_JD_UTC};
use adcs_plant::OrbitElements;
use nalgebra::Vector3;
use std::hint::black_box;
use std::io::{BufRead, Write};
use std::time::Instant;

fn nums(words: &[&str]) -> Result<Vec<f64>, String> {
    words.iter().map(|w| w.parse::<f64>().map_err(|_| format!("not a number: {w:?}"))).collect()
}

fn row(out: &mut Vec<String>, t: f64, r: &Vector3<f64>, v: Option<&Vector3<f64>>) {
    let mut s = format!("{t:.16e}");
    for x in r.iter().chain(v.into_iter().flat_map(|v| v.iter())) {
        s.push_str(&format!(" {x:.16e}"));
    }
    out.push(s);
}

fn j2(words: &[&str]) -> Result<Vec<String>, String> {
    let x = nums(words)?;
    if x.len() < 7 {
        return Err("j2 needs a e i raan argp nu0 j2 and times".into());
    }
    let el = OrbitElements { a_m: x[0], e: x[1], i_rad: x[2], raan_rad: x[3], argp_rad: x[4], nu0_rad: x[5] };
    let mut orbit = J2Orbit::new(&el, x[6], R_EARTH_M)?;
    let mut out = Vec::new();
    for &t in &x[7..] {
        let s = orbit.propagate_to(t);
        row(&mut out, t, &s.r_n_m, Some(&s.v_n_m_s));
    }
    Ok(out)
}

fn split3(rest: &str) -> Result<Vec<&str>, String> {
    let parts: Vec<&str> = rest.split('|').map(str::trim).collect();
    if parts.len() < 3 {
        return Err("expected fields separated by '|'".into());
    }
    Ok(parts)
}

fn sgp4_teme(rest: &str) -> Result<Vec<String>, String> {
    let p = split3(rest)?;
    let orbit = Sgp4Orbit::new(p[0], p[1], DEFAULT_EPOCH_JD_UTC, f64::INFINITY)?;
    let mut out = Vec::new();
    for m in nums(&p[2].split_whitespace().collect::<Vec<_>>())? {
        match orbit.teme_at_minutes(m) {
            Ok((r, v)) => row(&mut out, m, &r, Some(&v)),
            Err(e) => out.push(format!("{m:.16e} error {e}")),
        }
    }
    Ok(out)
}

fn sgp4_gcrf(rest: &str) -> Result<Vec<String>, String> {
    let p: Vec<&str> = rest.split('|').map(str::trim).collect();
    if p.len() < 4 {
        return Err("sgp4_gcrf needs epoch_jd max_age_days | LINE1 | LINE2 | times".into());
    }
    let head = nums(&p[0].split_whitespace().collect::<Vec<_>>())?;
    if head.len() != 2 {
        return Err("sgp4_gcrf needs epoch_jd and max_age_days".into());
    }
    let mut orbit = Sgp4Orbit::new(p[1], p[2], head[0], head[1])?;
    let mut out = Vec::new();
    for t in nums(&p[3].split_whitespace().collect::<Vec<_>>())? {
        match orbit.state_at(t) {
            Ok(s) => row(&mut out, t, &s.r_n_m, Some(&s.v_n_m_s)),
            Err(e) => out.push(format!("{t:.16e} error {e}")),
        }
    }
    Ok(out)
}

fn teme2gcrf(words: &[&str]) -> Result<Vec<String>, String> {
    let x = nums(words)?;
    if x.len() != 5 {
        return Err("teme2gcrf needs utc1 utc2 rx ry rz".into());
    }
    let m = teme_to_gcrf_matrix(x[0], x[1])?;
    let mut out = Vec::new();
    row(&mut out, x[0] + x[1], &(m * Vector3::new(x[2], x[3], x[4])), None);
    Ok(out)
}

/// Mean time of `f` over `n` calls [ns].
fn time_ns(n: u32, mut f: impl FnMut(u32)) -> f64 {
    let start = Instant::now();
    for k in 0..n {
        f(k);
    }
    start.elapsed().as_secs_f64() * 1e9 / n as f64
}

fn bench() -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let el = adcs_plant::PlantParams::default().orbit;
    let orbit = J2Orbit::earth(&el)?;
    let r = Vector3::new(6.9e6, 1.0e5, 2.0e5);
    out.push(format!(
        "j2_acceleration_ns {:.1}",
        time_ns(10_000_000, |k| {
            black_box(orbit.acceleration_n_m_s2(black_box(&(r * (1.0 + k as f64 * 1e-12)))));
        })
    ));
    let mut o = orbit;
    out.push(format!(
        "j2_propagate_to_0.1s_steps_ns {:.1}",
        time_ns(1_000_000, |k| {
            black_box(o.propagate_to(black_box(k as f64 * 0.1)));
        })
    ));
    let period = orbit.period_s();
    out.push(format!(
        "j2_cold_start_one_orbit_ns {:.1}",
        time_ns(2000, |_| {
            let mut o = orbit;
            black_box(o.propagate_to(black_box(period)));
        })
    ));
    let iss = (
        "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927",
        "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537",
    );
    let molniya = (
        "1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
        "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656",
    );
    let geo = (
        "1 24208U 96044A   06177.04061740 -.00000094  00000-0  10000-3 0  1600",
        "2 24208   3.8536  80.0121 0026640 311.0977  48.3000  1.00778054 36119",
    );
    let cases = [
        ("near_earth_iss_1d", iss, 1.0),
        ("deep_molniya_12h_1d", molniya, 1.0),
        ("deep_molniya_12h_10d", molniya, 10.0),
        ("deep_geo_24h_1d", geo, 1.0),
        ("deep_geo_24h_10d", geo, 10.0),
    ];
    for (name, (l1, l2), days) in cases {
        // t = 0 `days` after the TLE epoch
        let jd = Sgp4Orbit::new(l1, l2, DEFAULT_EPOCH_JD_UTC, f64::INFINITY)?.tle_epoch_jd_utc();
        let mut s = Sgp4Orbit::new(l1, l2, jd + days, 30.0)?;
        out.push(format!(
            "sgp4_teme_{name}_ns {:.1}",
            time_ns(200_000, |k| {
                black_box(s.state_teme_at(black_box(k as f64 * 0.1)).ok());
            })
        ));
        out.push(format!(
            "sgp4_gcrf_state_at_{name}_0.1s_steps_ns {:.1}",
            time_ns(200_000, |k| {
                black_box(s.state_at(black_box(k as f64 * 0.1)).ok());
            })
        ));
    }
    out.push(format!(
        "teme_to_gcrf_exact_ns {:.1}",
        time_ns(20_000, |k| {
            black_box(teme_to_gcrf_matrix(DEFAULT_EPOCH_JD_UTC, black_box(k as f64 * 1e-3)).ok());
        })
    ));
    Ok(out)
}

fn run(line: &str) -> Result<Vec<String>, String> {
    let line = line.trim();
    let (cmd, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    let words: Vec<&str> = rest.split_whitespace().collect();
    match cmd {
        "j2" => j2(&words),
        "sgp4_teme" => sgp4_teme(rest),
        "sgp4_gcrf" => sgp4_gcrf(rest),
        "teme2gcrf" => teme2gcrf(&words),
        "bench" => bench(),
        _ => Err(format!("unknown command {cmd:?}")),
    }
}

fn main() {
    let stdin = std::io::stdin();
    let mut stdout = std::io::stdout().lock();
    for line in stdin.lock().lines() {
        let line = line.expect("stdin");
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        match run(&line) {
            Ok(rows) => {
                for r in rows {
                    writeln!(stdout, "{r}").unwrap();
                }
            }
            Err(e) => writeln!(stdout, "error {e}").unwrap(),
        }
        writeln!(stdout, "end").unwrap();
    }
}
