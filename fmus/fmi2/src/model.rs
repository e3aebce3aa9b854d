//! What a unit implements to become an FMU: its set-up and its step, over the variables of its
//! table (`variables!`).

use crate::model_description::{ModelInfo, LOG_EVENTS, LOG_STATUS_WARNING};
use crate::table::VarTable;
use crate::vars::{shown_text, ScalarVariable, Values, MAX_STRING_BYTES};
use std::path::PathBuf;

/// Status a model call can report besides failure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum StepStatus {
    Ok,
    /// The step was done but something the user should know happened (logged).
    Warning,
}

/// Messages a model hands to the importer's logger, through the export layer.
#[derive(Debug, Default)]
pub struct Log {
    /// (status, index into `LOG_CATEGORIES`, message)
    pub(crate) entries: Vec<(StepStatus, usize, String)>,
}

impl Log {
    /// An event (category `logEvents`, shown when debug logging is on).
    pub fn event(&mut self, msg: impl Into<String>) {
        self.entries.push((StepStatus::Ok, LOG_EVENTS, msg.into()));
    }
    /// A warning (category `logStatusWarning`); the call returns `fmi2Warning`.
    pub fn warning(&mut self, msg: impl Into<String>) {
        self.entries.push((StepStatus::Warning, LOG_STATUS_WARNING, msg.into()));
    }
    pub fn worst(&self) -> StepStatus {
        self.entries.iter().map(|e| e.0).max().unwrap_or(StepStatus::Ok)
    }
}

/// Where the instance lives, as the importer said at `fmi2Instantiate`.
#[derive(Clone, Debug)]
pub struct InstantiateContext {
    pub instance_name: String,
    /// `resources/` of the unzipped FMU, decoded from `fmuResourceLocation`, when given.
    pub resource_dir: Option<PathBuf>,
    /// The raw `fmuResourceLocation` string, for messages.
    pub resource_location: String,
}

/// One FMI 2.0 Co-Simulation unit. Errors are plain strings that say what was wrong,
/// the value seen and the value allowed; the export layer logs them and answers `fmi2Error`.
pub trait Model: Sized + Send + 'static {
    /// Handles to the unit's variables: the struct its `variables!` table defines, whose
    /// declaration gives the model description, the GUID and the value checks.
    type Vars: VarTable + Send + 'static;

    fn info() -> ModelInfo;

    /// A fresh model; load resources here, refuse what is missing.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String>;

    /// Checks one value being set, beyond its type, finiteness and declared min/max.
    fn check_value(_vars: &Self::Vars, _name: &str, _value: f64) -> Result<(), String> {
        Ok(())
    }

    /// Checks one String value being set (`fmi2SetString`, a restored FMU state,
    /// [`crate::params_from_named`]) for variable `name`, after the layer's own checks (UTF-8,
    /// at most [`MAX_STRING_BYTES`] bytes, no NUL). Answer only the reason of a refusal, what is
    /// allowed (`"a TLE line is 69 characters, this one has 12"`): the layer's message names
    /// the variable and the value (cut short when long) before it.
    fn check_string(_vars: &Self::Vars, _name: &str, _value: &str) -> Result<(), String> {
        Ok(())
    }

    /// Reads parameters and inputs, validates them, builds the physics and writes every
    /// output at `t_start`. Called at `fmi2ExitInitializationMode` and when outputs are read
    /// during initialization mode.
    fn setup(&mut self, vars: &Self::Vars, values: &mut Values, t_start: f64, log: &mut Log) -> Result<(), String>;

    /// Advances from `t` by `h` with the inputs in `values`, writes the outputs at `t + h`.
    fn do_step(&mut self, vars: &Self::Vars, values: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), String>;

    /// Checks a restored state (`fmi2SetFMUstate`, `fmi2DeSerializeFMUstate`) whose model is set
    /// up: `self` holds what [`Model::restore_state`] read, `values` the state's values, whose
    /// parameters and inputs have passed the setters' checks already. Refuse what the model could
    /// not have reached itself (internal parameters that differ from `values`, out-of-range
    /// internal values), so that an altered state with a valid checksum is refused instead of
    /// run. `t_start` is the state's start time (`fmi2SetupExperiment`), `t` its current time.
    /// The default reads the parameters as `setup` does (the table's conversions).
    fn check_restored(&self, vars: &Self::Vars, values: &Values, t_start: f64, t: f64) -> Result<(), String> {
        let _ = (t_start, t);
        vars.read_params(values).map(|_| ())
    }

    /// The model's internal state (everything not in `values`) as bytes.
    fn save_state(&self) -> Result<Vec<u8>, String>;

    /// Restores what `save_state` wrote.
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String>;
}

/// The checks of one value being set for variable `v` (beyond its type): finiteness, the declared
/// min/max, then the model's own [`Model::check_value`]; the reason of a refusal.
pub(crate) fn check_scalar<M: Model>(vars: &M::Vars, v: &ScalarVariable, x: f64) -> Result<(), String> {
    match v.refusal(x) {
        Some(why) => Err(why),
        None => M::check_value(vars, &v.name, x),
    }
}

/// The checks of one String value being set for variable `v`, given as the bytes an importer
/// passed: at most [`MAX_STRING_BYTES`] bytes, no NUL (a C string ends there: only a value not
/// set through `fmi2SetString` can hold one), UTF-8, then the model's own
/// [`Model::check_string`]; the value as text, or the reason of a refusal, which names the
/// variable, the value (cut short when long) and what is allowed.
pub(crate) fn check_string_value<'a, M: Model>(
    vars: &M::Vars,
    v: &ScalarVariable,
    bytes: &'a [u8],
) -> Result<&'a str, String> {
    let refused = |why: String| format!("\"{}\" = {} refused: {why}", v.name, shown_text(bytes));
    if bytes.len() > MAX_STRING_BYTES {
        return Err(refused(format!("{} bytes; a String value is at most {MAX_STRING_BYTES} bytes", bytes.len())));
    }
    if let Some(k) = bytes.iter().position(|&b| b == 0) {
        return Err(refused(format!("NUL character at byte {k}; a String value has none")));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        refused(format!("not valid UTF-8 from byte {} on; a String value is UTF-8 text", e.valid_up_to()))
    })?;
    M::check_string(vars, &v.name, text).map_err(refused)?;
    Ok(text)
}

/// Serialises a model part with the layer's byte format (postcard: fixed, portable, f64 bit-exact).
pub fn encode<T: serde::Serialize>(t: &T) -> Result<Vec<u8>, String> {
    postcard::to_stdvec(t).map_err(|e| format!("cannot serialise the model state: {e}"))
}

/// Reads back what `encode` wrote.
pub fn decode<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    postcard::from_bytes(bytes).map_err(|e| format!("cannot restore the model state: {e}"))
}
