//! One FMU instance: the state machine, the value store, checked get/set, logging, stepping
//! and FMU states. Everything here is safe Rust; `ffi` does the pointer work around it.

use crate::model::{InstantiateContext, Log, Model, StepStatus};
use crate::model_description::{self, LOG_CALLS, LOG_CATEGORIES, LOG_STATUS_ERROR, LOG_STATUS_FATAL};
use crate::state_machine::{Call, State};
use crate::vars::{num, num_prec, Causality, Declarations, Values, VarType};
use fmi_sys::fmi2 as sys;
use serde::{Deserialize, Serialize};
use std::any::TypeId;
use std::collections::HashMap;
use std::ffi::{c_char, CString};

/// The largest |startTime| and |stopTime| `fmi2SetupExperiment` accepts [s]. The sensors count a
/// sample as due within a tolerance relative to |t| (1e-10·|t|, capped at a thousandth of the
/// period), and doubles are 1.5e-8 s apart at 1e8 s: up to here the tolerance stays a tenth of
/// the default 0.1 s magnetometer period or less and the sample instants are resolved to better
/// than a microsecond; beyond it, samples are taken early and huge times make
/// `fmi2ExitInitializationMode` run for minutes (1e22 s: 13.7 s). 1e8 s is over three years:
/// count the time from the start of the run (docs/USERS.md).
pub const MAX_ABS_TIME_S: f64 = 1e8;

/// Status codes, ordered by severity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    pub fn raw(self) -> sys::fmi2Status {
        match self {
            Status::Ok => sys::fmi2Status_fmi2OK,
            Status::Warning => sys::fmi2Status_fmi2Warning,
            Status::Discard => sys::fmi2Status_fmi2Discard,
            Status::Error => sys::fmi2Status_fmi2Error,
            Status::Fatal => sys::fmi2Status_fmi2Fatal,
        }
    }
}

/// Marks live instances so that a stray pointer is refused rather than used.
pub const INSTANCE_MAGIC: u64 = 0x4144_4353_464d_4932; // "ADCSFMI2"
const FREED_MAGIC: u64 = 0xdead_dead_dead_dead;

/// Byte format of a serialised FMU state: magic (8 bytes), format version (u16 LE), CRC-32 of
/// the payload (u32 LE), then the payload (postcard). Version 2 added the checksum: a state
/// whose bytes were altered (a flipped bit, a rewritten state field, bytes appended) is refused
/// instead of restored. Version 3 added the String values (`Values::string`, after the
/// Booleans); states of earlier versions are refused as of another format version.
const STATE_MAGIC: &[u8; 8] = b"ADCSST\x00\x01";
pub const STATE_FORMAT_VERSION: u16 = 3;
/// Bytes before the payload: magic, version, checksum.
const STATE_HEADER_LEN: usize = 14;

/// A snapshot as kept by `fmi2GetFMUstate` and written by `fmi2SerializeFMUstate`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot {
    pub guid: String,
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub set_up: bool,
    pub values: Values,
    pub model: Vec<u8>,
}

impl Snapshot {
    pub fn to_bytes(&self) -> Result<Vec<u8>, String> {
        let payload = postcard::to_stdvec(self).map_err(|e| format!("cannot serialise the FMU state: {e}"))?;
        let mut out = Vec::with_capacity(STATE_HEADER_LEN + payload.len());
        out.extend_from_slice(STATE_MAGIC);
        out.extend_from_slice(&STATE_FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        out.extend(payload);
        Ok(out)
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot, String> {
        if bytes.len() < 10 || &bytes[..8] != STATE_MAGIC {
            return Err(format!(
                "the {} bytes given are not a serialised FMU state of this exporter (no header)",
                bytes.len()
            ));
        }
        let version = u16::from_le_bytes([bytes[8], bytes[9]]);
        if version != STATE_FORMAT_VERSION {
            return Err(format!(
                "serialised FMU state has format version {version}, this FMU reads version {STATE_FORMAT_VERSION}"
            ));
        }
        if bytes.len() < STATE_HEADER_LEN {
            return Err(format!(
                "serialised FMU state is corrupt: {} bytes, shorter than its {STATE_HEADER_LEN}-byte header",
                bytes.len()
            ));
        }
        let stored = u32::from_le_bytes([bytes[10], bytes[11], bytes[12], bytes[13]]);
        let payload = &bytes[STATE_HEADER_LEN..];
        let computed = crc32fast::hash(payload);
        if stored != computed {
            return Err(format!(
                "serialised FMU state is corrupt: the CRC-32 of its {} payload bytes is {computed:08x}, the header says \
                 {stored:08x} (bytes altered, truncated or appended)",
                payload.len()
            ));
        }
        postcard::from_bytes(payload).map_err(|e| format!("serialised FMU state is corrupt: {e}"))
    }
}

/// What the hot get/set paths need of one variable, indexed by value reference (a compact copy
/// of the variable table: type, slot, the states in which it may be set, declared range).
#[derive(Clone, Copy, Debug)]
struct Access {
    var_type: VarType,
    /// Bits of the states (`State::bit`) in which the variable may be set.
    settable_in: u8,
    slot: u32,
    /// The finite values allowed: the declared min/max, or ∓f64::MAX when absent, so that
    /// `lo ≤ x ≤ hi` is also the finiteness check (±∞ and NaN fail it).
    lo: f64,
    hi: f64,
}

impl Access {
    fn table(decl: &Declarations) -> Vec<Access> {
        decl.vars
            .iter()
            .map(|v| Access {
                var_type: v.var_type,
                settable_in: match v.causality {
                    Causality::Parameter => State::Instantiated.bit() | State::InitializationMode.bit(),
                    Causality::Input => u8::MAX,
                    Causality::Output | Causality::Local => 0,
                },
                slot: v.slot as u32,
                lo: v.min.map_or(f64::MIN, |m| m.max(f64::MIN)),
                hi: v.max.map_or(f64::MAX, |m| m.min(f64::MAX)),
            })
            .collect()
    }
}

/// `repr(C)`: `magic` and `unit` are at the same offsets in every unit's instance, so that a
/// pointer to an instance of another unit of this exporter (same magic) is told apart too.
#[repr(C)]
pub struct Instance<M: Model> {
    /// First field, checked before every use of the pointer.
    pub magic: u64,
    /// The unit's model type, checked with `magic` (`Instance::is_of_this_unit`).
    pub unit: TypeId,
    pub name: String,
    c_name: CString,
    logger: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    pub log_enabled: [bool; LOG_CATEGORIES.len()],
    pub state: State,
    pub guid: String,
    pub decl: Declarations,
    /// `decl` in the form the get/set fast paths read (same checks, no messages).
    access: Vec<Access>,
    pub vars: M::Vars,
    pub values: Values,
    pub model: M,
    pub ctx: InstantiateContext,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Whether `setup` has run on the current parameter values.
    pub set_up: bool,
    /// (slot, index into `decl.vars`) of every Real output: what the output guard checks.
    real_outputs: Vec<(usize, usize)>,
    /// The FMU states this instance handed out and the importer has not freed, by the address
    /// handed out (`fmi2FMUstate`). A pointer is looked up here before it is used, so a freed,
    /// foreign or other instance's state is refused without being dereferenced; dropping the
    /// instance (`fmi2FreeInstance`) frees every state left.
    states: HashMap<usize, Box<Snapshot>>,
    /// The texts the last `fmi2GetString` handed out, as C strings: its pointers stay valid until
    /// the next `fmi2GetString` on this instance or `fmi2FreeInstance` (FMI 2.0: the importer
    /// copies what it keeps).
    strings_handed_out: Vec<CString>,
}

// The importer's environment pointer is only handed back to its own logger.
unsafe impl<M: Model> Send for Instance<M> {}

impl<M: Model> Instance<M> {
    pub fn new(
        ctx: InstantiateContext,
        logger: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        logging_on: bool,
        model: M,
    ) -> Self {
        let mut decl = Declarations::default();
        let vars = <M::Vars as crate::table::VarTable>::declare(&mut decl);
        let guid = model_description::guid(&M::info(), &decl);
        let values = decl.initial_values();
        let access = Access::table(&decl);
        let real_outputs = (decl.vars.iter().enumerate())
            .filter(|(_, v)| v.causality == Causality::Output && v.var_type == VarType::Real)
            .map(|(i, v)| (v.slot, i))
            .collect();
        let c_name = CString::new(ctx.instance_name.replace('\0', "?")).unwrap_or_default();
        let mut inst = Instance {
            magic: INSTANCE_MAGIC,
            unit: TypeId::of::<M>(),
            name: ctx.instance_name.clone(),
            c_name,
            logger,
            environment,
            log_enabled: [false; LOG_CATEGORIES.len()],
            state: State::Instantiated,
            guid,
            decl,
            access,
            vars,
            values,
            model,
            ctx,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            set_up: false,
            real_outputs,
            states: HashMap::new(),
            strings_handed_out: Vec::new(),
        };
        inst.set_default_logging(logging_on);
        inst
    }

    /// Warnings, errors and fatal errors are always reported; debug categories follow `on`.
    fn set_default_logging(&mut self, on: bool) {
        for (k, (name, _)) in LOG_CATEGORIES.iter().enumerate() {
            self.log_enabled[k] = on || name.starts_with("logStatus");
        }
    }

    /// A live instance of this very unit: `magic` set and `unit` this unit's model type. A
    /// freed instance, another unit's instance of this exporter or foreign memory fails.
    pub fn is_of_this_unit(&self) -> bool {
        self.magic == INSTANCE_MAGIC && self.unit == TypeId::of::<M>()
    }

    pub fn mark_freed(&mut self) {
        self.magic = FREED_MAGIC;
    }

    /// Sends `msg` to the importer's logger if its category is on. The text is passed as the
    /// argument of a "%s" format, never as the format itself; doubles printed at length are
    /// shortened ([`crate::vars::short_numbers`]).
    pub fn log(&self, status: Status, category: &str, msg: &str) {
        let k = LOG_CATEGORIES.iter().position(|(n, _)| *n == category);
        if let Some(k) = k {
            if !self.log_enabled[k] {
                return;
            }
        }
        log_raw(self.logger, self.environment, &self.c_name, status, category, msg);
    }

    /// [`Instance::log`] for the category of index `k` in `LOG_CATEGORIES` (no lookup by name).
    #[inline]
    pub fn log_at(&self, status: Status, k: usize, msg: &str) {
        if self.log_enabled[k] {
            log_raw(self.logger, self.environment, &self.c_name, status, LOG_CATEGORIES[k].0, msg);
        }
    }

    /// Logs an error, moves to the error state, answers `Error`.
    #[cold]
    pub fn fail(&mut self, msg: &str) -> Status {
        self.log_at(Status::Error, LOG_STATUS_ERROR, msg);
        if self.state != State::Fatal {
            self.state = State::Error;
        }
        Status::Error
    }

    /// Logs a fatal error, moves to the fatal state.
    #[cold]
    pub fn fatal(&mut self, msg: &str) -> Status {
        self.log_at(Status::Fatal, LOG_STATUS_FATAL, msg);
        self.state = State::Fatal;
        Status::Fatal
    }

    /// The state-machine check of one call; with `logCalls` on, logs the call and its
    /// arguments (`args`, evaluated only then; empty for a call without arguments).
    #[inline]
    pub fn check_call(&mut self, call: Call, fn_name: &str, args: impl FnOnce() -> String) -> Result<(), Status> {
        if self.log_enabled[LOG_CALLS] {
            let a = args();
            let line = if a.is_empty() { fn_name.to_string() } else { format!("{fn_name}({a})") };
            self.log_at(Status::Ok, LOG_CALLS, &line);
        }
        if call.is_allowed(self.state) {
            return Ok(());
        }
        self.refuse_call(call, fn_name)
    }

    #[cold]
    fn refuse_call(&mut self, call: Call, fn_name: &str) -> Result<(), Status> {
        let msg = format!(
            "{fn_name}: illegal call sequence: called in state {}, allowed only in {}",
            self.state.name(),
            call.allowed_states()
        );
        if self.state == State::Fatal {
            self.log_at(Status::Fatal, LOG_STATUS_FATAL, &msg);
            return Err(Status::Fatal);
        }
        Err(self.fail(&msg))
    }

    #[inline]
    fn forward(&mut self, log: Log) -> Status {
        if log.entries.is_empty() {
            return Status::Ok;
        }
        let mut worst = Status::Ok;
        for (s, cat, msg) in log.entries {
            let st = if s == StepStatus::Warning { Status::Warning } else { Status::Ok };
            worst = worst.max(st);
            self.log_at(st, cat, &msg);
        }
        worst
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        if categories.is_empty() {
            self.log_enabled = [on; LOG_CATEGORIES.len()];
            return Status::Ok;
        }
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(k) => self.log_enabled[k] = on,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    return self.fail(&format!(
                        "fmi2SetDebugLogging: unknown log category \"{c}\"; the categories are {}",
                        known.join(", ")
                    ));
                }
            }
        }
        Status::Ok
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Status {
        if let Err(e) = check_times(start, stop) {
            return self.fail(&format!("fmi2SetupExperiment: {e}"));
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return self.fail(&format!("fmi2SetupExperiment: tolerance = {} refused: must be > 0", num(tol)));
            }
        }
        self.start_time = start;
        self.time = start;
        self.stop_time = stop;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.state = State::InitializationMode;
        Status::Ok
    }

    fn run_setup(&mut self) -> Status {
        let mut log = Log::default();
        let r = self.model.setup(&self.vars, &mut self.values, self.start_time, &mut log);
        let st = self.forward(log);
        match r {
            Ok(()) => {
                let t0 = self.start_time;
                if let Err(s) = self.guard_outputs(|| format!("initialisation at t = {} s", num(t0))) {
                    return s;
                }
                self.set_up = true;
                st
            }
            Err(e) => self.fail(&e),
        }
    }

    /// The output guard: a non-finite Real output is never handed out with `fmi2OK`. After a
    /// set-up or a step, the first non-finite output fails the call (`fmi2Error`, error state)
    /// with a message naming the variable, its value and the time (`when`).
    #[inline]
    fn guard_outputs(&mut self, when: impl FnOnce() -> String) -> Result<(), Status> {
        let real = &self.values.real;
        let Some(k) = self.real_outputs.iter().position(|&(slot, _)| !real[slot].is_finite()) else {
            return Ok(());
        };
        Err(self.refuse_outputs(k, &when()))
    }

    #[cold]
    fn refuse_outputs(&mut self, k: usize, when: &str) -> Status {
        let (slot, i) = self.real_outputs[k];
        let more = self.real_outputs[k + 1..].iter().filter(|&&(s, _)| !self.values.real[s].is_finite()).count();
        let more = if more > 0 { format!(" (and {more} more output(s) not finite)") } else { String::new() };
        let msg = format!(
            "{when}: output {} = {} (not finite){more}; the unit stops",
            self.decl.vars[i].name, self.values.real[slot]
        );
        self.fail(&msg)
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let st = if self.set_up { Status::Ok } else { self.run_setup() };
        if st >= Status::Error {
            return st;
        }
        self.time = self.start_time;
        self.state = State::StepComplete;
        st
    }

    pub fn terminate(&mut self) -> Status {
        self.state = State::Terminated;
        Status::Ok
    }

    /// Back to the freshly instantiated state: values, model, random generators, time.
    pub fn reset(&mut self) -> Status {
        match M::instantiate(&self.ctx) {
            Ok(m) => self.model = m,
            Err(e) => return self.fail(&format!("fmi2Reset: {e}")),
        }
        self.values = self.decl.initial_values();
        self.state = State::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.set_up = false;
        Status::Ok
    }

    /// The index of the variable of `vr` in the table, refused unless it has type `want`.
    /// (No copy of the variable on this hot path: get/set of ~100 values per step.)
    fn lookup(&mut self, fn_name: &str, vr: u32, want: VarType) -> Result<usize, Status> {
        let msg = match self.decl.by_vr(vr) {
            Some(v) if v.var_type == want => return Ok(vr as usize),
            Some(v) => format!(
                "{fn_name}: value reference {vr} is {} \"{}\", not a {} variable",
                v.var_type.name(),
                v.name,
                want.name()
            ),
            None => format!(
                "{fn_name}: unknown value reference {vr}; this FMU has value references 0..{} (see modelDescription.xml)",
                self.decl.vars.len().saturating_sub(1)
            ),
        };
        Err(self.fail(&msg))
    }

    /// Before a get in initialization mode, outputs are computed from the current values.
    fn refresh_for_get(&mut self) -> Status {
        if self.state == State::InitializationMode && !self.set_up {
            return self.run_setup();
        }
        Status::Ok
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let st = self.refresh_for_get();
        if st >= Status::Error {
            return st;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            match self.access.get(vr as usize) {
                Some(a) if a.var_type == VarType::Real => *o = self.values.real[a.slot as usize],
                _ => match self.lookup("fmi2GetReal", vr, VarType::Real) {
                    Ok(i) => *o = self.values.real[self.decl.vars[i].slot],
                    Err(s) => return s,
                },
            }
        }
        st
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        let st = self.refresh_for_get();
        if st >= Status::Error {
            return st;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            match self.access.get(vr as usize) {
                Some(a) if a.var_type == VarType::Integer => *o = self.values.integer[a.slot as usize],
                _ => match self.lookup("fmi2GetInteger", vr, VarType::Integer) {
                    Ok(i) => *o = self.values.integer[self.decl.vars[i].slot],
                    Err(s) => return s,
                },
            }
        }
        st
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        let st = self.refresh_for_get();
        if st >= Status::Error {
            return st;
        }
        for (o, &vr) in out.iter_mut().zip(vrs) {
            match self.access.get(vr as usize) {
                Some(a) if a.var_type == VarType::Boolean => *o = self.values.boolean[a.slot as usize] as i32,
                _ => match self.lookup("fmi2GetBoolean", vr, VarType::Boolean) {
                    Ok(i) => *o = self.values.boolean[self.decl.vars[i].slot] as i32,
                    Err(s) => return s,
                },
            }
        }
        st
    }

    /// `fmi2GetString`: a pointer to each value's text in `out`, valid until the next
    /// `fmi2GetString` on this instance (the texts of the previous call are dropped now) or
    /// `fmi2FreeInstance`. A text with a NUL (only a model can write one: the setters refuse it)
    /// is handed out up to it, as a C string reads it.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const c_char]) -> Status {
        let st = self.refresh_for_get();
        if st >= Status::Error {
            return st;
        }
        self.strings_handed_out.clear();
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let i = match self.lookup("fmi2GetString", vr, VarType::String) {
                Ok(i) => i,
                Err(s) => return s,
            };
            let text = &self.values.string[self.decl.vars[i].slot];
            let c_text = CString::new(text.as_str()).unwrap_or_else(|e| {
                let before_nul = e.nul_position();
                let mut bytes = e.into_vec();
                bytes.truncate(before_nul);
                CString::new(bytes).expect("no NUL before the first one")
            });
            // the CString's heap buffer does not move when the vector grows
            *o = c_text.as_ptr();
            self.strings_handed_out.push(c_text);
        }
        st
    }

    /// `fmi2SetString`, each value given as the bytes of its C string (`None`: a null pointer).
    /// Each is checked as [`crate::model::check_string_value`] says, after the type and the
    /// state; the first refused value answers `fmi2Error` with a message naming it (the values
    /// before it are set).
    pub fn set_string(&mut self, vrs: &[u32], vals: &[Option<&[u8]>]) -> Status {
        for (k, (&vr, &bytes)) in vrs.iter().zip(vals).enumerate() {
            if let Err(s) = self.set_string_checked(k, vr, bytes) {
                return s;
            }
        }
        Status::Ok
    }

    fn set_string_checked(&mut self, k: usize, vr: u32, bytes: Option<&[u8]>) -> Result<(), Status> {
        let i = self.lookup("fmi2SetString", vr, VarType::String)?;
        self.check_settable("fmi2SetString", i)?;
        let v = &self.decl.vars[i];
        let Some(bytes) = bytes else {
            let msg = format!(
                "fmi2SetString: value[{k}] for \"{}\" (vr {vr}) is a null pointer; a String value is a NUL-terminated \
                 string (\"\" for an empty one)",
                v.name
            );
            return Err(self.fail(&msg));
        };
        let text = match crate::model::check_string_value::<M>(&self.vars, v, bytes) {
            Ok(text) => text,
            Err(why) => return Err(self.fail(&format!("fmi2SetString: {why}"))),
        };
        let slot = v.slot;
        self.values.string[slot].clear();
        self.values.string[slot].push_str(text);
        self.touched();
        Ok(())
    }

    /// Whether variable `i` may be set in the current state (FMI 2.0, table of section 4.2.4).
    fn check_settable(&mut self, fn_name: &str, i: usize) -> Result<(), Status> {
        let v = &self.decl.vars[i];
        let ok = match v.causality {
            Causality::Parameter => matches!(self.state, State::Instantiated | State::InitializationMode),
            Causality::Input => true,
            Causality::Output | Causality::Local => false,
        };
        if ok {
            return Ok(());
        }
        let allowed = match v.causality {
            Causality::Parameter => "a parameter can be set only before fmi2ExitInitializationMode",
            _ => "only parameters and inputs can be set",
        };
        let msg = format!(
            "{fn_name}: \"{}\" (vr {}, causality {}) cannot be set in state {}: {allowed}",
            v.name,
            v.value_reference,
            v.causality.name(),
            self.state.name()
        );
        Err(self.fail(&msg))
    }

    /// Finiteness, the declared min/max, and the model's own check of one value for variable `i`.
    fn check_range(&mut self, fn_name: &str, i: usize, x: f64) -> Result<(), Status> {
        match crate::model::check_scalar::<M>(&self.vars, &self.decl.vars[i], x) {
            Ok(()) => Ok(()),
            Err(why) => Err(self.fail(&format!("{fn_name}: {why}"))),
        }
    }

    /// Before initialisation ends, any new parameter or input value makes the t = start outputs stale.
    fn touched(&mut self) {
        if self.touches() {
            self.set_up = false;
        }
    }

    #[inline(always)]
    fn touches(&self) -> bool {
        matches!(self.state, State::Instantiated | State::InitializationMode)
    }

    /// The fast path of a set: the value reference is a variable of type `want`, settable in
    /// the current state, `x` finite, inside the declared range and accepted by the model; then
    /// its slot. Anything else goes the checked way, which names what was refused.
    #[inline(always)]
    fn settable_slot(&self, state_bit: u8, vr: u32, want: VarType, x: f64) -> Option<usize> {
        let a = self.access.get(vr as usize)?;
        let ok = a.var_type == want
            && a.settable_in & state_bit != 0
            && x >= a.lo
            && x <= a.hi
            && M::check_value(&self.vars, &self.decl.vars[vr as usize].name, x).is_ok();
        ok.then_some(a.slot as usize)
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        // The state changes only when a value is refused, and then the call returns.
        let (bit, touches) = (self.state.bit(), self.touches());
        for (&vr, &x) in vrs.iter().zip(vals) {
            if let Some(slot) = self.settable_slot(bit, vr, VarType::Real, x) {
                self.values.real[slot] = x;
                if touches {
                    self.set_up = false;
                }
            } else if let Err(s) = self.set_real_checked(vr, x) {
                return s;
            }
        }
        Status::Ok
    }

    /// One value the checked way (type, state, finiteness, range, the model's check), with the
    /// message that says what was refused.
    #[cold]
    fn set_real_checked(&mut self, vr: u32, x: f64) -> Result<(), Status> {
        let i = self.lookup("fmi2SetReal", vr, VarType::Real)?;
        self.check_settable("fmi2SetReal", i)?;
        let slot = self.decl.vars[i].slot;
        self.check_range("fmi2SetReal", i, x)?;
        self.values.real[slot] = x;
        self.touched();
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        // The state changes only when a value is refused, and then the call returns.
        let (bit, touches) = (self.state.bit(), self.touches());
        for (&vr, &x) in vrs.iter().zip(vals) {
            if let Some(slot) = self.settable_slot(bit, vr, VarType::Integer, x as f64) {
                self.values.integer[slot] = x;
                if touches {
                    self.set_up = false;
                }
            } else if let Err(s) = self.set_integer_checked(vr, x) {
                return s;
            }
        }
        Status::Ok
    }

    /// One value the checked way (type, state, finiteness, range, the model's check), with the
    /// message that says what was refused.
    #[cold]
    fn set_integer_checked(&mut self, vr: u32, x: i32) -> Result<(), Status> {
        let i = self.lookup("fmi2SetInteger", vr, VarType::Integer)?;
        self.check_settable("fmi2SetInteger", i)?;
        let slot = self.decl.vars[i].slot;
        self.check_range("fmi2SetInteger", i, x as f64)?;
        self.values.integer[slot] = x;
        self.touched();
        Ok(())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        let (bit, touches) = (self.state.bit(), self.touches());
        for (&vr, &x) in vrs.iter().zip(vals) {
            // Booleans have no range: the type, the state and fmi2False (0) or fmi2True (1).
            match self.access.get(vr as usize) {
                Some(a) if a.var_type == VarType::Boolean && a.settable_in & bit != 0 && (x == 0 || x == 1) => {
                    self.values.boolean[a.slot as usize] = x != 0;
                    if touches {
                        self.set_up = false;
                    }
                }
                _ => {
                    if let Err(s) = self.set_boolean_checked(vr, x) {
                        return s;
                    }
                }
            }
        }
        Status::Ok
    }

    /// One value the checked way (type, state), with the message that says what was refused.
    #[cold]
    fn set_boolean_checked(&mut self, vr: u32, x: i32) -> Result<(), Status> {
        let i = self.lookup("fmi2SetBoolean", vr, VarType::Boolean)?;
        self.check_settable("fmi2SetBoolean", i)?;
        if x != 0 && x != 1 {
            let name = &self.decl.vars[i].name;
            return Err(self.fail(&format!(
                "fmi2SetBoolean: \"{name}\" = {x} refused: an fmi2Boolean is fmi2False (0) or fmi2True (1)"
            )));
        }
        let slot = self.decl.vars[i].slot;
        self.values.boolean[slot] = x != 0;
        self.touched();
        Ok(())
    }

    /// `fmi2DoStep`: the communication point must be the instance's own time;
    /// `no_prior` (noSetFMUStatePriorToCurrentPoint) an fmi2Boolean.
    pub fn do_step(&mut self, t: f64, h: f64, no_prior: i32) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self
                .fail(&format!("fmi2DoStep: communicationStepSize = {h:.16e} refused: must be a finite number > 0"));
        }
        let tol = 1e-9 * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return self.fail(&format!(
                "fmi2DoStep: expected currentCommunicationPoint = {} but was {} (tolerance {tol:.1e} s)",
                num_prec(self.time, 16),
                num_prec(t, 16)
            ));
        }
        // within the tolerance, but never further before startTime than it (repeated tiny steps
        // from just before the instance's time would otherwise walk the time back without end)
        let start_tol = start_time_tolerance(self.start_time);
        if t < self.start_time - start_tol {
            return self.fail(&format!(
                "fmi2DoStep: currentCommunicationPoint = {} refused: before startTime = {} by more than {start_tol:.1e} s",
                num_prec(t, 16),
                num_prec(self.start_time, 16)
            ));
        }
        if no_prior != 0 && no_prior != 1 {
            return self.fail(&format!(
                "fmi2DoStep: noSetFMUStatePriorToCurrentPoint = {no_prior} refused: an fmi2Boolean is fmi2False (0) \
                 or fmi2True (1)"
            ));
        }
        if let Some(stop) = self.stop_time {
            let end = t + h;
            if end > stop + 1e-9 * stop.abs().max(1.0) {
                return self.fail(&format!(
                    "fmi2DoStep: step to t = {} goes beyond stopTime = {} set in fmi2SetupExperiment",
                    num_prec(end, 16),
                    num_prec(stop, 16)
                ));
            }
        }
        let mut log = Log::default();
        let r = self.model.do_step(&self.vars, &mut self.values, t, h, &mut log);
        let st = self.forward(log);
        match r {
            Ok(()) => {
                if let Err(s) = self.guard_outputs(|| format!("fmi2DoStep at t = {} s, step {} s", num(t), num(h))) {
                    return s;
                }
                self.time = t + h;
                st
            }
            Err(e) => self.fail(&format!("fmi2DoStep at t = {}: {e}", num(t))),
        }
    }

    pub fn snapshot(&self) -> Result<Snapshot, String> {
        Ok(Snapshot {
            guid: self.guid.clone(),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            set_up: self.set_up,
            values: self.values.clone(),
            model: self.model.save_state()?,
        })
    }

    /// What a state must be to be restored, before the model sees it: this FMU's GUID and value
    /// table, a state of the state machine an FMU state can be taken in (a model that is set up
    /// in the stepping states), times as `fmi2SetupExperiment` and `fmi2DoStep` allow them, and
    /// every parameter and input value as the setters allow it (finite, declared min/max, the
    /// model's `check_value`; a String at most `MAX_STRING_BYTES` bytes, no NUL, the model's
    /// `check_string`), every Real output finite (the output guard).
    pub fn check_snapshot(&self, s: &Snapshot) -> Result<(), String> {
        if s.guid != self.guid {
            return Err(format!(
                "the state belongs to an FMU with GUID {}, this instance has GUID {}",
                s.guid, self.guid
            ));
        }
        if s.values.real.len() != self.values.real.len()
            || s.values.integer.len() != self.values.integer.len()
            || s.values.boolean.len() != self.values.boolean.len()
            || s.values.string.len() != self.values.string.len()
        {
            let counts =
                |v: &Values| format!("{}, {}, {}, {}", v.real.len(), v.integer.len(), v.boolean.len(), v.string.len());
            return Err(format!(
                "the state's value table does not match this FMU: it has {} Real, Integer, Boolean and String \
                 values, this FMU {}",
                counts(&s.values),
                counts(&self.values)
            ));
        }
        let stepping = matches!(s.state, State::StepComplete | State::Terminated);
        if s.state == State::Fatal || (stepping && !s.set_up) {
            return Err(format!(
                "the state says state {} with the model {}set up, which no FMU state of this FMU is (altered state)",
                s.state.name(),
                if s.set_up { "" } else { "not " }
            ));
        }
        check_times(s.start_time, s.stop_time)?;
        let end = s.stop_time.map_or(MAX_ABS_TIME_S, |stop| stop + 1e-9 * stop.abs().max(1.0));
        if !(s.time.is_finite() && s.time >= s.start_time - start_time_tolerance(s.start_time) && s.time <= end) {
            return Err(format!(
                "the state's time {} s is refused: it lies before its startTime {} s or is out of range",
                num(s.time),
                num(s.start_time)
            ));
        }
        for v in &self.decl.vars {
            let x = match v.var_type {
                VarType::Real => s.values.real[v.slot],
                VarType::Integer => s.values.integer[v.slot] as f64,
                VarType::Boolean => continue,
                VarType::String => {
                    if matches!(v.causality, Causality::Parameter | Causality::Input) {
                        let text = s.values.string[v.slot].as_bytes();
                        crate::model::check_string_value::<M>(&self.vars, v, text)?;
                    }
                    continue;
                }
            };
            match v.causality {
                Causality::Parameter | Causality::Input => crate::model::check_scalar::<M>(&self.vars, v, x)?,
                Causality::Output if !x.is_finite() => {
                    return Err(format!("output {} = {x} refused: the value must be a finite number", v.name))
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Every check of a state to be restored, the model's included ([`Model::check_restored`],
    /// on a scratch model of a fresh instantiation, so that this instance is left as it was):
    /// what `fmi2DeSerializeFMUstate` runs on the bytes it is given.
    pub fn check_restorable(&self, s: &Snapshot) -> Result<(), String> {
        self.check_snapshot(s)?;
        if !s.set_up {
            return Ok(());
        }
        let mut scratch = M::instantiate(&self.ctx)?;
        scratch.restore_state(&s.model)?;
        scratch.check_restored(&self.vars, &s.values, s.start_time, s.time)
    }

    /// `fmi2SetFMUstate`. A refused state answers `fmi2Error` and leaves the instance in the
    /// error state, its values and time as they were (the model may hold the refused state:
    /// `fmi2SetFMUstate` of a valid state or `fmi2Reset` brings the instance back).
    pub fn restore(&mut self, s: &Snapshot) -> Status {
        if let Err(e) = self.check_snapshot(s) {
            return self.fail(&format!("fmi2SetFMUstate: state refused: {e}"));
        }
        if let Err(e) = self.model.restore_state(&s.model) {
            return self.fail(&format!("fmi2SetFMUstate: {e}"));
        }
        if s.set_up {
            if let Err(e) = self.model.check_restored(&self.vars, &s.values, s.start_time, s.time) {
                return self.fail(&format!("fmi2SetFMUstate: state refused: {e}"));
            }
        }
        self.values = s.values.clone();
        self.state = s.state;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.set_up = s.set_up;
        Status::Ok
    }
}

impl<M: Model> Instance<M> {
    /// A new FMU state owned by this instance; the pointer handed out to the importer.
    pub fn add_state(&mut self, s: Snapshot) -> sys::fmi2FMUstate {
        let mut b = Box::new(s);
        let p = &mut *b as *mut Snapshot;
        self.states.insert(p as usize, b);
        p as sys::fmi2FMUstate
    }

    /// The state behind `p` if it is one of this instance's live states (never dereferences `p`).
    pub fn state_of(&mut self, p: sys::fmi2FMUstate) -> Option<&mut Snapshot> {
        self.states.get_mut(&(p as usize)).map(|b| &mut **b)
    }

    /// Frees state `p`; false if it is none of this instance's live states.
    pub fn free_state(&mut self, p: sys::fmi2FMUstate) -> bool {
        self.states.remove(&(p as usize)).is_some()
    }

    /// How many FMU states the instance holds (handed out, not freed).
    pub fn state_count(&self) -> usize {
        self.states.len()
    }
}

/// The start and stop time of an experiment: finite, |t| ≤ [`MAX_ABS_TIME_S`], stop ≥ start.
fn check_times(start: f64, stop: Option<f64>) -> Result<(), String> {
    let why_big = || {
        format!(
            "|t| must be <= {MAX_ABS_TIME_S:e} s: the sensors' sample clock resolves its instants relative to |t| \
             (see docs/USERS.md: count the time from the start of the run)"
        )
    };
    if !start.is_finite() {
        return Err(format!("startTime = {start} refused: must be finite"));
    }
    if start.abs() > MAX_ABS_TIME_S {
        return Err(format!("startTime = {} s refused: {}", num(start), why_big()));
    }
    if let Some(stop) = stop {
        if !(stop.is_finite() && stop >= start) {
            return Err(format!("stopTime = {} refused: must be finite and >= startTime = {}", num(stop), num(start)));
        }
        if stop.abs() > MAX_ABS_TIME_S {
            return Err(format!("stopTime = {} s refused: {}", num(stop), why_big()));
        }
    }
    Ok(())
}

/// Calls an importer's logger safely; used also before an instance exists.
/// How far before startTime a communication point (and so the time of a state) may lie: the
/// tolerance `fmi2DoStep` allows around the instance's time, at the start.
fn start_time_tolerance(start: f64) -> f64 {
    1e-9 * start.abs().max(1.0)
}

pub(crate) fn log_raw(
    logger: sys::fmi2CallbackLogger,
    env: sys::fmi2ComponentEnvironment,
    instance_name: &CString,
    status: Status,
    category: &str,
    msg: &str,
) {
    let Some(f) = logger else { return };
    let cat = CString::new(category).unwrap_or_default();
    let text = CString::new(crate::vars::short_numbers(msg).replace('\0', "?")).unwrap_or_default();
    let fmt = c"%s";
    // SAFETY: the importer promised a valid logger; every string is NUL-terminated and
    // outlives the call; the message is an argument, never the format.
    unsafe { f(env, instance_name.as_ptr(), status.raw(), cat.as_ptr(), fmt.as_ptr(), text.as_ptr()) }
}
