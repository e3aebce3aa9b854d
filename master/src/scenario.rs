//! Run settings: a small TOML scenario (stop time, each component's communication step, the
//! variables to record, the seed, parameter overrides, the metric settings), and the
//! `--set comp.var=value` overrides of the command line.
//!
//! ```toml
//! # start_time_s = 0.0             # default: the SSD's DefaultExperiment startTime, else 0
//! stop_time_s = 17030.0            # default: the SSD's DefaultExperiment stopTime
//! seed = 1                         # written to every component's Integer parameter `seed`
//! record = ["plant.omega_BN_B", "gnc.mode"]   # an array variable records all its elements
//! record_interval_s = 1.0
//! # tick_s = 0.1                   # default: the GCD of the steps
//! # order = ["plant", "sensors", "gnc"]        # default: the SSD's component order
//!
//! [step_s]                         # default: each FMU's DefaultExperiment stepSize
//! plant = 0.1
//!
//! [parameters]                     # after the SSD's parameter values
//! "plant.orbit_e" = 0.02
//! "plant.omega0_BN_B" = [0.08, 0.08, 0.08]    # array → omega0_BN_B[1..3]
//! gnc.kp = [0.04, 0.04, 0.16]      # a table per component works too
//!
//! [metrics]
//! settling_time_s = 6500.0         # evaluation window starts at handover + this
//! ```

use crate::ssp::ParamValue;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The default scenario of MISSION.md (3 orbits), compiled in.
pub const DEFAULT_SCENARIO: &str = include_str!("../systems/default.toml");

fn one() -> f64 {
    1.0
}
fn seed_parameter() -> String {
    "seed".into()
}
fn debug_log() -> Vec<String> {
    vec!["logEvents".into()]
}

/// Which components play the plant and the GNC for the mission figures, and how the figures
/// are evaluated.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsConfig {
    /// Compute the mission figures (needs the variables listed in `crate::system`).
    pub enabled: bool,
    /// The component that gives the truth (`A_BN`, `omega_BN_B`, `h_rw`, `m_applied`, …).
    pub truth: String,
    /// The component that gives the estimate and the mode (`A_BN_est`, `omega_BN_B_est`, `mode`).
    pub gnc: String,
    /// Time after the handover before the pointing figures are evaluated [s].
    pub settling_time_s: f64,
    /// Sampling interval of the figures; default: every common communication point of the
    /// two components (0.1 s in the default loop) [s].
    pub sample_interval_s: Option<f64>,
    /// Detumbling threshold on the true ‖ω‖ [rad/s].
    pub detumble_rate_rad_s: f64,
    /// The `mode` value of POINTING.
    pub pointing_mode: i32,
    /// Orbital period [s]; default: from the truth component's `orbit_a`.
    pub orbit_period_s: Option<f64>,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        MetricsConfig {
            enabled: true,
            truth: "plant".into(),
            gnc: "gnc".into(),
            settling_time_s: 6500.0,
            sample_interval_s: None,
            detumble_rate_rad_s: 0.05,
            pointing_mode: 2,
            orbit_period_s: None,
        }
    }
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
    #[serde(default)]
    pub metrics: MetricsConfig,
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

    pub fn default_mission() -> Scenario {
        Scenario::parse(DEFAULT_SCENARIO, "<embedded default scenario>").expect("the embedded scenario parses")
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
    fn the_default_scenario_is_the_mission() {
        let s = Scenario::default_mission();
        assert_eq!(s.stop_time_s, Some(17030.0));
        assert_eq!(s.step_s.get("plant"), Some(&0.1));
        assert_eq!(s.step_s.get("sensors"), Some(&0.1));
        assert_eq!(s.step_s.get("gnc"), Some(&0.1));
        assert_eq!(s.metrics.settling_time_s, 6500.0);
        assert!(s.record.iter().any(|r| r == "plant.omega_BN_B"));
    }

    #[test]
    fn parameters_in_both_forms() {
        let s = Scenario::parse(
            r#"
            [parameters]
            "plant.orbit_e" = 0.01
            gnc.kp = [1, 2, 3]
            [parameters.sensors]
            "mag_bias0[1]" = 1e-7
            "#,
            "t.toml",
        )
        .unwrap();
        let e = s.parameter_entries().unwrap();
        assert_eq!(e.len(), 3);
        assert_eq!(e[0], ("gnc".into(), "kp".into(), toml::Value::Array(vec![1.into(), 2.into(), 3.into()])));
        assert_eq!(e[1].1, "orbit_e");
        assert_eq!(e[2], ("sensors".into(), "mag_bias0[1]".into(), toml::Value::Float(1e-7)));
        assert!(Scenario::parse("[parameters]\norbit_e = 1.0", "t").unwrap().parameter_entries().is_err());
    }

    #[test]
    fn unknown_keys_and_bad_types_are_refused() {
        let e = Scenario::parse("stop_time = 5", "t.toml").unwrap_err();
        assert!(e.0.contains("invalid scenario t.toml") && e.0.contains("stop_time"), "{e}");
        let e = Scenario::parse("stop_time_s = \"long\"", "t.toml").unwrap_err();
        assert!(e.0.contains("stop_time_s"), "{e}");
        assert!(Scenario::parse("[metrics]\nsettle = 3", "t").is_err());
    }

    #[test]
    fn set_arguments() {
        assert_eq!(
            parse_set("plant.orbit_e=0.01").unwrap(),
            ("plant".into(), "orbit_e".into(), toml::Value::Float(0.01))
        );
        assert_eq!(parse_set("sensors.seed = 7").unwrap().2, toml::Value::Integer(7));
        assert_eq!(parse_set("plant.gravity_gradient=false").unwrap().2, toml::Value::Boolean(false));
        assert_eq!(parse_set("plant.omega0_BN_B=[0.1,0,0]").unwrap().2.as_array().unwrap().len(), 3);
        assert_eq!(parse_set("x.name=hello").unwrap().2, toml::Value::String("hello".into()));
        assert_eq!(parse_set("plant.A0_BN[1,1]=1").unwrap().1, "A0_BN[1,1]");
        assert!(parse_set("orbit_e=0.01").unwrap_err().contains("names no component"));
        assert!(parse_set("plant.orbit_e").unwrap_err().contains("expected component.variable=value"));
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
