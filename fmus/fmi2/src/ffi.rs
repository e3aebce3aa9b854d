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
//! strings are NUL-terminated; an `fmi2FMUstate` is one this library made and has not freed. What
//! can be checked (null pointers, the call sequence, value references, values) is checked and
//! refused with `fmi2Error` and a log message.
#![allow(clippy::missing_safety_doc)] // the contract above holds for every function of the module

use crate::instance::{log_raw, Instance, Snapshot, Status};
use crate::model::{InstantiateContext, Model};
use crate::model_description;
use crate::resources::resource_dir_from_uri;
use crate::state_machine::Call;
use crate::table::VarTable;
use crate::vars::Declarations;
use fmi_sys::fmi2 as sys;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

const STATE_BOX_MAGIC: u64 = 0x4144_4353_5354_4154; // "ADCSSTAT"

/// What an `fmi2FMUstate` points to.
pub struct StateBox {
    magic: u64,
    snapshot: Snapshot,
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
    let r = catch_unwind(AssertUnwindSafe(|| match inst.check_call(call, fn_name) {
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
        (*inst).log_at(Status::Ok, model_description::LOG_CALLS, "fmi2FreeInstance");
        (*inst).mark_freed();
        drop(Box::from_raw(inst));
    }));
}

pub unsafe fn set_debug_logging<M: Model>(
    c: sys::fmi2Component,
    logging_on: sys::fmi2Boolean,
    n: usize,
    categories: *const sys::fmi2String,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::SetDebugLogging, "fmi2SetDebugLogging", |inst| {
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
    with_instance::<M>(c, Call::SetupExperiment, "fmi2SetupExperiment", |inst| {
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

pub unsafe fn get_real<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> sys::fmi2Status {
    with_instance::<M>(c, Call::GetValues, "fmi2GetReal", |inst| {
        if let Err(s) = arrays_ok(inst, "fmi2GetReal", n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        inst.get_real(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, n))
    })
}

pub unsafe fn get_integer<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *mut c_int) -> sys::fmi2Status {
    with_instance::<M>(c, Call::GetValues, "fmi2GetInteger", |inst| {
        if let Err(s) = arrays_ok(inst, "fmi2GetInteger", n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        inst.get_integer(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, n))
    })
}

pub unsafe fn get_boolean<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *mut c_int) -> sys::fmi2Status {
    with_instance::<M>(c, Call::GetValues, "fmi2GetBoolean", |inst| {
        if let Err(s) = arrays_ok(inst, "fmi2GetBoolean", n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        inst.get_boolean(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts_mut(v, n))
    })
}

/// This FMU has no String variables: any value reference is refused.
pub unsafe fn strings<M: Model>(
    c: sys::fmi2Component,
    call: Call,
    fn_name: &str,
    vr: *const u32,
    n: usize,
) -> sys::fmi2Status {
    with_instance::<M>(c, call, fn_name, |inst| {
        if n == 0 {
            return Status::Ok;
        }
        let first = if vr.is_null() { "(null)".to_string() } else { (*vr).to_string() };
        inst.fail(&format!("{fn_name}: value reference {first} refused: this FMU has no String variables"))
    })
}

pub unsafe fn set_real<M: Model>(c: sys::fmi2Component, vr: *const u32, n: usize, v: *const f64) -> sys::fmi2Status {
    with_instance::<M>(c, Call::SetValues, "fmi2SetReal", |inst| {
        if let Err(s) = arrays_ok(inst, "fmi2SetReal", n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        inst.set_real(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, n))
    })
}

pub unsafe fn set_integer<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const c_int,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::SetValues, "fmi2SetInteger", |inst| {
        if let Err(s) = arrays_ok(inst, "fmi2SetInteger", n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        inst.set_integer(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, n))
    })
}

pub unsafe fn set_boolean<M: Model>(
    c: sys::fmi2Component,
    vr: *const u32,
    n: usize,
    v: *const c_int,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::SetValues, "fmi2SetBoolean", |inst| {
        if let Err(s) = arrays_ok(inst, "fmi2SetBoolean", n, &[vr.is_null(), v.is_null()]) {
            return s;
        }
        if n == 0 {
            return Status::Ok;
        }
        inst.set_boolean(std::slice::from_raw_parts(vr, n), std::slice::from_raw_parts(v, n))
    })
}

unsafe fn state_box<'a>(s: sys::fmi2FMUstate) -> Option<&'a mut StateBox> {
    if s.is_null() {
        return None;
    }
    let b = &mut *(s as *mut StateBox);
    (b.magic == STATE_BOX_MAGIC).then_some(b)
}

pub unsafe fn get_fmu_state<M: Model>(c: sys::fmi2Component, state: *mut sys::fmi2FMUstate) -> sys::fmi2Status {
    with_instance::<M>(c, Call::FmuState, "fmi2GetFMUstate", |inst| {
        if state.is_null() {
            return inst.fail("fmi2GetFMUstate: null FMUstate pointer");
        }
        let snap = match inst.snapshot() {
            Ok(s) => s,
            Err(e) => return inst.fail(&format!("fmi2GetFMUstate: {e}")),
        };
        if let Some(existing) = state_box(*state) {
            existing.snapshot = snap;
        } else {
            *state = Box::into_raw(Box::new(StateBox { magic: STATE_BOX_MAGIC, snapshot: snap })) as sys::fmi2FMUstate;
        }
        Status::Ok
    })
}

pub unsafe fn set_fmu_state<M: Model>(c: sys::fmi2Component, state: sys::fmi2FMUstate) -> sys::fmi2Status {
    with_instance::<M>(c, Call::FmuState, "fmi2SetFMUstate", |inst| match state_box(state) {
        Some(b) => {
            let snap = b.snapshot.clone();
            inst.restore(&snap)
        }
        None => inst.fail("fmi2SetFMUstate: the FMUstate is null or was not made by fmi2GetFMUstate of this FMU"),
    })
}

pub unsafe fn free_fmu_state<M: Model>(c: sys::fmi2Component, state: *mut sys::fmi2FMUstate) -> sys::fmi2Status {
    with_instance::<M>(c, Call::FmuState, "fmi2FreeFMUstate", |inst| {
        if state.is_null() || (*state).is_null() {
            return Status::Ok;
        }
        match state_box(*state) {
            Some(b) => {
                b.magic = 0;
                drop(Box::from_raw(b as *mut StateBox));
                *state = std::ptr::null_mut();
                Status::Ok
            }
            None => inst.fail("fmi2FreeFMUstate: the FMUstate was not made by this FMU or is already freed"),
        }
    })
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
        match state_box(state).map(|b| b.snapshot.to_bytes()) {
            Some(Ok(bytes)) => {
                *size = bytes.len();
                Status::Ok
            }
            Some(Err(e)) => inst.fail(&format!("fmi2SerializedFMUstateSize: {e}")),
            None => inst.fail("fmi2SerializedFMUstateSize: the FMUstate is null or not made by this FMU"),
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
        match state_box(state).map(|b| b.snapshot.to_bytes()) {
            Some(Ok(data)) if data.len() <= size => {
                std::ptr::copy_nonoverlapping(data.as_ptr() as *const sys::fmi2Byte, bytes, data.len());
                Status::Ok
            }
            Some(Ok(data)) => inst.fail(&format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes is too small, the state needs {} (fmi2SerializedFMUstateSize)",
                data.len()
            )),
            Some(Err(e)) => inst.fail(&format!("fmi2SerializeFMUstate: {e}")),
            None => inst.fail("fmi2SerializeFMUstate: the FMUstate is null or not made by this FMU"),
        }
    })
}

pub unsafe fn deserialize_fmu_state<M: Model>(
    c: sys::fmi2Component,
    bytes: *const sys::fmi2Byte,
    size: usize,
    state: *mut sys::fmi2FMUstate,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::FmuState, "fmi2DeSerializeFMUstate", |inst| {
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
        if let Some(existing) = state_box(*state) {
            existing.snapshot = snap;
        } else {
            *state = Box::into_raw(Box::new(StateBox { magic: STATE_BOX_MAGIC, snapshot: snap })) as sys::fmi2FMUstate;
        }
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

pub unsafe fn do_step<M: Model>(c: sys::fmi2Component, t: f64, h: f64, _no_prior: sys::fmi2Boolean) -> sys::fmi2Status {
    with_instance::<M>(c, Call::DoStep, "fmi2DoStep", |inst| inst.do_step(t, h))
}

pub unsafe fn get_status<M: Model>(c: sys::fmi2Component, kind: sys::fmi2StatusKind, fn_name: &str) -> sys::fmi2Status {
    with_instance::<M>(c, Call::GetStatus, fn_name, |inst| {
        inst.log_at(
            Status::Discard,
            model_description::LOG_STATUS_WARNING,
            &format!("{fn_name}: status kind {kind} is not available: fmi2DoStep is synchronous here"),
        );
        Status::Discard
    })
}

pub unsafe fn get_real_status<M: Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut f64,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::GetStatus, "fmi2GetRealStatus", |inst| {
        if value.is_null() {
            return inst.fail("fmi2GetRealStatus: null value pointer");
        }
        if kind == sys::fmi2StatusKind_fmi2LastSuccessfulTime {
            *value = inst.time;
            Status::Ok
        } else {
            Status::Discard
        }
    })
}

pub unsafe fn get_boolean_status<M: Model>(
    c: sys::fmi2Component,
    kind: sys::fmi2StatusKind,
    value: *mut c_int,
) -> sys::fmi2Status {
    with_instance::<M>(c, Call::GetStatus, "fmi2GetBooleanStatus", |inst| {
        if value.is_null() {
            return inst.fail("fmi2GetBooleanStatus: null value pointer");
        }
        if kind == sys::fmi2StatusKind_fmi2Terminated {
            *value = 0;
            Status::Ok
        } else {
            Status::Discard
        }
    })
}
