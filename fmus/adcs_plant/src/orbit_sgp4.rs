//! Orbit from a two-line element set (TLE) by SGP4/SDP4, output in GCRF.
//!
//! # Model
//!
//! SGP4 (near-Earth, period < 225 min) and SDP4 (deep space: lunar–solar terms and the 12 h /
//! 24 h resonances) as revised by Vallado, Crawford, Hujsak & Kelso, *Revisiting Spacetrack
//! Report #3*, AIAA 2006-6753, through the `sgp4` crate 2.4 (a Rust transcription of that
//! revision). The constants are the WGS72 ones TLEs are fitted with (`sgp4::WGS72`), the
//! epoch's sidereal time the IAU-82 expression and the Lyddane choice the "improved" one:
//! the `'i'` operation mode of Vallado's code, which is what `sgp4.api.Satrec.twoline2rv` of
//! the Python `sgp4` package (Vallado's C++) uses by default.
//!
//! # Time
//!
//! FMU time t = 0 is `epoch_jd` (a UTC Julian date, default 2461034.5); the TLE carries its
//! own epoch (UTC, year and day of year, columns 19–32 of line 1). SGP4 is evaluated at
//!
//! ```text
//! tsince [min] = (epoch_jd − tle_epoch_jd) · 1440 + t / 60
//! ```
//!
//! (a difference of UTC Julian dates, which ignores a leap second between the two epochs: an
//! error of 1 s along track, ~7 km in LEO, only if one was inserted in between). A TLE epoch
//! more than `max_age_days` (default [`DEFAULT_MAX_AGE_DAYS`] = 30 days) from `epoch_jd` is
//! refused: SGP4's error grows by ~1–3 km/day from the epoch.
//!
//! # Frames
//!
//! SGP4 gives r, v in TEME (true equator, mean equinox of date). Converted to GCRF (N):
//!
//! ```text
//! r_GCRF = M(t) r_TEME,   M = NPB(t)ᵀ · R3(−Eq_E(t)) · R3(GMST82(t) − GMST06(t))
//! v_GCRF = M(t) v_TEME + Ṁ(t) r_TEME
//! ```
//!
//! NPB is the IAU 2006/2000A bias–precession–nutation matrix (`v_true-of-date = NPB v_GCRS`,
//! SOFA `pnm06a`), Eq_E the IAU 2006/2000A equation of the equinoxes (`ee06a`, GAST06 −
//! GMST06), R3(θ) the frame rotation about Z by θ (R3(θ) = [[cos θ, sin θ, 0], [−sin θ, cos θ,
//! 0], [0, 0, 1]]). NPBᵀ R3(−Eq_E) alone takes a frame on the true equator whose X axis is the
//! IAU 2006 mean equinox to GCRF. SGP4's own TEME has its X axis where its Earth rotation,
//! GMST-82, puts it: Vallado et al. 2006 take TEME to the pseudo-Earth-fixed frame by
//! r_PEF = R3(GMST82) r_TEME, and with r_PEF = R3(GAST06) r_TOD, GAST06 = GMST06 + Eq_E, this
//! gives the last factor. GMST82 and GMST06 (SOFA `gmst82`,
//! `gmst06`) take UT1, for which UTC is used: their difference depends on UT1 only through the
//! precession in right ascension, ~5e-12 rad/s · |UT1 − UTC| < 5e-12 rad, so neither UT1 nor
//! polar motion is needed (they cancel). TT comes from UTC by SOFA's leap-second table (`dat`,
//! `utctai`, `taitt`).
//!
//! Without the GMST-82 factor (TEME read as "true equator, IAU 2006 mean equinox") M would
//! differ by GMST82 − GMST06: 7e-8 rad in 2000, 3e-7 rad in 2026, 6e-7 rad in 2050 (the IAU
//! 2000 correction of the precession rate, −0.3″ per century): that is the 1e-7–1e-6 rad
//! spread between the definitions of TEME in use. With it, measured against astropy 8's
//! `TEME → GCRS` (GMST-82 then IAU 2006/2000A via ITRS, offline IERS tables;
//! `tests/test_orbits.py`): ≤ 1.2e-10 rad over 2000–2050, i.e. < 5 mm at GEO.
//!
//! The frame's rotation Ṁ r (precession 2.4e-7 rad/day, nutation up to ~5e-12 rad/s) is
//! *kept*: 6e-5 m/s in LEO and 3e-4 m/s at GEO (the rate 7.7e-12 rad/s times r), well
//! above the 1e-7 m/s level at which it could be neglected, and free here. End to end (this
//! SGP4 + M, Ṁ against Vallado's SGP4 + astropy, position and velocity, over 5 days):
//! < 1e-2 m (2.3e-10 rad) and < 4e-6 m/s (ISS, GEO, Molniya).
//!
//! **Interpolation.** M costs ~0.1 ms (the 1365-term IAU 2000A nutation series, twice: in
//! `pnm06a` and `ee06a`), so it is evaluated at nodes t_k = k · [`FRAME_NODE_STEP_S`] (3 h,
//! anchored at t = 0) and interpolated linearly in between; Ṁ is the slope between the
//! nodes. Measured error against the exact M and its central difference: 2.7e-10 rad and
//! 1e-13 rad/s (test below). The two node matrices are a cache (not serialised): the result
//! is a function of t only, whatever the call sequence, and bit-identical after a clone or a
//! serde round trip.
//!
//! # Accuracy (measured, `tests/test_orbits.py`)
//!
//! TEME states against Vallado's reference code (Python `sgp4` 2.27, C++, WGS72, opsmode 'i')
//! on the 33 TLEs of its verification file `SGP4-VER.TLE`, at the file's tsince lists: 29
//! cases compared; near-Earth ones within 1e-6 m, deep-space ones within 7e-5 m except WIND
//! (e = 0.97, 4e-3 m) and SL-12 R/B over 3.5 years (5e-4 m); velocities within 2e-6 m/s.
//! Where Vallado's code reports an error (decay, eccentricity out of range) this one does
//! too. Not compared: the original STR#3 SDP4 case (11801: blank ephemeris type, which the
//! `sgp4` crate refuses) and the three error-code cases 33333–33335 (checksums not updated).
//! The accuracy of SGP4 itself against a real orbit is ~1 km at the epoch, growing by ~1–3 km
//! per day.
//!
//! Not checked by the `sgp4` crate and so added here: Vallado's error 6 (the satellite has
//! decayed, r below the WGS72 radius). Vallado's error 1 for a mean semi-major axis < 0.95
//! Earth radii is not reproduced (the crate does not expose it; such an orbit fails the other
//! checks or decays).
//!
//! # Cost (release, `orbit_points bench`; shared 2-core machine, ±50 % with its load)
//!
//! [`Sgp4Orbit::state_at`] (SGP4 + interpolated M) at 0.1 s steps: ~0.46 µs for a near-Earth
//! TLE, ~0.65 µs at GEO and ~0.8 µs for a Molniya orbit, whatever the time from the TLE epoch:
//! the resonance integrator's state (720 min steps from the epoch) is kept between calls, a
//! cache like the frame nodes that gives the same bits as a fresh integration (test below;
//! after a restore the first call re-integrates from the epoch, ~0.4 µs per day of tsince).
//! Plus ~0.1 ms once per 3 h of simulated time for a new frame node, ~0.2 ms for the first
//! call. The stateless [`Sgp4Orbit::teme_at_minutes`] re-runs the resonance integrator every
//! call (Molniya: 1.2 µs one day from the epoch, 4.9 µs ten days from it).

use crate::orbit::OrbitState;
use crate::orbit_j2::osculating_orbit_state;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Default largest |TLE epoch − epoch_jd| [days].
pub const DEFAULT_MAX_AGE_DAYS: f64 = 30.0;
/// The FMU epoch's default (`epoch_jd`, UTC Julian date).
pub const DEFAULT_EPOCH_JD_UTC: f64 = 2461034.5;
/// Spacing of the TEME → GCRF nodes [s] (3 h).
pub const FRAME_NODE_STEP_S: f64 = 10_800.0;
/// Length of a TLE line.
pub const TLE_LINE_LEN: usize = 69;

const SECONDS_PER_DAY: f64 = 86_400.0;
/// Largest |tsince| accepted [min] (100 years).
pub const MAX_TSINCE_MIN: f64 = 100.0 * 365.25 * 1440.0;
/// The WGS72 equatorial radius SGP4 works in [m]; below it the satellite has decayed.
const WGS72_RADIUS_M: f64 = 6378.135e3;
const MINUTES_PER_DAY: f64 = 1440.0;

/// What builds an [`Sgp4Orbit`]; also its serialised form (the propagator's constants are
/// rebuilt, and revalidated, on deserialisation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sgp4OrbitSpec {
    /// TLE line 1 (`orbit_tle_line1`), 69 characters.
    pub line1: String,
    /// TLE line 2 (`orbit_tle_line2`), 69 characters.
    pub line2: String,
    /// UTC Julian date of t = 0 (`epoch_jd`).
    pub epoch_jd_utc: f64,
    /// Largest |TLE epoch − epoch_jd| accepted [days] (≥ 0, may be infinite).
    pub max_age_days: f64,
}

/// Cache of the TEME → GCRF matrices at the two nodes around the last time asked (not
/// serialised; a pure function of the node index).
#[derive(Clone, Copy, Debug)]
struct FrameCache {
    /// Index k of the first node (t_k = k · FRAME_NODE_STEP_S); `None` when empty.
    node: Option<i64>,
    m0: Matrix3<f64>,
    m1: Matrix3<f64>,
}

/// An SGP4 orbit: the TLE's propagator, the offset of its epoch from the FMU's, and a frame
/// cache. `PartialEq` compares the [`Sgp4OrbitSpec`] (everything else derives from it).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(try_from = "Sgp4OrbitSpec", into = "Sgp4OrbitSpec")]
pub struct Sgp4Orbit {
    spec: Sgp4OrbitSpec,
    constants: sgp4::Constants,
    /// TLE epoch as a two-part UTC Julian date (Jan 0.0 of its year, day of year).
    tle_epoch_jd_utc: (f64, f64),
    /// tsince at t = 0 [min].
    minutes_at_t0: f64,
    cache: FrameCache,
    /// The resonance integrator's state (resonant deep-space orbits only), a cache.
    resonance: Option<ResonanceCache>,
}

/// `sgp4::ResonanceState` (which has no `Debug`).
#[derive(Clone, Copy)]
struct ResonanceCache(sgp4::ResonanceState);

impl std::fmt::Debug for ResonanceCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ResonanceCache {{ t: {} min }}", self.0.t())
    }
}

impl PartialEq for Sgp4Orbit {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec
    }
}

impl TryFrom<Sgp4OrbitSpec> for Sgp4Orbit {
    type Error = String;
    fn try_from(spec: Sgp4OrbitSpec) -> Result<Self, String> {
        Sgp4Orbit::new(&spec.line1, &spec.line2, spec.epoch_jd_utc, spec.max_age_days)
    }
}

impl From<Sgp4Orbit> for Sgp4OrbitSpec {
    fn from(orbit: Sgp4Orbit) -> Self {
        orbit.spec
    }
}

/// Kinds of TLE fields, for the checks of [`validate_tle`].
#[derive(Clone, Copy)]
enum Field {
    /// Blanks, then at least one digit.
    Integer,
    /// Digits only.
    Digits,
    /// A decimal number: blanks, an optional sign, digits with at most one '.'.
    Decimal,
    /// Blanks then digits: a fraction with the decimal point assumed before it.
    AssumedFraction,
    /// sddddd±d: sign (blank, + or −) and mantissa with an assumed leading decimal point, then
    /// the exponent's sign and digit.
    AssumedExponent,
    /// Satellite number: blanks and digits, or Alpha-5 (a letter other than I and O, 4 digits).
    Catalog,
    /// One of U, C, S.
    Classification,
    /// Anything (international designator).
    Free,
}

/// (1-based first column, last column, name, kind) of a TLE field.
type FieldSpec = (usize, usize, &'static str, Field);

/// The fields of line 1 and line 2.
const LINE1_FIELDS: [FieldSpec; 11] = [
    (3, 7, "satellite number", Field::Catalog),
    (8, 8, "classification", Field::Classification),
    (10, 17, "international designator", Field::Free),
    (19, 20, "epoch year", Field::Digits),
    (21, 32, "epoch day of year", Field::Decimal),
    (34, 43, "first derivative of the mean motion", Field::Decimal),
    (45, 52, "second derivative of the mean motion", Field::AssumedExponent),
    (54, 61, "drag term B*", Field::AssumedExponent),
    (63, 63, "ephemeris type", Field::Integer),
    (65, 68, "element set number", Field::Integer),
    (69, 69, "checksum", Field::Integer),
];
const LINE2_FIELDS: [FieldSpec; 9] = [
    (3, 7, "satellite number", Field::Catalog),
    (9, 16, "inclination [deg]", Field::Decimal),
    (18, 25, "right ascension of the ascending node [deg]", Field::Decimal),
    (27, 33, "eccentricity", Field::AssumedFraction),
    (35, 42, "argument of perigee [deg]", Field::Decimal),
    (44, 51, "mean anomaly [deg]", Field::Decimal),
    (53, 63, "mean motion [rev/day]", Field::Decimal),
    (64, 68, "revolution number", Field::Integer),
    (69, 69, "checksum", Field::Integer),
];
/// 1-based columns that must be blank.
const LINE1_BLANKS: [usize; 8] = [2, 9, 18, 33, 44, 53, 62, 64];
const LINE2_BLANKS: [usize; 7] = [2, 8, 17, 26, 34, 43, 52];

fn line_name(n: u8) -> String {
    format!("TLE line {n} (orbit_tle_line{n})")
}

fn field_ok(s: &[u8], kind: Field) -> bool {
    let body: &[u8] = {
        let start = s.iter().position(|&c| c != b' ').unwrap_or(s.len());
        &s[start..]
    };
    let digits = |b: &[u8]| !b.is_empty() && b.iter().all(u8::is_ascii_digit);
    match kind {
        Field::Integer | Field::AssumedFraction => digits(body),
        Field::Digits => digits(s),
        Field::Decimal => {
            let unsigned = match body.first() {
                Some(b'+' | b'-') => &body[1..],
                _ => body,
            };
            let dots = unsigned.iter().filter(|&&c| c == b'.').count();
            dots <= 1
                && unsigned.iter().any(u8::is_ascii_digit)
                && unsigned.iter().all(|&c| c.is_ascii_digit() || c == b'.')
        }
        Field::AssumedExponent => {
            s.len() == 8
                && matches!(s[0], b' ' | b'+' | b'-')
                && digits(&s[1..6])
                && matches!(s[6], b'+' | b'-')
                && s[7].is_ascii_digit()
        }
        Field::Catalog => {
            digits(body)
                || (s.len() == 5 && s[0].is_ascii_uppercase() && s[0] != b'I' && s[0] != b'O' && digits(&s[1..]))
        }
        Field::Classification => matches!(s, [b'U' | b'C' | b'S']),
        Field::Free => true,
    }
}

/// The checksum digit of columns 1–68: the sum of the digits, each '-' counting 1, mod 10.
pub fn tle_checksum(line: &[u8]) -> u32 {
    line.iter()
        .take(TLE_LINE_LEN - 1)
        .map(|&c| match c {
            b'0'..=b'9' => (c - b'0') as u32,
            b'-' => 1,
            _ => 0,
        })
        .sum::<u32>()
        % 10
}

/// Refuses TLE line `n` (1 or 2) unless it is well formed on its own: 69 printable ASCII
/// characters, its line number in column 1, numeric fields where the format has them, the
/// checksum in column 69; the message says the line and the column.
pub fn validate_line(n: u8, line: &str) -> Result<(), String> {
    let name = line_name(n);
    if let Some((k, c)) = line.chars().enumerate().find(|(_, c)| !c.is_ascii() || c.is_ascii_control()) {
        return Err(format!("{name}, column {}: character {c:?} refused: a TLE is printable ASCII", k + 1));
    }
    let b = line.as_bytes();
    if b.len() != TLE_LINE_LEN {
        return Err(format!(
            "{name} has {} characters (columns 1-{}): a TLE line has {TLE_LINE_LEN}",
            b.len(),
            b.len()
        ));
    }
    if b[0] != b'0' + n {
        return Err(format!("{name}, column 1: line number '{}' refused: must be '{n}'", b[0] as char));
    }
    let (fields, blanks): (&[FieldSpec], &[usize]) =
        if n == 1 { (&LINE1_FIELDS, &LINE1_BLANKS) } else { (&LINE2_FIELDS, &LINE2_BLANKS) };
    for &col in blanks {
        if b[col - 1] != b' ' {
            return Err(format!(
                "{name}, column {col}: '{}' refused: must be blank (between fields)",
                b[col - 1] as char
            ));
        }
    }
    for &(first, last, what, kind) in fields {
        let s = &b[first - 1..last];
        if !field_ok(s, kind) {
            let cols = if first == last { format!("column {first}") } else { format!("columns {first}-{last}") };
            let expected = match kind {
                Field::Integer => "at least one digit (leading blanks allowed)",
                Field::Digits => "digits",
                Field::Decimal => "a decimal number",
                Field::AssumedFraction => "digits (a fraction with an assumed leading decimal point)",
                Field::AssumedExponent => "a mantissa and exponent with an assumed decimal point, e.g. ' 12345-3'",
                Field::Catalog => "digits or Alpha-5 (a letter then 4 digits)",
                Field::Classification => "U, C or S",
                Field::Free => "",
            };
            return Err(format!(
                "{name}, {cols} ({what}): \"{}\" refused: must be {expected}",
                String::from_utf8_lossy(s)
            ));
        }
    }
    let sum = tle_checksum(b);
    let given = (b[68] - b'0') as u32;
    if sum != given {
        return Err(format!(
            "{name}, column 69: checksum {given} refused: columns 1-68 give {sum} (sum of the digits, '-' counting 1, mod 10)"
        ));
    }
    Ok(())
}

fn decimal(line: &str, first: usize, last: usize) -> f64 {
    // validated by `validate_line`
    line[first - 1..last].trim().parse().unwrap_or(f64::NAN)
}

/// Checks two TLE lines: 69 printable ASCII characters, the line numbers '1' and '2' in
/// column 1, blanks between fields, each field's format (numeric fields numeric), the
/// checksum of column 69, equal satellite numbers (columns 3–7) and the ranges of the angles,
/// eccentricity, mean motion and epoch day. Every message names the line (with its ICD
/// variable, `orbit_tle_line1` / `orbit_tle_line2`) and the column(s).
pub fn validate_tle(line1: &str, line2: &str) -> Result<(), String> {
    validate_line(1, line1)?;
    validate_line(2, line2)?;
    if line1[2..7] != line2[2..7] {
        return Err(format!(
            "{} and {}, columns 3-7: satellite numbers \"{}\" and \"{}\" differ",
            line_name(1),
            line_name(2),
            &line1[2..7],
            &line2[2..7]
        ));
    }
    let (year, _) = tle_year_day(line1);
    let days_in_year = if year % 4 == 0 && (year % 100 != 0 || year % 400 == 0) { 366.0 } else { 365.0 };
    let day = decimal(line1, 21, 32);
    if !(1.0..days_in_year + 1.0).contains(&day) {
        return Err(format!(
            "{}, columns 21-32 (epoch day of year): {day} refused: must be in [1, {}) for {year}",
            line_name(1),
            days_in_year + 1.0
        ));
    }
    let ranges = [
        (9, 16, "inclination", 0.0, 180.0),
        (18, 25, "right ascension of the ascending node", 0.0, 360.0),
        (35, 42, "argument of perigee", 0.0, 360.0),
        (44, 51, "mean anomaly", 0.0, 360.0),
    ];
    for (first, last, what, lo, hi) in ranges {
        let x = decimal(line2, first, last);
        if !(lo..=hi).contains(&x) {
            return Err(format!(
                "{}, columns {first}-{last} ({what}): {x} deg refused: must be in [{lo}, {hi}]",
                line_name(2)
            ));
        }
    }
    let n = decimal(line2, 53, 63);
    if n.is_nan() || n <= 0.0 {
        return Err(format!("{}, columns 53-63 (mean motion): {n} rev/day refused: must be > 0", line_name(2)));
    }
    Ok(())
}

/// (4-digit year, day of year) of a validated line 1 (years 57–99 are 19xx, 00–56 20xx).
fn tle_year_day(line1: &str) -> (i32, f64) {
    let yy: i32 = line1[18..20].trim().parse().unwrap_or(0);
    (if yy < 57 { 2000 + yy } else { 1900 + yy }, decimal(line1, 21, 32))
}

/// UTC (two-part Julian date) to TT, by SOFA's leap-second table.
pub fn utc_to_tt(utc1: f64, utc2: f64) -> Result<(f64, f64), String> {
    let (tai1, tai2) = sofars::ts::utctai(utc1, utc2)
        .map_err(|s| format!("UTC Julian date {} refused by SOFA utctai (status {s})", utc1 + utc2))?;
    sofars::ts::taitt(tai1, tai2).map_err(|s| format!("SOFA taitt failed (status {s})"))
}

fn matrix_of(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
}

/// M = NPB(t)ᵀ R3(−Eq_E(t)), with r_GCRF = M r_TEME, at the UTC two-part Julian date
/// (`utc1` + `utc2`), evaluated exactly (IAU 2006/2000A; ~0.1 ms).
pub fn teme_to_gcrf_matrix(utc1: f64, utc2: f64) -> Result<Matrix3<f64>, String> {
    let (tt1, tt2) = utc_to_tt(utc1, utc2)?;
    let npb = matrix_of(&sofars::pnp::pnm06a(tt1, tt2));
    // R3(−Eq_E) R3(GMST82 − GMST06) = R3(GMST82 − GMST06 − Eq_E); UT1 ≈ UTC (module docs).
    let d_gmst = sofars::vm::anpm(sofars::erst::gmst82(utc1, utc2) - sofars::erst::gmst06(utc1, utc2, tt1, tt2));
    let theta = d_gmst - sofars::erst::ee06a(tt1, tt2);
    let (s, c) = theta.sin_cos();
    let r3 = Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
    Ok(npb.transpose() * r3)
}

/// The Celestial Intermediate Pole (the true pole of date) in GCRF at a UTC two-part Julian
/// date: the third row of NPB (IAU 2006/2000A), e.g. a pole for
/// [`J2Orbit::with_pole`](crate::orbit_j2::J2Orbit::with_pole).
pub fn cip_pole_gcrf(utc1: f64, utc2: f64) -> Result<Vector3<f64>, String> {
    let (tt1, tt2) = utc_to_tt(utc1, utc2)?;
    let npb = sofars::pnp::pnm06a(tt1, tt2);
    Ok(Vector3::new(npb[2][0], npb[2][1], npb[2][2]))
}

impl Sgp4Orbit {
    /// The orbit of a TLE (validated by [`validate_tle`]) with t = 0 at `epoch_jd_utc`;
    /// refuses a TLE epoch more than `max_age_days` from `epoch_jd_utc` (`f64::INFINITY`
    /// accepts any), and elements SGP4 cannot start from (its message).
    pub fn new(line1: &str, line2: &str, epoch_jd_utc: f64, max_age_days: f64) -> Result<Sgp4Orbit, String> {
        let (line1, line2) = (line1.trim_end_matches(['\r', '\n']), line2.trim_end_matches(['\r', '\n']));
        validate_tle(line1, line2)?;
        if !epoch_jd_utc.is_finite() {
            return Err(format!("epoch_jd = {epoch_jd_utc} refused: must be finite"));
        }
        if max_age_days.is_nan() || max_age_days < 0.0 {
            return Err(format!("max_age_days = {max_age_days} refused: must be >= 0"));
        }
        let elements = sgp4::Elements::from_tle(None, line1.as_bytes(), line2.as_bytes())
            .map_err(|e| format!("orbit_tle_line1/orbit_tle_line2 refused by the sgp4 parser: {e}"))?;
        let deg = std::f64::consts::PI / 180.0;
        let orbit0 = sgp4::Orbit::from_kozai_elements(
            &sgp4::WGS72,
            elements.inclination * deg,
            elements.right_ascension * deg,
            elements.eccentricity,
            elements.argument_of_perigee * deg,
            elements.mean_anomaly * deg,
            elements.mean_motion * (std::f64::consts::PI / 720.0),
        )
        .map_err(|e| format!("orbit_tle_line2 refused: {e}"))?;
        let constants = sgp4::Constants::new(
            sgp4::WGS72,
            sgp4::iau_epoch_to_sidereal_time,
            elements.epoch(),
            elements.drag_term,
            orbit0,
        )
        .map_err(|e| format!("orbit_tle_line2 refused: {e}"))?;
        let (year, day) = tle_year_day(line1);
        let (d1, d2) = sofars::cal::cal2jd(year, 1, 1).map_err(|s| format!("TLE epoch year {year}: status {s}"))?;
        let tle_epoch_jd_utc = (d1 + d2 - 1.0, day);
        let days_from_tle = (epoch_jd_utc - tle_epoch_jd_utc.0) - tle_epoch_jd_utc.1;
        if days_from_tle.is_nan() || days_from_tle.abs() > max_age_days {
            return Err(format!(
                "{}, columns 19-32: TLE epoch JD {:.8} (UTC) is {:.3} days from epoch_jd = {epoch_jd_utc}; \
                 at most {max_age_days} days allowed (max_age_days)",
                line_name(1),
                tle_epoch_jd_utc.0 + tle_epoch_jd_utc.1,
                -days_from_tle
            ));
        }
        Ok(Sgp4Orbit {
            spec: Sgp4OrbitSpec { line1: line1.to_string(), line2: line2.to_string(), epoch_jd_utc, max_age_days },
            constants,
            tle_epoch_jd_utc,
            minutes_at_t0: days_from_tle * MINUTES_PER_DAY,
            cache: FrameCache { node: None, m0: Matrix3::zeros(), m1: Matrix3::zeros() },
            resonance: None,
        })
    }

    /// What the orbit was built from.
    pub fn spec(&self) -> &Sgp4OrbitSpec {
        &self.spec
    }

    /// The TLE epoch, UTC Julian date.
    pub fn tle_epoch_jd_utc(&self) -> f64 {
        self.tle_epoch_jd_utc.0 + self.tle_epoch_jd_utc.1
    }

    /// tsince [min from the TLE epoch] at FMU time `t_s`.
    pub fn minutes_since_tle_epoch(&self, t_s: f64) -> f64 {
        self.minutes_at_t0 + t_s / 60.0
    }

    /// SGP4's position [m] and velocity [m/s] in TEME at `minutes` from the TLE epoch (no
    /// frame conversion; what Vallado's code gives, in SI units). Stateless: a resonant
    /// deep-space orbit re-runs its resonance integrator from the TLE epoch (see
    /// [`Sgp4Orbit::state_at`] for the cached path, which gives the same bits).
    pub fn teme_at_minutes(&self, minutes: f64) -> Result<(Vector3<f64>, Vector3<f64>), String> {
        self.check_minutes(minutes)?;
        let mut state = self.constants.initial_state();
        self.finish(
            minutes,
            self.constants.propagate_from_state(sgp4::MinutesSinceEpoch(minutes), state.as_mut(), false),
        )
    }

    /// As [`Sgp4Orbit::teme_at_minutes`], keeping the resonance integrator's state (at its last
    /// 720 min node) between calls: the crate's integrator steps on a fixed grid from the epoch
    /// and ends with a Taylor step from the last node it keeps, so the result is the same bits
    /// as from the epoch; a call behind the kept node (or across the epoch) restarts it.
    fn teme_at_minutes_cached(&mut self, minutes: f64) -> Result<(Vector3<f64>, Vector3<f64>), String> {
        self.check_minutes(minutes)?;
        let behind = match &self.resonance {
            Some(ResonanceCache(s)) => {
                (s.t() != 0.0 && s.t().is_sign_positive() != minutes.is_sign_positive()) || minutes.abs() < s.t().abs()
            }
            None => true,
        };
        if behind {
            self.resonance = self.constants.initial_state().map(ResonanceCache);
        }
        let state = self.resonance.as_mut().map(|c| &mut c.0);
        let p = self.constants.propagate_from_state(sgp4::MinutesSinceEpoch(minutes), state, false);
        self.finish(minutes, p)
    }

    fn check_minutes(&self, minutes: f64) -> Result<(), String> {
        // (the crate's resonance integrator would loop forever on a NaN)
        if minutes.is_finite() && minutes.abs() <= MAX_TSINCE_MIN {
            Ok(())
        } else {
            Err(format!(
                "SGP4 refused at {minutes} min from the TLE epoch (satellite {}): |tsince| must be finite and <= {MAX_TSINCE_MIN} min (100 years)",
                self.spec.line1[2..7].trim()
            ))
        }
    }

    fn finish(
        &self,
        minutes: f64,
        p: Result<sgp4::Prediction, sgp4::Error>,
    ) -> Result<(Vector3<f64>, Vector3<f64>), String> {
        let p = p.map_err(|e| {
            format!("SGP4 failed at {minutes} min from the TLE epoch (satellite {}): {e}", self.spec.line1[2..7].trim())
        })?;
        let r = Vector3::from(p.position) * 1e3;
        let v = Vector3::from(p.velocity) * 1e3;
        // Vallado's error 6 (the crate does not check it): the satellite has decayed.
        if r.norm().is_nan() || r.norm() < WGS72_RADIUS_M {
            return Err(format!(
                "SGP4 failed at {minutes} min from the TLE epoch (satellite {}): the satellite has decayed \
                 (r = {:.3} km < {} km, the WGS72 radius)",
                self.spec.line1[2..7].trim(),
                r.norm() / 1e3,
                WGS72_RADIUS_M / 1e3
            ));
        }
        Ok((r, v))
    }

    /// Position [m] and velocity [m/s] in TEME at FMU time `t_s`.
    pub fn state_teme_at(&self, t_s: f64) -> Result<(Vector3<f64>, Vector3<f64>), String> {
        self.teme_at_minutes(self.minutes_since_tle_epoch(t_s))
    }

    /// The exact M(t) (no interpolation) at FMU time `t_s`.
    pub fn teme_to_gcrf_exact(&self, t_s: f64) -> Result<Matrix3<f64>, String> {
        teme_to_gcrf_matrix(self.spec.epoch_jd_utc, t_s / SECONDS_PER_DAY)
    }

    /// M(t) and Ṁ(t) [1/s] at FMU time `t_s`, interpolated between the 3 h nodes.
    pub fn teme_to_gcrf_interpolated(&mut self, t_s: f64) -> Result<(Matrix3<f64>, Matrix3<f64>), String> {
        let q = (t_s / FRAME_NODE_STEP_S).floor();
        if q.is_nan() || q.abs() >= 9.0e15 {
            return Err(format!("t = {t_s} s refused: must be finite"));
        }
        let k = q as i64;
        let node = |j: i64| self.teme_to_gcrf_exact(j as f64 * FRAME_NODE_STEP_S);
        match self.cache.node {
            Some(c) if c == k => {}
            Some(c) if c + 1 == k => {
                let m1 = node(k + 1)?;
                self.cache = FrameCache { node: Some(k), m0: self.cache.m1, m1 };
            }
            _ => {
                let (m0, m1) = (node(k)?, node(k + 1)?);
                self.cache = FrameCache { node: Some(k), m0, m1 };
            }
        }
        let c = &self.cache;
        let s = (t_s - k as f64 * FRAME_NODE_STEP_S) / FRAME_NODE_STEP_S;
        let dm = c.m1 - c.m0;
        Ok((c.m0 + dm * s, dm / FRAME_NODE_STEP_S))
    }

    /// Position and velocity in N (GCRF) at FMU time `t_s` (module docs for the frames). An
    /// error when SGP4 fails (a decayed or diverging orbit) or `t_s` is not finite.
    ///
    /// The [`OrbitState`] eccentric anomaly is the osculating two-body one (diagnostics).
    pub fn state_at(&mut self, t_s: f64) -> Result<OrbitState, String> {
        let (r_teme, v_teme) = self.teme_at_minutes_cached(self.minutes_since_tle_epoch(t_s))?;
        let (m, m_dot) = self.teme_to_gcrf_interpolated(t_s)?;
        Ok(osculating_orbit_state(&(m * r_teme), &(m * v_teme + m_dot * r_teme)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // ISS (ZARYA), from the sgp4 crate's documentation (epoch 2008-09-20).
    const ISS1: &str = "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927";
    const ISS2: &str = "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537";
    const ISS_EPOCH_JD: f64 = 2454730.01782528; // 2008 Jan 0.0 = 2454465.5, + 264.51782528

    fn with_char(line: &str, col: usize, c: char) -> String {
        let mut s: Vec<char> = line.chars().collect();
        s[col - 1] = c;
        s.into_iter().collect()
    }

    /// Replaces columns and fixes the checksum, so that the field check is what refuses.
    fn with_field(line: &str, first: usize, text: &str) -> String {
        let mut b = line.as_bytes().to_vec();
        b[first - 1..first - 1 + text.len()].copy_from_slice(text.as_bytes());
        b[68] = b'0' + tle_checksum(&b) as u8;
        String::from_utf8(b).unwrap()
    }

    fn iss() -> Sgp4Orbit {
        Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD + 0.25, DEFAULT_MAX_AGE_DAYS).unwrap()
    }

    #[test]
    fn tle_epoch_and_time_offset() {
        let o = iss();
        assert!((o.tle_epoch_jd_utc() - ISS_EPOCH_JD).abs() < 1e-9);
        assert!((o.minutes_since_tle_epoch(0.0) - 360.0).abs() < 1e-6);
        assert!((o.minutes_since_tle_epoch(600.0) - 370.0).abs() < 1e-6);
        // the same time reached through either epoch gives the same TEME state
        let at_tle = Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD, 1.0).unwrap();
        let (a, b) = (o.state_teme_at(60.0).unwrap(), at_tle.state_teme_at(0.25 * 86400.0 + 60.0).unwrap());
        assert!((a.0 - b.0).norm() < 1e-6);
    }

    /// Each kind of bad TLE is refused with its line and column.
    #[test]
    fn bad_tles_are_refused_with_line_and_column() {
        let cases: Vec<(String, String, &str)> = vec![
            (ISS1[..68].to_string(), ISS2.into(), "TLE line 1 (orbit_tle_line1) has 68 characters"),
            (ISS1.into(), format!("{ISS2} "), "TLE line 2 (orbit_tle_line2) has 70 characters"),
            (
                with_char(ISS1, 69, '8'),
                ISS2.into(),
                "TLE line 1 (orbit_tle_line1), column 69: checksum 8 refused: columns 1-68 give 7",
            ),
            (ISS1.into(), with_char(ISS2, 69, '0'), "TLE line 2 (orbit_tle_line2), column 69: checksum 0"),
            (with_char(ISS1, 1, '3'), ISS2.into(), "TLE line 1 (orbit_tle_line1), column 1: line number '3'"),
            (ISS2.into(), ISS1.into(), "TLE line 1 (orbit_tle_line1), column 1: line number '2'"),
            (
                ISS1.into(),
                with_field(ISS2, 9, " 51.6x16"),
                "TLE line 2 (orbit_tle_line2), columns 9-16 (inclination [deg])",
            ),
            (ISS1.into(), with_field(ISS2, 27, "00067O3"), "columns 27-33 (eccentricity)"),
            (
                with_field(ISS1, 21, "264.5178252x"),
                ISS2.into(),
                "TLE line 1 (orbit_tle_line1), columns 21-32 (epoch day of year)",
            ),
            (with_field(ISS1, 54, "-11606x4"), ISS2.into(), "columns 54-61 (drag term B*)"),
            (with_field(ISS1, 19, "0x"), ISS2.into(), "columns 19-20 (epoch year)"),
            (with_field(ISS1, 8, "X"), ISS2.into(), "column 8 (classification)"),
            (with_field(ISS1, 33, "1"), ISS2.into(), "column 33: '1' refused: must be blank"),
            (
                with_field(ISS1, 3, "25545"),
                ISS2.into(),
                "columns 3-7: satellite numbers \"25545\" and \"25544\" differ",
            ),
            (ISS1.into(), with_field(ISS2, 9, "181.6416"), "columns 9-16 (inclination): 181.6416 deg refused"),
            (ISS1.into(), with_field(ISS2, 53, " 0.00000000"), "columns 53-63 (mean motion): 0 rev/day refused"),
            (
                with_field(ISS1, 21, "367.51782528"),
                ISS2.into(),
                "columns 21-32 (epoch day of year): 367.51782528 refused",
            ),
            (with_char(ISS1, 30, 'é'), ISS2.into(), "TLE line 1 (orbit_tle_line1), column 30: character 'é' refused"),
        ];
        for (l1, l2, expected) in cases {
            let e = Sgp4Orbit::new(&l1, &l2, ISS_EPOCH_JD, DEFAULT_MAX_AGE_DAYS).unwrap_err();
            assert!(e.contains(expected), "expected {expected:?}, got {e:?}");
        }
        // a fixed-up line is accepted again (the test helper itself is right)
        assert!(Sgp4Orbit::new(&with_field(ISS1, 65, " 292"), ISS2, ISS_EPOCH_JD, 30.0).is_ok());
    }

    /// The TLE age limit: 30 days by default, `max_age_days` allows more or less.
    #[test]
    fn tle_age_is_limited() {
        let e = Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD + 31.0, DEFAULT_MAX_AGE_DAYS).unwrap_err();
        assert!(e.contains("columns 19-32") && e.contains("-31.000 days") && e.contains("max_age_days"), "{e}");
        assert!(Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD - 29.0, DEFAULT_MAX_AGE_DAYS).is_ok());
        assert!(Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD + 31.0, 40.0).is_ok());
        assert!(Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD + 1.0, 0.5).is_err());
        assert!(Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD + 1e4, f64::INFINITY).is_ok());
        assert!(Sgp4Orbit::new(ISS1, ISS2, ISS_EPOCH_JD, f64::NAN).is_err());
        assert!(Sgp4Orbit::new(ISS1, ISS2, f64::NAN, 30.0).is_err());
    }

    /// Truth: M is a rotation (orthonormal, det 1); TEME and GCRF differ by precession since
    /// J2000 (~2008: 8.7 years × 50.3″/yr ≈ 2.1e-3 rad about the ecliptic pole) plus nutation
    /// and bias; and M maps the CIP (true pole) to TEME's Z axis.
    #[test]
    fn teme_to_gcrf_is_the_precession_rotation() {
        let m = teme_to_gcrf_matrix(ISS_EPOCH_JD, 0.0).unwrap();
        assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-14);
        assert!((m.determinant() - 1.0).abs() < 1e-14);
        let angle = ((m.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
        assert!((angle - 2.12e-3).abs() < 0.1e-3, "{angle}");
        let pole = cip_pole_gcrf(ISS_EPOCH_JD, 0.0).unwrap();
        assert!((m * Vector3::z() - pole).norm() < 1e-15);
    }

    /// Truth: the interpolated M and Ṁ against the exact M and its central difference, over 3
    /// days at points between the nodes: < 1e-9 rad and < 1e-12 rad/s (measured 3e-10 and 3e-13).
    #[test]
    fn frame_interpolation_error() {
        let mut o = iss();
        let (mut worst, mut worst_rate) = (0.0_f64, 0.0_f64);
        for k in 0..60 {
            let t = k as f64 * 4321.0 - 2000.0;
            let (mi, md) = o.teme_to_gcrf_interpolated(t).unwrap();
            let me = o.teme_to_gcrf_exact(t).unwrap();
            worst = worst.max((mi - me).amax());
            let dt = 60.0;
            let rate = (o.teme_to_gcrf_exact(t + dt).unwrap() - o.teme_to_gcrf_exact(t - dt).unwrap()) / (2.0 * dt);
            worst_rate = worst_rate.max((md - rate).amax());
        }
        assert!(worst < 1e-9 && worst_rate < 1e-12, "{worst:e} rad, {worst_rate:e} rad/s");
    }

    /// The GCRF state depends on t only (not on the cache's history), survives a serde round
    /// trip, and its velocity is the derivative of its position (the frame rate is included).
    #[test]
    fn gcrf_state_depends_on_time_only() {
        let mut a = iss();
        let mut b = iss();
        let fresh = a.state_at(7000.0).unwrap();
        for t in [30000.0, -500.0, 6999.0, 11000.0] {
            b.state_at(t).unwrap();
        }
        assert_eq!(b.state_at(7000.0).unwrap(), fresh);
        let json = serde_json_roundtrip(&b);
        let mut c: Sgp4Orbit = json;
        assert_eq!(c, b);
        assert_eq!(c.state_at(7000.0).unwrap(), fresh);
        // The frame's rate: v_GCRF − M v_TEME = Ṁ r_TEME (~6e-5 m/s in LEO) is what the
        // GCRF positions' central difference (±0.5 s) has beyond M times the TEME positions'.
        let m = a.teme_to_gcrf_exact(7000.0).unwrap();
        let (r_t, v_t) = a.state_teme_at(7000.0).unwrap();
        let frame_term = fresh.v_n_m_s - m * v_t;
        let d_gcrf = a.state_at(7000.5).unwrap().r_n_m - a.state_at(6999.5).unwrap().r_n_m;
        let d_teme = a.state_teme_at(7000.5).unwrap().0 - a.state_teme_at(6999.5).unwrap().0;
        let fd_frame_term = d_gcrf - m * d_teme;
        assert!((4e-5..1e-4).contains(&frame_term.norm()), "{:e} m/s", frame_term.norm());
        assert!((frame_term - fd_frame_term).norm() < 1e-7, "{:e}", (frame_term - fd_frame_term).norm());
        assert!((fresh.r_n_m - m * r_t).norm() < 1e-9 * r_t.norm());
        assert!(a.state_at(f64::NAN).is_err());
    }

    fn serde_json_roundtrip(o: &Sgp4Orbit) -> Sgp4Orbit {
        let bytes = postcard::to_allocvec(o).unwrap();
        postcard::from_bytes(&bytes).unwrap()
    }

    /// A forged serialised spec is revalidated on deserialisation.
    #[test]
    fn deserialisation_revalidates() {
        let mut spec = iss().spec().clone();
        spec.line2 = with_char(&spec.line2, 69, '0');
        let bytes = postcard::to_allocvec(&spec).unwrap();
        assert!(postcard::from_bytes::<Sgp4Orbit>(&bytes).is_err());
    }

    /// The kept resonance state gives the same bits as integrating from the TLE epoch, in any
    /// call order (forward, backward, across the epoch); tsince NaN or beyond 100 years is an
    /// error (the crate's integrator would not end on a NaN).
    #[test]
    fn resonance_cache_is_transparent() {
        let molniya = (
            "1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
            "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656",
        );
        let geo = (
            "1 24208U 96044A   06177.04061740 -.00000094  00000-0  10000-3 0  1600",
            "2 24208   3.8536  80.0121 0026640 311.0977  48.3000  1.00778054 36119",
        );
        for (l1, l2) in [molniya, geo] {
            let jd = Sgp4Orbit::new(l1, l2, 0.0, f64::INFINITY).unwrap().tle_epoch_jd_utc();
            let mut o = Sgp4Orbit::new(l1, l2, jd, 1.0).unwrap();
            for minutes in [0.0, 100.0, 2000.0, 1999.0, 7300.5, 721.0, -10.0, -5000.0, -4000.0, 30000.0] {
                let t = minutes * 60.0;
                let cached = o.teme_at_minutes_cached(o.minutes_since_tle_epoch(t)).unwrap();
                assert_eq!(cached, o.state_teme_at(t).unwrap(), "{minutes} min");
            }
            assert!(o.resonance.is_some());
            assert!(o.teme_at_minutes(f64::NAN).unwrap_err().contains("must be finite"));
            assert!(o.teme_at_minutes(1e12).is_err());
        }
    }

    /// A decayed orbit is an error, not NaN (verification case 28872, MINOTAUR R/B, lost in
    /// ~50 min per Vallado et al.).
    #[test]
    fn decay_is_an_error() {
        let l1 = "1 28872U 05037B   05333.02012661  .25992681  00000-0  24476-3 0  1534";
        let l2 = "2 28872  96.4736 157.9986 0303955 244.0492 110.6523 16.46015938 10708";
        let o = Sgp4Orbit::new(l1, l2, 0.0, f64::INFINITY).unwrap();
        assert!(o.teme_at_minutes(0.0).is_ok());
        let e = o.teme_at_minutes(60.0).unwrap_err();
        assert!(e.contains("SGP4 failed at 60 min") && e.contains("28872"), "{e}");
    }
}
