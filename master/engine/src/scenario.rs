//! Run settings: a small TOML scenario (stop time, each component's communication step, the
//! variables to record, the seed, parameter overrides, the metric settings), and the
//! `--set comp.var=value` overrides of the command line.
//!
//! ```toml
//! # start_time_s = 0.0             # default: the SSD's DefaultExperiment startTime, else 0
//! stop_time_s = 17030.0            # default: the SSD's DefaultExperiment stopTime
//! seed = 1                         # written to every component's Integer parameter `seed`
//! record = ["body.v", "ctrl.mode"]         # an array variable records all its elements
//! record_interval_s = 1.0
//! # tick_s = 0.1                   # default: the GCD of the steps
//! # order = ["body", "sensor", "ctrl"]      # default: the SSD's component order
//!
//! [step_s]                         # default: each FMU's DefaultExperiment stepSize
//! body = 0.1
//!
//! [parameters]                     # after the SSD's parameter values
//! "body.mass" = 2.5
//! "body.v0" = [0.1, 0.0, 0.0]      # array → v0[1..3]
//! ctrl.k = [0.04, 0.04, 0.16]      # a table per component works too
//!
//! [metrics]                        # read by the tool that computes figures, not by the engine
//! settling_time_s = 6500.0
//! ```

use crate::ssp::ParamValue;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

fn one() -> f64 {
    1.0
}
fn seed_parameter() -> String {
    "seed".into()
}
fn debug_log() -> Vec<String> {
    vec!["logEvents".into()]
}

/// A scenario as read (see the module documentation for the format).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub description: Option<String>,
    /// Every unit's startTime [s]; default: the SSD's DefaultExperiment startTime, else 0.
    #[serde(default)]
    pub start_time_s: Option<f64>,
    #[serde(default)]
    pub stop_time_s: Option<f64>,
    #[serde(default)]
    pub tick_s: Option<f64>,
    #[serde(default)]
    pub step_s: BTreeMap<String, f64>,
    #[serde(default)]
    pub order: Option<Vec<String>>,
    #[serde(default)]
    pub seed: Option<i64>,
    /// The Integer parameter the seed is written to, in every component that has one.
    #[serde(default = "seed_parameter")]
    pub seed_parameter: String,
    #[serde(default)]
    pub record: Vec<String>,
    #[serde(default = "one")]
    pub record_interval_s: f64,
    #[serde(default)]
    pub parameters: toml::Table,
    /// The `[metrics]` table: the settings of the figures a tool computes from the run (its
    /// [`crate::run::Probe`]); the engine passes it through unread, and the tool checks it.
    #[serde(default)]
    pub metrics: toml::Table,
    /// Debug log categories switched on in every unit that declares them.
    #[serde(default = "debug_log")]
    pub debug_log: Vec<String>,
}

/// A scenario that cannot be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError(pub String);

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ScenarioError {}

impl Scenario {
    /// Parses a scenario; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError(format!("invalid scenario {file}: {e}")))
    }

    /// The parameter overrides as (component, variable, TOML value), in key order. Keys are
    /// `"comp.var"`, or a table per component (`[parameters.comp]`, or `comp.var = …`).
    pub fn parameter_entries(&self) -> Result<Vec<(String, String, toml::Value)>, ScenarioError> {
        let mut out = Vec::new();
        for (k, v) in &self.parameters {
            match (k.split_once('.'), v) {
                (Some((c, var)), _) => out.push((c.to_string(), var.to_string(), v.clone())),
                (None, toml::Value::Table(t)) => {
                    for (var, x) in t {
                        if let toml::Value::Table(_) = x {
                            return Err(ScenarioError(format!(
                                "scenario parameter `{k}.{var}` is a table; quote names with dots or brackets: \"{var}[1]\" = …"
                            )));
                        }
                        out.push((k.clone(), var.clone(), x.clone()));
                    }
                }
                (None, _) => {
                    return Err(ScenarioError(format!(
                        "scenario parameter `{k}` names no component: write \"component.variable\" = value"
                    )))
                }
            }
        }
        Ok(out)
    }
}

/// Parses `comp.var=value` of `--set`. The value is read as a TOML value (numbers, `true`,
/// `"text"`, arrays `[0.1, 0, 0]`); anything that is not one is taken as a string.
pub fn parse_set(arg: &str) -> Result<(String, String, toml::Value), String> {
    let (lhs, rhs) = arg.split_once('=').ok_or_else(|| format!("--set {arg:?}: expected component.variable=value"))?;
    let (comp, var) = lhs
        .trim()
        .split_once('.')
        .ok_or_else(|| format!("--set {arg:?}: `{lhs}` names no component; expected component.variable=value"))?;
    if comp.is_empty() || var.is_empty() {
        return Err(format!("--set {arg:?}: expected component.variable=value"));
    }
    let rhs = rhs.trim();
    let value = match toml::from_str::<toml::Table>(&format!("v = {rhs}")) {
        Ok(mut t) => t.remove("v").expect("the key just written"),
        Err(_) => toml::Value::String(rhs.to_string()),
    };
    Ok((comp.to_string(), var.to_string(), value))
}

/// Expands a TOML value into (name, value) pairs for a variable `var`: a scalar sets `var`,
/// an array `var[i]`, an array of arrays `var[i,j]` (1-based, the FMI structured convention).
pub fn expand_value(var: &str, v: &toml::Value) -> Result<Vec<(String, ParamValue)>, String> {
    fn scalar(v: &toml::Value) -> Option<ParamValue> {
        Some(match v {
            toml::Value::Float(x) => ParamValue::Real(*x),
            toml::Value::Integer(x) => ParamValue::Integer(*x),
            toml::Value::Boolean(x) => ParamValue::Boolean(*x),
            toml::Value::String(x) => ParamValue::String(x.clone()),
            _ => return None,
        })
    }
    if let Some(s) = scalar(v) {
        return Ok(vec![(var.to_string(), s)]);
    }
    let bad = || format!("`{var}`: {v} is not a number, boolean, string, array or array of arrays");
    let toml::Value::Array(rows) = v else { return Err(bad()) };
    let mut out = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        if let Some(s) = scalar(row) {
            out.push((format!("{var}[{}]", i + 1), s));
        } else if let toml::Value::Array(cols) = row {
            for (j, x) in cols.iter().enumerate() {
                out.push((format!("{var}[{},{}]", i + 1, j + 1), scalar(x).ok_or_else(bad)?));
            }
        } else {
            return Err(bad());
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_in_both_forms() {
        let s = Scenario::parse(
            r#"
            [parameters]
            "body.mass" = 0.01
            ctrl.k = [1, 2, 3]
            [parameters.sensor]
            "bias[1]" = 1e-7
            "#,
            "t.toml",
        )
        .unwrap();
        let e = s.parameter_entries().unwrap();
        assert_eq!(e.len(), 3);
        assert_eq!(e[1], ("ctrl".into(), "k".into(), toml::Value::Array(vec![1.into(), 2.into(), 3.into()])));
        assert_eq!(e[0].1, "mass");
        assert_eq!(e[2], ("sensor".into(), "bias[1]".into(), toml::Value::Float(1e-7)));
        assert!(Scenario::parse("[parameters]\nmass = 1.0", "t").unwrap().parameter_entries().is_err());
    }

    #[test]
    fn unknown_keys_and_bad_types_are_refused() {
        let e = Scenario::parse("stop_time = 5", "t.toml").unwrap_err();
        assert!(e.0.contains("invalid scenario t.toml") && e.0.contains("stop_time"), "{e}");
        let e = Scenario::parse("stop_time_s = \"long\"", "t.toml").unwrap_err();
        assert!(e.0.contains("stop_time_s"), "{e}");
        // the [metrics] table is the tool's: kept as it is, unread
        let s = Scenario::parse("[metrics]\nsettle = 3", "t").unwrap();
        assert_eq!(s.metrics["settle"].as_integer(), Some(3));
    }

    #[test]
    fn set_arguments() {
        assert_eq!(parse_set("body.mass=0.01").unwrap(), ("body".into(), "mass".into(), toml::Value::Float(0.01)));
        assert_eq!(parse_set("sensor.seed = 7").unwrap().2, toml::Value::Integer(7));
        assert_eq!(parse_set("body.drag=false").unwrap().2, toml::Value::Boolean(false));
        assert_eq!(parse_set("body.v0=[0.1,0,0]").unwrap().2.as_array().unwrap().len(), 3);
        assert_eq!(parse_set("x.name=hello").unwrap().2, toml::Value::String("hello".into()));
        assert_eq!(parse_set("body.R0[1,1]=1").unwrap().1, "R0[1,1]");
        assert!(parse_set("mass=0.01").unwrap_err().contains("names no component"));
        assert!(parse_set("body.mass").unwrap_err().contains("expected component.variable=value"));
    }

    #[test]
    fn values_expand_to_structured_names() {
        let v: toml::Value = toml::from_str::<toml::Table>("v = [[1.0, 0], [0, 2.5]]").unwrap()["v"].clone();
        let e = expand_value("J", &v).unwrap();
        assert_eq!(e[1], ("J[1,2]".into(), ParamValue::Integer(0)));
        assert_eq!(e[3], ("J[2,2]".into(), ParamValue::Real(2.5)));
        assert_eq!(expand_value("e", &toml::Value::Float(0.1)).unwrap(), vec![("e".into(), ParamValue::Real(0.1))]);
    }
}
