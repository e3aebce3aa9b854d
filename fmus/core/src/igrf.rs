//! The International Geomagnetic Reference Field, 14th generation (IGRF-14), degree 1 to 13
//! (issue 16).
//!
//! **Source.** The coefficients are IAGA Working Group V-MOD's IGRF-14 (finalised November 2024;
//! International Association of Geomagnetism and Aeronomy, IGRF-14, Zenodo,
//! <https://doi.org/10.5281/zenodo.14012302>; summary paper Alken et al., "International
//! Geomagnetic Reference Field: the fourteenth generation", Earth, Planets and Space), file
//! `data/IGRF14.shc` embedded at compile time (`include_str!`, copied unchanged from the PyPI
//! package ppigrf 2.1.0; origin and SHA-256 in `data/README.md`) and parsed when an [`Igrf`] is
//! made (≈ 0.1 ms, at a unit's set-up; no static cache: the libraries hold no mutable global
//! data, tests/test_binaries.py).
//!
//! **Model.** The internal field is `B = −∇V` with the potential
//!
//! ```text
//! V(r, θ, φ) = a Σ_{n=1..N} (a/r)^(n+1) Σ_{m=0..n} (g_n^m cos mφ + h_n^m sin mφ) P_n^m(cos θ)
//! ```
//!
//! `a = 6371.2 km` ([`R_FIELD_REF_M`]), `P_n^m` the Schmidt semi-normalised associated Legendre
//! functions (no Condon–Shortley phase), hence
//!
//! ```text
//! B_r =  Σ (n+1) (a/r)^(n+2) Σ (g cos mφ + h sin mφ) P_n^m
//! B_θ = −Σ       (a/r)^(n+2) Σ (g cos mφ + h sin mφ) dP_n^m/dθ
//! B_φ =  Σ       (a/r)^(n+2) Σ m (g sin mφ − h cos mφ) P_n^m / sin θ
//! ```
//!
//! **Frames.** Geocentric spherical coordinates of the Earth-fixed frame (ITRF): `r` the distance
//! from the Earth's centre, `θ` the geocentric colatitude (0 at the north pole, π at the south
//! pole), `φ` the east longitude; components `B_r` (up, radial), `B_θ` (south), `B_φ` (east).
//! [`Igrf::field_itrf_t`] gives the same field in ITRF Cartesian axes (X to the Greenwich
//! meridian on the equator, Z to the north pole). Not geodetic: no ellipsoid anywhere.
//!
//! **Time.** The main-field models are given every 5 years from 1900.0 to 2025.0 (degree 10 up to
//! 1995, 13 from 2000; the missing coefficients are zero). Between epochs the coefficients are
//! interpolated linearly in decimal years; after 2025.0 they are extrapolated with the secular
//! variation (SV) of IGRF-14, `(c₂₀₃₀ − c₂₀₂₅)/5` per year from the file's last column (the
//! predicted 2030 coefficients, i.e. 2025 + 5 SV; the SV stops at degree 8). The model is valid
//! from 1900.0 to 2030.0; this module extrapolates linearly up to 2035.0 (the caller warns beyond
//! 2030.0) and refuses dates outside [1900.0, 2035.0]. The models up to 2020.0 are definitive
//! (DGRF), 2025.0 is not yet. Which calendar turns a date into a decimal year is the caller's.
//!
//! **Evaluation.** The Legendre functions come from recursions in the degree `n` at fixed order
//! `m`, which never divide by `sin θ`: with `x = cos θ`, `s = sin θ` and `Q_n^m = P_n^m / s`
//! (`m ≥ 1`, a polynomial in `x` times `s^(m−1)`, finite at the poles),
//!
//! ```text
//! Q_1^1 = 1,  Q_m^m = √((2m−1)/(2m)) s Q_{m−1}^{m−1}                                (m ≥ 2)
//! Q_n^m = [(2n−1) x Q_{n−1}^m − √((n−1)²−m²) Q_{n−2}^m] / √(n²−m²)                  (n > m)
//! P_n^m = s Q_n^m,    dP_n^m/dθ = n x Q_n^m − √(n²−m²) Q_{n−1}^m                    (m ≥ 1)
//! ```
//!
//! (the last from `sin θ dP_n^m/dθ = n cos θ P_n^m − √(n²−m²) P_{n−1}^m` for Schmidt functions),
//! and for `m = 0` the Legendre polynomials with their θ-derivative by the differentiated
//! recursion `n P_n = (2n−1) x P_{n−1} − (n−1) P_{n−2}`. So `B_φ` carries the `1/sin θ`
//! analytically and the poles are ordinary points: there `B_θ` and `B_φ` are the limits along the
//! meridian `φ`, and the Cartesian field is the same for every `φ`. `cos mφ`, `sin mφ` come from
//! the angle-addition recursion, `(a/r)^(n+2)` by repeated products; the square roots of the
//! recursions are computed once (with the table). No heap allocation per evaluation (fixed
//! arrays, degree ≤ 13).
//!
//! **Accuracy and cost.** Against ppigrf 2.1.0 (`ppigrf.igrf_gc`, an independent pure-Python
//! implementation with Wertz's recursion and the same file), at 1040 random positions (altitude
//! 0–2000 km above 6371.2 km, all colatitudes with 20 points exactly at each pole, all longitudes)
//! and dates 1900–2030, degree 13: max |difference| 1.0e-10 nT on `B_r`, 4.7e-11 nT on `B_θ`,
//! 2.4e-10 nT on `B_φ`, i.e. rounding (tests/test_igrf.py; also degrees 1, 2, 5, 10, 12). ppigrf
//! interpolates linearly in time (datetimes), this module in decimal years (IGRF's convention);
//! a decimal year placed in its year by the civil calendar is up to 0.8 day from the instant at
//! the same fraction of the 5-year interval, which makes up to ~0.25 nT (early 1900s, surface):
//! the accuracy test gives ppigrf the instant at the same fraction.
//!
//! **Cost** at degree 13: about 4500 instructions per call (valgrind, two `sin_cos` included),
//! ~2000 floating-point operations, ~18 per (g, h) pair; 0.37 µs of CPU per call (0.5 µs wall)
//! on the loaded 2-vCPU development machine, where one `sin_cos` takes 20–30 ns (example
//! `igrf_points --bench`, which also counts 0 heap allocations). `field_itrf_t` needs no
//! trigonometric function (cos θ, sin θ, cos φ, sin φ from the coordinates).
//!
//! **Limits.** The main (core) field only: no crustal field beyond degree 13, no external
//! (magnetospheric, ionospheric) or induced fields. The model's own error (tens of nT for recent
//! epochs, more early in the 20th century and as the predicted SV ages) is far above the
//! numerical one.

use crate::constants::{NT, R_FIELD_REF_M};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Highest degree of IGRF-14.
pub const MAX_DEGREE: usize = 13;
/// First date of the model [decimal year].
pub const FIRST_YEAR: f64 = 1900.0;
/// Last date for which IGRF-14 is defined (the end of its predictive secular variation) [decimal year].
pub const VALID_UNTIL_YEAR: f64 = 2030.0;
/// Last date accepted here, extrapolated with the 2025–2030 secular variation [decimal year].
pub const EXTRAPOLATE_UNTIL_YEAR: f64 = 2035.0;

/// `N + 1`: coefficient arrays are indexed `[n][m]`, `0 ≤ m ≤ n ≤ 13`.
const N1: usize = MAX_DEGREE + 1;
/// Gauss coefficients indexed `[n][m]` [nT] (or [nT/yr]); entries with `m > n` or `n = 0` are zero.
type Coefficients = [[f64; N1]; N1];

/// The embedded coefficient file (IGRF-14, `data/IGRF14.shc`, see `data/README.md`).
const IGRF14_SHC: &str = include_str!("../data/IGRF14.shc");

/// The parsed file, parsed when an [`Igrf`] is made (≈ 0.1 ms, once per unit set-up: no
/// static cache, so that the library holds no mutable global data).
#[derive(Debug)]
struct Model {
    /// Main-field epochs, 1900.0 to 2025.0 [decimal year].
    epochs_year: Vec<f64>,
    /// Per epoch, `g_n^m` and `h_n^m` [nT].
    g_nt: Vec<Coefficients>,
    h_nt: Vec<Coefficients>,
    /// Secular variation after the last epoch [nT/yr].
    g_sv_nt_yr: Coefficients,
    h_sv_nt_yr: Coefficients,
}

/// Constants of the Legendre recursions (see the module documentation), `[n][m]`: a pure
/// function of the degrees, rebuilt (not serialised) when an [`Igrf`] is restored.
#[derive(Clone, Debug, PartialEq)]
struct Recursion {
    /// `(2n−1)/√(n²−m²)`, the factor of `x Q_{n−1}^m` (`m ≥ 1`), or `(2n−1)/n` for `m = 0`.
    a: Coefficients,
    /// `√((n−1)²−m²)/√(n²−m²)`, the factor of `Q_{n−2}^m` (`m ≥ 1`), or `(n−1)/n` for `m = 0`.
    b: Coefficients,
    /// `√(n²−m²)`, the factor of `Q_{n−1}^m` in `dP_n^m/dθ`.
    d: Coefficients,
    /// `√((2m−1)/(2m))` (`m ≥ 2`), the sectoral step `Q_m^m = k_m s Q_{m−1}^{m−1}`.
    sectoral: [f64; N1],
}

impl Recursion {
    fn new() -> Self {
        let mut r = Recursion { a: [[0.0; N1]; N1], b: [[0.0; N1]; N1], d: [[0.0; N1]; N1], sectoral: [0.0; N1] };
        for n in 1..N1 {
            let nf = n as f64;
            r.a[n][0] = (2.0 * nf - 1.0) / nf;
            r.b[n][0] = (nf - 1.0) / nf;
            for m in 1..=n {
                let mf = m as f64;
                let root = (nf * nf - mf * mf).sqrt();
                r.d[n][m] = root;
                if m < n {
                    r.a[n][m] = (2.0 * nf - 1.0) / root;
                    r.b[n][m] = ((nf - 1.0) * (nf - 1.0) - mf * mf).sqrt() / root;
                }
            }
        }
        for m in 2..N1 {
            let mf = m as f64;
            r.sectoral[m] = ((2.0 * mf - 1.0) / (2.0 * mf)).sqrt();
        }
        r
    }
}

fn model() -> Model {
    parse_shc(IGRF14_SHC).expect("the embedded IGRF14.shc parses (tested)")
}

/// Parses an IGRF `.shc` file: `#` comment lines; a header `N_MIN N_MAX N_TIMES SP_ORDER N_STEPS
/// [start end]`; the `N_TIMES` epochs; then one line per coefficient `n m value(epoch)…`, `m < 0`
/// for `h_n^|m|`. The last epoch is the prediction, from which the secular variation is taken.
fn parse_shc(text: &str) -> Result<Model, String> {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#'));
    let numbers = |line: &str| -> Result<Vec<f64>, String> {
        line.split_whitespace()
            .map(|w| match w.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(format!("{w:?} in {line:?}: not finite")),
                Err(e) => Err(format!("{w:?} in {line:?}: {e}")),
            })
            .collect()
    };
    let header = numbers(lines.next().ok_or("no header line")?)?;
    if header.len() < 3 || header[0] != 1.0 || header[1] != MAX_DEGREE as f64 {
        return Err(format!("header {header:?}: expected degrees 1 to {MAX_DEGREE}"));
    }
    let n_times = header[2] as usize;
    let times = numbers(lines.next().ok_or("no epoch line")?)?;
    if n_times < 3 || times.len() != n_times {
        return Err(format!("{} epochs listed, the header says {n_times}", times.len()));
    }
    if times.windows(2).any(|w| w[1] <= w[0]) || times[0] != FIRST_YEAR || times[n_times - 1] != VALID_UNTIL_YEAR {
        return Err(format!("epochs {times:?}: expected increasing from {FIRST_YEAR} to {VALID_UNTIL_YEAR}"));
    }
    // columns[k][n][m] for every column k, the prediction included
    let mut g = vec![[[0.0; N1]; N1]; n_times];
    let mut h = vec![[[0.0; N1]; N1]; n_times];
    let mut seen = [[[false; N1]; N1]; 2];
    let mut rows = 0;
    for line in lines {
        let v = numbers(line)?;
        if v.len() != n_times + 2 {
            return Err(format!("{} values in {line:?}, expected n, m and {n_times}", v.len()));
        }
        let (n, m) = (v[0], v[1]);
        if n.fract() != 0.0 || m.fract() != 0.0 || !(1.0..=MAX_DEGREE as f64).contains(&n) || m.abs() > n {
            return Err(format!("bad degree/order in {line:?}"));
        }
        let (n, m_abs, sine) = (n as usize, m.abs() as usize, m < 0.0);
        let which = usize::from(sine);
        if seen[which][n][m_abs] {
            return Err(format!("coefficient repeated: {line:?}"));
        }
        seen[which][n][m_abs] = true;
        rows += 1;
        let target = if sine { &mut h } else { &mut g };
        for (k, column) in target.iter_mut().enumerate() {
            column[n][m_abs] = v[k + 2];
        }
    }
    // every g_n^m (m = 0..n) and h_n^m (m = 1..n): Σ (2n + 1) = 195 lines
    let expected = (1..N1).map(|n| 2 * n + 1).sum::<usize>();
    if rows != expected {
        return Err(format!("{rows} coefficient lines, expected {expected}"));
    }
    let last = n_times - 2;
    let step_yr = times[n_times - 1] - times[last];
    let mut g_sv_nt_yr = [[0.0; N1]; N1];
    let mut h_sv_nt_yr = [[0.0; N1]; N1];
    for n in 1..N1 {
        for m in 0..=n {
            g_sv_nt_yr[n][m] = (g[n_times - 1][n][m] - g[last][n][m]) / step_yr;
            h_sv_nt_yr[n][m] = (h[n_times - 1][n][m] - h[last][n][m]) / step_yr;
        }
    }
    g.truncate(n_times - 1);
    h.truncate(n_times - 1);
    Ok(Model { epochs_year: times[..n_times - 1].to_vec(), g_nt: g, h_nt: h, g_sv_nt_yr, h_sv_nt_yr })
}

/// The IGRF degree of an Integer parameter (`field_degree`), or the reason of its refusal:
/// "allowed are 1 to 13".
pub fn degree_from_code(degree: i32) -> Result<usize, String> {
    match usize::try_from(degree) {
        Ok(n) if (1..=MAX_DEGREE).contains(&n) => Ok(n),
        _ => Err(format!("allowed are 1 to {MAX_DEGREE}")),
    }
}

/// IGRF-14 Gauss coefficients at one date, truncated at one degree, and the field they give.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Igrf {
    /// The date of the coefficients [decimal year].
    decimal_year: f64,
    /// The truncation degree, 1 to 13.
    degree: usize,
    /// `g_n^m` [nT], indexed `[n][m]`; zero above `degree`.
    g_nt: Coefficients,
    /// `h_n^m` [nT], indexed `[n][m]`; zero above `degree` and for `m = 0`.
    h_nt: Coefficients,
    #[serde(skip, default = "Recursion::new")]
    rec: Recursion,
}

impl Igrf {
    /// The coefficients at `decimal_year` (e.g. 2026.5 for the 2nd of July 2026), truncated at
    /// `degree` (1 = centred dipole … 13 = the full model): linear between the 5-yearly epochs
    /// 1900.0–2025.0, extrapolated with the secular variation after 2025.0.
    ///
    /// # Errors
    /// A date outside [1900.0, 2035.0] (or not finite), a degree outside 1..=13.
    pub fn at_decimal_year(decimal_year: f64, degree: usize) -> Result<Igrf, String> {
        if !(FIRST_YEAR..=EXTRAPOLATE_UNTIL_YEAR).contains(&decimal_year) {
            return Err(format!(
                "IGRF-14: date {decimal_year} (decimal year) outside {FIRST_YEAR:.1} to \
                 {EXTRAPOLATE_UNTIL_YEAR:.1} (the model covers {FIRST_YEAR:.1}-{VALID_UNTIL_YEAR:.1}, \
                 extrapolated here to {EXTRAPOLATE_UNTIL_YEAR:.1})"
            ));
        }
        if !(1..=MAX_DEGREE).contains(&degree) {
            return Err(format!("IGRF-14: degree {degree} outside 1 to {MAX_DEGREE}"));
        }
        let md = model();
        // the last epoch at or before the date
        let i = md.epochs_year.partition_point(|&e| e <= decimal_year) - 1;
        let mut g_nt = [[0.0; N1]; N1];
        let mut h_nt = [[0.0; N1]; N1];
        for n in 1..=degree {
            for m in 0..=n {
                let (g, h) = if i + 1 < md.epochs_year.len() {
                    let w = (decimal_year - md.epochs_year[i]) / (md.epochs_year[i + 1] - md.epochs_year[i]);
                    let (g0, h0) = (md.g_nt[i][n][m], md.h_nt[i][n][m]);
                    (g0 + w * (md.g_nt[i + 1][n][m] - g0), h0 + w * (md.h_nt[i + 1][n][m] - h0))
                } else {
                    let dt_yr = decimal_year - md.epochs_year[i];
                    (md.g_nt[i][n][m] + dt_yr * md.g_sv_nt_yr[n][m], md.h_nt[i][n][m] + dt_yr * md.h_sv_nt_yr[n][m])
                };
                g_nt[n][m] = g;
                h_nt[n][m] = h;
            }
        }
        Ok(Igrf { decimal_year, degree, g_nt, h_nt, rec: Recursion::new() })
    }

    /// The date of the coefficients [decimal year].
    pub fn decimal_year(&self) -> f64 {
        self.decimal_year
    }

    /// The truncation degree.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// `g_n^m` [nT] (0 for `n` above the degree, `m > n` or `n = 0`).
    pub fn g_nt(&self, n: usize, m: usize) -> f64 {
        self.g_nt.get(n).and_then(|row| row.get(m)).copied().unwrap_or(0.0)
    }

    /// `h_n^m` [nT] (0 for `m = 0`, `n` above the degree, `m > n` or `n = 0`).
    pub fn h_nt(&self, n: usize, m: usize) -> f64 {
        self.h_nt.get(n).and_then(|row| row.get(m)).copied().unwrap_or(0.0)
    }

    /// The field at geocentric radius `r_m` (> 0), colatitude `colat_rad` and east longitude
    /// `lon_rad`: `[B_r, B_θ, B_φ]` (up, south, east) [nT]. At the poles `B_θ`, `B_φ` are the
    /// limits along the meridian `lon_rad`.
    pub fn field_spherical(&self, r_m: f64, colat_rad: f64, lon_rad: f64) -> [f64; 3] {
        let (sin_t, cos_t) = colat_rad.sin_cos();
        let (sin_p, cos_p) = lon_rad.sin_cos();
        self.field_sc(r_m, cos_t, sin_t, cos_p, sin_p)
    }

    /// The field at `r_itrf_m` (Earth-fixed, geocentric Cartesian, m; not the origin), ITRF
    /// components [T].
    pub fn field_itrf_t(&self, r_itrf_m: &Vector3<f64>) -> Vector3<f64> {
        let (x, y, z) = (r_itrf_m.x, r_itrf_m.y, r_itrf_m.z);
        let rho_m = x.hypot(y);
        let r_m = rho_m.hypot(z);
        let (cos_t, sin_t) = (z / r_m, rho_m / r_m);
        // on the polar axis any meridian will do: take φ = 0
        let (cos_p, sin_p) = if rho_m > 0.0 { (x / rho_m, y / rho_m) } else { (1.0, 0.0) };
        let [b_r, b_t, b_p] = self.field_sc(r_m, cos_t, sin_t, cos_p, sin_p);
        // r̂ = (s cφ, s sφ, c), θ̂ = (c cφ, c sφ, −s), φ̂ = (−sφ, cφ, 0)
        let b_rho = b_r * sin_t + b_t * cos_t;
        Vector3::new(b_rho * cos_p - b_p * sin_p, b_rho * sin_p + b_p * cos_p, b_r * cos_t - b_t * sin_t) * NT
    }

    /// `[B_r, B_θ, B_φ]` [nT] from `r` and the cosines and sines of colatitude and longitude.
    ///
    /// Degree by degree: row `n` of the Legendre functions needs rows `n − 1` and `n − 2` only,
    /// and its orders are independent of each other (short dependency chains, ~13 deep).
    fn field_sc(&self, r_m: f64, cos_t: f64, sin_t: f64, cos_p: f64, sin_p: f64) -> [f64; 3] {
        let rec = &self.rec;
        let n_max = self.degree.min(MAX_DEGREE);
        let (x, s) = (cos_t, sin_t);
        // cos mφ, sin mφ by angle addition
        let mut cos_m = [0.0; N1];
        let mut sin_m = [0.0; N1];
        cos_m[0] = 1.0;
        for m in 1..n_max + 1 {
            cos_m[m] = cos_m[m - 1] * cos_p - sin_m[m - 1] * sin_p;
            sin_m[m] = sin_m[m - 1] * cos_p + cos_m[m - 1] * sin_p;
        }
        let ratio = R_FIELD_REF_M / r_m;
        // (a/r)^(n+2) after the update at the top of the loop
        let mut k = ratio * ratio;
        // m = 0: P_{n−1}, dP_{n−1}/dθ, P_{n−2}, dP_{n−2}/dθ (dx/dθ = −s)
        let (mut p1, mut dp1, mut p2, mut dp2) = (1.0, 0.0, 0.0, 0.0);
        // m ≥ 1: Q_n^m = P_n^m / s, rows of even and odd n; row n overwrites row n − 2 in place.
        // An entry with m > n is never written and stays 0 (Q_n^m = 0 there).
        let mut rows = [[0.0; N1]; 2];
        let (mut b_r, mut b_t, mut b_p) = (0.0, 0.0, 0.0);
        for n in 1..n_max + 1 {
            k *= ratio;
            let (a0, b0) = (rec.a[n][0], rec.b[n][0]);
            let p = a0 * x * p1 - b0 * p2;
            let dp = a0 * (x * dp1 - s * p1) - b0 * dp2;
            (p2, dp2, p1, dp1) = (p1, dp1, p, dp);
            let [even, odd] = &mut rows;
            let (q, q1) = if n % 2 == 0 { (even, &*odd) } else { (odd, &*even) };
            // row n of Q: upward recursion for m < n (q holds row n − 2), sectoral at m = n
            let (a_n, b_n, d_n) = (&rec.a[n], &rec.b[n], &rec.d[n]);
            for m in 1..n {
                q[m] = a_n[m] * x * q1[m] - b_n[m] * q[m];
            }
            q[n] = if n == 1 { 1.0 } else { rec.sectoral[n] * s * q1[n - 1] };
            // Σ_m≥1 over the row, with c = g cos mφ + h sin mφ: c Q, c √(n²−m²) Q_{n−1}^m (then
            // Σ c dP/dθ = n x Σ c Q − that) and m (g sin mφ − h cos mφ) Q
            let (g_n, h_n) = (&self.g_nt[n], &self.h_nt[n]);
            let (mut sum_q, mut sum_q1, mut sum_phi) = (0.0, 0.0, 0.0);
            for m in 1..n + 1 {
                let along = g_n[m] * cos_m[m] + h_n[m] * sin_m[m];
                let across = g_n[m] * sin_m[m] - h_n[m] * cos_m[m];
                sum_q += along * q[m];
                sum_q1 += along * (d_n[m] * q1[m]);
                sum_phi += ORDER[m] * across * q[m];
            }
            b_r += (n + 1) as f64 * k * (g_n[0] * p + s * sum_q);
            b_t -= k * (g_n[0] * dp + n as f64 * x * sum_q - sum_q1);
            b_p += k * sum_phi;
        }
        [b_r, b_t, b_p]
    }
}

/// The orders `m` as floats.
const ORDER: [f64; N1] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0];

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn igrf(year: f64, degree: usize) -> Igrf {
        Igrf::at_decimal_year(year, degree).unwrap()
    }

    /// Spherical components [nT] to ITRF Cartesian [nT] (the unit vectors of the module doc).
    fn to_cartesian(b: [f64; 3], colat_rad: f64, lon_rad: f64) -> Vector3<f64> {
        let (st, ct) = colat_rad.sin_cos();
        let (sp, cp) = lon_rad.sin_cos();
        let r_hat = Vector3::new(st * cp, st * sp, ct);
        let t_hat = Vector3::new(ct * cp, ct * sp, -st);
        let p_hat = Vector3::new(-sp, cp, 0.0);
        b[0] * r_hat + b[1] * t_hat + b[2] * p_hat
    }

    fn position_m(r_m: f64, colat_rad: f64, lon_rad: f64) -> Vector3<f64> {
        let (st, ct) = colat_rad.sin_cos();
        let (sp, cp) = lon_rad.sin_cos();
        r_m * Vector3::new(st * cp, st * sp, ct)
    }

    /// A small deterministic generator of points in [0, 1) (a 64-bit LCG, Knuth's MMIX constants).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Truth: the file itself (data/IGRF14.shc, the IGRF-14 table of Alken et al. 2025): 26 main
    /// field epochs 1900.0–2025.0 every 5 years; g10(1900) = −31543, h11(1900) = 5922, g10(2025) =
    /// −29350.0, h13_13(2025) = −0.5; the IGRF-14 secular variation of g10 for 2025–2030 is
    /// +12.6 nT/yr, of h11 −21.5 nT/yr; degree 10 up to 1995 (all n > 10 zero), 13 from 2000
    /// (h13_13(2000) = −0.9).
    #[test]
    fn table_is_the_file() {
        let md = model();
        assert_eq!(md.epochs_year.len(), 26);
        for (i, e) in md.epochs_year.iter().enumerate() {
            assert_eq!(*e, 1900.0 + 5.0 * i as f64);
        }
        assert_eq!(md.g_nt[0][1][0], -31543.0);
        assert_eq!(md.h_nt[0][1][1], 5922.0);
        assert_eq!(md.g_nt[25][1][0], -29350.0);
        assert_eq!(md.h_nt[25][13][13], -0.5);
        assert_eq!(md.h_nt[20][13][13], -0.9);
        assert!((md.g_sv_nt_yr[1][0] - 12.6).abs() < 1e-9);
        assert!((md.h_sv_nt_yr[1][1] + 21.5).abs() < 1e-9);
        for (i, e) in md.epochs_year.iter().enumerate() {
            let highest =
                (1..N1).filter(|&n| (0..=n).any(|m| md.g_nt[i][n][m] != 0.0 || md.h_nt[i][n][m] != 0.0)).max().unwrap();
            assert_eq!(highest, if *e < 2000.0 { 10 } else { 13 }, "epoch {e}");
            for n in 1..N1 {
                assert_eq!(md.h_nt[i][n][0], 0.0);
            }
        }
    }

    /// Truth: malformed files are refused, not half read (hand-made cases).
    #[test]
    fn parser_refuses_malformed_files() {
        assert!(parse_shc("").is_err());
        assert!(parse_shc("1 13 3 2 1\n1900.0 1905.0 2030.0\n").is_err()); // no coefficients
        let cut: String = IGRF14_SHC.lines().take(50).map(|l| format!("{l}\n")).collect();
        assert!(parse_shc(&cut).unwrap_err().contains("coefficient lines"));
        let repeated = format!("{IGRF14_SHC}\n 1   0 {}\n", vec!["1.0"; 27].join(" "));
        assert!(parse_shc(&repeated).unwrap_err().contains("repeated"));
        let short = IGRF14_SHC.replacen("-31543", "", 1);
        assert!(parse_shc(&short).is_err());
        assert!(parse_shc(&IGRF14_SHC.replacen("-31543", "NaN", 1)).unwrap_err().contains("not finite"));
        assert!(parse_shc(&IGRF14_SHC.replacen("1905.0", "1900.0", 1)).unwrap_err().contains("increasing"));
    }

    /// Truth: linear interpolation by hand from the file's columns: 1902.5 is halfway between
    /// 1900 and 1905 (g10 = (−31543 − 31464)/2 = −31503.5); 2012.5 gives h13_13 = (−0.79 −
    /// 0.71)/2 = −0.75; 1997.5 half of 2000's g11_0 = 2.7 / 2 = 1.35 (zero in 1995); after 2025
    /// g10 = −29350.0 + 12.6 (t − 2025): −29318.5 at 2027.5, −29224.0 at 2035.0; the epochs exact.
    #[test]
    fn interpolation_and_extrapolation() {
        assert!((igrf(1902.5, 13).g_nt(1, 0) + 31503.5).abs() < 1e-9);
        assert!((igrf(2012.5, 13).h_nt(13, 13) + 0.75).abs() < 1e-12);
        assert!((igrf(1997.5, 13).g_nt(11, 0) - 1.35).abs() < 1e-12);
        assert!((igrf(2027.5, 13).g_nt(1, 0) + 29318.5).abs() < 1e-9);
        assert!((igrf(2035.0, 13).g_nt(1, 0) + 29224.0).abs() < 1e-9);
        assert_eq!(igrf(1900.0, 13).g_nt(1, 0), -31543.0);
        assert_eq!(igrf(2020.0, 13).h_nt(1, 1), 4653.35);
        assert_eq!(igrf(2025.0, 13).g_nt(13, 13), -0.4);
        // truncation: nothing above the degree; h_n^0 and out-of-range indices are 0
        let d3 = igrf(2020.0, 3);
        assert_eq!(d3.g_nt(4, 0), 0.0);
        assert_eq!(d3.g_nt(3, 3), 525.60);
        assert_eq!(d3.h_nt(2, 0), 0.0);
        assert_eq!(d3.g_nt(2, 5), 0.0);
        assert_eq!(d3.g_nt(99, 0), 0.0);
        assert_eq!((d3.degree(), d3.decimal_year()), (3, 2020.0));
    }

    /// Truth: the module's contract — dates outside [1900.0, 2035.0], NaN and degrees outside
    /// 1..=13 are refused with the date (or degree) and the allowed range in the message.
    #[test]
    fn refuses_dates_and_degrees_outside_the_model() {
        for year in [1899.999, 2035.001, -1e9, f64::NAN, f64::INFINITY] {
            let e = Igrf::at_decimal_year(year, 13).unwrap_err();
            assert!(e.contains(&format!("{year}")) && e.contains("1900.0 to 2035.0"), "{e}");
        }
        for degree in [0, 14, 100] {
            let e = Igrf::at_decimal_year(2020.0, degree).unwrap_err();
            assert!(e.contains(&format!("degree {degree}")) && e.contains("1 to 13"), "{e}");
        }
        assert!(Igrf::at_decimal_year(1900.0, 1).is_ok());
        assert!(Igrf::at_decimal_year(2035.0, 13).is_ok());
    }

    /// Truth: the degree-1 potential `a³ (m·r)/r³` with `m = (g11, h11, g10)` is a centred dipole,
    /// `B = (a/r)³ [3 (m·r̂) r̂ − m]` (e.g. Wertz, Spacecraft Attitude Determination and Control,
    /// App. H; Merrill, McElhinny & McFadden, The Magnetic Field of the Earth, §2). Random points
    /// (including both poles at several longitudes) and dates, both outputs; relative 1e-9.
    #[test]
    fn degree_one_is_the_centred_dipole() {
        let mut rng = Lcg(16);
        let mut points: Vec<(f64, f64, f64)> =
            (0..500).map(|_| (R_FIELD_REF_M + 2000e3 * rng.next(), PI * rng.next(), 2.0 * PI * rng.next())).collect();
        for lon in [0.0, 1.0, 4.0] {
            points.push((R_FIELD_REF_M, 0.0, lon));
            points.push((7000e3, PI, lon));
        }
        for (i, &(r_m, colat, lon)) in points.iter().enumerate() {
            let year = 1900.0 + 135.0 * (i as f64 / points.len() as f64);
            let f = igrf(year, 1);
            let m = Vector3::new(f.g_nt(1, 1), f.h_nt(1, 1), f.g_nt(1, 0));
            let r_hat = position_m(1.0, colat, lon);
            let dipole_nt = (R_FIELD_REF_M / r_m).powi(3) * (3.0 * m.dot(&r_hat) * r_hat - m);
            let spherical = to_cartesian(f.field_spherical(r_m, colat, lon), colat, lon);
            let cartesian = f.field_itrf_t(&position_m(r_m, colat, lon)) / NT;
            let scale = dipole_nt.norm();
            assert!((spherical - dipole_nt).norm() < 1e-9 * scale, "{i}: {spherical} vs {dipole_nt}");
            assert!((cartesian - dipole_nt).norm() < 1e-9 * scale, "{i}: {cartesian} vs {dipole_nt}");
        }
    }

    /// Truth: ppigrf 2.1.0 (independent pure-Python IGRF), `ppigrf.igrf_gc(r_km, θ_deg, φ_deg,
    /// datetime)` at epochs (no interpolation convention involved), printed with 17 digits:
    /// (6771.2, 45, 30, 2020-01-01) → (−36133.39121958491, −18743.354001421318, 1866.4671879687426)
    /// and (6371.2, 120, 250, 1965-01-01) → (23826.829632818168, −26360.294116211993,
    /// 7758.608805436801). Tolerance 1e-7 nT.
    #[test]
    fn matches_ppigrf_at_epochs() {
        let cases = [
            (2020.0, 6771.2e3, 45.0, 30.0, [-36133.39121958491, -18743.354001421318, 1866.4671879687426]),
            (1965.0, 6371.2e3, 120.0, 250.0, [23826.829632818168, -26360.294116211993, 7758.608805436801]),
        ];
        for (year, r_m, colat_deg, lon_deg, truth) in cases {
            let b = igrf(year, 13).field_spherical(r_m, f64::to_radians(colat_deg), f64::to_radians(lon_deg));
            for i in 0..3 {
                assert!((b[i] - truth[i]).abs() < 1e-7, "{year}: {b:?} vs {truth:?}");
            }
        }
    }

    /// Truth: outside its sources a potential field is free of divergence and curl (∇·B = 0,
    /// ∇×B = 0, Maxwell in vacuum): central differences of `field_itrf_t` (step 10 m) at random
    /// points, compared with the size of the gradient `|B|/r` (1e-6 of it). This checks the signs
    /// and scales of B_θ and B_φ against B_r, and the Cartesian conversion.
    #[test]
    fn field_is_divergence_and_curl_free() {
        let f = igrf(2024.3, 13);
        let mut rng = Lcg(7);
        let h_m = 10.0;
        for _ in 0..200 {
            let r_m = R_FIELD_REF_M + 2000e3 * rng.next();
            let p = position_m(r_m, PI * rng.next(), 2.0 * PI * rng.next());
            let mut jac = [[0.0; 3]; 3]; // jac[i][j] = ∂B_i/∂x_j
            for j in 0..3 {
                let mut e = Vector3::zeros();
                e[j] = h_m;
                let d = (f.field_itrf_t(&(p + e)) - f.field_itrf_t(&(p - e))) / (2.0 * h_m);
                for i in 0..3 {
                    jac[i][j] = d[i];
                }
            }
            let scale = f.field_itrf_t(&p).norm() / r_m;
            let div = jac[0][0] + jac[1][1] + jac[2][2];
            let curl = [jac[2][1] - jac[1][2], jac[0][2] - jac[2][0], jac[1][0] - jac[0][1]];
            assert!(div.abs() < 1e-6 * scale, "div {div} vs {scale}");
            for c in curl {
                assert!(c.abs() < 1e-6 * scale, "curl {c} vs {scale}");
            }
        }
    }

    /// Truth: the field is a smooth vector field, so at the poles (θ = 0 and π) it is finite and
    /// its Cartesian value is the same on every meridian, and equals the limit from points
    /// 1e-9 rad off the pole (to 1e-3 nT: |∇B| ~ 1e-2 nT/m times 6 mm); at r = a and at 8371.2 km,
    /// degree 1 to 13, several dates (the 1/sin θ of B_φ is carried analytically, never divided).
    #[test]
    fn poles_are_finite_and_continuous() {
        for year in [1900.0, 1987.3, 2000.0, 2025.0, 2034.9] {
            for degree in [1, 2, 10, 13] {
                let f = igrf(year, degree);
                for r_m in [R_FIELD_REF_M, 8371.2e3] {
                    for colat in [0.0, PI] {
                        let at_pole = f.field_itrf_t(&position_m(r_m, colat, 0.0)) / NT;
                        assert!(at_pole.iter().all(|v| v.is_finite()) && at_pole.norm() > 1e3);
                        for lon in [0.0, 0.7, 2.0, 3.5, 5.9] {
                            let b = f.field_spherical(r_m, colat, lon);
                            assert!(b.iter().all(|v| v.is_finite()), "{year} {degree} {colat} {lon}: {b:?}");
                            let v = to_cartesian(b, colat, lon);
                            assert!((v - at_pole).norm() < 1e-9 * at_pole.norm(), "{v} vs {at_pole}");
                            let off = if colat == 0.0 { 1e-9 } else { PI - 1e-9 };
                            let near = f.field_itrf_t(&position_m(r_m, off, lon)) / NT;
                            assert!((near - at_pole).norm() < 1e-3, "{near} vs {at_pole}");
                        }
                    }
                }
            }
        }
    }

    /// Truth: coefficients above the degree contribute nothing — a model evaluated with a forged
    /// degree above 13 (as from a hand-edited state) is read as 13 and does not panic.
    #[test]
    fn forged_degree_does_not_panic() {
        let mut f = igrf(2020.0, 13);
        let b = f.field_spherical(7e6, 1.0, 2.0);
        f.degree = 99;
        assert_eq!(f.field_spherical(7e6, 1.0, 2.0), b);
    }
}
