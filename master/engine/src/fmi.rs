//! Loading FMI 2.0 Co-Simulation FMUs as any importer would.
//!
//! [`Fmu::open`] unpacks the archive into a private temporary folder (removed when the last
//! [`Fmu`] handle goes), reads and checks `modelDescription.xml` with the `fmi-schema` types,
//! and finds `binaries/linux64/<modelIdentifier>.so`. The shared library is loaded later
//! ([`Fmu::library`], once, through `fmi-sys`' generated bindings and `libloading`), after the
//! system has been checked, so a bad connection is refused without running any FMU code.
//!
//! [`Instance`] is one `fmi2Component`: created with the resource location as a `file:` URI
//! and the `fmi-sys` logger shim ([`crate::fmu_log`]), it keeps its callbacks boxed for its
//! whole life and calls `fmi2FreeInstance` when dropped (on success, on error, on panic). It
//! implements the scheduler's [`Unit`]. `fmi2Warning` is accepted (the message reaches the
//! log); `fmi2Discard`, `fmi2Error`, `fmi2Fatal` and `fmi2Pending` are errors.

use crate::scheduler::{Status, Unit, UnitError};
use crate::ssp::{ParamValue, ScalarType};
use fmi_schema::fmi2::{Causality, Fmi2ModelDescription, ScalarVariableElement, Variability};
use fmi_sys::fmi2 as sys;
use std::collections::HashMap;
use std::ffi::{c_void, CString};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// The platform folder of the binaries this master loads.
pub const PLATFORM: &str = "linux64";

/// An FMU that cannot be used, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FmuError {
    pub path: PathBuf,
    pub message: String,
}

impl fmt::Display for FmuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "FMU {}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for FmuError {}

/// One variable of a model description.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    pub ty: ScalarType,
    pub causality: Causality,
    pub variability: Variability,
    /// The start value, when the model description gives one.
    pub start: Option<ParamValue>,
}

/// The functions this master calls; an FMU without one of them is refused at load.
const REQUIRED: [&str; 14] = [
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2DoStep",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetDebugLogging",
];

/// An unpacked FMU with its checked model description. Shared (`Arc`) by all its instances,
/// in one run or many, on any thread.
pub struct Fmu {
    pub path: PathBuf,
    dir: tempfile::TempDir,
    pub model_description: Fmi2ModelDescription,
    pub model_identifier: String,
    pub variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
    library: OnceLock<Result<Arc<sys::Fmi2Binding>, String>>,
}

impl fmt::Debug for Fmu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Fmu({}, {})", self.path.display(), self.model_identifier)
    }
}

fn variable_of(sv: &fmi_schema::fmi2::ScalarVariable) -> Variable {
    let (ty, start) = match &sv.elem {
        ScalarVariableElement::Real(r) => (ScalarType::Real, r.start.map(ParamValue::Real)),
        ScalarVariableElement::Integer(i) => (ScalarType::Integer, i.start.map(|x| ParamValue::Integer(x as i64))),
        ScalarVariableElement::Boolean(b) => (ScalarType::Boolean, b.start.map(ParamValue::Boolean)),
        ScalarVariableElement::String => (ScalarType::String, None),
        ScalarVariableElement::Enumeration => (ScalarType::Enumeration, None),
    };
    let variability = sv.variability.unwrap_or(match ty {
        ScalarType::Real => Variability::Continuous,
        _ => Variability::Discrete,
    });
    Variable { name: sv.name.clone(), vr: sv.value_reference, ty, causality: sv.causality.clone(), variability, start }
}

/// Standard FMI 2.0 content that `fmi-schema` 0.8 refuses as an unknown field and that this
/// master does not use: (element, attribute or child element). Third-party FMUs have them
/// (Model Exchange's `canHandleMultipleSetPerTimeInstant`, tool annotations on a variable).
const NOT_MODELLED: [(&str, &str); 2] =
    [("ScalarVariable", "canHandleMultipleSetPerTimeInstant"), ("ScalarVariable", "Annotations")];

/// `xml` with every item of [`NOT_MODELLED`] cut out (by the byte ranges roxmltree reports), so
/// that `fmi-schema` reads the rest; an XML syntax error is left for `fmi-schema` to report.
fn without_not_modelled(xml: &str) -> String {
    let Ok(doc) = roxmltree::Document::parse(xml) else {
        return xml.to_string();
    };
    let mut cuts: Vec<std::ops::Range<usize>> = Vec::new();
    for node in doc.descendants().filter(|n| n.is_element()) {
        let name = node.tag_name().name();
        for (element, field) in NOT_MODELLED {
            if name != element {
                continue;
            }
            cuts.extend(node.attributes().filter(|a| a.name() == field).map(|a| a.range()));
            cuts.extend(node.children().filter(|c| c.is_element() && c.tag_name().name() == field).map(|c| c.range()));
        }
    }
    cuts.sort_by_key(|r| std::cmp::Reverse(r.start));
    let mut out = xml.to_string();
    for r in cuts {
        out.replace_range(r, "");
    }
    out
}

/// Reads a model description with the `fmi-schema` types, ignoring the standard content they
/// do not model ([`NOT_MODELLED`]); anything else they refuse is an error naming it.
fn parse_model_description(xml: &str) -> Result<Fmi2ModelDescription, String> {
    fmi_schema::deserialize(&without_not_modelled(xml))
        .map_err(|e| format!("modelDescription.xml is not a valid FMI 2.0 model description: {e}"))
}

impl Fmu {
    /// Unpacks and checks an FMU (no code of it runs).
    pub fn open(path: &Path) -> Result<Arc<Fmu>, FmuError> {
        let err = |m: String| FmuError { path: path.to_path_buf(), message: m };
        if !path.is_file() {
            return Err(err("no such file (missing FMU)".into()));
        }
        let f = std::fs::File::open(path).map_err(|e| err(format!("cannot open: {e}")))?;
        let mut zip = zip::ZipArchive::new(f).map_err(|e| err(format!("not an FMU: not a zip archive ({e})")))?;
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
        let dir = tempfile::Builder::new()
            .prefix(&format!("cosim-{stem}-"))
            .tempdir()
            .map_err(|e| err(format!("cannot make a temporary folder: {e}")))?;
        zip.extract(dir.path()).map_err(|e| err(format!("cannot unpack: {e}")))?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path)
            .map_err(|_| err("not an FMU: no modelDescription.xml at the root of the archive".into()))?;
        let md = parse_model_description(&xml).map_err(err)?;
        if md.fmi_version != "2.0" {
            return Err(err(format!("fmiVersion = {:?}; this master imports FMI 2.0 (\"2.0\")", md.fmi_version)));
        }
        let cs = md.co_simulation.as_ref().ok_or_else(|| {
            err("has no CoSimulation interface (Model Exchange only); this master runs co-simulation".into())
        })?;
        let model_identifier = cs.model_identifier.clone();
        if cs.needs_execution_tool == Some(true) {
            return Err(err("needsExecutionTool = true: tool-coupling FMUs are not supported".into()));
        }
        let so = dir.path().join("binaries").join(PLATFORM).join(format!("{model_identifier}.so"));
        if !so.is_file() {
            return Err(err(format!("has no binary for this platform: binaries/{PLATFORM}/{model_identifier}.so")));
        }
        let mut variables = Vec::new();
        let mut by_name = HashMap::new();
        for sv in &md.model_variables.variables {
            let v = variable_of(sv);
            if by_name.insert(v.name.clone(), variables.len()).is_some() {
                return Err(err(format!("the model description declares variable `{}` twice", v.name)));
            }
            variables.push(v);
        }
        Ok(Arc::new(Fmu {
            path: path.to_path_buf(),
            dir,
            model_description: md,
            model_identifier,
            variables,
            by_name,
            library: OnceLock::new(),
        }))
    }

    /// The variable of that name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&k| &self.variables[k])
    }

    /// The folder the FMU was unpacked into.
    pub fn unpacked_dir(&self) -> &Path {
        self.dir.path()
    }

    /// `file:` URI of the unpacked `resources/` folder (with a trailing slash).
    pub fn resource_uri(&self) -> String {
        url::Url::from_directory_path(self.dir.path().join("resources"))
            .map(|u| u.to_string())
            .unwrap_or_else(|_| format!("file://{}/resources/", self.dir.path().display()))
    }

    fn cs(&self) -> &fmi_schema::fmi2::CoSimulation {
        self.model_description.co_simulation.as_ref().expect("checked in open")
    }

    pub fn can_handle_variable_step(&self) -> bool {
        self.cs().can_handle_variable_communication_step_size.unwrap_or(false)
    }

    pub fn can_be_instantiated_only_once_per_process(&self) -> bool {
        self.cs().can_be_instantiated_only_once_per_process.unwrap_or(false)
    }

    /// The default experiment's step size, if any.
    pub fn default_step_s(&self) -> Option<f64> {
        self.model_description.default_experiment.as_ref().and_then(|d| d.step_size)
    }

    /// Declared log categories.
    pub fn log_categories(&self) -> Vec<String> {
        self.model_description
            .log_categories
            .as_ref()
            .map(|c| c.categories.iter().map(|k| k.name.clone()).collect())
            .unwrap_or_default()
    }

    /// Loads the shared library (once) and checks it has every function this master calls.
    pub fn library(&self) -> Result<Arc<sys::Fmi2Binding>, FmuError> {
        let r = self.library.get_or_init(|| {
            let so = self.dir.path().join("binaries").join(PLATFORM).join(format!("{}.so", self.model_identifier));
            // SAFETY: loading a library runs its initialisers; that is what importing an FMU
            // means. The bindings are only used through the checks below.
            let b = unsafe { sys::Fmi2Binding::new(&so) }.map_err(|e| format!("cannot load {}: {e}", so.display()))?;
            let missing: Vec<&str> = REQUIRED
                .iter()
                .copied()
                .filter(|f| match *f {
                    "fmi2Instantiate" => b.fmi2Instantiate.is_err(),
                    "fmi2FreeInstance" => b.fmi2FreeInstance.is_err(),
                    "fmi2SetupExperiment" => b.fmi2SetupExperiment.is_err(),
                    "fmi2EnterInitializationMode" => b.fmi2EnterInitializationMode.is_err(),
                    "fmi2ExitInitializationMode" => b.fmi2ExitInitializationMode.is_err(),
                    "fmi2Terminate" => b.fmi2Terminate.is_err(),
                    "fmi2DoStep" => b.fmi2DoStep.is_err(),
                    "fmi2GetReal" => b.fmi2GetReal.is_err(),
                    "fmi2GetInteger" => b.fmi2GetInteger.is_err(),
                    "fmi2GetBoolean" => b.fmi2GetBoolean.is_err(),
                    "fmi2SetReal" => b.fmi2SetReal.is_err(),
                    "fmi2SetInteger" => b.fmi2SetInteger.is_err(),
                    "fmi2SetBoolean" => b.fmi2SetBoolean.is_err(),
                    "fmi2SetDebugLogging" => b.fmi2SetDebugLogging.is_err(),
                    _ => false,
                })
                .collect();
            if !missing.is_empty() {
                return Err(format!(
                    "binaries/{PLATFORM}/{}.so does not export {}",
                    self.model_identifier,
                    missing.join(", ")
                ));
            }
            Ok(Arc::new(b))
        });
        r.clone().map_err(|m| FmuError { path: self.path.clone(), message: m })
    }
}

unsafe extern "C" {
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(ptr: *mut c_void);
}

/// Where an instance is in the FMI 2.0 state machine, as far as freeing it is concerned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Health {
    Ok,
    /// After fmi2Error: only freeing is left (and it is done).
    Error,
    /// After fmi2Fatal: no function may be called any more, not even fmi2FreeInstance.
    Fatal,
}

/// One instance of an FMU (`fmi2Component`), freed on drop.
pub struct Instance {
    name: String,
    fmu: Arc<Fmu>,
    lib: Arc<sys::Fmi2Binding>,
    component: sys::fmi2Component,
    /// Must outlive the component: the FMU may keep the pointer.
    _callbacks: Box<sys::fmi2CallbackFunctions>,
    _c_strings: [CString; 3],
    bool_buf: Vec<sys::fmi2Boolean>,
    health: Health,
}

// SAFETY: an fmi2Component belongs to no thread; FMI 2.0 only forbids concurrent calls on the
// same instance, which `&mut self` rules out. The FMUs this master is for declare
// canBeInstantiatedOnlyOncePerProcess="false" and keep no state outside their instances.
unsafe impl Send for Instance {}

fn status_of(s: sys::fmi2Status) -> Result<bool, Status> {
    #[allow(non_upper_case_globals)]
    match s {
        sys::fmi2Status_fmi2OK => Ok(false),
        sys::fmi2Status_fmi2Warning => Ok(true),
        sys::fmi2Status_fmi2Discard => Err(Status::Discard),
        sys::fmi2Status_fmi2Error => Err(Status::Error),
        sys::fmi2Status_fmi2Pending => Err(Status::Pending),
        _ => Err(Status::Fatal),
    }
}

impl Instance {
    /// `fmi2Instantiate` (Co-Simulation, not visible) with `name` as the instance name.
    pub fn new(fmu: &Arc<Fmu>, name: &str, logging_on: bool) -> Result<Instance, FmuError> {
        crate::fmu_log::install();
        let lib = fmu.library()?;
        let err = |m: String| FmuError { path: fmu.path.clone(), message: m };
        let c_name = CString::new(name).map_err(|_| err(format!("instance name {name:?} contains NUL")))?;
        let c_guid = CString::new(fmu.model_description.guid.clone()).map_err(|_| err("guid contains NUL".into()))?;
        let c_res = CString::new(fmu.resource_uri()).map_err(|_| err("resource location contains NUL".into()))?;
        let callbacks = Box::new(sys::fmi2CallbackFunctions {
            logger: Some(sys::logger::callback_logger_handler),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        // SAFETY: every pointer is valid for the call; the callbacks and strings are kept in
        // the instance for as long as the component lives.
        let component = unsafe {
            lib.fmi2Instantiate(
                c_name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                c_guid.as_ptr(),
                c_res.as_ptr(),
                &*callbacks as *const sys::fmi2CallbackFunctions,
                0,
                logging_on as sys::fmi2Boolean,
            )
        };
        if component.is_null() {
            return Err(err(format!("fmi2Instantiate of `{name}` failed (returned NULL); see the unit's log")));
        }
        Ok(Instance {
            name: name.to_string(),
            fmu: fmu.clone(),
            lib,
            component,
            _callbacks: callbacks,
            _c_strings: [c_name, c_guid, c_res],
            bool_buf: Vec::new(),
            health: Health::Ok,
        })
    }

    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    fn check(&mut self, call: &'static str, s: sys::fmi2Status) -> Result<(), UnitError> {
        match status_of(s) {
            Ok(_) => Ok(()),
            Err(status) => {
                self.health = if status == Status::Fatal { Health::Fatal } else { Health::Error.max_with(self.health) };
                Err(UnitError { call, status, detail: String::new() })
            }
        }
    }

    fn usable(&self, call: &'static str) -> Result<(), UnitError> {
        match self.health {
            Health::Ok => Ok(()),
            Health::Error => {
                Err(UnitError { call, status: Status::Error, detail: "the instance is in the error state".into() })
            }
            Health::Fatal => {
                Err(UnitError { call, status: Status::Fatal, detail: "the instance is in the fatal state".into() })
            }
        }
    }

    /// `fmi2SetDebugLogging(on, categories)`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), UnitError> {
        self.usable("fmi2SetDebugLogging")?;
        let cs: Vec<CString> = categories.iter().filter_map(|c| CString::new(c.as_str()).ok()).collect();
        let ptrs: Vec<sys::fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: valid component; `ptrs` points into `cs`, alive for the call.
        let s =
            unsafe { self.lib.fmi2SetDebugLogging(self.component, on as sys::fmi2Boolean, ptrs.len(), ptrs.as_ptr()) };
        self.check("fmi2SetDebugLogging", s)
    }

    /// Sets a parameter (or start value) before initialisation.
    pub fn set_value(&mut self, v: &Variable, value: &ParamValue) -> Result<(), UnitError> {
        match (v.ty, value) {
            (ScalarType::Real, ParamValue::Real(x)) => self.set_real(&[v.vr], &[*x]),
            (ScalarType::Real, ParamValue::Integer(x)) => self.set_real(&[v.vr], &[*x as f64]),
            (ScalarType::Integer | ScalarType::Enumeration, ParamValue::Integer(x)) => {
                let x = i32::try_from(*x).map_err(|_| UnitError {
                    call: "fmi2SetInteger",
                    status: Status::Error,
                    detail: format!("{x} does not fit a 32-bit Integer"),
                })?;
                self.set_integer(&[v.vr], &[x])
            }
            (ScalarType::Boolean, ParamValue::Boolean(x)) => self.set_boolean(&[v.vr], &[*x]),
            (ScalarType::String, ParamValue::String(s)) => {
                self.usable("fmi2SetString")?;
                let c = CString::new(s.as_str()).map_err(|_| UnitError {
                    call: "fmi2SetString",
                    status: Status::Error,
                    detail: "string contains NUL".into(),
                })?;
                let p = [c.as_ptr()];
                // SAFETY: valid component; one valid string for one value reference.
                let st = unsafe { self.lib.fmi2SetString(self.component, &v.vr, 1, p.as_ptr()) };
                self.check("fmi2SetString", st)
            }
            (ty, val) => Err(UnitError {
                call: "set",
                status: Status::Error,
                detail: format!("value {val} does not fit variable `{}` of type {ty}", v.name),
            }),
        }
    }

    /// `fmi2GetReal` of one variable.
    pub fn get_real_one(&mut self, vr: u32) -> Result<f64, UnitError> {
        let mut x = [0.0];
        self.get_real(&[vr], &mut x)?;
        Ok(x[0])
    }
}

impl Health {
    fn max_with(self, other: Health) -> Health {
        if self == Health::Fatal || other == Health::Fatal {
            Health::Fatal
        } else {
            Health::Error
        }
    }
}

impl Unit for Instance {
    fn name(&self) -> &str {
        &self.name
    }

    fn enter_initialization(&mut self, start_s: f64, stop_s: f64) -> Result<(), UnitError> {
        self.usable("fmi2SetupExperiment")?;
        // SAFETY (every call below): the component is valid until drop, and the slices passed
        // have the lengths given.
        let s = unsafe { self.lib.fmi2SetupExperiment(self.component, 0, 0.0, start_s, 1, stop_s) };
        self.check("fmi2SetupExperiment", s)?;
        let s = unsafe { self.lib.fmi2EnterInitializationMode(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.usable("fmi2ExitInitializationMode")?;
        let s = unsafe { self.lib.fmi2ExitInitializationMode(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    fn do_step(&mut self, t_s: f64, h_s: f64) -> Result<(), UnitError> {
        self.usable("fmi2DoStep")?;
        let s = unsafe { self.lib.fmi2DoStep(self.component, t_s, h_s, 1) };
        self.check("fmi2DoStep", s)
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), UnitError> {
        debug_assert_eq!(vrs.len(), out.len());
        let s = unsafe { self.lib.fmi2GetReal(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s)
    }

    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), UnitError> {
        debug_assert_eq!(vrs.len(), values.len());
        let s = unsafe { self.lib.fmi2SetReal(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s)
    }

    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), UnitError> {
        debug_assert_eq!(vrs.len(), out.len());
        let s = unsafe { self.lib.fmi2GetInteger(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        self.check("fmi2GetInteger", s)
    }

    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), UnitError> {
        debug_assert_eq!(vrs.len(), values.len());
        let s = unsafe { self.lib.fmi2SetInteger(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetInteger", s)
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), UnitError> {
        debug_assert_eq!(vrs.len(), out.len());
        self.bool_buf.resize(vrs.len(), 0);
        let s = unsafe { self.lib.fmi2GetBoolean(self.component, vrs.as_ptr(), vrs.len(), self.bool_buf.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s)?;
        for (o, b) in out.iter_mut().zip(&self.bool_buf) {
            *o = *b != 0;
        }
        Ok(())
    }

    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), UnitError> {
        debug_assert_eq!(vrs.len(), values.len());
        self.bool_buf.clear();
        self.bool_buf.extend(values.iter().map(|&b| b as sys::fmi2Boolean));
        let s = unsafe { self.lib.fmi2SetBoolean(self.component, vrs.as_ptr(), vrs.len(), self.bool_buf.as_ptr()) };
        self.check("fmi2SetBoolean", s)
    }

    fn terminate(&mut self) -> Result<(), UnitError> {
        self.usable("fmi2Terminate")?;
        let s = unsafe { self.lib.fmi2Terminate(self.component) };
        self.check("fmi2Terminate", s)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        if self.health != Health::Fatal {
            // SAFETY: the component was returned by fmi2Instantiate and is freed once.
            unsafe { self.lib.fmi2FreeInstance(self.component) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{x}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" ATTR>
      <Real/>
      CHILD
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    fn md(attr: &str, child: &str) -> String {
        MD.replace("ATTR", attr).replace("CHILD", child)
    }

    /// Truth: FMI 2.0 §2.2.7 — ScalarVariable may carry `canHandleMultipleSetPerTimeInstant`
    /// and an `Annotations` child (tool-specific XML). Model descriptions with them (as
    /// Reference-FMUs and other exporters write) are read, with the same variables as without;
    /// fmi-schema alone refuses both (checked here, so that the workaround goes when it does).
    #[test]
    fn standard_content_fmi_schema_does_not_model_is_ignored() {
        let attr = r#"canHandleMultipleSetPerTimeInstant="true""#;
        let child = r#"<Annotations><Tool name="t"><any x="1"><deeper/></any></Tool></Annotations>"#;
        let plain = parse_model_description(&md("", "")).unwrap();
        for xml in [md(attr, ""), md("", child), md(attr, child)] {
            assert!(fmi_schema::deserialize::<Fmi2ModelDescription>(&xml).is_err());
            let got = parse_model_description(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
            let names = |m: &Fmi2ModelDescription| {
                m.model_variables.variables.iter().map(|v| (v.name.clone(), v.value_reference)).collect::<Vec<_>>()
            };
            assert_eq!(names(&got), names(&plain));
        }
    }

    /// Truth: anything else fmi-schema refuses still fails, and the message names it.
    #[test]
    fn unknown_content_is_still_refused_by_name() {
        let e = parse_model_description(&md(r#"notAnFmiAttribute="1""#, "")).unwrap_err();
        assert!(e.contains("notAnFmiAttribute"), "{e}");
        let e = parse_model_description("<fmiModelDescription").unwrap_err();
        assert!(e.contains("not a valid FMI 2.0 model description"), "{e}");
    }
}
