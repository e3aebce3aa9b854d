//! The C side of every FMI 2.0 function, generic over the model. `export_fmi2!` wraps these in
//! `#[no_mangle] extern "C"` symbols. Every entry checks its pointers, runs the state-machine
//! check, and catches panics: a panic becomes `fmi2Fatal` and a log line, never an abort.
//!
//! # Safety (every `pub unsafe fn` here)
//!
//! The caller is the importer, through the symbols of `export_fmi2!`, and must keep the FMI 2.0
//! contract of the function of the same name: a component is one this library returned from
//! `fmi2Instantiate` and has not freed (a null one is refused, and a foreign one is detected by
//! its magic number where that is possible); the arrays are valid for the `nvr` elements given;
//! strings are NUL-terminated. What can be checked (null pointers, the call sequence, value
//! references, values, whether an `fmi2FMUstate` is one of the instance's live states) is checked
//! and refused with `fmi2Error` and a log message.
#![allow(clippy::missing_safety_doc)] // the contract above holds for every function of the module

use crate::instance::{log_raw, Instance, Snapshot, Status};
use crate::model::{InstantiateContext, Model};
use crate::model_description;
use crate::resources::resource_dir_from_uri;
use crate::state_machine::{Call, State};
use crate::table::VarTable;
use crate::vars::{num, shown_text, Declarations};
use fmi_sys::fmi2 as sys;
use std::ffi::{c_char, c_int, CStr, CString};
use std::fmt::Display;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `vr = [..]` of the `n` value references at `vr` for the `logCalls` line, `(null)` for a null array.
unsafe fn vr_list(vr: *const u32, n: usize) -> String {
    if vr.is_null() || n == 0 {
        return format!("nvr = {n}, vr = {}", if vr.is_null() { "(null)" } else { "[]" });
    }
    format!("nvr = {n}, vr = {}", list(std::slice::from_raw_parts(vr, n), |x| x.to_string()))
}

/// `[a, b, ...]` of the values, each as `f` writes it.
fn list<T>(xs: &[T], f: impl Fn(&T) -> String) -> String {
    let items: Vec<String> = xs.iter().map(f).collect();
    format!("[{}]", items.join(", "))
}

/// The `n` values at `v` for the `logCalls` line (`(null)` for a null array).
unsafe fn values<T: Copy>(v: *const T, n: usize, f: impl Fn(&T) -> String) -> String {
    if v.is_null() {
        return "(null)".to_string();
    }
    list(std::slice::from_raw_parts(v, n), f)
}

fn real(x: &f64) -> String {
    num(*x).to_string()
}

fn display<T: Display>(x: &T) -> String {
    x.to_string()
}

/// A C string of a String getter or setter for the `logCalls` line: quoted and cut short when
/// long ([`shown_text`]), `(null)` for a null pointer.
unsafe fn c_text(p: &sys::fmi2String) -> String {
    if p.is_null() {
        "(null)".to_string()
    } else {
        shown_text(CStr::from_ptr(*p).to_bytes())
    }
}

fn panic_text(p: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

unsafe fn cstr(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        Some(CStr::from_ptr(p).to_string_lossy().into_owned())
    }
}

/// Runs `f` on a checked instance. A null or foreign pointer has no logger to report to, so
/// it is refused with `fmi2Error` and a line on standard error.
pub unsafe fn with_instance<M: Model>(
    c: sys::fmi2Component,
    call: Call,
    fn_name: &str,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> sys::fmi2Status {
    with_instance_args(c, call, fn_name, String::new, f)
}

/// [`with_instance`] for a call with arguments: `args` writes them for the `logCalls` line
/// (called only when that category is on, after the instance pointer was checked).
pub unsafe fn with_instance_args<M: Model>(
    c: sys::fmi2Component,
    call: Call,
    fn_name: &str,
    args: impl FnOnce() -> String,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> sys::fmi2Status {
    if c.is_null() {
        eprintln!("{}: {fn_name} called with a null fmi2Component", M::info().model_identifier);
        return Status::Error.raw();
    }
    let inst = &mut *(c as *mut Instance<M>);
    if !inst.is_of_this_unit() {
        eprintln!(
            "{}: {fn_name} called with a pointer that is not a live instance of this FMU (freed, another unit's or foreign)",
            M::info().model_identifier
        );
        return Status::Error.raw();
    }
    let r = catch_unwind(AssertUnwindSafe(|| match inst.check_call(call, fn_name, args) {
        Ok(()) => f(inst),
        Err(s) => s,
    }));
    match r {
        Ok(s) => s.raw(),
        Err(p) => {
            let msg = format!("{fn_name}: internal error (panic: {}); the instance is unusable", panic_text(&p));
            let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(&msg)));
            Status::Fatal.raw()
        }
    }
}

/// Refuses a null array when `n > 0`.
fn arrays_ok<M: Model>(inst: &mut Instance<M>, fn_name: &str, n: usize, ptrs: &[bool]) -> Result<(), Status> {
    if n > 0 && ptrs.iter().any(|null| *null) {
        return Err(inst.fail(&format!("{fn_name}: null array pointer with nvr = {n}")));
    }
    Ok(())
}

pub fn declarations<M: Model>() -> Declarations {
    let mut d = Declarations::default();
    let _ = M::Vars::declare(&mut d);
    d
}

/// The model description of `M`, into a caller's buffer; returns the length it needs
/// (without the terminating NUL). Used by the packager.
pub unsafe fn model_description<M: Model>(buf: *mut c_char, len: usize) -> usize {
    catch_unwind(|| {
        let xml = model_description::generate(&M::info(), &declarations::<M>());
        let bytes = xml.as_bytes();
        if !buf.is_null() && len > bytes.len() {
            std::ptr::copy_nonoverlapping(bytes.as_ptr() as *const c_char, buf, bytes.len());
            *buf.add(bytes.len()) = 0;
        }
        bytes.len()
    })
    .unwrap_or(0)
}

#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    instance_name: sys::fmi2String,
    fmu_type: sys::fmi2Type,
    guid: sys::fmi2String,
    resource_location: sys::fmi2String,
    functions: *const sys::fmi2CallbackFunctions,
    _visible: sys::fmi2Boolean,
    logging_on: sys::fmi2Boolean,
) -> sys::fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            eprintln!("{}: fmi2Instantiate called with null callback functions", M::info().model_identifier);
            return std::ptr::null_mut();
        }
        let cb = *functions;
        let name = cstr(instance_name).unwrap_or_default();
        let c_name = CString::new(name.clone()).unwrap_or_default();
        let refuse = |msg: String| {
            log_raw(cb.logger, cb.componentEnvironment, &c_name, Status::Error, "logStatusError", &msg);
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("fmi2Instantiate: instanceName is null or empty; a non-empty name is required".into());
        }
        if fmu_type != sys::fmi2Type_fmi2CoSimulation {
            return refuse(format!(
                "fmi2Instantiate: fmuType = {fmu_type} refused: {} is a Co-Simulation FMU only (fmi2CoSimulation = 1)",
                M::info().model_identifier
            ));
        }
        let expected = model_description::guid(&M::info(), &declarations::<M>());
        let given = cstr(guid).unwrap_or_default();
        if given != expected {
            return refuse(format!(
                "fmi2Instantiate: GUID \"{given}\" refused: this binary is {} with GUID \"{expected}\"; \
                 the modelDescription.xml does not belong to this binary",
                M::info().model_identifier
            ));
        }
        let location = cstr(resource_location).unwrap_or_default();
        let resource_dir = if location.is_empty() { None } else { resource_dir_from_uri(&location) };
        let ctx = InstantiateContext { instance_name: name.clone(), resource_dir, resource_location: location };
        match M::instantiate(&ctx) {
            Ok(model) => {
                let inst = Instance::new(ctx, cb.logger, cb.componentEnvironment, logging_on != 0, model);
                inst.log_at(
                    Status::Ok,
                    model_description::LOG_EVENTS,
                    &format!("instantiated {} (GUID {})", M::info().model_identifier, inst.guid),
                );
                Box::into_raw(Box::new(inst)) as sys::fmi2Component
            }
            Err(e) => refuse(format!("fmi2Instantiate: {e}")),
        }
    }));
    r.unwrap_or_else(|p| {
        eprintln!("{}: fmi2Instantiate: internal error (panic: {})", M::info().model_identifier, panic_text(&p));
        std::ptr::null_mut()
    })
}

pub unsafe fn free_instance<M: Model>(c: sys::fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let inst = c as *mut Instance<M>;
        if !(*inst).is_of_this_unit() {
            eprintln!("{}: fmi2FreeInstance: not a live instance (already freed?)", M::info().model_identifier);
            return;
        }
        let n = (*inst).state_count();
        let line = if n == 0 {
            "fmi2FreeInstance".to_string()
        } else {
            format!("fmi2FreeInstance (frees the {n} FMU state(s) of the instance not freed by fmi2FreeFMUstate)")
        };
        (*inst).log_at(Status::Ok, model_description::LOG_CALLS, &line);
        (*inst).mark_freed();
        // Dropping the instance frees everything it owns, its FMU states included.
        drop(Box::from_raw(inst));
    }));
}

pub unsafe fn set_debug_logging<M: Model>(
    c: sys::fmi2Component,
    logging_on: sys::fmi2Boolean,
    n: usize,
    categories: *const sys::fmi2String,
) -> sys::fmi2Status {
    let args = || {
        let names = if categories.is_null() {
            "(null)".to_string()
        } else {
            values(categories, n, |p| cstr(*p).map_or("(null)".to_string(), |s| format!("{s:?}")))
        };
        format!("loggingOn = {logging_on}, nCategories = {n}, categories = {names}")
    };
    with_instance_args::<M>(c, Call::SetDebugLogging, "fmi2SetDebugLogging", args, |inst| {
        if n > 0 && categories.is_null() {
            return inst.fail(&format!("fmi2SetDebugLogging: null categories with nCategories = {n}"));
        }
        let mut names = Vec::with_capacity(n);
        for k in 0..n {
            match cstr(*categories.add(k)) {
                Some(s) => names.push(s),
                None => return inst.fail(&format!("fmi2SetDebugLogging: category {k} is a null string")),
            }
        }
        inst.set_debug_logging(logging_on != 0, &names)
    })
}

pub unsafe fn setup_experiment<M: Model>(
    c: sys::fmi2Component,
    tolerance_defined: sys::fmi2Boolean,
    tolerance: f64,
    start: f64,
    stop_defined: sys::fmi2Boolean,
    stop: f64,
) -> sys::fmi2Status {
    let args = || {
        format!(
            "toleranceDefined = {tolerance_defined}, tolerance = {}, startTime = {}, stopTimeDefined = {stop_defined}, \
             stopTime = {}",
            num(tolerance),
            num(start),
            num(stop)
        )
    };
    with_instance_args::<M>(c, Call::SetupExperiment, "fmi2SetupExperiment", args, |inst| {
        inst.setup_experiment((tolerance_defined != 0).then_some(tolerance), start, (stop_defined != 0).then_some(stop))
    })
}

pub unsafe fn enter_initialization_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    with_instance::<M>(c, Call::EnterInitializationMode, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    })
}

pub unsafe fn exit_initialization_mode<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    with_instance::<M>(c, Call::ExitInitializationMode, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())
}

pub unsafe fn terminate<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    with_instance::<M>(c, Call::Terminate, "fmi2Terminate", |i| i.terminate())
}

pub unsafe fn reset<M: Model>(c: sys::fmi2Component) -> sys::fmi2Status {
    with_instance::<M>(c, Call::Reset, "fmi2Reset", |i| i.reset())
}

/// A getter: the arrays checked, the values read, and with `logCalls` on the values logged.
unsafe fn get_values<M: Model, T: Copy>(
    c: sys::fmi2Component,
    fn_name: &str,
    (vr, n, v): (*const u32, usize, *mut T),
    get: fn(&mut Instance<M>, &[u32], &mut [T]) -> Status,
    show: fn(&T) -> String,
) -> sys::fmi2Status {
    with_instance_args::<M>(
        c,
        Call::GetValues,
        fn_name,
        || vr_list(vr, n),
        |inst| {
            if let Err(s) = arrays_ok(inst, fn_name, n, &[vr.is_null(), v.is_null()]) {
                return s;
            }
            if n == 0 {
                return Status::Ok;
            }
            let st = get(inst, std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, n));
            if st < Status::Error && inst.log_enabled[model_description::LOG_CALLS] {
                let line = format!("{fn_name}: value = {}", values(v, n, show));
                inst.log_at(Status::Ok, model_description::LOG_CALLS, &line);
            }
            st
        },
    )
}

pub unsafe fn get_real<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> sys::fmi2Status {
    get_values::<M, f64>(c, "fmi2GetReal", (vr, n, v), Instance::get_real, real)
}

pub unsafe fn get_integer<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *mut c_int) -> sys::fmi2Status {
    get_values::<M, c_int>(c, "fmi2GetInteger", (vr, n, v), Instance::get_integer, display)
}

pub unsafe fn get_boolean<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *mut c_int) -> sys::fmi2Status {
    get_values::<M, c_int>(c, "fmi2GetBoolean", (vr, n, v), Instance::get_boolean, display)
}

/// `fmi2GetString`: a pointer to each value's text in `value`, valid until the next
/// `fmi2GetString` on this instance or `fmi2FreeInstance` (copy what is kept).
pub unsafe fn get_string<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *mut sys::fmi2String,
) -> sys::fmi2Status {
    const FN: &str = "fmi2GetString";
    with_instance_args::<M>(
        c,
        Call::GetValues,
        FN,
        || vr_list(vr, n),
        |inst| {
            if let Err(s) = arrays_ok(inst, FN, n, &[vr.is_null(), value.is_null()]) {
                return s;
            }
            if n == 0 {
                return Status::Ok;
            }
            let st = inst.get_string(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(value, n));
            if st < Status::Error && inst.log_enabled[model_description::LOG_CALLS] {
                let line = format!("{FN}: value = {}", values(value, n, |p| c_text(p)));
                inst.log_at(Status::Ok, model_description::LOG_CALLS, &line);
            }
            st
        },
    )
}

/// `fmi2SetString`: each value a NUL-terminated C string, copied; checked as
/// [`Instance::set_string`] says (a null pointer among them is refused).
pub unsafe fn set_string<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    value: *const sys::fmi2String,
) -> sys::fmi2Status {
    const FN: &str = "fmi2SetString";
    let args = || format!("{}, value = {}", vr_list(vr, n), values(value, n, |p| c_text(p)));
    with_instance_args::<M>(c, Call::SetValues, FN, args, |inst| {
        if let Err(s) = arrays_ok(inst, FN, n, &[vr.is_null(), value.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        let texts: Vec<Option<&[u8]>> = std::slice::from_raw_parts(value, n)
            .iter()
            .map(|&p| (!p.is_null()).then(|| CStr::from_ptr(p).to_bytes()))
            .collect();
        inst.set_string(std::slice::from_raw_parts(vr, n), &texts)
    })
}

/// A setter: the arrays checked, the values set; with `logCalls` on the call is logged with them.
unsafe fn set_values<M: Model, T: Copy>(
    c: sys::fmi2Component,
    fn_name: &str,
    (vr, n, v): (*const u32, usize, *const T),
    set: fn(&mut Instance<M>, &[u32], &[T]) -> Status,
    show: fn(&T) -> String,
) -> sys::fmi2Status {
    let args = || format!("{}, value = {}", vr_list(vr, n), values(v, n, show));
    with_instance_args::<M>(c, Call::SetValues, fn_name, args, |inst| {
        if let Err(s) = arrays_ok(inst, fn_name, n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        set(inst, std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, n))
    })
}

pub unsafe fn set_real<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *const f64) -> sys::fmi2Status {
    set_values::<M, f64>(c, "fmi2SetReal", (vr, n, v), Instance::set_real, real)
}

pub unsafe fn set_integer<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const c_int,
) -> sys::fmi2Status {
    set_values::<M, c_int>(c, "fmi2SetInteger", (vr, n, v), Instance::set_integer, display)
}

pub unsafe fn set_boolean<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const c_int,
) -> sys::fmi2Status {
    set_values::<M, c_int>(c, "fmi2SetBoolean", (vr, n, v), Instance::set_boolean, display)
}

/// Why a state pointer is refused: it is none of the instance's live states.
const NOT_OURS: &str = "the FMUstate is null or not a live state of this instance (freed, made by another instance, \
                        or foreign)";

/// The `*state` of a get or deserialise: a live state of this instance is overwritten; anything
/// else (null, foreign, freed, another instance's) is left alone and a new state is handed out.
unsafe fn store_state<M: Model>(inst: &mut Instance<M>, state: *mut sys::fmi2FMUstate, snap: Snapshot) {
    match inst.state_of(*state) {
        Some(existing) => *existing = snap,
        None => *state = inst.add_state(snap),
    }
}

unsafe fn state_arg(state: *const sys::fmi2FMUstate) -> String {
    if state.is_null() {
        "FMUstate = (null pointer)".to_string()
    } else {
        format!("*FMUstate = {:?}", *state)
    }
}

pub unsafe fn get_fmu_state<M: Model>(c: sys::fmi2Component, state: *mut sys::fmi2FMUstate) -> sys::fmi2Status {
    with_instance_args::<M>(
        c,
        Call::FmuState,
        "fmi2GetFMUstate",
        || state_arg(state),
        |inst| {
            if state.is_null() {
                return inst.fail("fmi2GetFMUstate: null FMUstate pointer");
            }
            let snap = match inst.snapshot() {
                Ok(s) => s,
                Err(e) => return inst.fail(&format!("fmi2GetFMUstate: {e}")),
            };
            store_state(inst, state, snap);
            Status::Ok
        },
    )
}

pub unsafe fn set_fmu_state<M: Model>(c: sys::fmi2Component, state: sys::fmi2FMUstate) -> sys::fmi2Status {
    let args = || format!("FMUstate = {state:?}");
    with_instance_args::<M>(c, Call::FmuState, "fmi2SetFMUstate", args, |inst| match inst.state_of(state) {
        Some(b) => {
            let snap = b.clone();
            inst.restore(&snap)
        }
        None => inst.fail(&format!("fmi2SetFMUstate: {NOT_OURS}")),
    })
}

pub unsafe fn free_fmu_state<M: Model>(c: sys::fmi2Component, state: *mut sys::fmi2FMUstate) -> sys::fmi2Status {
    with_instance_args::<M>(
        c,
        Call::FmuState,
        "fmi2FreeFMUstate",
        || state_arg(state),
        |inst| {
            if state.is_null() || (*state).is_null() {
                return Status::Ok;
            }
            if inst.free_state(*state) {
                *state = std::ptr::null_mut();
                Status::Ok
            } else {
                inst.fail(&format!("fmi2FreeFMUstate: {NOT_OURS}"))
            }
        },
    )
}

pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    size: *mut usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::FmuState, "fmi2SerializedFMUstateSize", |inst| {
        if size.is_null() {
            return inst.fail("fmi2SerializedFMUstateSize: null size pointer");
        }
        match inst.state_of(state).map(|b| b.to_bytes()) {
            Some(Ok(bytes)) => {
                *size = bytes.len();
                Status::Ok
            }
            Some(Err(e)) => inst.fail(&format!("fmi2SerializedFMUstateSize: {e}")),
            None => inst.fail(&format!("fmi2SerializedFMUstateSize: {NOT_OURS}")),
        }
    })
}

pub unsafe fn serialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    state: sys::fmi2FMUstate,
    bytes: *mut sys::fmi2Byte,
    size: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::FmuState, "fmi2SerializeFMUstate", |inst| {
        if bytes.is_null() {
            return inst.fail("fmi2SerializeFMUstate: null byte buffer");
        }
        match inst.state_of(state).map(|b| b.to_bytes()) {
            Some(Ok(data)) if data.len() <= size => {
                std::ptr::copy_nonoverlapping(data.as_ptr() as *const sys::fmi2Byte, bytes, data.len());
                Status::Ok
            }
            Some(Ok(data)) => inst.fail(&format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes is too small, the state needs {} (fmi2SerializedFMUstateSize)",
                data.len()
            )),
            Some(Err(e)) => inst.fail(&format!("fmi2SerializeFMUstate: {e}")),
            None => inst.fail(&format!("fmi2SerializeFMUstate: {NOT_OURS}")),
        }
    })
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    bytes: *const sys::fmi2Byte,
    size: usize,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    let args = || format!("size = {size}, {}", state_arg(state));
    with_instance_args::<M>(c, Call::FmuState, "fmi2DeSerializeFMUstate", args, |inst| {
        if bytes.is_null() || state.is_null() {
            return inst.fail("fmi2DeSerializeFMUstate: null byte buffer or null FMUstate pointer");
        }
        let data = std::slice::from_raw_parts(bytes as *const u8, size);
        let snap = match Snapshot::from_bytes(data) {
            Ok(s) => s,
            Err(e) => return inst.fail(&format!("fmi2DeSerializeFMUstate: {e}")),
        };
        if snap.guid != inst.guid {
            return inst.fail(&format!(
                "fmi2DeSerializeFMUstate: the state belongs to GUID {}, this FMU is {}",
                snap.guid, inst.guid
            ));
        }
        if let Err(e) = inst.check_restorable(&snap) {
            return inst.fail(&format!("fmi2DeSerializeFMUstate: state refused: {e}"));
        }
        store_state(inst, state, snap);
        Status::Ok
    })
}

/// A capability this FMU does not offer: `fmi2Error` with a line that says so.
pub unsafe fn unsupported<M: Model>(c: sys::fmi2Component, call: Call, fn_name: &str, why: &str) -> sys::fmi2Status {
    with_instance::<M>(c, call, fn_name, |inst| inst.fail(&format!("{fn_name}: not supported: {why}")))
}

/// A Model Exchange function, exported so that importers that resolve every symbol load us.
pub unsafe fn model_exchange<M: Model>(c: sys::fmi2Component, fn_name: &str) -> sys::fmi2Status {
    with_instance::<M>(c, Call::ModelExchange, fn_name, |_| Status::Error)
}

pub unsafe fn do_step<M: Model>(c: sys::fmi2Component, t: f64, h: f64, no_prior: sys::fmi2Boolean) -> sys::fmi2Status {
    let args = || {
        format!(
            "currentCommunicationPoint = {}, communicationStepSize = {}, noSetFMUStatePriorToCurrentPoint = {no_prior}",
            num(t),
            num(h)
        )
    };
    with_instance_args::<M>(c, Call::DoStep, "fmi2DoStep", args, |inst| inst.do_step(t, h, no_prior))
}

/// The status functions in the error state: `fmi2Error` with a message (a status query does not
/// make an instance that failed usable again).
fn status_in_error<M: Model>(inst: &mut Instance<M>, fn_name: &str) -> Option<Status> {
    (inst.state == State::Error).then(|| {
        inst.fail(&format!(
            "{fn_name}: the instance is in the error state (a call failed, see the log); only fmi2Reset, \
             fmi2SetFMUstate, the getters and fmi2FreeInstance are meaningful"
        ))
    })
}

/// A status kind this FMU cannot answer: `fmi2Discard` with a message; `fmi2DoStep` is
/// synchronous here (it never answers fmi2Pending), so there is no asynchronous step to ask about.
fn status_discard<M: Model>(inst: &mut Instance<M>, fn_name: &str, kind: sys::fmi2StatusKind) -> Status {
    inst.log_at(
        Status::Discard,
        model_description::LOG_STATUS_WARNING,
        &format!("{fn_name}: status kind {kind} is not available: fmi2DoStep is synchronous here"),
    );
    Status::Discard
}

pub unsafe fn get_status<M: Model>(c: sys::fmi2Component, kind: sys::fmi2StatusKind, fn_name: &str) -> sys::fmi2Status {
    with_instance_args::<M>(
        c,
        Call::GetStatus,
        fn_name,
        || format!("statusKind = {kind}"),
        |inst| {
            if let Some(s) = status_in_error(inst, fn_name) {
                return s;
            }
            status_discard(inst, fn_name, kind)
        },
    )
}

/// A status function that can answer one status kind (`known`, with the value `answer()`): that
/// one `fmi2OK`, any other `fmi2Discard` with a message, `fmi2Error` in the error state.
unsafe fn kind_status<M: Model, T>(
    c: sys::fmi2Component,
    fn_name: &str,
    (kind, value): (sys::fmi2StatusKind, *mut T),
    known: sys::fmi2StatusKind,
    answer: impl FnOnce(&Instance<M>) -> T,
) -> sys::fmi2Status {
    with_instance_args::<M>(
        c,
        Call::GetStatus,
        fn_name,
        || format!("statusKind = {kind}"),
        |inst| {
            if value.is_null() {
                return inst.fail(&format!("{fn_name}: null value pointer"));
            }
            if let Some(s) = status_in_error(inst, fn_name) {
                return s;
            }
            if kind == known {
                *value = answer(inst);
                Status::Ok
            } else {
                status_discard(inst, fn_name, kind)
            }
        },
    )
}

pub unsafe fn get_real_status<M: Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut f64,
) -> sys::fmi2Status {
    kind_status::<M, f64>(c, "fmi2GetRealStatus", (kind, value), sys::fmi2StatusKind_fmi2LastSuccessfulTime, |i| i.time)
}

/// `fmi2Terminated`: false, the FMU never asks to end the simulation.
pub unsafe fn get_boolean_status<M: Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut c_int,
) -> sys::fmi2Status {
    kind_status::<M, c_int>(c, "fmi2GetBooleanStatus", (kind, value), sys::fmi2StatusKind_fmi2Terminated, |_| 0)
}
