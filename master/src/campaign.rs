//! Monte Carlo campaigns: the campaign file (which quantities are dispersed, how, within which
//! bounds), the inputs of case i drawn from its own random streams, and the case applied to
//! the shared plan.
//!
//! # Determinism
//! Case i is a pure function of (campaign seed, i): each dispersed quantity draws from its own
//! ChaCha20 stream whose 256-bit key is the campaign seed (8 bytes, little endian) followed by
//! the quantity's name (zero padded), with the 64-bit stream number i and the word position 0.
//! Nothing is shared between cases or between quantities, so the order in which cases run,
//! the number of threads, the sharding and the machine do not matter; adding a dispersion
//! does not change the others. The samplers use only IEEE-754 operations that are exactly
//! rounded everywhere (+, −, ×, ÷, √): uniform values from the top 53 bits of a 64-bit word,
//! directions and rotations by Marsaglia's (1972) rejection methods on the unit disc (no
//! sin/cos), integers by rejection (no modulo bias). Only `distribution = "normal"` (ln) and a
//! nonzero `axes_max_deg` (sin, cos) call the platform's libm.

use crate::mission::MissionPlan;
use cosim::scenario::Scenario;
use cosim::ssp::{self, ParamValue};
use cosim::system::{self, BuildOptions, SystemPlan, ValueOrigin};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The default campaign, compiled in (`master/systems/campaign.toml`).
pub const DEFAULT_CAMPAIGN: &str = include_str!("../systems/campaign.toml");

/// A campaign file that cannot be used, with the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CampaignError(pub String);

impl std::fmt::Display for CampaignError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CampaignError {}

impl From<CampaignError> for crate::Error {
    fn from(e: CampaignError) -> Self {
        crate::Error::Config(system::ConfigError(e.0))
    }
}

fn err<T>(m: impl Into<String>) -> Result<T, CampaignError> {
    Err(CampaignError(m.into()))
}

// ---------------------------------------------------------------------------------------
// random streams

/// One quantity's random stream of one case.
pub struct Stream(ChaCha20Rng);

impl Stream {
    /// The stream of `quantity` (at most 24 bytes) for case `case` of a campaign `seed`.
    pub fn new(seed: u64, quantity: &str, case: u64) -> Stream {
        let tag = quantity.as_bytes();
        assert!(tag.len() <= 24, "stream tag {quantity:?} longer than 24 bytes");
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..8 + tag.len()].copy_from_slice(tag);
        let mut rng = ChaCha20Rng::from_seed(key);
        rng.set_stream(case);
        rng.set_word_pos(0);
        Stream(rng)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [0, 1), a multiple of 2⁻⁵³.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// Uniform in [a, b).
    pub fn uniform(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Uniform in (−1, 1).
    fn symmetric(&mut self) -> f64 {
        loop {
            let x = 2.0 * self.unit() - 1.0;
            if x > -1.0 {
                return x;
            }
        }
    }

    /// An integer uniform in [lo, hi] (rejection: no modulo bias).
    pub fn integer(&mut self, lo: i64, hi: i64) -> i64 {
        assert!(lo <= hi);
        let span = (hi as i128 - lo as i128 + 1) as u128;
        if span > u64::MAX as u128 {
            return self.next_u64() as i64;
        }
        let span = span as u64;
        let zone = u64::MAX - (u64::MAX % span + 1) % span; // largest multiple of span, minus 1
        loop {
            let x = self.next_u64();
            if x <= zone {
                return (lo as i128 + (x % span) as i128) as i64;
            }
        }
    }

    /// A standard normal value (Marsaglia's polar method).
    pub fn normal(&mut self) -> f64 {
        loop {
            let (u, v) = (self.symmetric(), self.symmetric());
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                return u * (-2.0 * s.ln() / s).sqrt();
            }
        }
    }

    /// A point uniform in the open unit disc, (x, y, x² + y²) with x² + y² > 0.
    fn disc(&mut self) -> (f64, f64, f64) {
        loop {
            let (x, y) = (self.symmetric(), self.symmetric());
            let s = x * x + y * y;
            if s > 0.0 && s < 1.0 {
                return (x, y, s);
            }
        }
    }

    /// A direction uniform on the unit sphere (Marsaglia 1972).
    pub fn direction(&mut self) -> [f64; 3] {
        let (x, y, s) = self.disc();
        let r = 2.0 * (1.0 - s).sqrt();
        normalized3([x * r, y * r, 1.0 - 2.0 * s])
    }

    /// A unit quaternion uniform on S³, i.e. a rotation uniform over SO(3) (Haar measure)
    /// (Marsaglia 1972: two points in the unit disc).
    pub fn quaternion(&mut self) -> [f64; 4] {
        let (x1, x2, s1) = self.disc();
        let (x3, x4, s2) = self.disc();
        let f = ((1.0 - s1) / s2).sqrt();
        let q = [x1, x2, x3 * f, x4 * f];
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
    }
}

fn normalized3(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The DCM of a unit quaternion q = [s, x, y, z] (scalar first), row-major. With v_B = A v_N
/// and q the rotation from N to B: A = (s² − |v|²) I + 2 v vᵀ − 2 s [v×].
pub fn dcm_of_quaternion(q: &[f64; 4]) -> [f64; 9] {
    let [s, x, y, z] = *q;
    [
        s * s + x * x - y * y - z * z,
        2.0 * (x * y + s * z),
        2.0 * (x * z - s * y),
        2.0 * (x * y - s * z),
        s * s - x * x + y * y - z * z,
        2.0 * (y * z + s * x),
        2.0 * (x * z + s * y),
        2.0 * (y * z - s * x),
        s * s - x * x - y * y + z * z,
    ]
}

/// The quaternion (scalar first, s ≥ 0) of a rotation DCM (Shepperd's method).
pub fn quaternion_of_dcm(a: &[f64; 9]) -> [f64; 4] {
    let (t, a11, a22, a33) = (a[0] + a[4] + a[8], a[0], a[4], a[8]);
    let q = if t >= a11 && t >= a22 && t >= a33 {
        let s = 0.5 * (1.0 + t).sqrt();
        [s, (a[5] - a[7]) / (4.0 * s), (a[6] - a[2]) / (4.0 * s), (a[1] - a[3]) / (4.0 * s)]
    } else if a11 >= a22 && a11 >= a33 {
        let x = 0.5 * (1.0 + 2.0 * a11 - t).sqrt();
        [(a[5] - a[7]) / (4.0 * x), x, (a[1] + a[3]) / (4.0 * x), (a[2] + a[6]) / (4.0 * x)]
    } else if a22 >= a33 {
        let y = 0.5 * (1.0 + 2.0 * a22 - t).sqrt();
        [(a[6] - a[2]) / (4.0 * y), (a[1] + a[3]) / (4.0 * y), y, (a[5] + a[7]) / (4.0 * y)]
    } else {
        let z = 0.5 * (1.0 + 2.0 * a33 - t).sqrt();
        [(a[1] - a[3]) / (4.0 * z), (a[2] + a[6]) / (4.0 * z), (a[5] + a[7]) / (4.0 * z), z]
    };
    if q[0] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

// ---------------------------------------------------------------------------------------
// the campaign file

/// How the GNC's onboard value of a dispersed plant quantity is set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Knowledge {
    /// The GNC keeps its nominal value (the dispersion is a knowledge error).
    Nominal,
    /// The GNC is given the dispersed value.
    True,
}

/// A scalar dispersion.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum ScalarDist {
    None,
    /// Uniform in [min, max).
    Uniform {
        min: f64,
        max: f64,
    },
    /// nominal × (1 + U(−percent, percent) / 100).
    UniformPercent {
        percent: f64,
    },
    /// nominal + sigma N(0, 1), redrawn until in [min, max].
    Normal {
        sigma: f64,
        min: f64,
        max: f64,
    },
    /// nominal × (1 + sigma_percent N(0, 1) / 100), redrawn until within ± percent.
    NormalPercent {
        sigma_percent: f64,
        percent: f64,
    },
}

/// A 3-vector dispersion.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum VectorDist {
    None,
    /// Each axis uniform in [min[k], max[k]).
    Uniform {
        min: [f64; 3],
        max: [f64; 3],
    },
    /// A uniformly random direction, the magnitude uniform in [magnitude_min, magnitude_max).
    UniformDirection {
        magnitude_min: f64,
        magnitude_max: f64,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum SeedDist {
    None,
    Uniform {
        min: i64,
        max: i64,
    },
    /// first + i.
    Offset {
        first: i64,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum AttitudeDist {
    None,
    UniformRotation,
}

/// The inertia: principal moments dispersed (only the percent forms of [`ScalarDist`]), the
/// principal axes optionally rotated, kept physical by redrawing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InertiaDist {
    pub moments: ScalarDist,
    pub axes_max_deg: f64,
    pub gnc: Knowledge,
    pub max_tries: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LimitDist {
    pub value: ScalarDist,
    pub gnc: Knowledge,
}

/// Every dispersed quantity (`none` where not dispersed).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Dispersions {
    pub sensor_seed: SeedDist,
    pub initial_rate: VectorDist,
    pub initial_attitude: AttitudeDist,
    pub inertia: InertiaDist,
    pub residual_dipole: VectorDist,
    pub orbit_phase: ScalarDist,
    pub orbit_node: ScalarDist,
    pub mtq_max: LimitDist,
    pub rw_torque_max: LimitDist,
    pub rw_h_max: LimitDist,
}

/// The sections of `[dispersions]`, in the order they are drawn and reported.
pub const QUANTITIES: [&str; 10] = [
    "sensor_seed",
    "initial_rate",
    "initial_attitude",
    "inertia",
    "residual_dipole",
    "orbit_phase",
    "orbit_node",
    "mtq_max",
    "rw_torque_max",
    "rw_h_max",
];

/// A campaign: the mission it disperses and how.
#[derive(Clone, Debug)]
pub struct Campaign {
    pub name: String,
    pub description: String,
    pub seed: u64,
    /// The default number of runs (`--runs` overrides it).
    pub runs: Option<u64>,
    /// The system (None: the embedded default system).
    pub system: Option<PathBuf>,
    /// The scenario (None: the embedded default scenario).
    pub scenario: Option<PathBuf>,
    pub stop_time_s: Option<f64>,
    pub settling_time_s: Option<f64>,
    pub dispersions: Dispersions,
    /// The campaign file's text, and where it came from (for messages).
    pub text: String,
    pub label: String,
}

type Table = toml::map::Map<String, toml::Value>;

fn num(section: &str, t: &Table, key: &str) -> Result<Option<f64>, CampaignError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(x)) => Ok(Some(*x)),
        Some(toml::Value::Integer(x)) => Ok(Some(*x as f64)),
        Some(v) => err(format!("[dispersions.{section}] {key} = {v}: expected a number")),
    }
}

fn need(section: &str, t: &Table, key: &str) -> Result<f64, CampaignError> {
    let x = num(section, t, key)?
        .ok_or_else(|| CampaignError(format!("[dispersions.{section}]: `{key}` is missing for this distribution")))?;
    if !x.is_finite() {
        return err(format!("[dispersions.{section}] {key} = {x}: must be finite"));
    }
    Ok(x)
}

fn int(section: &str, t: &Table, key: &str) -> Result<i64, CampaignError> {
    match t.get(key) {
        Some(toml::Value::Integer(x)) => Ok(*x),
        Some(v) => err(format!("[dispersions.{section}] {key} = {v}: expected an integer")),
        None => err(format!("[dispersions.{section}]: `{key}` is missing for this distribution")),
    }
}

fn vec3(section: &str, t: &Table, key: &str) -> Result<[f64; 3], CampaignError> {
    let bad = || CampaignError(format!("[dispersions.{section}] `{key}`: expected an array of 3 numbers"));
    let a = t.get(key).and_then(|v| v.as_array()).ok_or_else(bad)?;
    if a.len() != 3 {
        return Err(bad());
    }
    let mut o = [0.0; 3];
    for (k, v) in a.iter().enumerate() {
        o[k] = match v {
            toml::Value::Float(x) if x.is_finite() => *x,
            toml::Value::Integer(x) => *x as f64,
            _ => return Err(bad()),
        };
    }
    Ok(o)
}

/// Refuses keys other than `allowed` (and `distribution`) in a section.
fn only(section: &str, t: &Table, dist: &str, allowed: &[&str]) -> Result<(), CampaignError> {
    for k in t.keys() {
        if k != "distribution" && !allowed.contains(&k.as_str()) {
            let list = if allowed.is_empty() { "none".to_string() } else { allowed.join(", ") };
            return err(format!(
                "[dispersions.{section}]: unknown key `{k}` for distribution = \"{dist}\" (allowed: {list})"
            ));
        }
    }
    Ok(())
}

fn distribution<'a>(section: &str, t: &'a Table) -> Result<&'a str, CampaignError> {
    match t.get("distribution") {
        Some(toml::Value::String(s)) => Ok(s.as_str()),
        Some(v) => err(format!("[dispersions.{section}] distribution = {v}: expected a string")),
        None => err(format!("[dispersions.{section}]: `distribution` is missing")),
    }
}

fn unknown_distribution<T>(section: &str, d: &str, allowed: &str) -> Result<T, CampaignError> {
    err(format!("[dispersions.{section}] distribution = \"{d}\" is not known here (allowed: {allowed})"))
}

fn knowledge(section: &str, t: &Table) -> Result<Knowledge, CampaignError> {
    match t.get("gnc") {
        None => Ok(Knowledge::Nominal),
        Some(toml::Value::String(s)) if s == "nominal" => Ok(Knowledge::Nominal),
        Some(toml::Value::String(s)) if s == "true" => Ok(Knowledge::True),
        Some(v) => err(format!(
            "[dispersions.{section}] gnc = {v}: expected \"nominal\" (the GNC keeps its nominal value) or \"true\" (the GNC is told the dispersed value)"
        )),
    }
}

fn ordered(section: &str, lo: f64, hi: f64, what: &str) -> Result<(), CampaignError> {
    if lo > hi {
        return err(format!("[dispersions.{section}]: {what} lower bound {lo} above the upper bound {hi}"));
    }
    Ok(())
}

fn scalar(section: &str, t: &Table, extra: &[&str]) -> Result<ScalarDist, CampaignError> {
    let d = distribution(section, t)?;
    let with = |keys: &[&str]| -> Vec<String> { keys.iter().chain(extra).map(|s| s.to_string()).collect() };
    let check = |keys: &[&str]| -> Result<(), CampaignError> {
        let w = with(keys);
        let refs: Vec<&str> = w.iter().map(String::as_str).collect();
        only(section, t, d, &refs)
    };
    let percent_ok = |p: f64, what: &str| {
        if p < 0.0 {
            err(format!("[dispersions.{section}] {what} = {p}: must be ≥ 0"))
        } else {
            Ok(())
        }
    };
    match d {
        "none" => {
            check(&[])?;
            Ok(ScalarDist::None)
        }
        "uniform" if t.contains_key("percent") => {
            check(&["percent"])?;
            let p = need(section, t, "percent")?;
            percent_ok(p, "percent")?;
            Ok(ScalarDist::UniformPercent { percent: p })
        }
        "uniform" => {
            check(&["min", "max"])?;
            let (lo, hi) = (need(section, t, "min")?, need(section, t, "max")?);
            ordered(section, lo, hi, "the")?;
            Ok(ScalarDist::Uniform { min: lo, max: hi })
        }
        "normal" if t.contains_key("sigma_percent") => {
            check(&["sigma_percent", "percent"])?;
            let (s, p) = (need(section, t, "sigma_percent")?, need(section, t, "percent")?);
            percent_ok(s, "sigma_percent")?;
            percent_ok(p, "percent")?;
            Ok(ScalarDist::NormalPercent { sigma_percent: s, percent: p })
        }
        "normal" => {
            check(&["sigma", "min", "max"])?;
            let (s, lo, hi) = (need(section, t, "sigma")?, need(section, t, "min")?, need(section, t, "max")?);
            percent_ok(s, "sigma")?;
            ordered(section, lo, hi, "the")?;
            Ok(ScalarDist::Normal { sigma: s, min: lo, max: hi })
        }
        other => unknown_distribution(
            section,
            other,
            "\"none\", \"uniform\" (percent, or min and max), \"normal\" (sigma_percent and percent, or sigma, min and max)",
        ),
    }
}

fn vector(section: &str, t: &Table) -> Result<VectorDist, CampaignError> {
    let d = distribution(section, t)?;
    match d {
        "none" => {
            only(section, t, d, &[])?;
            Ok(VectorDist::None)
        }
        "uniform" => {
            only(section, t, d, &["min", "max"])?;
            let (lo, hi) = (vec3(section, t, "min")?, vec3(section, t, "max")?);
            for k in 0..3 {
                ordered(section, lo[k], hi[k], &format!("axis {}:", k + 1))?;
            }
            Ok(VectorDist::Uniform { min: lo, max: hi })
        }
        "uniform_direction" => {
            only(section, t, d, &["magnitude_min", "magnitude_max"])?;
            let (lo, hi) = (need(section, t, "magnitude_min")?, need(section, t, "magnitude_max")?);
            if lo < 0.0 {
                return err(format!("[dispersions.{section}] magnitude_min = {lo}: must be ≥ 0"));
            }
            ordered(section, lo, hi, "the magnitude's")?;
            Ok(VectorDist::UniformDirection { magnitude_min: lo, magnitude_max: hi })
        }
        other => unknown_distribution(
            section,
            other,
            "\"none\", \"uniform\" (min, max per axis), \"uniform_direction\" (magnitude_min, magnitude_max)",
        ),
    }
}

fn seed_dist(t: &Table) -> Result<SeedDist, CampaignError> {
    let s = "sensor_seed";
    let d = distribution(s, t)?;
    let fits = |x: i64, what: &str| {
        if i32::try_from(x).is_err() {
            err(format!("[dispersions.sensor_seed] {what} = {x}: a seed is an FMI Integer (32 bits)"))
        } else {
            Ok(())
        }
    };
    match d {
        "none" => {
            only(s, t, d, &[])?;
            Ok(SeedDist::None)
        }
        "uniform" => {
            only(s, t, d, &["min", "max"])?;
            let (lo, hi) = (int(s, t, "min")?, int(s, t, "max")?);
            fits(lo, "min")?;
            fits(hi, "max")?;
            if lo > hi {
                return err(format!("[dispersions.sensor_seed]: min {lo} above max {hi}"));
            }
            Ok(SeedDist::Uniform { min: lo, max: hi })
        }
        "offset" => {
            only(s, t, d, &["first"])?;
            let f = int(s, t, "first")?;
            fits(f, "first")?;
            Ok(SeedDist::Offset { first: f })
        }
        other => unknown_distribution(s, other, "\"none\", \"uniform\" (min, max), \"offset\" (first)"),
    }
}

impl Campaign {
    /// Parses a campaign file; `file` is where it is (relative paths inside it are taken from
    /// its folder), None for the embedded default.
    pub fn parse(text: &str, file: Option<&Path>) -> Result<Campaign, CampaignError> {
        let label = file.map_or("<embedded default campaign>".to_string(), |p| p.display().to_string());
        let mut top: Table =
            toml::from_str(text).map_err(|e| CampaignError(format!("invalid campaign {label}: {e}")))?;
        let base = file.and_then(|p| p.parent()).map(Path::to_path_buf).unwrap_or_default();
        let string = |top: &mut Table, k: &str| -> Result<Option<String>, CampaignError> {
            match top.remove(k) {
                None => Ok(None),
                Some(toml::Value::String(s)) => Ok(Some(s)),
                Some(v) => err(format!("campaign {label}: {k} = {v}: expected a string")),
            }
        };
        let name = string(&mut top, "name")?.unwrap_or_else(|| "campaign".into());
        let description = string(&mut top, "description")?.unwrap_or_default();
        let path = |s: Option<String>| s.map(|s| base.join(s));
        let system = path(string(&mut top, "system")?);
        let scenario = path(string(&mut top, "scenario")?);
        let seed = match top.remove("seed") {
            Some(toml::Value::Integer(x)) if x >= 0 => x as u64,
            Some(v) => return err(format!("campaign {label}: seed = {v}: expected an integer ≥ 0")),
            None => return err(format!("campaign {label}: `seed` is missing (the campaign seed)")),
        };
        let runs = match top.remove("runs") {
            None => None,
            Some(toml::Value::Integer(x)) if x >= 1 => Some(x as u64),
            Some(v) => return err(format!("campaign {label}: runs = {v}: expected an integer ≥ 1")),
        };
        let mut time = |k: &str| -> Result<Option<f64>, CampaignError> {
            match top.remove(k) {
                None => Ok(None),
                Some(toml::Value::Float(x)) if x.is_finite() && x >= 0.0 => Ok(Some(x)),
                Some(toml::Value::Integer(x)) if x >= 0 => Ok(Some(x as f64)),
                Some(v) => err(format!("campaign {label}: {k} = {v}: expected a number of seconds ≥ 0")),
            }
        };
        let stop_time_s = time("stop_time_s")?;
        let settling_time_s = time("settling_time_s")?;
        let mut disp = match top.remove("dispersions") {
            None => Table::new(),
            Some(toml::Value::Table(t)) => t,
            Some(v) => return err(format!("campaign {label}: dispersions = {v}: expected a table")),
        };
        if let Some(k) = top.keys().next() {
            return err(format!(
                "campaign {label}: unknown key `{k}` (allowed: name, description, seed, runs, system, scenario, stop_time_s, settling_time_s, [dispersions.*])"
            ));
        }
        if let Some(k) = disp.keys().find(|k| !QUANTITIES.contains(&k.as_str())) {
            return err(format!(
                "campaign {label}: unknown dispersion [dispersions.{k}] (known: {})",
                QUANTITIES.join(", ")
            ));
        }
        let mut section = |name: &str| -> Result<Option<Table>, CampaignError> {
            match disp.remove(name) {
                None => Ok(None),
                Some(toml::Value::Table(t)) => Ok(Some(t)),
                Some(v) => err(format!("campaign {label}: dispersions.{name} = {v}: expected a table")),
            }
        };
        let wrap = |e: CampaignError| CampaignError(format!("campaign {label}: {}", e.0));
        let sensor_seed = section("sensor_seed")?.map_or(Ok(SeedDist::None), |t| seed_dist(&t)).map_err(wrap)?;
        let initial_rate =
            section("initial_rate")?.map_or(Ok(VectorDist::None), |t| vector("initial_rate", &t)).map_err(wrap)?;
        let initial_attitude = match section("initial_attitude")? {
            None => AttitudeDist::None,
            Some(t) => {
                let d = distribution("initial_attitude", &t).map_err(wrap)?;
                only("initial_attitude", &t, d, &[]).map_err(wrap)?;
                match d {
                    "none" => AttitudeDist::None,
                    "uniform_rotation" => AttitudeDist::UniformRotation,
                    o => {
                        return unknown_distribution("initial_attitude", o, "\"none\", \"uniform_rotation\"")
                            .map_err(wrap)
                    }
                }
            }
        };
        let inertia = match section("inertia")? {
            None => {
                InertiaDist { moments: ScalarDist::None, axes_max_deg: 0.0, gnc: Knowledge::Nominal, max_tries: 1000 }
            }
            Some(t) => {
                let moments = scalar("inertia", &t, &["axes_max_deg", "gnc", "max_tries"]).map_err(wrap)?;
                if matches!(moments, ScalarDist::Uniform { .. } | ScalarDist::Normal { .. }) {
                    return Err(wrap(CampaignError(
                        "[dispersions.inertia]: the principal moments are dispersed in percent of their nominal values: give `percent` (and `sigma_percent` for \"normal\")".into(),
                    )));
                }
                let axes_max_deg = num("inertia", &t, "axes_max_deg").map_err(wrap)?.unwrap_or(0.0);
                if !(0.0..=180.0).contains(&axes_max_deg) {
                    return Err(wrap(CampaignError(format!(
                        "[dispersions.inertia] axes_max_deg = {axes_max_deg}: expected an angle in [0, 180] degrees"
                    ))));
                }
                let max_tries = match t.get("max_tries") {
                    None => 1000,
                    Some(toml::Value::Integer(x)) if *x >= 1 && *x <= 1_000_000 => *x as u32,
                    Some(v) => {
                        return Err(wrap(CampaignError(format!(
                            "[dispersions.inertia] max_tries = {v}: expected an integer in [1, 1000000]"
                        ))))
                    }
                };
                InertiaDist { moments, axes_max_deg, gnc: knowledge("inertia", &t).map_err(wrap)?, max_tries }
            }
        };
        let residual_dipole = section("residual_dipole")?
            .map_or(Ok(VectorDist::None), |t| vector("residual_dipole", &t))
            .map_err(wrap)?;
        let mut plain = |name: &str| -> Result<ScalarDist, CampaignError> {
            section(name)?.map_or(Ok(ScalarDist::None), |t| scalar(name, &t, &[])).map_err(wrap)
        };
        let orbit_phase = plain("orbit_phase")?;
        let orbit_node = plain("orbit_node")?;
        let mut limit = |name: &str| -> Result<LimitDist, CampaignError> {
            match section(name)? {
                None => Ok(LimitDist { value: ScalarDist::None, gnc: Knowledge::Nominal }),
                Some(t) => Ok(LimitDist {
                    value: scalar(name, &t, &["gnc"]).map_err(wrap)?,
                    gnc: knowledge(name, &t).map_err(wrap)?,
                }),
            }
        };
        let mtq_max = limit("mtq_max")?;
        let rw_torque_max = limit("rw_torque_max")?;
        let rw_h_max = limit("rw_h_max")?;
        Ok(Campaign {
            name,
            description,
            seed,
            runs,
            system,
            scenario,
            stop_time_s,
            settling_time_s,
            dispersions: Dispersions {
                sensor_seed,
                initial_rate,
                initial_attitude,
                inertia,
                residual_dipole,
                orbit_phase,
                orbit_node,
                mtq_max,
                rw_torque_max,
                rw_h_max,
            },
            text: text.to_string(),
            label,
        })
    }

    pub fn default_campaign() -> Campaign {
        Campaign::parse(DEFAULT_CAMPAIGN, None).expect("the embedded campaign parses")
    }

    /// Reads a campaign file, or the embedded default.
    pub fn load(file: Option<&Path>) -> Result<Campaign, crate::Error> {
        match file {
            None => Ok(Campaign::default_campaign()),
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| crate::Error::Io(format!("cannot read the campaign {}: {e}", p.display())))?;
                Ok(Campaign::parse(&text, Some(p))?)
            }
        }
    }

    /// The texts that determine the runs besides the FMUs: the campaign, the scenario and the
    /// system (for the campaign's identity).
    pub fn identity_texts(&self) -> Result<Vec<(String, Vec<u8>)>, crate::Error> {
        let read =
            |p: &Path| std::fs::read(p).map_err(|e| crate::Error::Io(format!("cannot read {}: {e}", p.display())));
        let mut v = vec![("campaign".to_string(), self.text.clone().into_bytes())];
        v.push((
            "scenario".into(),
            match &self.scenario {
                Some(p) => read(p)?,
                None => crate::defaults::DEFAULT_SCENARIO.as_bytes().to_vec(),
            },
        ));
        v.push((
            "system".into(),
            match &self.system {
                Some(p) => read(p)?,
                None => crate::defaults::DEFAULT_SSD.as_bytes().to_vec(),
            },
        ));
        Ok(v)
    }

    /// The shared plan of every run: the system and scenario with the campaign's stop and
    /// settling times, checked once.
    pub fn base_plan(&self, fmu_dir: Option<PathBuf>) -> Result<MissionPlan, crate::Error> {
        let loaded = match &self.system {
            Some(p) => ssp::load(p)?,
            None => crate::defaults::load_default()?,
        };
        let mut scenario = match &self.scenario {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .map_err(|e| crate::Error::Io(format!("cannot read the scenario {}: {e}", p.display())))?;
                Scenario::parse(&text, &p.display().to_string())?
            }
            None => crate::defaults::default_scenario(),
        };
        if let Some(s) = self.settling_time_s {
            scenario.metrics.insert("settling_time_s".into(), toml::Value::Float(s));
        }
        let opts = BuildOptions { fmu_dir, overrides: Vec::new(), stop_time_s: self.stop_time_s, seed: None };
        MissionPlan::new(system::build(&loaded, &scenario, &opts)?)
    }

    /// The nominal values of the dispersed quantities, from the plan (its parameter values,
    /// else the FMUs' start values). Refuses a plan that lacks a variable a dispersion sets.
    pub fn nominal(&self, mission: &MissionPlan) -> Result<Nominal, crate::Error> {
        let truth = mission.config.truth.clone();
        let gnc = mission.config.gnc.clone();
        let plan = &mission.system;
        let get = |comp: &str, var: &str| -> Option<f64> { plan_value(plan, comp, var) };
        let must = |var: &str, why: &str| -> Result<f64, crate::Error> {
            get(&truth, var).ok_or_else(|| {
                CampaignError(format!(
                    "the campaign needs the parameter `{truth}.{var}` ({why}), which the system does not have"
                ))
                .into()
            })
        };
        let vec = |base: &str, why: &str| -> Result<[f64; 3], crate::Error> {
            let n = system::vec3_names(base);
            Ok([must(&n[0], why)?, must(&n[1], why)?, must(&n[2], why)?])
        };
        let mat = |base: &str, why: &str| -> Result<[f64; 9], crate::Error> {
            let n = system::mat3_names(base);
            let mut m = [0.0; 9];
            for k in 0..9 {
                m[k] = must(&n[k], why)?;
            }
            Ok(m)
        };
        let seed = plan.scenario.seed.unwrap_or(0);
        let sensor_seed = plan
            .components
            .iter()
            .find_map(|c| {
                c.parameters.iter().find(|p| p.var.name == plan.scenario.seed_parameter).and_then(|p| match p.value {
                    ParamValue::Integer(x) => Some(x),
                    _ => None,
                })
            })
            .unwrap_or(seed);
        let gnc_has = |var: &str| plan.components.iter().any(|c| c.name == gnc && c.fmu.variable(var).is_some());
        let d = &self.dispersions;
        for (know, var, q) in [
            (d.inertia.gnc, "J[1,1]", "inertia"),
            (d.mtq_max.gnc, "mtq_max", "mtq_max"),
            (d.rw_torque_max.gnc, "rw_torque_max", "rw_torque_max"),
            (d.rw_h_max.gnc, "rw_h_max", "rw_h_max"),
        ] {
            if know == Knowledge::True && !gnc_has(var) {
                return Err(CampaignError(format!(
                    "[dispersions.{q}] gnc = \"true\": the GNC component `{gnc}` has no parameter `{var}`"
                ))
                .into());
            }
        }
        Ok(Nominal {
            truth: truth.clone(),
            gnc: gnc.clone(),
            sensor_seed,
            omega0_bn_b: vec("omega0_BN_B", "the initial rate")?,
            a0_bn: mat("A0_BN", "the initial attitude")?,
            j: mat("J", "the inertia")?,
            m_res_b: vec("m_res_B", "the residual dipole")?,
            orbit_nu0: must("orbit_nu0", "the orbit phase")?,
            orbit_raan: must("orbit_raan", "the orbit node")?,
            mtq_max: must("mtq_max", "the magnetorquer limit")?,
            rw_torque_max: must("rw_torque_max", "the wheel torque limit")?,
            rw_h_max: must("rw_h_max", "the wheel momentum limit")?,
        })
    }

    /// The inputs of case `i`: a pure function of (campaign seed, i) and the nominal values.
    pub fn case(&self, nominal: &Nominal, i: u64) -> Result<CaseInputs, String> {
        let d = &self.dispersions;
        let s = |q: &str| Stream::new(self.seed, q, i);
        let sensor_seed = match d.sensor_seed {
            SeedDist::None => nominal.sensor_seed,
            SeedDist::Uniform { min, max } => s("sensor_seed").integer(min, max),
            SeedDist::Offset { first } => {
                let x = first as i128 + i as i128;
                i32::try_from(x).map_err(|_| format!("sensor seed {first} + {i} does not fit an FMI Integer"))? as i64
            }
        };
        let omega0_bn_b = draw_vector(&d.initial_rate, &mut s("initial_rate"), nominal.omega0_bn_b);
        let a0_bn = match d.initial_attitude {
            AttitudeDist::None => nominal.a0_bn,
            AttitudeDist::UniformRotation => dcm_of_quaternion(&s("initial_attitude").quaternion()),
        };
        let j = draw_inertia(&d.inertia, &mut s("inertia"), &nominal.j)?;
        let m_res_b = draw_vector(&d.residual_dipole, &mut s("residual_dipole"), nominal.m_res_b);
        let orbit_nu0 = draw_scalar(&d.orbit_phase, &mut s("orbit_phase"), nominal.orbit_nu0);
        let orbit_raan = draw_scalar(&d.orbit_node, &mut s("orbit_node"), nominal.orbit_raan);
        let mtq_max = draw_scalar(&d.mtq_max.value, &mut s("mtq_max"), nominal.mtq_max);
        let rw_torque_max = draw_scalar(&d.rw_torque_max.value, &mut s("rw_torque_max"), nominal.rw_torque_max);
        let rw_h_max = draw_scalar(&d.rw_h_max.value, &mut s("rw_h_max"), nominal.rw_h_max);
        Ok(CaseInputs {
            index: i,
            sensor_seed,
            omega0_bn_b,
            q0_bn: quaternion_of_dcm(&a0_bn),
            a0_bn,
            j,
            m_res_b,
            orbit_nu0,
            orbit_raan,
            mtq_max,
            rw_torque_max,
            rw_h_max,
        })
    }

    /// The plan of a case: the shared plan with the case's values (only the dispersed
    /// quantities are written; the GNC's onboard values as the campaign says).
    pub fn apply(&self, base: &MissionPlan, n: &Nominal, c: &CaseInputs) -> Result<MissionPlan, crate::Error> {
        let d = &self.dispersions;
        let mut mission = base.clone();
        let p = &mut mission.system;
        let o = ValueOrigin::Campaign;
        let f = |x: f64| toml::Value::Float(x);
        let v3 = |v: &[f64; 3]| toml::Value::Array(v.iter().map(|x| f(*x)).collect());
        let m3 =
            |m: &[f64; 9]| toml::Value::Array((0..3).map(|r| v3(&[m[3 * r], m[3 * r + 1], m[3 * r + 2]])).collect());
        if d.sensor_seed != SeedDist::None {
            p.set_seed(c.sensor_seed)?;
        }
        if d.initial_rate != VectorDist::None {
            p.set_parameter(&n.truth, "omega0_BN_B", &v3(&c.omega0_bn_b), o.clone())?;
        }
        if d.initial_attitude != AttitudeDist::None {
            p.set_parameter(&n.truth, "A0_BN", &m3(&c.a0_bn), o.clone())?;
        }
        if d.inertia.moments != ScalarDist::None || d.inertia.axes_max_deg > 0.0 {
            p.set_parameter(&n.truth, "J", &m3(&c.j), o.clone())?;
            if d.inertia.gnc == Knowledge::True {
                p.set_parameter(&n.gnc, "J", &m3(&c.j), o.clone())?;
            }
        }
        if d.residual_dipole != VectorDist::None {
            p.set_parameter(&n.truth, "m_res_B", &v3(&c.m_res_b), o.clone())?;
        }
        if d.orbit_phase != ScalarDist::None {
            p.set_parameter(&n.truth, "orbit_nu0", &f(c.orbit_nu0), o.clone())?;
        }
        if d.orbit_node != ScalarDist::None {
            p.set_parameter(&n.truth, "orbit_raan", &f(c.orbit_raan), o.clone())?;
        }
        for (l, var, x) in [
            (&d.mtq_max, "mtq_max", c.mtq_max),
            (&d.rw_torque_max, "rw_torque_max", c.rw_torque_max),
            (&d.rw_h_max, "rw_h_max", c.rw_h_max),
        ] {
            if l.value != ScalarDist::None {
                p.set_parameter(&n.truth, var, &f(x), o.clone())?;
                if l.gnc == Knowledge::True {
                    p.set_parameter(&n.gnc, var, &f(x), o.clone())?;
                }
            }
        }
        Ok(mission)
    }
}

/// The value a plan gives a Real or Integer parameter: its last setting, else the FMU's start.
pub fn plan_value(plan: &SystemPlan, comp: &str, var: &str) -> Option<f64> {
    let c = plan.components.iter().find(|c| c.name == comp)?;
    let v = match c.parameters.iter().rev().find(|p| p.var.name == var) {
        Some(p) => Some(p.value.clone()),
        None => c.fmu.variable(var).and_then(|v| v.start.clone()),
    };
    match v? {
        ParamValue::Real(x) => Some(x),
        ParamValue::Integer(x) => Some(x as f64),
        _ => None,
    }
}

/// The nominal values of the dispersed quantities (the plan's).
#[derive(Clone, Debug, PartialEq)]
pub struct Nominal {
    pub truth: String,
    pub gnc: String,
    pub sensor_seed: i64,
    pub omega0_bn_b: [f64; 3],
    pub a0_bn: [f64; 9],
    pub j: [f64; 9],
    pub m_res_b: [f64; 3],
    pub orbit_nu0: f64,
    pub orbit_raan: f64,
    pub mtq_max: f64,
    pub rw_torque_max: f64,
    pub rw_h_max: f64,
}

/// The inputs of one case, as drawn (nominal values for quantities not dispersed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseInputs {
    pub index: u64,
    pub sensor_seed: i64,
    pub omega0_bn_b: [f64; 3],
    /// A0_BN as a quaternion, scalar first (s ≥ 0), for the tables.
    pub q0_bn: [f64; 4],
    pub a0_bn: [f64; 9],
    pub j: [f64; 9],
    pub m_res_b: [f64; 3],
    pub orbit_nu0: f64,
    pub orbit_raan: f64,
    pub mtq_max: f64,
    pub rw_torque_max: f64,
    pub rw_h_max: f64,
}

impl CaseInputs {
    /// Column names and values for campaign.csv.
    pub fn columns() -> Vec<&'static str> {
        vec![
            "sensor_seed",
            "omega0_1",
            "omega0_2",
            "omega0_3",
            "omega0_norm",
            "q0_s",
            "q0_x",
            "q0_y",
            "q0_z",
            "J11",
            "J22",
            "J33",
            "J12",
            "J13",
            "J23",
            "m_res_1",
            "m_res_2",
            "m_res_3",
            "orbit_nu0",
            "orbit_raan",
            "mtq_max",
            "rw_torque_max",
            "rw_h_max",
        ]
    }

    pub fn values(&self) -> Vec<String> {
        let w = &self.omega0_bn_b;
        let mut v = vec![self.sensor_seed.to_string()];
        v.extend(w.iter().map(|x| x.to_string()));
        v.push((w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt().to_string());
        v.extend(self.q0_bn.iter().map(|x| x.to_string()));
        for k in [0, 4, 8, 1, 2, 5] {
            v.push(self.j[k].to_string());
        }
        v.extend(self.m_res_b.iter().map(|x| x.to_string()));
        for x in [self.orbit_nu0, self.orbit_raan, self.mtq_max, self.rw_torque_max, self.rw_h_max] {
            v.push(x.to_string());
        }
        v
    }
}

fn draw_scalar(d: &ScalarDist, s: &mut Stream, nominal: f64) -> f64 {
    match *d {
        ScalarDist::None => nominal,
        ScalarDist::Uniform { min, max } => s.uniform(min, max),
        ScalarDist::UniformPercent { percent } => nominal * (1.0 + percent / 100.0 * s.symmetric()),
        ScalarDist::Normal { sigma, min, max } => {
            if sigma == 0.0 {
                return nominal.clamp(min, max);
            }
            loop {
                let x = nominal + sigma * s.normal();
                if (min..=max).contains(&x) {
                    return x;
                }
            }
        }
        ScalarDist::NormalPercent { sigma_percent, percent } => loop {
            let e = sigma_percent * s.normal();
            if e.abs() <= percent {
                return nominal * (1.0 + e / 100.0);
            }
        },
    }
}

fn draw_vector(d: &VectorDist, s: &mut Stream, nominal: [f64; 3]) -> [f64; 3] {
    match *d {
        VectorDist::None => nominal,
        VectorDist::Uniform { min, max } => {
            let mut v = [0.0; 3];
            for k in 0..3 {
                v[k] = s.uniform(min[k], max[k]);
            }
            v
        }
        VectorDist::UniformDirection { magnitude_min, magnitude_max } => {
            let u = s.direction();
            let m = s.uniform(magnitude_min, magnitude_max);
            [m * u[0], m * u[1], m * u[2]]
        }
    }
}

fn mat_mul(a: &[f64; 9], b: &[f64; 9]) -> [f64; 9] {
    let mut m = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            m[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
        }
    }
    m
}

fn transpose(a: &[f64; 9]) -> [f64; 9] {
    [a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]]
}

/// Strictly physical principal moments: all > 0 and each below the sum of the other two.
pub fn physical_moments(l: &[f64; 3]) -> bool {
    l.iter().all(|x| x.is_finite() && *x > 0.0) && l[0] + l[1] > l[2] && l[0] + l[2] > l[1] && l[1] + l[2] > l[0]
}

/// Disperses the principal moments (and optionally the axes) of `nominal`, redrawing until
/// the result is physical.
fn draw_inertia(d: &InertiaDist, s: &mut Stream, nominal: &[f64; 9]) -> Result<[f64; 9], String> {
    if d.moments == ScalarDist::None && d.axes_max_deg == 0.0 {
        return Ok(*nominal);
    }
    let diagonal = [1, 2, 3, 5, 6, 7].iter().all(|&k| nominal[k] == 0.0);
    // principal moments λ and axes R (columns), J = R diag(λ) Rᵀ
    let (lambda, r) = if diagonal {
        ([nominal[0], nominal[4], nominal[8]], [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
    } else {
        let m = nalgebra::Matrix3::from_row_slice(nominal);
        let e = nalgebra::SymmetricEigen::new(0.5 * (m + m.transpose()));
        let mut r = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                r[3 * i + j] = e.eigenvectors[(i, j)];
            }
        }
        ([e.eigenvalues[0], e.eigenvalues[1], e.eigenvalues[2]], r)
    };
    if !physical_moments(&lambda) {
        return Err(format!("the nominal inertia's principal moments {lambda:?} kg m² are not physical"));
    }
    for _ in 0..d.max_tries {
        let l = [
            draw_scalar(&d.moments, s, lambda[0]),
            draw_scalar(&d.moments, s, lambda[1]),
            draw_scalar(&d.moments, s, lambda[2]),
        ];
        let r = if d.axes_max_deg > 0.0 {
            // a rotation by an angle uniform in [0, max] about a uniformly random axis
            let axis = s.direction();
            let half = 0.5 * s.uniform(0.0, d.axes_max_deg.to_radians());
            let (sn, cs) = half.sin_cos();
            mat_mul(&dcm_of_quaternion(&[cs, sn * axis[0], sn * axis[1], sn * axis[2]]), &r)
        } else {
            r
        };
        if !physical_moments(&l) {
            continue;
        }
        if diagonal && d.axes_max_deg == 0.0 {
            return Ok([l[0], 0.0, 0.0, 0.0, l[1], 0.0, 0.0, 0.0, l[2]]);
        }
        let dl = [l[0], 0.0, 0.0, 0.0, l[1], 0.0, 0.0, 0.0, l[2]];
        let j = mat_mul(&mat_mul(&r, &dl), &transpose(&r));
        // exactly symmetric
        let mut o = j;
        for (a, b) in [(1, 3), (2, 6), (5, 7)] {
            let m = 0.5 * (j[a] + j[b]);
            o[a] = m;
            o[b] = m;
        }
        return Ok(o);
    }
    Err(format!(
        "no physical inertia in {} draws (positive principal moments satisfying the triangle inequality): the dispersion is too wide",
        d.max_tries
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn det(a: &[f64; 9]) -> f64 {
        a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) + a[2] * (a[3] * a[7] - a[4] * a[6])
    }

    /// Truth: the streams are a function of (seed, quantity, case) only, and differ when any
    /// of them changes.
    #[test]
    fn streams_are_keyed() {
        let a: Vec<u64> = (0..4).map(|_| Stream::new(7, "inertia", 3).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let x = Stream::new(7, "inertia", 3).next_u64();
        assert_ne!(x, Stream::new(8, "inertia", 3).next_u64());
        assert_ne!(x, Stream::new(7, "inertia", 4).next_u64());
        assert_ne!(x, Stream::new(7, "orbit_node", 3).next_u64());
        // a known value: ChaCha20 is a fixed algorithm, so this never changes with the machine
        let mut s = Stream::new(0, "", 0);
        let first = s.next_u64();
        let mut r = ChaCha20Rng::from_seed([0u8; 32]);
        assert_eq!(first, r.next_u64());
    }

    /// Truth: integer draws stay in their bounds and reach both ends.
    #[test]
    fn integers_in_bounds() {
        let mut s = Stream::new(1, "t", 0);
        let v: Vec<i64> = (0..2000).map(|_| s.integer(-2, 3)).collect();
        assert!(v.iter().all(|x| (-2..=3).contains(x)));
        assert!(v.contains(&-2) && v.contains(&3));
        assert_eq!(s.integer(5, 5), 5);
        let big = s.integer(1, 2147483647);
        assert!((1..=2147483647).contains(&big));
    }

    /// Truth: for rotations uniform over SO(3), the rotation angle θ has the CDF
    /// (θ − sin θ)/π, and the mean DCM is 0. Kolmogorov–Smirnov on 20 000 draws (critical
    /// value at 0.1 %: 1.95/√n = 0.0138), and every DCM orthonormal with det +1.
    #[test]
    fn rotations_are_uniform() {
        let n = 20_000;
        let mut s = Stream::new(42, "initial_attitude", 0);
        let mut angles = Vec::with_capacity(n);
        let mut mean = [0.0; 9];
        for _ in 0..n {
            let q = s.quaternion();
            let a = dcm_of_quaternion(&q);
            let ata = mat_mul(&a, &transpose(&a));
            for k in 0..9 {
                let id = if k % 4 == 0 { 1.0 } else { 0.0 };
                assert!((ata[k] - id).abs() < 1e-14);
                mean[k] += a[k] / n as f64;
            }
            assert!((det(&a) - 1.0).abs() < 1e-14);
            let tr = a[0] + a[4] + a[8];
            angles.push(((tr - 1.0) / 2.0).clamp(-1.0, 1.0).acos());
            let back = quaternion_of_dcm(&a);
            let sgn = if q[0] < 0.0 { -1.0 } else { 1.0 };
            for k in 0..4 {
                assert!((back[k] - sgn * q[k]).abs() < 1e-12, "{q:?} {back:?}");
            }
        }
        angles.sort_by(f64::total_cmp);
        let pi = std::f64::consts::PI;
        let ks = angles
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let f = (t - t.sin()) / pi;
                (f - k as f64 / n as f64).abs().max((f - (k + 1) as f64 / n as f64).abs())
            })
            .fold(0.0, f64::max);
        assert!(ks < 0.0138, "KS distance {ks}");
        assert!(mean.iter().all(|m| m.abs() < 0.02), "{mean:?}");
    }

    /// Truth: uniform directions have uniform z (Archimedes) and zero mean.
    #[test]
    fn directions_are_uniform() {
        let n = 20_000;
        let mut s = Stream::new(3, "initial_rate", 9);
        let mut z: Vec<f64> = Vec::with_capacity(n);
        let mut m = [0.0; 3];
        for _ in 0..n {
            let d = s.direction();
            assert!(((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - 1.0).abs() < 1e-15);
            for k in 0..3 {
                m[k] += d[k] / n as f64;
            }
            z.push(d[2]);
        }
        z.sort_by(f64::total_cmp);
        let ks = z
            .iter()
            .enumerate()
            .map(|(k, &x)| {
                let f = (x + 1.0) / 2.0;
                (f - k as f64 / n as f64).abs().max((f - (k + 1) as f64 / n as f64).abs())
            })
            .fold(0.0, f64::max);
        assert!(ks < 0.0138, "{ks}");
        assert!(m.iter().all(|x| x.abs() < 0.02));
    }

    /// Truth: dispersed inertias are physical and within the bounds, also when a wide
    /// dispersion needs redraws; a general (non-diagonal) J keeps its symmetry.
    #[test]
    fn inertia_kept_physical() {
        let nominal = [62.46, 0.0, 0.0, 0.0, 81.04, 0.0, 0.0, 0.0, 62.45];
        let d = InertiaDist {
            moments: ScalarDist::UniformPercent { percent: 60.0 },
            axes_max_deg: 0.0,
            gnc: Knowledge::Nominal,
            max_tries: 1000,
        };
        for i in 0..500 {
            let j = draw_inertia(&d, &mut Stream::new(1, "inertia", i), &nominal).unwrap();
            let l = [j[0], j[4], j[8]];
            assert!(physical_moments(&l), "{l:?}");
            for k in 0..3 {
                let r = l[k] / nominal[4 * k];
                assert!((0.4..=1.6).contains(&r));
            }
            assert_eq!([j[1], j[2], j[3], j[5], j[6], j[7]], [0.0; 6]);
        }
        let d = InertiaDist {
            moments: ScalarDist::UniformPercent { percent: 10.0 },
            axes_max_deg: 5.0,
            gnc: Knowledge::Nominal,
            max_tries: 1000,
        };
        let j = draw_inertia(&d, &mut Stream::new(1, "inertia", 0), &nominal).unwrap();
        assert_eq!(j[1], j[3]);
        assert_eq!(j[2], j[6]);
        assert_eq!(j[5], j[7]);
        assert!(j[1] != 0.0);
        let m = nalgebra::Matrix3::from_row_slice(&j);
        let e = nalgebra::SymmetricEigen::new(m).eigenvalues;
        assert!(physical_moments(&[e[0], e[1], e[2]]));
        let never = InertiaDist { moments: ScalarDist::UniformPercent { percent: 0.0 }, ..d.clone() };
        let flat = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0];
        assert!(draw_inertia(&never, &mut Stream::new(1, "inertia", 0), &flat).is_err());
    }

    /// Truth: the embedded campaign parses with every quantity dispersed; unknown keys,
    /// sections and distributions are refused with their names.
    #[test]
    fn campaign_files() {
        let c = Campaign::default_campaign();
        assert_eq!(c.runs, Some(1000));
        assert_eq!(c.dispersions.initial_attitude, AttitudeDist::UniformRotation);
        assert_eq!(c.dispersions.inertia.gnc, Knowledge::Nominal);
        assert!(matches!(c.dispersions.mtq_max.value, ScalarDist::UniformPercent { percent } if percent == 5.0));
        let e = |t: &str| Campaign::parse(t, None).unwrap_err().0;
        assert!(e("seed = 1\nrunz = 3").contains("unknown key `runz`"));
        assert!(e("runs = 3").contains("`seed` is missing"));
        assert!(e("seed = 1\n[dispersions.gravity]\ndistribution = \"none\"").contains("unknown dispersion"));
        assert!(e("seed = 1\n[dispersions.orbit_node]\ndistribution = \"uniform\"\nmin = 1\nmax = 0\nx = 2")
            .contains("unknown key `x`"));
        assert!(e("seed = 1\n[dispersions.orbit_node]\ndistribution = \"uniform\"\nmin = 1\nmax = 0")
            .contains("above the upper bound"));
        assert!(e("seed = 1\n[dispersions.initial_attitude]\ndistribution = \"cone\"").contains("\"uniform_rotation\""));
        assert!(e("seed = 1\n[dispersions.inertia]\ndistribution = \"uniform\"\nmin = 1\nmax = 2").contains("percent"));
        assert!(e("seed = 1\n[dispersions.mtq_max]\ndistribution = \"uniform\"\npercent = 5\ngnc = \"yes\"")
            .contains("gnc"));
        assert!(e("seed = 1\n[dispersions.sensor_seed]\ndistribution = \"uniform\"\nmin = 0\nmax = 4294967296")
            .contains("32 bits"));
    }

    /// Truth: uniform percent draws stay within their bounds; normal draws are truncated.
    #[test]
    fn scalar_draws() {
        let mut s = Stream::new(5, "mtq_max", 0);
        for _ in 0..1000 {
            let x = draw_scalar(&ScalarDist::UniformPercent { percent: 5.0 }, &mut s, 30.0);
            assert!((28.5..=31.5).contains(&x));
            let y = draw_scalar(&ScalarDist::NormalPercent { sigma_percent: 2.0, percent: 3.0 }, &mut s, 30.0);
            assert!((29.1..=30.9).contains(&y));
            let z = draw_scalar(&ScalarDist::Uniform { min: 0.0, max: 1.0 }, &mut s, 5.0);
            assert!((0.0..1.0).contains(&z));
        }
    }
}
