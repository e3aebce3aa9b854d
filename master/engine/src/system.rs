//! From an SSD, a scenario and the FMUs' model descriptions to a checked, runnable plan.
//!
//! Everything a user can get wrong is refused here, before any FMU code runs, with a message
//! that names the component, the variable, the value seen and what is allowed: a missing or
//! invalid FMU, a connector or parameter that is not a variable of its FMU, a causality or
//! type mismatch, a step that is not a whole number of ticks, a stop time that is not, an
//! unknown component in the scenario, a recorded variable that does not exist.
//!
//! # Where the FMUs are
//! A component's `source` is a URI reference relative to the SSD: to the folder of an `.ssd`
//! file, to the root of an `.ssp` archive, to the folder of the path a system compiled into a
//! tool is taken to have ([`ssp::Embedded`]). [`BuildOptions::fmu_dir`] overrides all of this:
//! every component's FMU is then `DIR/<file name of its source>`.

use crate::fmi::{Fmu, Variable};
use crate::scenario::{expand_value, Scenario};
use crate::scheduler::{Link, Schedule, Transfer};
use crate::ssp::{self, ConnectorKind, LoadedSsd, Origin, ParamValue, ScalarType};
use fmi_schema::fmi2::{Causality, Variability};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A problem with the system or the scenario, found before the run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigError(pub String);

impl std::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ConfigError {}

fn cfg<T>(m: impl Into<String>) -> Result<T, crate::Error> {
    Err(ConfigError(m.into()).into())
}

/// Where a parameter value came from (later ones win).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ValueOrigin {
    Ssd,
    Scenario,
    CommandLine,
    Seed,
    /// A Monte Carlo case's dispersed value.
    Campaign,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ParamSetting {
    pub var: Variable,
    pub value: ParamValue,
    pub origin: ValueOrigin,
}

/// One component, ready to be instantiated.
#[derive(Clone, Debug)]
pub struct ComponentPlan {
    pub name: String,
    pub fmu: Arc<Fmu>,
    pub step_s: f64,
    /// Parameter values to set before initialisation, in order (one per variable).
    pub parameters: Vec<ParamSetting>,
    /// Debug log categories to switch on (those of the scenario that the FMU declares).
    pub debug_categories: Vec<String>,
}

/// A recorded column.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordVar {
    pub comp: usize,
    pub var: Variable,
    /// `comp.var`, the CSV header.
    pub column: String,
}

/// A checked system and scenario: what [`crate::run`] executes.
#[derive(Clone, Debug)]
pub struct SystemPlan {
    pub name: String,
    /// Where the SSD came from, for the report.
    pub ssd_label: String,
    pub components: Vec<ComponentPlan>,
    pub schedule: Schedule,
    pub record: Vec<RecordVar>,
    pub record_every_ticks: u64,
    pub scenario: Scenario,
    /// Inputs that no connection drives (they keep their start values).
    pub unconnected_inputs: Vec<String>,
    /// The SSD connections left out because an end does not exist (none: every connection of
    /// the SSD is checked and refused if broken). Kept for the report.
    pub connection_count: usize,
}

impl SystemPlan {
    /// Sets (or replaces) a parameter value of one component, with the checks of [`build`]
    /// and without opening the FMUs again: a Monte Carlo run is the shared plan plus its own
    /// values. `value` expands like a scenario value (arrays → `var[i]`, `var[i,j]`).
    pub fn set_parameter(
        &mut self,
        comp: &str,
        var: &str,
        value: &toml::Value,
        origin: ValueOrigin,
    ) -> Result<(), crate::Error> {
        let names = self.components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ");
        let k = self.components.iter().position(|c| c.name == comp).ok_or_else(|| {
            ConfigError(format!("parameter `{comp}.{var}`: no component named `{comp}` (components: {names})"))
        })?;
        let what = format!("parameter `{comp}.{var}`");
        for (name, v) in expand_value(var, value).map_err(|m| ConfigError(format!("{what}: {m}")))? {
            let c = &mut self.components[k];
            let checked = check_setting(comp, &c.fmu, &name, &v, &what)?;
            c.parameters.retain(|p| p.var.name != checked.name);
            c.parameters.push(ParamSetting { var: checked, value: v, origin: origin.clone() });
        }
        Ok(())
    }

    /// Writes `seed` to every component's Integer parameter named as the scenario says
    /// (`seed`), replacing any value there.
    pub fn set_seed(&mut self, seed: i64) -> Result<(), crate::Error> {
        let pname = self.scenario.seed_parameter.clone();
        let comps: Vec<String> = self
            .components
            .iter()
            .filter(|c| {
                c.fmu
                    .variable(&pname)
                    .is_some_and(|v| v.causality == Causality::Parameter && v.ty == ScalarType::Integer)
            })
            .map(|c| c.name.clone())
            .collect();
        for c in comps {
            self.set_parameter(&c, &pname, &toml::Value::Integer(seed), ValueOrigin::Seed)?;
        }
        self.scenario.seed = Some(seed);
        Ok(())
    }
}

/// Options of [`build`] that come from the command line.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    pub fmu_dir: Option<PathBuf>,
    /// `--set` overrides, in order: (component, variable, value).
    pub overrides: Vec<(String, String, toml::Value)>,
    pub stop_time_s: Option<f64>,
    pub seed: Option<i64>,
}

/// The path of a component's FMU (see the module documentation for the rule).
pub fn fmu_path(origin: &Origin, source: &str, fmu_dir: Option<&Path>) -> Result<PathBuf, String> {
    if let Some(dir) = fmu_dir {
        let resolved = ssp::resolve_source(Path::new("/"), source)?;
        let file = resolved.file_name().ok_or_else(|| format!("source {source:?} names no file"))?;
        return Ok(dir.join(file));
    }
    match origin {
        Origin::File(p) => ssp::resolve_source(p.parent().unwrap_or(Path::new(".")), source),
        Origin::Archive { dir, .. } => ssp::resolve_source(dir.path(), source),
        Origin::Embedded(e) => {
            let ssd_path = e.treated_as.as_ref().map_err(String::clone)?;
            ssp::resolve_source(ssd_path.parent().unwrap_or(Path::new(".")), source)
        }
    }
}

fn causality_matches(kind: ConnectorKind, c: &Causality) -> bool {
    matches!(
        (kind, c),
        (ConnectorKind::Input, Causality::Input)
            | (ConnectorKind::Output, Causality::Output)
            | (ConnectorKind::Parameter, Causality::Parameter)
            | (ConnectorKind::CalculatedParameter, Causality::CalculatedParameter)
            | (ConnectorKind::Inout, Causality::Input | Causality::Output)
    )
}

fn file_name(p: &Path) -> String {
    p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| p.display().to_string())
}

/// A whole number ≥ 1 within the rounding of a decimal input: |x − round(x)| ≤ 1e-6 + 1e-13 x.
fn whole(x: f64) -> Option<u64> {
    let r = x.round();
    (x.is_finite() && r >= 1.0 && (x - r).abs() <= 1e-6 + 1e-13 * r).then_some(r as u64)
}

/// Nanoseconds in `x_s` when it is a whole number of them.
fn whole_ns(x_s: f64) -> Option<u64> {
    whole(x_s * 1e9)
}

/// `x_ns / tick_ns` when it is a whole number.
pub fn whole_multiple(x_ns: f64, tick_ns: u64) -> Option<u64> {
    whole(x_ns / tick_ns as f64)
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

pub fn lcm(a: u64, b: u64) -> u64 {
    a / gcd(a, b) * b
}

/// Checks a value against a variable that a parameter setting targets.
fn check_setting(comp: &str, fmu: &Fmu, var: &str, value: &ParamValue, what: &str) -> Result<Variable, crate::Error> {
    let v = fmu.variable(var).ok_or_else(|| {
        let elements = fmu.variables.iter().filter(|x| x.name.starts_with(&format!("{var}["))).count();
        let hint = if elements > 0 {
            format!(" (it has {elements} elements {var}[…]: give an array, or one element)")
        } else {
            String::new()
        };
        ConfigError(format!("{what}: component `{comp}` ({}) has no variable `{var}`{hint}", file_name(&fmu.path)))
    })?;
    if !matches!(v.causality, Causality::Parameter | Causality::Input) {
        return cfg(format!(
            "{what}: `{comp}.{var}` has causality {}; only parameters (and input start values) can be set",
            v.causality
        ));
    }
    if v.variability == Variability::Constant {
        return cfg(format!("{what}: `{comp}.{var}` is a constant"));
    }
    let ok = match (v.ty, value) {
        (ScalarType::Real, ParamValue::Real(_) | ParamValue::Integer(_)) => true,
        (ScalarType::Integer | ScalarType::Enumeration, ParamValue::Integer(x)) => i32::try_from(*x).is_ok(),
        (ScalarType::Boolean, ParamValue::Boolean(_)) => true,
        (ScalarType::String, ParamValue::String(_)) => true,
        _ => false,
    };
    if !ok {
        return cfg(format!("{what}: `{comp}.{var}` is of type {} and cannot take the value {value}", v.ty));
    }
    if let (ScalarType::Real, ParamValue::Real(x)) = (v.ty, value) {
        if !x.is_finite() {
            return cfg(format!("{what}: `{comp}.{var}` = {x} is not a finite number"));
        }
    }
    Ok(v.clone())
}

/// Checks everything and builds the plan (see the module documentation), in this order: the
/// FMUs, the connectors, the connections, the scenario's names, the parameters, the time
/// grid, the order, the recorded variables.
pub fn build(loaded: &LoadedSsd, scenario: &Scenario, opts: &BuildOptions) -> Result<SystemPlan, crate::Error> {
    let ssd = &loaded.ssd;
    let ssd_label = match &loaded.origin {
        Origin::File(p) => p.display().to_string(),
        Origin::Archive { archive, .. } => archive.display().to_string(),
        Origin::Embedded(e) => e.label.clone(),
    };
    let fmus = open_fmus(loaded, opts)?;
    let index: HashMap<&str, usize> = ssd.components.iter().enumerate().map(|(k, c)| (c.name.as_str(), k)).collect();
    check_connectors(ssd, &fmus)?;
    let (links, unconnected_inputs) = links_of(ssd, &fmus, &index)?;
    check_scenario_names(ssd, scenario, &index)?;
    let params = parameters(ssd, &fmus, &index, scenario, opts)?;
    let grid = time_grid(ssd, &fmus, scenario, opts)?;
    let order = order_of(ssd, scenario, &index)?;
    let (record, record_every_ticks) = recorded(ssd, &fmus, &index, scenario, grid.tick_ns)?;

    let components = ssd
        .components
        .iter()
        .zip(fmus)
        .zip(params)
        .zip(&grid.steps)
        .map(|(((c, fmu), parameters), &step_s)| {
            let declared = fmu.log_categories();
            let debug_categories = scenario.debug_log.iter().filter(|d| declared.contains(d)).cloned().collect();
            ComponentPlan { name: c.name.clone(), fmu, step_s, parameters, debug_categories }
        })
        .collect();
    let mut scenario = scenario.clone();
    scenario.start_time_s = Some(grid.start_s);
    scenario.stop_time_s = Some(grid.stop_s);
    if let Some(s) = opts.seed {
        scenario.seed = Some(s);
    }
    Ok(SystemPlan {
        name: ssd.name.clone(),
        ssd_label,
        components,
        schedule: Schedule {
            tick_ns: grid.tick_ns,
            start_s: grid.start_s,
            stop_tick: grid.stop_tick,
            periods: grid.periods,
            order,
            links,
        },
        record,
        record_every_ticks,
        scenario,
        unconnected_inputs,
        connection_count: ssd.connections.len(),
    })
}

/// The FMU of each component, each file opened once.
fn open_fmus(loaded: &LoadedSsd, opts: &BuildOptions) -> Result<Vec<Arc<Fmu>>, crate::Error> {
    let ssd = &loaded.ssd;
    let mut opened: HashMap<PathBuf, Arc<Fmu>> = HashMap::new();
    let mut fmus = Vec::new();
    for c in &ssd.components {
        let path = fmu_path(&loaded.origin, &c.source, opts.fmu_dir.as_deref())
            .map_err(|m| ConfigError(format!("component `{}`: {m}", c.name)))?;
        let fmu = match opened.get(&path) {
            Some(f) => {
                if f.can_be_instantiated_only_once_per_process() {
                    return Err(ConfigError(format!(
                        "component `{}`: {} declares canBeInstantiatedOnlyOncePerProcess=\"true\" and is used by two components",
                        c.name,
                        path.display()
                    ))
                    .into());
                }
                f.clone()
            }
            None => {
                let f = Fmu::open(&path).map_err(|mut e| {
                    e.message = format!("{} (component `{}`)", e.message, c.name);
                    if let (Origin::Embedded(emb), false) = (&loaded.origin, path.exists()) {
                        e.message.push_str(&emb.missing_fmu_hint);
                    }
                    e
                })?;
                opened.insert(path.clone(), f.clone());
                f
            }
        };
        fmus.push(fmu);
    }
    Ok(fmus)
}

/// Every connector is a variable of its FMU, of the declared causality and type.
fn check_connectors(ssd: &ssp::Ssd, fmus: &[Arc<Fmu>]) -> Result<(), crate::Error> {
    for (c, fmu) in ssd.components.iter().zip(fmus) {
        for k in &c.connectors {
            let v = fmu.variable(&k.name).ok_or_else(|| {
                ConfigError(format!(
                    "component `{}`: connector `{}` is not a variable of {} (unknown variable)",
                    c.name,
                    k.name,
                    file_name(&fmu.path)
                ))
            })?;
            if !causality_matches(k.kind, &v.causality) {
                return cfg(format!(
                    "component `{}`: connector `{}` is declared {} in the SSD but the FMU's variable has causality {} (causality mismatch)",
                    c.name,
                    k.name,
                    k.kind.fmi_causality(),
                    v.causality
                ));
            }
            if let Some(t) = k.ty {
                if t != v.ty {
                    return Err(ConfigError(format!(
                        "component `{}`: connector `{}` is declared {t} in the SSD but the FMU's variable is {} (type mismatch)",
                        c.name, k.name, v.ty
                    ))
                    .into());
                }
            }
        }
    }

    Ok(())
}

/// (source vr, destination vr) pairs of one link: Real, Integer, Boolean.
type Pairs = (Vec<(u32, u32)>, Vec<(u32, u32)>, Vec<(u32, u32)>);

/// The connections as links between components, and the inputs that no connection drives.
fn links_of(
    ssd: &ssp::Ssd,
    fmus: &[Arc<Fmu>],
    index: &HashMap<&str, usize>,
) -> Result<(Vec<Link>, Vec<String>), crate::Error> {
    let mut links: BTreeMap<(usize, usize), Pairs> = BTreeMap::new();
    let mut driven: Vec<(usize, String)> = Vec::new();
    for conn in &ssd.connections {
        let (a, b) = (index[conn.start_element.as_str()], index[conn.end_element.as_str()]);
        let va = fmus[a].variable(&conn.start_connector).expect("connectors checked");
        let vb = fmus[b].variable(&conn.end_connector).expect("connectors checked");
        if va.causality != Causality::Output {
            return Err(ConfigError(format!(
                "connection {conn}: the start `{}` has causality {}; expected output (causality mismatch)",
                conn.start_connector, va.causality
            ))
            .into());
        }
        if vb.causality != Causality::Input {
            return Err(ConfigError(format!(
                "connection {conn}: the end `{}` has causality {}; expected input (causality mismatch)",
                conn.end_connector, vb.causality
            ))
            .into());
        }
        let same = va.ty == vb.ty
            || matches!(
                (va.ty, vb.ty),
                (ScalarType::Integer, ScalarType::Enumeration) | (ScalarType::Enumeration, ScalarType::Integer)
            );
        if !same {
            return Err(ConfigError(format!("connection {conn}: type mismatch, {} → {}", va.ty, vb.ty)).into());
        }
        if a == b {
            return Err(ConfigError(format!(
                "connection {conn}: a component connected to itself (an algebraic loop) is not supported"
            ))
            .into());
        }
        let e = links.entry((a, b)).or_default();
        match va.ty {
            ScalarType::Real => e.0.push((va.vr, vb.vr)),
            ScalarType::Integer | ScalarType::Enumeration => e.1.push((va.vr, vb.vr)),
            ScalarType::Boolean => e.2.push((va.vr, vb.vr)),
            t => return Err(ConfigError(format!("connection {conn}: {t} connections are not supported")).into()),
        }
        driven.push((b, conn.end_connector.clone()));
    }
    let links: Vec<Link> = links
        .into_iter()
        .map(|((src, dst), (r, i, b))| Link {
            src,
            dst,
            real: Transfer::new(r),
            integer: Transfer::new(i),
            boolean: Transfer::new(b),
        })
        .collect();
    let mut unconnected_inputs = Vec::new();
    for (k, (c, fmu)) in ssd.components.iter().zip(fmus).enumerate() {
        for v in fmu.variables.iter().filter(|v| v.causality == Causality::Input) {
            if !driven.iter().any(|(b, n)| *b == k && *n == v.name) {
                unconnected_inputs.push(format!("{}.{}", c.name, v.name));
            }
        }
    }

    Ok((links, unconnected_inputs))
}

/// Every component the scenario names exists.
fn check_scenario_names(ssd: &ssp::Ssd, scenario: &Scenario, index: &HashMap<&str, usize>) -> Result<(), crate::Error> {
    for name in scenario.step_s.keys() {
        if !index.contains_key(name.as_str()) {
            return cfg(format!(
                "scenario [step_s]: no component named `{name}` in the system (components: {})",
                names(ssd)
            ));
        }
    }

    Ok(())
}

/// The parameter values of each component, in order: the SSD's, the scenario's, `--set`, the seed.
fn parameters(
    ssd: &ssp::Ssd,
    fmus: &[Arc<Fmu>],
    index: &HashMap<&str, usize>,
    scenario: &Scenario,
    opts: &BuildOptions,
) -> Result<Vec<Vec<ParamSetting>>, crate::Error> {
    let mut params: Vec<Vec<ParamSetting>> = vec![Vec::new(); fmus.len()];
    fn put(params: &mut [Vec<ParamSetting>], k: usize, s: ParamSetting) {
        let list = &mut params[k];
        list.retain(|p| p.var.name != s.var.name);
        list.push(s);
    }
    for (k, c) in ssd.components.iter().enumerate() {
        for (name, value) in &c.parameters {
            let var = check_setting(&c.name, &fmus[k], name, value, &format!("SSD parameter `{}.{name}`", c.name))?;
            put(&mut params, k, ParamSetting { var, value: value.clone(), origin: ValueOrigin::Ssd });
        }
    }
    let entries = scenario.parameter_entries().map_err(|e| ConfigError(e.0))?;
    let from_cli = opts.overrides.iter().map(|(c, v, x)| (c.clone(), v.clone(), x.clone(), ValueOrigin::CommandLine));
    for (comp, var, value, origin) in
        entries.into_iter().map(|(c, v, x)| (c, v, x, ValueOrigin::Scenario)).chain(from_cli)
    {
        let what = match origin {
            ValueOrigin::CommandLine => format!("--set {comp}.{var}"),
            _ => format!("scenario parameter `{comp}.{var}`"),
        };
        let k = *index
            .get(comp.as_str())
            .ok_or_else(|| ConfigError(format!("{what}: no component named `{comp}` (components: {})", names(ssd))))?;
        for (name, v) in expand_value(&var, &value).map_err(|m| ConfigError(format!("{what}: {m}")))? {
            let var = check_setting(&comp, &fmus[k], &name, &v, &what)?;
            put(&mut params, k, ParamSetting { var, value: v, origin: origin.clone() });
        }
    }
    if let Some(seed) = opts.seed.or(scenario.seed) {
        for (k, fmu) in fmus.iter().enumerate() {
            if let Some(v) = fmu.variable(&scenario.seed_parameter) {
                let explicit = params[k].iter().any(|p| p.var.name == v.name && p.origin != ValueOrigin::Ssd);
                if v.causality == Causality::Parameter && v.ty == ScalarType::Integer && !explicit {
                    let value = ParamValue::Integer(seed);
                    let var = check_setting(&ssd.components[k].name, fmu, &v.name.clone(), &value, "seed")?;
                    put(&mut params, k, ParamSetting { var, value, origin: ValueOrigin::Seed });
                }
            }
        }
    }

    Ok(params)
}

/// Each component's step, the tick, the start and stop times, in ticks.
struct TimeGrid {
    steps: Vec<f64>,
    tick_ns: u64,
    periods: Vec<u64>,
    start_s: f64,
    stop_s: f64,
    stop_tick: u64,
}

fn time_grid(
    ssd: &ssp::Ssd,
    fmus: &[Arc<Fmu>],
    scenario: &Scenario,
    opts: &BuildOptions,
) -> Result<TimeGrid, crate::Error> {
    let mut steps = Vec::new();
    for (c, fmu) in ssd.components.iter().zip(fmus) {
        let h = scenario.step_s.get(&c.name).copied().or_else(|| fmu.default_step_s()).ok_or_else(|| {
            ConfigError(format!(
                "component `{}`: no communication step; set [step_s] {} = … in the scenario",
                c.name, c.name
            ))
        })?;
        if !(h.is_finite() && h > 0.0) {
            return cfg(format!("component `{}`: step {h} s; allowed: a finite number > 0", c.name));
        }
        steps.push(h);
    }
    let tick_ns = match scenario.tick_s {
        Some(t) => whole_ns(t)
            .ok_or_else(|| ConfigError(format!("tick_s = {t} s is not a whole number ≥ 1 of nanoseconds")))?,
        None => {
            let mut g = 0;
            for (c, h) in ssd.components.iter().zip(&steps) {
                let ns = whole_ns(*h).ok_or_else(|| {
                    ConfigError(format!("component `{}`: step {h} s is not a whole number of nanoseconds; set tick_s so that every step is a whole number of ticks", c.name))
                })?;
                g = gcd(g, ns);
            }
            g
        }
    };
    let tick_s = tick_ns as f64 / 1e9;
    let mut periods = Vec::new();
    for (c, h) in ssd.components.iter().zip(&steps) {
        let k = whole_multiple(h * 1e9, tick_ns).ok_or_else(|| {
            ConfigError(format!(
                "component `{}`: step {h} s does not fit the tick: it is not a whole number of ticks of {tick_s} s",
                c.name
            ))
        })?;
        periods.push(k);
    }
    let start_s = scenario.start_time_s.or(ssd.start_time_s).unwrap_or(0.0);
    if !start_s.is_finite() {
        return cfg(format!("start time {start_s} s; allowed: a finite time"));
    }
    let stop_s = opts.stop_time_s.or(scenario.stop_time_s).or(ssd.stop_time_s).ok_or_else(|| {
        ConfigError(
            "no stop time: set stop_time_s in the scenario, --stop, or a DefaultExperiment stopTime in the SSD".into(),
        )
    })?;
    if !(stop_s.is_finite() && stop_s > start_s) {
        return cfg(format!("stop time {stop_s} s; allowed: a finite time after the start time {start_s} s"));
    }
    let stop_tick = whole_multiple((stop_s - start_s) * 1e9, tick_ns).ok_or_else(|| {
        ConfigError(format!("stop time {stop_s} s does not fit the tick: it is not a whole number of ticks of {tick_s} s after the start"))
    })?;
    for (k, c) in ssd.components.iter().enumerate() {
        if stop_tick % periods[k] != 0 && !fmus[k].can_handle_variable_step() {
            return cfg(format!(
                "component `{}`: its step {} s does not divide the run ({stop_s} s) and its FMU cannot handle a variable communication step size",
                c.name, steps[k]
            ));
        }
    }

    Ok(TimeGrid { steps, tick_ns, periods, start_s, stop_s, stop_tick })
}

/// The order in which the components step (the scenario's, else the SSD's).
fn order_of(ssd: &ssp::Ssd, scenario: &Scenario, index: &HashMap<&str, usize>) -> Result<Vec<usize>, crate::Error> {
    Ok(match &scenario.order {
        None => (0..ssd.components.len()).collect(),
        Some(o) => {
            let mut v = Vec::new();
            for n in o {
                let k = *index.get(n.as_str()).ok_or_else(|| {
                    ConfigError(format!("scenario order: no component named `{n}` (components: {})", names(ssd)))
                })?;
                if v.contains(&k) {
                    return cfg(format!("scenario order: `{n}` appears twice"));
                }
                v.push(k);
            }
            if v.len() != ssd.components.len() {
                return cfg(format!("scenario order: it must list every component once ({})", names(ssd)));
            }
            v
        }
    })
}

/// The recorded columns and the recording interval in ticks.
fn recorded(
    ssd: &ssp::Ssd,
    fmus: &[Arc<Fmu>],
    index: &HashMap<&str, usize>,
    scenario: &Scenario,
    tick_ns: u64,
) -> Result<(Vec<RecordVar>, u64), crate::Error> {
    let tick_s = tick_ns as f64 / 1e9;
    let mut record = Vec::new();
    for r in &scenario.record {
        let (comp, var) =
            r.split_once('.').ok_or_else(|| ConfigError(format!("record: `{r}` is not component.variable")))?;
        let k = *index.get(comp).ok_or_else(|| {
            ConfigError(format!("record: `{r}`: no component named `{comp}` (components: {})", names(ssd)))
        })?;
        let fmu = &fmus[k];
        let chosen: Vec<&Variable> = if var == "*" {
            fmu.variables.iter().filter(|v| v.causality == Causality::Output).collect()
        } else if let Some(v) = fmu.variable(var) {
            vec![v]
        } else {
            let prefix = format!("{var}[");
            fmu.variables.iter().filter(|v| v.name.starts_with(&prefix)).collect()
        };
        if chosen.is_empty() {
            return cfg(format!(
                "record: `{r}`: component `{comp}` ({}) has no variable `{var}` (unknown variable)",
                file_name(&fmu.path)
            ));
        }
        for v in chosen {
            if matches!(v.ty, ScalarType::String | ScalarType::Binary) {
                return cfg(format!(
                    "record: `{comp}.{}` is a {}; only numbers and booleans are recorded",
                    v.name, v.ty
                ));
            }
            let column = format!("{comp}.{}", v.name);
            if !record.iter().any(|x: &RecordVar| x.column == column) {
                record.push(RecordVar { comp: k, var: v.clone(), column });
            }
        }
    }
    let record_every_ticks = whole_multiple(scenario.record_interval_s * 1e9, tick_ns).ok_or_else(|| {
        ConfigError(format!(
            "record_interval_s = {} s does not fit the tick: it is not a whole number of ticks of {tick_s} s",
            scenario.record_interval_s
        ))
    })?;

    Ok((record, record_every_ticks))
}

fn names(ssd: &ssp::Ssd) -> String {
    ssd.components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
}

/// Structured names of a 3-vector and a 3×3 matrix.
pub fn vec3_names(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

pub fn mat3_names(base: &str) -> Vec<String> {
    (1..=3).flat_map(|i| (1..=3).map(move |j| format!("{base}[{i},{j}]"))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_and_multiples() {
        assert_eq!(whole_ns(0.1), Some(100_000_000));
        assert_eq!(whole_ns(0.2), Some(200_000_000));
        assert_eq!(whole_ns(1.0 / 3.0), None);
        assert_eq!(whole_ns(0.0), None);
        assert_eq!(whole_multiple(0.3 * 1e9, 100_000_000), Some(3));
        assert_eq!(whole_multiple(0.15 * 1e9, 100_000_000), None);
        assert_eq!(whole_multiple(17030.0 * 1e9, 100_000_000), Some(170_300));
        assert_eq!(whole_multiple(17030.001 * 1e9, 100_000_000), None);
        assert_eq!(gcd(100_000_000, 250_000_000), 50_000_000);
        assert_eq!(lcm(2, 5), 10);
    }

    #[test]
    fn fmu_dir_takes_the_file_name() {
        let embedded = Origin::Embedded(ssp::Embedded {
            label: "x".into(),
            treated_as: Err("nowhere".into()),
            missing_fmu_hint: String::new(),
        });
        let p = fmu_path(&embedded, "../../target/fmu/unit.fmu", Some(Path::new("/opt/fmus"))).unwrap();
        assert_eq!(p, PathBuf::from("/opt/fmus/unit.fmu"));
        assert_eq!(fmu_path(&embedded, "unit.fmu", None).unwrap_err(), "nowhere");
        let embedded = Origin::Embedded(ssp::Embedded {
            label: "x".into(),
            treated_as: Ok(PathBuf::from("/r/systems/s.ssd")),
            missing_fmu_hint: String::new(),
        });
        assert_eq!(fmu_path(&embedded, "../fmu/u.fmu", None).unwrap(), PathBuf::from("/r/fmu/u.fmu"));
        let p = fmu_path(&Origin::File(PathBuf::from("/a/b/sys.ssd")), "u/x%20y.fmu", None).unwrap();
        assert_eq!(p, PathBuf::from("/a/b/u/x y.fmu"));
    }

    /// A plan is shared by the runs of a campaign, on any thread.
    #[test]
    fn a_plan_is_send_and_sync() {
        fn shared<T: Send + Sync>() {}
        shared::<SystemPlan>();
        shared::<crate::run::RunRecord>();
    }

    #[test]
    fn structured_names() {
        assert_eq!(vec3_names("r_N"), ["r_N[1]", "r_N[2]", "r_N[3]"]);
        assert_eq!(mat3_names("A")[5], "A[2,3]");
    }
}
