//! The campaign file: its TOML format (master/README.md "Monte Carlo campaigns", the example
//! master/systems/campaign.toml) and its checks. Unknown keys, sections and distributions,
//! reversed bounds and seeds beyond 32 bits are refused with the section and key named.

use super::draws::{
    AttitudeDist, Dispersions, InertiaDist, Knowledge, LimitDist, ScalarDist, SeedDist, VectorDist, QUANTITIES,
};
use super::{err, Campaign, CampaignError};
use std::path::Path;

/// The default campaign, compiled in (`master/systems/campaign.toml`).
pub const DEFAULT_CAMPAIGN: &str = include_str!("../../systems/campaign.toml");

/// The inertia's redraws when `max_tries` is not given.
const DEFAULT_MAX_TRIES: u32 = 1000;

type Table = toml::map::Map<String, toml::Value>;

impl Campaign {
    /// Parses a campaign file; `file` is where it is (relative paths inside it are taken from
    /// its folder), None for the embedded default.
    pub fn parse(text: &str, file: Option<&Path>) -> Result<Campaign, CampaignError> {
        let label = file.map_or("<embedded default campaign>".to_string(), |p| p.display().to_string());
        let table: Table = toml::from_str(text).map_err(|e| CampaignError(format!("invalid campaign {label}: {e}")))?;
        let base = file.and_then(|p| p.parent()).map(Path::to_path_buf).unwrap_or_default();
        let mut top = TopLevel { table, label: &label };
        let name = top.string("name")?.unwrap_or_else(|| "campaign".into());
        let description = top.string("description")?.unwrap_or_default();
        let system = top.string("system")?.map(|s| base.join(s));
        let scenario = top.string("scenario")?.map(|s| base.join(s));
        let seed = top.seed()?;
        let runs = top.runs()?;
        let stop_time_s = top.seconds("stop_time_s")?;
        let settling_time_s = top.seconds("settling_time_s")?;
        let dispersions = dispersions(top.last_dispersions()?, &label)?;
        Ok(Campaign {
            name,
            description,
            seed,
            runs,
            system,
            scenario,
            stop_time_s,
            settling_time_s,
            dispersions,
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
}

/// The top-level keys of a campaign file, taken one by one: what is left at the end is unknown.
struct TopLevel<'a> {
    table: Table,
    label: &'a str,
}

impl TopLevel<'_> {
    fn string(&mut self, k: &str) -> Result<Option<String>, CampaignError> {
        match self.table.remove(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s)),
            Some(v) => err(format!("campaign {}: {k} = {v}: expected a string", self.label)),
        }
    }

    fn seed(&mut self) -> Result<u64, CampaignError> {
        let label = self.label;
        match self.table.remove("seed") {
            Some(toml::Value::Integer(x)) if x >= 0 => Ok(x as u64),
            Some(v) => err(format!("campaign {label}: seed = {v}: expected an integer ≥ 0")),
            None => err(format!("campaign {label}: `seed` is missing (the campaign seed)")),
        }
    }

    fn runs(&mut self) -> Result<Option<u64>, CampaignError> {
        match self.table.remove("runs") {
            None => Ok(None),
            Some(toml::Value::Integer(x)) if x >= 1 => Ok(Some(x as u64)),
            Some(v) => err(format!("campaign {}: runs = {v}: expected an integer ≥ 1", self.label)),
        }
    }

    fn seconds(&mut self, k: &str) -> Result<Option<f64>, CampaignError> {
        match self.table.remove(k) {
            None => Ok(None),
            Some(toml::Value::Float(x)) if x.is_finite() && x >= 0.0 => Ok(Some(x)),
            Some(toml::Value::Integer(x)) if x >= 0 => Ok(Some(x as f64)),
            Some(v) => err(format!("campaign {}: {k} = {v}: expected a number of seconds ≥ 0", self.label)),
        }
    }

    /// The `[dispersions]` table, the last key: any other key left is refused.
    fn last_dispersions(mut self) -> Result<Table, CampaignError> {
        let label = self.label;
        let disp = match self.table.remove("dispersions") {
            None => Table::new(),
            Some(toml::Value::Table(t)) => t,
            Some(v) => return err(format!("campaign {label}: dispersions = {v}: expected a table")),
        };
        if let Some(k) = self.table.keys().next() {
            return err(format!(
                "campaign {label}: unknown key `{k}` (allowed: name, description, seed, runs, system, scenario, stop_time_s, settling_time_s, [dispersions.*])"
            ));
        }
        Ok(disp)
    }
}

/// The `[dispersions.*]` sections, each parsed by the function of its kind, in the order of
/// [`QUANTITIES`].
fn dispersions(disp: Table, label: &str) -> Result<Dispersions, CampaignError> {
    if let Some(k) = disp.keys().find(|k| !QUANTITIES.contains(&k.as_str())) {
        return err(format!(
            "campaign {label}: unknown dispersion [dispersions.{k}] (known: {})",
            QUANTITIES.join(", ")
        ));
    }
    let mut s = Sections { disp, label };
    let no_inertia = InertiaDist {
        moments: ScalarDist::None,
        axes_max_deg: 0.0,
        gnc: Knowledge::Nominal,
        max_tries: DEFAULT_MAX_TRIES,
    };
    let no_limit = || LimitDist { value: ScalarDist::None, gnc: Knowledge::Nominal };
    let plain = |section: &str, t: &Table| scalar(section, t, &[]);
    Ok(Dispersions {
        sensor_seed: s.take("sensor_seed", SeedDist::None, seed_dist)?,
        initial_rate: s.take("initial_rate", VectorDist::None, vector)?,
        initial_attitude: s.take("initial_attitude", AttitudeDist::None, attitude)?,
        inertia: s.take("inertia", no_inertia, inertia)?,
        residual_dipole: s.take("residual_dipole", VectorDist::None, vector)?,
        orbit_phase: s.take("orbit_phase", ScalarDist::None, plain)?,
        orbit_node: s.take("orbit_node", ScalarDist::None, plain)?,
        mtq_max: s.take("mtq_max", no_limit(), limit)?,
        rw_torque_max: s.take("rw_torque_max", no_limit(), limit)?,
        rw_h_max: s.take("rw_h_max", no_limit(), limit)?,
    })
}

/// The sections of `[dispersions]`, taken one by one.
struct Sections<'a> {
    disp: Table,
    label: &'a str,
}

impl Sections<'_> {
    /// Section `name` parsed by `parse`, `absent` without the section; the errors name the
    /// campaign.
    fn take<T>(
        &mut self,
        name: &str,
        absent: T,
        parse: impl FnOnce(&str, &Table) -> Result<T, CampaignError>,
    ) -> Result<T, CampaignError> {
        let label = self.label;
        match self.disp.remove(name) {
            None => Ok(absent),
            Some(toml::Value::Table(t)) => {
                parse(name, &t).map_err(|e| CampaignError(format!("campaign {label}: {}", e.0)))
            }
            Some(v) => err(format!("campaign {label}: dispersions.{name} = {v}: expected a table")),
        }
    }
}

/// An optional number of the section.
fn num(section: &str, t: &Table, key: &str) -> Result<Option<f64>, CampaignError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(x)) => Ok(Some(*x)),
        Some(toml::Value::Integer(x)) => Ok(Some(*x as f64)),
        Some(v) => err(format!("[dispersions.{section}] {key} = {v}: expected a number")),
    }
}

/// A number the distribution needs, finite.
fn need(section: &str, t: &Table, key: &str) -> Result<f64, CampaignError> {
    let x = num(section, t, key)?
        .ok_or_else(|| CampaignError(format!("[dispersions.{section}]: `{key}` is missing for this distribution")))?;
    if !x.is_finite() {
        return err(format!("[dispersions.{section}] {key} = {x}: must be finite"));
    }
    Ok(x)
}

/// An integer the distribution needs.
fn int(section: &str, t: &Table, key: &str) -> Result<i64, CampaignError> {
    match t.get(key) {
        Some(toml::Value::Integer(x)) => Ok(*x),
        Some(v) => err(format!("[dispersions.{section}] {key} = {v}: expected an integer")),
        None => err(format!("[dispersions.{section}]: `{key}` is missing for this distribution")),
    }
}

/// An array of 3 finite numbers.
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

/// A scalar dispersion; `extra`: the keys of the section besides the distribution's.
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

/// A 3-vector dispersion.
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

/// The sensors' seed, an FMI Integer.
fn seed_dist(s: &str, t: &Table) -> Result<SeedDist, CampaignError> {
    let d = distribution(s, t)?;
    let fits = |x: i64, what: &str| {
        if i32::try_from(x).is_err() {
            err(format!("[dispersions.{s}] {what} = {x}: a seed is an FMI Integer (32 bits)"))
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
                return err(format!("[dispersions.{s}]: min {lo} above max {hi}"));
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

/// The initial attitude.
fn attitude(section: &str, t: &Table) -> Result<AttitudeDist, CampaignError> {
    let d = distribution(section, t)?;
    only(section, t, d, &[])?;
    match d {
        "none" => Ok(AttitudeDist::None),
        "uniform_rotation" => Ok(AttitudeDist::UniformRotation),
        o => unknown_distribution(section, o, "\"none\", \"uniform_rotation\""),
    }
}

/// The inertia: the principal moments in percent of the nominal ones, the axes' angle, the
/// GNC's knowledge and the redraws.
fn inertia(section: &str, t: &Table) -> Result<InertiaDist, CampaignError> {
    let moments = scalar(section, t, &["axes_max_deg", "gnc", "max_tries"])?;
    if matches!(moments, ScalarDist::Uniform { .. } | ScalarDist::Normal { .. }) {
        return err(format!(
            "[dispersions.{section}]: the principal moments are dispersed in percent of their nominal values: give `percent` (and `sigma_percent` for \"normal\")"
        ));
    }
    let axes_max_deg = num(section, t, "axes_max_deg")?.unwrap_or(0.0);
    if !(0.0..=180.0).contains(&axes_max_deg) {
        return err(format!(
            "[dispersions.{section}] axes_max_deg = {axes_max_deg}: expected an angle in [0, 180] degrees"
        ));
    }
    let max_tries = match t.get("max_tries") {
        None => DEFAULT_MAX_TRIES,
        Some(toml::Value::Integer(x)) if *x >= 1 && *x <= 1_000_000 => *x as u32,
        Some(v) => return err(format!("[dispersions.{section}] max_tries = {v}: expected an integer in [1, 1000000]")),
    };
    Ok(InertiaDist { moments, axes_max_deg, gnc: knowledge(section, t)?, max_tries })
}

/// An actuator limit: its dispersion and the GNC's knowledge.
fn limit(section: &str, t: &Table) -> Result<LimitDist, CampaignError> {
    Ok(LimitDist { value: scalar(section, t, &["gnc"])?, gnc: knowledge(section, t)? })
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
