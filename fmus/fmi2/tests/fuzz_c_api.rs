//! Fuzzes the exported C API of the three real units, as an importer would call it: the built
//! libraries `target/release/lib{adcs_plant,adcs_sensors,adcs_gnc}_fmu.so` (or those of
//! `ADCS_FUZZ_LIB_DIR`, e.g. the Zig-linked ones that go into the FMUs) are opened with
//! libloading and driven by random call sequences from proptest:
//!
//! - `fmi2Instantiate` with good and bad GUIDs, names, types, resource locations (file: URIs of
//!   the unzipped `target/fmu/<unit>.fmu`, other spellings, bogus ones), callbacks (none, a
//!   null logger, the real logger, the real logger with garbage `allocateMemory`/`freeMemory`/
//!   `stepFinished`/environment that the FMU must never call or use);
//! - set-up, initialisation, steps (sizes 0, negative, 1e-16, NaN, inf, ..., and communication
//!   points off the instance's time), terminate, reset, get and set of every type with valid,
//!   wrong-type and unknown value references and values incl. NaN, inf, huge, denormal, and for
//!   String variables texts of random length up to past the 4096-byte limit, bytes that are not
//!   UTF-8 and null strings (a unit without String variables answers every String call that
//!   names a value with an unknown or wrong-type value reference);
//! - FMU states: get (new, reused, over a foreign pointer), set, free, size, serialise into
//!   exact, short, long and null buffers, deserialise stored, truncated, extended, bit-flipped
//!   and random bytes;
//! - status queries, the unsupported and the Model Exchange functions, debug logging with known,
//!   unknown and null categories, and calls on a null or foreign component pointer.
//! - forged states (issue 15): a serialised state with one byte of its Real values altered and
//!   the CRC-32 recomputed (with ADCS_FUZZ_FORGE_MODEL=1 also any byte of the model's own state),
//!   restored and stepped: refused, or run without a hang (the time-out) and without a
//!   non-finite output answered fmi2OK (a caught panic, fmi2Fatal, is tolerated only after such a
//!   state);
//! - states never freed: each instance owns the states it handed out (another instance's are
//!   refused), and fmi2FreeInstance, with logCalls on, must say it frees exactly the states the
//!   model counts as not freed; the harness itself never frees a state after its instance;
//! - after every fmi2DoStep and fmi2ExitInitializationMode answered fmi2OK or fmi2Warning, every
//!   Real output is read and must be finite (the output guard).
//!
//! Random calls alone would leave an instance in the error state after a few calls, so about
//! half of the calls are `Op::Legal`: a call that is legal and sensible in the instance's state
//! at that moment (instantiate, set up, initialise, step, set inputs, get, save and restore
//! states, also offer a serialised state whose state field was rewritten (refused: its CRC-32 no
//! longer matches), reset after an error, free after a fatal one). A case is up to ADCS_FUZZ_MAX_OPS calls on two instances.
//!
//! Every answer is checked against a small model of the FMI 2.0 Co-Simulation state machine:
//! only the status codes 0..=4; an illegal call answers fmi2Error (fmi2Fatal once fatal) and
//! moves to the error state; after fmi2Error only what the error state allows succeeds; a refused
//! argument is fmi2Error; no fmi2Fatal (a caught panic) ever; the time reported by
//! fmi2GetRealStatus is the model's; and every fmi2Error/fmi2Warning reaches the importer's logger
//! (fmi-sys' C shim `callback_logger_handler`, captured through the `log` crate) under the
//! instance's name while the category is on. A crash (signal) or a hang is caught too: the cases
//! run in a child process (proptest's fork mode) with a time-out, and the shrunk sequence of
//! calls is printed.
//!
//! The FMU's own lines on standard error (a null or foreign instance pointer has no logger) go
//! to target/tmp/fuzz_c_api-stderr-<unit>.txt.
//!
//! Environment: ADCS_FUZZ_CASES (cases per unit, default 1024), ADCS_FUZZ_MAX_OPS (calls per case,
//! default 48), ADCS_FUZZ_SEED (a number, or `random`; default fixed, so CI is reproducible),
//! ADCS_FUZZ_TIMEOUT_MS (per case, default 60000), ADCS_FUZZ_STATS=1 (counts of every
//! function × state × status in target/tmp/), ADCS_FUZZ_LIB_DIR, ADCS_FUZZ_EXTREME=1,
//! ADCS_FUZZ_FORGE_MODEL=1 (forged bytes anywhere in a state, see tests/INTEROP.md).
//!
//! Extreme mode also draws steps up to 1e300 s, start times up to 1e300 s and sample periods
//! and internal steps below 1e-3 s. It fails, by design of the units rather than of the export
//! layer: a step costs time in proportion to h (plant: ⌈h / h_max_internal⌉ RK4 steps, sensors:
//! one sample per instant spanned), so `fmi2DoStep(h = 1e6)` takes longer than any time-out and
//! h = 1e300 never returns; and the sensors' "sample is due" tolerance grows with |t|
//! (1e-10·|t|), so from startTime ≈ 1e9 s samples are taken a period early, and at 1e16 s
//! `fmi2ExitInitializationMode` takes 10⁷ samples at once (1e300: never returns). docs/USERS.md
//! tells users.

use adcs_fmi2::fmi_sys::fmi2 as sys;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::strategy::Union;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CString};
use std::path::{Path, PathBuf};
use std::ptr::{null, null_mut};
use std::sync::OnceLock;

const OK: u32 = sys::fmi2Status_fmi2OK;
const WARNING: u32 = sys::fmi2Status_fmi2Warning;
const DISCARD: u32 = sys::fmi2Status_fmi2Discard;
const ERROR: u32 = sys::fmi2Status_fmi2Error;
const FATAL: u32 = sys::fmi2Status_fmi2Fatal;
const STATUS_NAMES: [&str; 6] = ["fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending"];

const UNITS: [&str; 3] = ["adcs_plant", "adcs_sensors", "adcs_gnc"];
const LOG_CATEGORIES: [&str; 5] = ["logEvents", "logStatusWarning", "logStatusError", "logStatusFatal", "logCalls"];
/// Parameters that set how much work one step does (samples, internal steps): tiny values are
/// only drawn in extreme mode.
const WORK_PARAMETERS: [&str; 3] = ["mag_period", "st_period", "h_max_internal"];
/// Serialised state: "ADCSST\0\x01", format version 3 (u16 LE), the CRC-32 of the payload (u32
/// LE), then the payload, postcard of the snapshot, whose first fields are the GUID (varint
/// length + bytes) and the state (varint variant). Any altered byte must be refused.
const STATE_MAGIC: &[u8; 8] = b"ADCSST\x00\x01";
const STATE_VERSION: u16 = 3;
/// The longest String value the FMU takes, in bytes (MAX_STRING_BYTES).
const MAX_STRING_BYTES: usize = 4096;
const STATE_HEADER_LEN: usize = 14;

// ------------------------------------------------------------------------------------------
// The libraries

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum VT {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Causality {
    Parameter,
    Input,
    Output,
    Other,
}

#[derive(Clone, Debug)]
struct Var {
    name: String,
    vr: u32,
    ty: VT,
    causality: Causality,
    /// The start value of a Real, Integer or Boolean (0 without one; 0 for a String).
    start: f64,
    /// The start value of a String ("" without one).
    start_text: String,
    min: Option<f64>,
    max: Option<f64>,
}

struct UnitLib {
    id: &'static str,
    api: sys::Fmi2Binding,
    guid: String,
    vars: Vec<Var>,
    /// The unzipped FMU's root folder.
    root: PathBuf,
    needs_resources: bool,
}

impl UnitLib {
    fn state_pos(&self) -> usize {
        // header (14) + varint of the GUID length (1 byte below 128) + the GUID
        assert!(self.guid.len() < 128);
        STATE_HEADER_LEN + 1 + self.guid.len()
    }
    fn of_type(&self, ty: VT) -> Vec<&Var> {
        self.vars.iter().filter(|v| v.ty == ty).collect()
    }
    fn settable(&self, ty: VT) -> Vec<&Var> {
        self.vars
            .iter()
            .filter(|v| v.ty == ty && matches!(v.causality, Causality::Parameter | Causality::Input))
            .collect()
    }
}

fn target_dir() -> PathBuf {
    // Integration tests know their target/tmp; the target folder is its parent.
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"))
}

fn lib_dir() -> PathBuf {
    match std::env::var_os("ADCS_FUZZ_LIB_DIR") {
        Some(d) => PathBuf::from(d),
        None => target_dir().join("release"),
    }
}

fn env_flag(name: &str) -> bool {
    std::env::var(name).map(|v| v == "1" || v == "true").unwrap_or(false)
}

fn extreme() -> bool {
    env_flag("ADCS_FUZZ_EXTREME")
}

/// Unzips `target/fmu/<id>.fmu` into a folder of this process (removing those of dead ones).
fn unzip_fmu(id: &str) -> PathBuf {
    let fmu = target_dir().join("fmu").join(format!("{id}.fmu"));
    assert!(fmu.is_file(), "{} is missing: run scripts/build-fmus first", fmu.display());
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let _ = std::fs::create_dir_all(&base);
    if let Ok(rd) = std::fs::read_dir(&base) {
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(pid) = name.strip_prefix("fuzz_c_api-") {
                if !Path::new("/proc").join(pid).exists() {
                    let _ = std::fs::remove_dir_all(e.path());
                }
            }
        }
    }
    let dir = base.join(format!("fuzz_c_api-{}", std::process::id())).join(id);
    let file = std::fs::File::open(&fmu).expect("open the FMU");
    let mut z = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    z.extract(&dir).expect("unzip the FMU");
    dir
}

fn parse_vars(xml: &str) -> (String, Vec<Var>) {
    let doc = roxmltree::Document::parse(xml).expect("model description parses");
    let root = doc.root_element();
    let guid = root.attribute("guid").expect("guid").to_string();
    let mut vars = Vec::new();
    for sv in doc.descendants().filter(|n| n.has_tag_name("ScalarVariable")) {
        let t = sv.children().find(|c| c.is_element()).expect("type element");
        let ty = match t.tag_name().name() {
            "Real" => VT::Real,
            "Integer" => VT::Integer,
            "Boolean" => VT::Boolean,
            "String" => VT::String,
            other => panic!("unexpected variable type {other}"),
        };
        let num = |a: &str| t.attribute(a).map(|s| s.parse::<f64>().expect("number"));
        let start = match (ty, t.attribute("start")) {
            (VT::Boolean, Some(s)) => (s == "true") as i32 as f64,
            (VT::String, _) | (_, None) => 0.0,
            (_, Some(_)) => num("start").unwrap(),
        };
        let start_text = if ty == VT::String { t.attribute("start").unwrap_or("").to_string() } else { String::new() };
        vars.push(Var {
            name: sv.attribute("name").unwrap().to_string(),
            vr: sv.attribute("valueReference").unwrap().parse().unwrap(),
            ty,
            causality: match sv.attribute("causality") {
                Some("parameter") => Causality::Parameter,
                Some("input") => Causality::Input,
                Some("output") => Causality::Output,
                _ => Causality::Other,
            },
            start,
            start_text,
            min: num("min"),
            max: num("max"),
        });
    }
    (guid, vars)
}

fn load(id: &'static str) -> UnitLib {
    let path = lib_dir().join(format!("lib{id}_fmu.so"));
    assert!(
        path.is_file(),
        "{} is missing: run scripts/build-fmus first (or point ADCS_FUZZ_LIB_DIR at the built libraries)",
        path.display()
    );
    // SAFETY: one of our units; the symbols have the signatures of fmi2Functions.h.
    let lib =
        unsafe { libloading::Library::new(&path) }.unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
    let xml = unsafe {
        let f: libloading::Symbol<unsafe extern "C" fn(*mut c_char, usize) -> usize> =
            lib.get(b"adcs_fmi2_model_description").expect("adcs_fmi2_model_description");
        let n = f(null_mut(), 0);
        let mut buf = vec![0u8; n + 1];
        f(buf.as_mut_ptr() as *mut c_char, buf.len());
        buf.truncate(n);
        String::from_utf8(buf).expect("UTF-8 model description")
    };
    let (guid, vars) = parse_vars(&xml);
    let api = unsafe { sys::Fmi2Binding::from_library(lib) }.expect("FMI 2.0 symbols");
    UnitLib { id, api, guid, vars, root: unzip_fmu(id), needs_resources: id == "adcs_sensors" }
}

fn unit(id: &str) -> &'static UnitLib {
    static LIBS: [OnceLock<UnitLib>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let k = UNITS.iter().position(|u| *u == id).expect("unit");
    LIBS[k].get_or_init(|| load(UNITS[k]))
}

// ------------------------------------------------------------------------------------------
// The logger: fmi-sys' variadic C shim formats the message and calls `callback_log`, which hands
// it to the `log` crate; records are kept per thread (the FMU logs on the calling thread).

thread_local! {
    /// (function, state before, status) -> count, printed with ADCS_FUZZ_STATS=1.
    static STATS: RefCell<std::collections::BTreeMap<(String, String, String), usize>> = RefCell::new(Default::default());
    static RECORDS: RefCell<Vec<LogRecord>> = const { RefCell::new(Vec::new()) };
}

/// A line the FMU logged: (level, instance name, message).
type LogRecord = (log::Level, String, String);

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        RECORDS.with(|v| v.borrow_mut().push((r.level(), r.target().to_string(), r.args().to_string())));
    }
    fn flush(&self) {}
}
static CAPTURE: Capture = Capture;

fn init_logger() {
    let _ = log::set_logger(&CAPTURE);
    log::set_max_level(log::LevelFilter::Trace);
}

fn take_records() -> Vec<LogRecord> {
    RECORDS.with(|v| std::mem::take(&mut *v.borrow_mut()))
}

/// Counts a call in `STATS`: its function (the name in `what`), the state before, the status.
fn count_call(what: &str, s0: S, st: u32) {
    let f = what.split(['(', ' ']).next().unwrap_or("").to_string();
    STATS.with(|m| {
        *m.borrow_mut()
            .entry((f, format!("{s0:?}"), STATUS_NAMES.get(st as usize).unwrap_or(&"?").to_string()))
            .or_default() += 1
    });
}

/// Non-null function pointers the FMU must never call (it would crash).
fn garbage_callbacks() -> sys::fmi2CallbackFunctions {
    // SAFETY: only ever stored; calling them is what the test would catch as a crash.
    unsafe {
        sys::fmi2CallbackFunctions {
            logger: Some(fmi_sys_logger()),
            allocateMemory: Some(std::mem::transmute::<usize, unsafe extern "C" fn(usize, usize) -> *mut c_void>(0x10)),
            freeMemory: Some(std::mem::transmute::<usize, unsafe extern "C" fn(*mut c_void)>(0x18)),
            stepFinished: Some(std::mem::transmute::<usize, unsafe extern "C" fn(*mut c_void, sys::fmi2Status)>(0x20)),
            componentEnvironment: 0xdead_beef_usize as *mut c_void,
        }
    }
}

fn fmi_sys_logger() -> unsafe extern "C" fn(
    sys::fmi2ComponentEnvironment,
    sys::fmi2String,
    sys::fmi2Status,
    sys::fmi2String,
    sys::fmi2String,
    ...
) {
    adcs_fmi2::fmi_sys::fmi2::logger::callback_logger_handler
}

/// 1 MiB of zeros, larger than any instance or state box: a "foreign" pointer that the FMU can
/// read without faulting, and must refuse.
fn foreign() -> *mut c_void {
    thread_local! {
        static BUF: *mut u64 = Box::leak(vec![0u64; 1 << 17].into_boxed_slice()).as_mut_ptr();
    }
    BUF.with(|b| *b as *mut c_void)
}

// ------------------------------------------------------------------------------------------
// The operations

#[derive(Clone, Copy, Debug)]
enum Tgt {
    Slot(usize),
    /// A pointer to zeroed memory that is no instance.
    Foreign,
}

#[derive(Clone, Debug)]
enum NameSel {
    Plain,
    Unicode,
    Format,
    Long,
    Empty,
    Null,
}

#[derive(Clone, Debug)]
enum GuidSel {
    Good,
    Null,
    Empty,
    Braced,
    LastCharChanged,
    Random(String),
}

#[derive(Clone, Debug)]
enum ResSel {
    FileUri,
    FileUriNoSlash,
    FileSingleSlash,
    FileLocalhost,
    FmuRoot,
    PlainPath,
    PercentEncoded,
    Null,
    Empty,
    Http,
    Missing,
    Random(String),
}

#[derive(Clone, Copy, Debug)]
enum CbSel {
    NullStruct,
    NoLogger,
    Logger,
    LoggerAndGarbage,
}

#[derive(Clone, Debug)]
enum Cat {
    Known(usize),
    Unknown(String),
    NullString,
}

#[derive(Clone, Copy, Debug)]
enum VrSel {
    /// A variable of the call's type.
    Typed(Index),
    /// A variable of the call's type that may be set (parameter or input).
    Settable(Index),
    /// Any variable, perhaps of another type.
    Any(Index),
    /// The same, by a number taken modulo the count (for `Op::Legal`).
    TypedAt(usize),
    SettableAt(usize),
    InputAt(usize),
    /// Past the last value reference.
    Past(u32),
    Max,
}

#[derive(Clone, Copy, Debug)]
enum Nulls {
    None,
    Vr,
    Values,
}

#[derive(Clone, Copy, Debug)]
enum RealSel {
    Start,
    /// Within ±10 % of the start value.
    Near(f64),
    Frac(f64),
    Special(Index),
    Bits(u64),
}

/// A String value for `fmi2SetString`.
#[derive(Clone, Debug)]
enum StrSel {
    /// The variable's start value.
    Start,
    /// Text of printable characters, any script.
    Text(String),
    /// `len` bytes of ASCII, around the limit of 4096 and past it.
    Len(usize),
    /// Bytes without NUL, mostly not UTF-8.
    Bytes(Vec<u8>),
    /// A null pointer in the array of strings.
    Null,
}

#[derive(Clone, Copy, Debug)]
enum IntSel {
    Start,
    Min,
    Max,
    Small(i32),
    Any(i32),
}

#[derive(Clone, Copy, Debug)]
enum TSel {
    Exact,
    /// Offset in units of the layer's tolerance, 1e-9·max(|t|, 1).
    Tol(f64),
    Abs(f64),
    Nan,
    Inf,
}

#[derive(Clone, Copy, Debug)]
enum HInit {
    Null,
    Reuse,
    Foreign,
    NullPointer,
}

#[derive(Clone, Copy, Debug)]
enum HSel {
    Slot(usize),
    Null,
    Foreign,
}

#[derive(Clone, Copy, Debug)]
enum BufSel {
    Exact,
    Short(usize),
    Long(usize),
    Null,
}

#[derive(Clone, Debug)]
enum Mutation {
    None,
    Truncate(Index),
    Append(Vec<u8>),
    /// XOR one byte of the header, the GUID or the state.
    Flip(Index, u8),
    /// Another state value (0..=5 are the states, larger ones are invalid).
    SetState(u8),
    /// XOR one byte of the values or the model's state and recompute the CRC-32: the checksum
    /// passes, the contents must be checked (refused, or restored and then stepped without a
    /// hang and without a non-finite output answered fmi2OK).
    Forge(Index, u8),
}

#[derive(Clone, Debug)]
enum BytesSel {
    Stored(usize, Mutation),
    Random(Vec<u8>),
    WithHeader(Vec<u8>),
    Empty,
    Null,
}

#[derive(Clone, Copy, Debug)]
enum StatusFn {
    Status,
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Debug)]
enum Op {
    Instantiate {
        slot: usize,
        name: NameSel,
        guid: GuidSel,
        ty: u32,
        res: ResSel,
        cb: CbSel,
        visible: bool,
        logging_on: bool,
    },
    Free(Tgt),
    DebugLogging {
        t: Tgt,
        on: bool,
        cats: Option<Vec<Cat>>,
    },
    Setup {
        t: Tgt,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    EnterInit(Tgt),
    ExitInit(Tgt),
    Terminate(Tgt),
    Reset(Tgt),
    Get {
        t: Tgt,
        ty: VT,
        vrs: Vec<VrSel>,
        nulls: Nulls,
    },
    SetReal {
        t: Tgt,
        items: Vec<(VrSel, RealSel)>,
        nulls: Nulls,
    },
    SetInteger {
        t: Tgt,
        items: Vec<(VrSel, IntSel)>,
        nulls: Nulls,
    },
    SetBoolean {
        t: Tgt,
        items: Vec<(VrSel, i32)>,
        nulls: Nulls,
    },
    SetString {
        t: Tgt,
        items: Vec<(VrSel, StrSel)>,
        nulls: Nulls,
    },
    DoStep {
        t: Tgt,
        at: TSel,
        h: f64,
        no_prior: bool,
    },
    GetState {
        t: Tgt,
        into: usize,
        init: HInit,
    },
    SetState {
        t: Tgt,
        h: HSel,
    },
    FreeState {
        t: Tgt,
        h: HSel,
        null_pointer: bool,
    },
    StateSize {
        t: Tgt,
        h: HSel,
        null_out: bool,
    },
    Serialize {
        t: Tgt,
        h: HSel,
        buf: BufSel,
        store: usize,
    },
    Deserialize {
        t: Tgt,
        src: BytesSel,
        into: usize,
        init: HInit,
    },
    Status {
        t: Tgt,
        which: StatusFn,
        kind: u32,
        null_out: bool,
    },
    Unsupported {
        t: Tgt,
        which: u8,
    },
    ModelExchange {
        t: Tgt,
        which: u8,
    },
    /// A call that is legal and sensible in the slot's current state (a guided walk that keeps
    /// the instances stepping between the random calls); executed as the concrete call it picks.
    Legal {
        slot: usize,
        pick: Index,
        arg: Index,
        x: f64,
    },
    /// Several calls (a recipe of `Op::Legal`).
    Seq(Vec<Op>),
}

const REAL_SPECIAL: [f64; 20] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e-300,
    5e-324,
    f64::MIN_POSITIVE,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e9,
    -1e9,
    1e-9,
    3.0e7,
    7.0e-5,
];

fn tgt() -> impl Strategy<Value = Tgt> {
    prop_oneof![10 => (0usize..2).prop_map(Tgt::Slot), 1 => Just(Tgt::Foreign)]
}

fn vr_sel(settable: bool) -> impl Strategy<Value = VrSel> {
    let w = if settable { 8 } else { 0 };
    prop_oneof![
        8 => any::<Index>().prop_map(VrSel::Typed),
        w => any::<Index>().prop_map(VrSel::Settable),
        1 => any::<Index>().prop_map(VrSel::Any),
        1 => (0u32..5).prop_map(VrSel::Past),
        1 => Just(VrSel::Max),
    ]
}

fn nulls() -> impl Strategy<Value = Nulls> {
    prop_oneof![20 => Just(Nulls::None), 1 => Just(Nulls::Vr), 1 => Just(Nulls::Values)]
}

fn real_sel() -> impl Strategy<Value = RealSel> {
    prop_oneof![
        4 => Just(RealSel::Start),
        4 => (0.0..=1.0f64).prop_map(RealSel::Frac),
        3 => any::<Index>().prop_map(RealSel::Special),
        1 => any::<u64>().prop_map(RealSel::Bits),
    ]
}

fn str_sel() -> impl Strategy<Value = StrSel> {
    prop_oneof![
        4 => Just(StrSel::Start),
        4 => "\\PC{0,80}".prop_map(StrSel::Text),
        2 => prop_oneof![
            Just(0usize),
            Just(69),
            Just(MAX_STRING_BYTES - 1),
            Just(MAX_STRING_BYTES),
            Just(MAX_STRING_BYTES + 1),
            MAX_STRING_BYTES - 8..MAX_STRING_BYTES + 8,
            0usize..20_000,
        ]
        .prop_map(StrSel::Len),
        2 => proptest::collection::vec(1u8..=255, 1..40).prop_map(StrSel::Bytes),
        1 => Just(StrSel::Null),
    ]
}

fn int_sel() -> impl Strategy<Value = IntSel> {
    prop_oneof![
        3 => Just(IntSel::Start),
        1 => Just(IntSel::Min),
        1 => Just(IntSel::Max),
        3 => (-3i32..10).prop_map(IntSel::Small),
        1 => any::<i32>().prop_map(IntSel::Any),
    ]
}

fn start_time() -> BoxedStrategy<f64> {
    let mut v: Vec<f64> = vec![0.0, 0.0, 0.0, 0.0, 1.5, -10.0, 1e6, 1e-300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    if extreme() {
        // Epoch-like start times and beyond: see the report on the sensors' sample clock.
        v.extend([7.6e8, 1.7e9, 1e12, 1e17, 1e300, f64::MAX]);
    }
    prop_oneof![4 => proptest::sample::select(v), 1 => -1e3..1e3f64].boxed()
}

fn step_size() -> BoxedStrategy<f64> {
    let mut v: Vec<f64> = vec![
        0.1,
        0.1,
        0.1,
        0.1,
        0.05,
        0.2,
        0.3,
        1.0,
        2.5,
        10.0,
        0.01,
        1e-3,
        1e-9,
        1e-16,
        5e-324,
        0.0,
        -0.0,
        -0.1,
        -1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    if extreme() {
        v.extend([1e3, 1e6, 1e300, f64::MAX]);
    }
    prop_oneof![6 => proptest::sample::select(v), 1 => 0.0..2.0f64].boxed()
}

fn hsel() -> impl Strategy<Value = HSel> {
    prop_oneof![8 => (0usize..4).prop_map(HSel::Slot), 1 => Just(HSel::Null), 1 => Just(HSel::Foreign)]
}

fn hinit() -> impl Strategy<Value = HInit> {
    prop_oneof![6 => Just(HInit::Null), 3 => Just(HInit::Reuse), 1 => Just(HInit::Foreign), 1 => Just(HInit::NullPointer)]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => Just(Mutation::None),
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => proptest::collection::vec(any::<u8>(), 1..16).prop_map(Mutation::Append),
        2 => (any::<Index>(), 1u8..=255).prop_map(|(i, x)| Mutation::Flip(i, x)),
        2 => (0u8..8).prop_map(Mutation::SetState),
        3 => (any::<Index>(), 1u8..=255).prop_map(|(i, x)| Mutation::Forge(i, x)),
    ]
}

fn bytes_sel() -> impl Strategy<Value = BytesSel> {
    prop_oneof![
        8 => ((0usize..3), mutation()).prop_map(|(i, m)| BytesSel::Stored(i, m)),
        1 => proptest::collection::vec(any::<u8>(), 0..200).prop_map(BytesSel::Random),
        1 => proptest::collection::vec(any::<u8>(), 0..200).prop_map(BytesSel::WithHeader),
        1 => Just(BytesSel::Empty),
        1 => Just(BytesSel::Null),
    ]
}

fn instantiate_op() -> impl Strategy<Value = Op> {
    let name = prop_oneof![
        12 => Just(NameSel::Plain),
        1 => Just(NameSel::Unicode),
        1 => Just(NameSel::Format),
        1 => Just(NameSel::Long),
        1 => Just(NameSel::Empty),
        1 => Just(NameSel::Null),
    ];
    let guid = prop_oneof![
        14 => Just(GuidSel::Good),
        1 => Just(GuidSel::Null),
        1 => Just(GuidSel::Empty),
        1 => Just(GuidSel::Braced),
        1 => Just(GuidSel::LastCharChanged),
        1 => "[ -~]{0,40}".prop_map(GuidSel::Random),
    ];
    let ty = prop_oneof![14 => Just(1u32), 1 => Just(0u32), 1 => Just(2u32), 1 => Just(u32::MAX)];
    let res = prop_oneof![
        10 => Just(ResSel::FileUri),
        1 => Just(ResSel::FileUriNoSlash),
        1 => Just(ResSel::FileSingleSlash),
        1 => Just(ResSel::FileLocalhost),
        1 => Just(ResSel::FmuRoot),
        1 => Just(ResSel::PlainPath),
        1 => Just(ResSel::PercentEncoded),
        1 => Just(ResSel::Null),
        1 => Just(ResSel::Empty),
        1 => Just(ResSel::Http),
        1 => Just(ResSel::Missing),
        1 => "[ -~]{0,30}".prop_map(ResSel::Random),
    ];
    let cb = prop_oneof![
        1 => Just(CbSel::NullStruct),
        2 => Just(CbSel::NoLogger),
        10 => Just(CbSel::Logger),
        4 => Just(CbSel::LoggerAndGarbage),
    ];
    (0usize..2, name, guid, ty, res, cb, any::<bool>(), prop::bool::weighted(0.3)).prop_map(
        |(slot, name, guid, ty, res, cb, visible, logging_on)| Op::Instantiate {
            slot,
            name,
            guid,
            ty,
            res,
            cb,
            visible,
            logging_on,
        },
    )
}

/// One random call: mostly `Op::Legal`, otherwise any of the other operations.
/// Long on purpose: the weights of all the operations form one table, so that they can be
/// read and tuned against each other (the strategies only it uses are defined first).
fn op() -> BoxedStrategy<Op> {
    let vt = prop_oneof![3 => Just(VT::Real), 3 => Just(VT::Integer), 3 => Just(VT::Boolean), 1 => Just(VT::String)];
    let cat = prop_oneof![
        6 => (0usize..5).prop_map(Cat::Known),
        1 => prop_oneof![Just("logAll".to_string()), Just(String::new()), Just("%s%n%n".to_string()), "[ -~]{0,12}"].prop_map(Cat::Unknown),
        1 => Just(Cat::NullString),
    ];
    let tol = prop_oneof![4 => Just(None), 2 => Just(Some(1e-6)), 1 => proptest::sample::select(vec![0.0, -1.0, f64::NAN, f64::INFINITY]).prop_map(Some)];
    let stop = prop_oneof![
        3 => Just(None),
        3 => proptest::sample::select(vec![0.05, 1.0, 10.0, 100.0, 1e4, 0.0, -1.0, f64::NAN, f64::INFINITY]).prop_map(Some),
    ];
    let at = prop_oneof![
        20 => Just(TSel::Exact),
        2 => (-3.0..3.0f64).prop_map(TSel::Tol),
        1 => (-1.0..1.0f64).prop_map(TSel::Abs),
        1 => Just(TSel::Nan),
        1 => Just(TSel::Inf),
    ];
    let buf = prop_oneof![6 => Just(BufSel::Exact), 1 => (1usize..40).prop_map(BufSel::Short), 2 => (1usize..40).prop_map(BufSel::Long), 1 => Just(BufSel::Null)];
    let status_fn = prop_oneof![
        Just(StatusFn::Status),
        Just(StatusFn::Real),
        Just(StatusFn::Integer),
        Just(StatusFn::Boolean),
        Just(StatusFn::String)
    ];
    let arms: Vec<(u32, BoxedStrategy<Op>)> = vec![
        (
            90,
            (0usize..2, any::<Index>(), any::<Index>(), 0.0..1.0f64)
                .prop_map(|(slot, pick, arg, x)| Op::Legal { slot, pick, arg, x })
                .boxed(),
        ),
        (3, instantiate_op().boxed()),
        (1, tgt().prop_map(Op::Free).boxed()),
        (
            2,
            (
                tgt(),
                any::<bool>(),
                prop_oneof![10 => proptest::collection::vec(cat, 0..4).prop_map(Some), 1 => Just(None)],
            )
                .prop_map(|(t, on, cats)| Op::DebugLogging { t, on, cats })
                .boxed(),
        ),
        (
            5,
            (tgt(), tol, start_time(), stop)
                .prop_map(|(t, tol, start, stop)| Op::Setup { t, tol, start, stop })
                .boxed(),
        ),
        (5, tgt().prop_map(Op::EnterInit).boxed()),
        (5, tgt().prop_map(Op::ExitInit).boxed()),
        (1, tgt().prop_map(Op::Terminate).boxed()),
        (1, tgt().prop_map(Op::Reset).boxed()),
        (
            6,
            (tgt(), vt, proptest::collection::vec(vr_sel(false), 0..12), nulls())
                .prop_map(|(t, ty, vrs, nulls)| Op::Get { t, ty, vrs, nulls })
                .boxed(),
        ),
        (
            6,
            (tgt(), proptest::collection::vec((vr_sel(true), real_sel()), 0..6), nulls())
                .prop_map(|(t, items, nulls)| Op::SetReal { t, items, nulls })
                .boxed(),
        ),
        (
            2,
            (tgt(), proptest::collection::vec((vr_sel(true), int_sel()), 0..4), nulls())
                .prop_map(|(t, items, nulls)| Op::SetInteger { t, items, nulls })
                .boxed(),
        ),
        (
            2,
            (
                tgt(),
                proptest::collection::vec(
                    (vr_sel(true), prop_oneof![Just(0), Just(1), Just(2), Just(-1), Just(i32::MIN)]),
                    0..4,
                ),
                nulls(),
            )
                .prop_map(|(t, items, nulls)| Op::SetBoolean { t, items, nulls })
                .boxed(),
        ),
        (
            2,
            (tgt(), proptest::collection::vec((vr_sel(true), str_sel()), 0..4), nulls())
                .prop_map(|(t, items, nulls)| Op::SetString { t, items, nulls })
                .boxed(),
        ),
        (
            12,
            (tgt(), at, step_size(), any::<bool>())
                .prop_map(|(t, at, h, no_prior)| Op::DoStep { t, at, h, no_prior })
                .boxed(),
        ),
        (3, (tgt(), 0usize..4, hinit()).prop_map(|(t, into, init)| Op::GetState { t, into, init }).boxed()),
        (3, (tgt(), hsel()).prop_map(|(t, h)| Op::SetState { t, h }).boxed()),
        (
            1,
            (tgt(), hsel(), prop::bool::weighted(0.1))
                .prop_map(|(t, h, null_pointer)| Op::FreeState { t, h, null_pointer })
                .boxed(),
        ),
        (
            1,
            (tgt(), hsel(), prop::bool::weighted(0.1))
                .prop_map(|(t, h, null_out)| Op::StateSize { t, h, null_out })
                .boxed(),
        ),
        (3, (tgt(), hsel(), buf, 0usize..3).prop_map(|(t, h, buf, store)| Op::Serialize { t, h, buf, store }).boxed()),
        (
            3,
            (tgt(), bytes_sel(), 0usize..4, hinit())
                .prop_map(|(t, src, into, init)| Op::Deserialize { t, src, into, init })
                .boxed(),
        ),
        (
            2,
            (
                tgt(),
                status_fn,
                prop_oneof![Just(0u32), Just(1), Just(2), Just(2), Just(3), Just(3), Just(4), Just(u32::MAX)],
                prop::bool::weighted(0.1),
            )
                .prop_map(|(t, which, kind, null_out)| Op::Status { t, which, kind, null_out })
                .boxed(),
        ),
        (1, (tgt(), 0u8..4).prop_map(|(t, which)| Op::Unsupported { t, which }).boxed()),
        (1, (tgt(), 0u8..10).prop_map(|(t, which)| Op::ModelExchange { t, which }).boxed()),
    ];
    Union::new_weighted(arms).boxed()
}

/// A case: often a good start (instantiate, set up, initialise), then random calls.
fn case() -> impl Strategy<Value = Vec<Op>> {
    let max_ops: usize = std::env::var("ADCS_FUZZ_MAX_OPS").ok().and_then(|s| s.parse().ok()).unwrap_or(48);
    (prop::bool::weighted(0.7), proptest::collection::vec(op(), 1..max_ops.max(2))).prop_map(|(good, mut ops)| {
        if good {
            let t = Tgt::Slot(0);
            let mut pre = vec![
                Op::Instantiate {
                    slot: 0,
                    name: NameSel::Plain,
                    guid: GuidSel::Good,
                    ty: 1,
                    res: ResSel::FileUri,
                    cb: CbSel::Logger,
                    visible: false,
                    logging_on: false,
                },
                Op::Setup { t, tol: None, start: 0.0, stop: None },
                Op::EnterInit(t),
                Op::ExitInit(t),
            ];
            pre.append(&mut ops);
            pre
        } else {
            ops
        }
    })
}

// ------------------------------------------------------------------------------------------
// The model of the state machine (FMI 2.0.4 section 4.2.4, as fmus/fmi2/src/state_machine.rs)

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    Error,
    Fatal,
}

impl S {
    fn from_code(v: u8) -> Option<S> {
        [S::Instantiated, S::Init, S::StepComplete, S::Terminated, S::Error, S::Fatal].get(v as usize).copied()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    SetDebugLogging,
    SetupExperiment,
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    GetValues,
    SetValues,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    ModelExchange,
}

fn legal(k: Kind, s: S) -> bool {
    use S::*;
    match k {
        Kind::SetDebugLogging | Kind::Reset | Kind::FmuState => {
            matches!(s, Instantiated | Init | StepComplete | Terminated | Error)
        }
        Kind::SetupExperiment | Kind::EnterInit => s == Instantiated,
        Kind::ExitInit => s == Init,
        Kind::Terminate | Kind::DoStep => s == StepComplete,
        Kind::GetValues | Kind::GetDirectionalDerivative => matches!(s, Init | StepComplete | Terminated | Error),
        Kind::SetValues | Kind::SetRealInputDerivatives => matches!(s, Instantiated | Init | StepComplete),
        Kind::GetRealOutputDerivatives | Kind::GetStatus => matches!(s, StepComplete | Terminated | Error),
        Kind::CancelStep | Kind::ModelExchange => false,
    }
}

/// What a snapshot holds, as far as the model is concerned.
#[derive(Clone, Copy, Debug)]
struct Snap {
    state: S,
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// The instance (`Inst::id`) the FMU state belongs to: only it may use or free it.
    owner: u64,
    /// Bytes altered with a recomputed checksum (a forged state that the FMU accepted).
    forged: bool,
}

struct Inst {
    ptr: sys::fmi2Component,
    _callbacks: Box<sys::fmi2CallbackFunctions>,
    /// The instance name as the logger sees it (None: not UTF-8 for fmi-sys).
    name: Option<String>,
    logger: bool,
    state: S,
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// Which log categories are on.
    log_on: [bool; 5],
    /// Unique in the case: owner of the FMU states the instance hands out.
    id: u64,
    /// FMU states handed out and not freed: fmi2FreeInstance frees them (it says how many).
    states: usize,
    /// A forged state was restored: its model may be anything that passed the checks.
    forged: bool,
}

impl Inst {
    fn snap(&self) -> Snap {
        Snap {
            state: self.state,
            time: self.time,
            start: self.start,
            stop: self.stop,
            owner: self.id,
            forged: self.forged,
        }
    }
}

/// The largest |startTime| and |stopTime| fmi2SetupExperiment accepts (MAX_ABS_TIME_S).
const MAX_ABS_TIME_S: f64 = 1e8;

fn set(statuses: &[u32]) -> u8 {
    statuses.iter().fold(0, |m, s| m | (1 << s))
}

fn names(mask: u8) -> String {
    (0..6).filter(|k| mask & (1 << k) != 0).map(|k| STATUS_NAMES[k]).collect::<Vec<_>>().join(" or ")
}

struct Harness {
    u: &'static UnitLib,
    insts: [Option<Inst>; 2],
    handles: [Option<(sys::fmi2FMUstate, Snap)>; 4],
    next_id: u64,
    bytes: [Option<(Vec<u8>, Snap)>; 3],
    step: usize,
    trace: Vec<String>,
    case_no: usize,
}

struct Pre {
    c: sys::fmi2Component,
    slot: Option<usize>,
    s0: S,
    legal: bool,
}

impl Harness {
    fn new(u: &'static UnitLib, case_no: usize) -> Self {
        Harness {
            u,
            insts: [None, None],
            handles: [None; 4],
            next_id: 0,
            bytes: [None, None, None],
            step: 0,
            trace: vec![],
            case_no,
        }
    }

    fn fail<T>(&self, msg: String) -> Result<T, TestCaseError> {
        let tail: Vec<&String> = self.trace.iter().rev().take(12).collect::<Vec<_>>().into_iter().rev().collect();
        Err(TestCaseError::fail(format!(
            "{}: call {}: {msg}\n  last calls (state before -> status):\n    {}",
            self.u.id,
            self.step,
            tail.iter().map(|s| s.as_str()).collect::<Vec<_>>().join("\n    ")
        )))
    }

    fn pre(&mut self, t: Tgt, kind: Kind) -> Pre {
        take_records();
        match t {
            Tgt::Slot(i) => match &self.insts[i] {
                Some(inst) => Pre { c: inst.ptr, slot: Some(i), s0: inst.state, legal: legal(kind, inst.state) },
                None => Pre { c: null_mut(), slot: None, s0: S::Fatal, legal: false },
            },
            Tgt::Foreign => Pre { c: foreign(), slot: None, s0: S::Fatal, legal: false },
        }
    }

    /// Checks the status of a call against the model and moves the model's state. Returns
    /// whether the call was legal and answered neither fmi2Error nor fmi2Fatal (the caller then
    /// applies the call's effect).
    fn post(&mut self, p: &Pre, what: &str, st: u32, if_legal: u8) -> Result<bool, TestCaseError> {
        let records = take_records();
        let Some(i) = p.slot else {
            self.trace.push(format!(
                "{what} on a {} component -> {}",
                if p.c.is_null() { "null" } else { "foreign" },
                STATUS_NAMES.get(st as usize).unwrap_or(&"?")
            ));
            if st != ERROR {
                return self.fail(format!("{what} on a null or foreign component answered {st}, expected fmi2Error"));
            }
            if !records.is_empty() {
                return self.fail(format!("{what} on a null or foreign component logged {records:?}"));
            }
            return Ok(false);
        };
        let allowed = if !p.legal {
            if p.s0 == S::Fatal {
                set(&[FATAL])
            } else {
                set(&[ERROR])
            }
        } else {
            if_legal
        };
        self.trace.push(format!("{what} [{:?}] -> {}", p.s0, STATUS_NAMES.get(st as usize).unwrap_or(&"not a status")));
        count_call(what, p.s0, st);
        if st > FATAL {
            return self.fail(format!("{what} answered {st}, which is no FMI 2.0 status of a synchronous call"));
        }
        if allowed & (1 << st) == 0 {
            let why = if !p.legal { format!(" (illegal in state {:?})", p.s0) } else { String::new() };
            return self.fail(format!(
                "{what} in state {:?} answered {}, expected {}{why}; log: {records:?}",
                p.s0,
                STATUS_NAMES[st as usize],
                names(allowed)
            ));
        }
        self.check_log(i, what, st, &records)?;
        let inst = self.insts[i].as_mut().unwrap();
        if !p.legal {
            if inst.state != S::Fatal {
                inst.state = S::Error;
            }
            return Ok(false);
        }
        match st {
            ERROR => {
                inst.state = S::Error;
                Ok(false)
            }
            FATAL => {
                inst.state = S::Fatal;
                Ok(false)
            }
            _ => Ok(true),
        }
    }

    /// Logging of a call on the instance in slot `i` that answered `st` (a status): every
    /// refusal and warning reaches the logger while its category is on, under the instance's
    /// name; nothing is logged without a logger.
    fn check_log(&self, i: usize, what: &str, st: u32, records: &[LogRecord]) -> Result<(), TestCaseError> {
        let inst = self.insts[i].as_ref().unwrap();
        if !inst.logger {
            if !records.is_empty() {
                return self.fail(format!("{what}: logged {records:?} although the instance has no logger"));
            }
            return Ok(());
        }
        let need = match st {
            ERROR if inst.log_on[2] => Some(log::Level::Error),
            FATAL if inst.log_on[3] => Some(log::Level::Error),
            WARNING if inst.log_on[1] => Some(log::Level::Warn),
            _ => None,
        };
        if let Some(level) = need {
            if !records.iter().any(|r| r.0 == level) {
                return self.fail(format!(
                    "{what} answered {} but logged no {level} line: {records:?}",
                    STATUS_NAMES[st as usize]
                ));
            }
        }
        if let Some(name) = &inst.name {
            if let Some(r) = records.iter().find(|r| &r.1 != name) {
                return self.fail(format!("{what}: log line under instance name {:?}, expected {name:?}: {r:?}", r.1));
            }
        }
        Ok(())
    }

    /// The instance in `slot` is gone: so are its FMU states.
    fn forget_states_of(&mut self, id: u64) {
        for h in self.handles.iter_mut() {
            if h.is_some_and(|h| h.1.owner == id) {
                *h = None;
            }
        }
    }

    /// The id of the instance a call goes to (None: null or foreign component).
    fn owner(&self, p: &Pre) -> Option<u64> {
        p.slot.and_then(|i| self.insts[i].as_ref()).map(|i| i.id)
    }

    /// The FMU's answer to a successful fmi2DoStep or fmi2ExitInitializationMode: no Real
    /// output may be non-finite (the output guard answers fmi2Error instead).
    fn check_outputs_finite(&mut self, p: &Pre, what: &str) -> Result<(), TestCaseError> {
        let outs: Vec<u32> =
            self.u.vars.iter().filter(|v| v.ty == VT::Real && v.causality == Causality::Output).map(|v| v.vr).collect();
        let mut vals = vec![0.0f64; outs.len()];
        let st = unsafe { self.u.api.fmi2GetReal(p.c, outs.as_ptr(), outs.len(), vals.as_mut_ptr()) };
        take_records();
        if st != OK {
            return self.fail(format!("{what}: fmi2GetReal of the outputs after it answered {st}"));
        }
        if let Some(k) = vals.iter().position(|x| !x.is_finite()) {
            return self.fail(format!("{what} answered {st} with the output vr {} = {}", outs[k], vals[k]));
        }
        Ok(())
    }

    fn inst(&mut self, p: &Pre) -> &mut Inst {
        self.insts[p.slot.unwrap()].as_mut().unwrap()
    }

    fn resolve(&self, ty: VT, s: VrSel) -> (u32, Option<&'static Var>) {
        let u = self.u;
        let pick =
            |list: Vec<&'static Var>, i: Index| if list.is_empty() { None } else { Some(list[i.index(list.len())]) };
        let v = match s {
            VrSel::Typed(i) => pick(u.of_type(ty), i),
            VrSel::Settable(i) => pick(u.settable(ty), i),
            VrSel::TypedAt(k) => u.of_type(ty).get(k % u.of_type(ty).len().max(1)).copied(),
            VrSel::SettableAt(k) => u.settable(ty).get(k % u.settable(ty).len().max(1)).copied(),
            VrSel::InputAt(k) => {
                let inputs: Vec<&Var> = u.of_type(ty).into_iter().filter(|v| v.causality == Causality::Input).collect();
                inputs.get(k % inputs.len().max(1)).copied()
            }
            VrSel::Any(i) => Some(&u.vars[i.index(u.vars.len())]),
            VrSel::Past(k) => return (u.vars.len() as u32 + k, None),
            VrSel::Max => return (u32::MAX, None),
        };
        match v {
            Some(v) => (v.vr, (v.ty == ty).then_some(v)),
            None => (u.vars.len() as u32, None),
        }
    }

    fn real_value(&self, v: Option<&Var>, s: RealSel) -> f64 {
        let (start, min, max) = v.map(|v| (v.start, v.min, v.max)).unwrap_or((0.0, None, None));
        let x = match s {
            RealSel::Start => start,
            RealSel::Near(f) => start * (1.0 + 0.2 * (f - 0.5)),
            RealSel::Frac(f) => match (min, max) {
                (Some(a), Some(b)) => a + f * (b - a),
                (Some(a), None) => a + f * 2.0 * start.abs().max(1.0),
                _ => start + (f - 0.5) * 2.0 * start.abs().max(1.0),
            },
            RealSel::Special(i) => REAL_SPECIAL[i.index(REAL_SPECIAL.len())],
            RealSel::Bits(b) => f64::from_bits(b),
        };
        match v {
            Some(v) if !extreme() && WORK_PARAMETERS.contains(&v.name.as_str()) && x > 0.0 && x < 1e-3 => start,
            _ => x,
        }
    }

    /// Frees the instances left; each frees the FMU states it still holds (never freed here:
    /// that is what fmi2FreeInstance must do).
    fn cleanup(&mut self) {
        let u = self.u;
        self.handles = [None; 4];
        for k in 0..2 {
            if let Some(i) = self.insts[k].take() {
                unsafe { u.api.fmi2FreeInstance(i.ptr) };
            }
        }
        take_records();
    }

    fn run(&mut self, ops: &[Op]) -> Result<(), TestCaseError> {
        let r = (|| {
            for (k, op) in ops.iter().enumerate() {
                self.step = k;
                self.exec(op)?;
            }
            Ok(())
        })();
        self.cleanup();
        r
    }

    /// Makes the call `op` stands for and checks the answer against the model.
    /// Long on purpose: one `match` arm per operation of `Op`, each with its call, the status the
    /// model expects and the model's update side by side; arms split into functions would read
    /// no easier and lose that one-to-one view of `Op`.
    fn exec(&mut self, op: &Op) -> Result<(), TestCaseError> {
        let u = self.u;
        let api = &u.api;
        match op.clone() {
            Op::Legal { slot, pick, arg, x } => {
                let concrete = self.legal_op(slot, pick, arg, x);
                self.exec(&concrete)?;
            }
            Op::Seq(ops) => {
                for op in &ops {
                    self.exec(op)?;
                }
            }
            Op::Instantiate { slot, name, guid, ty, res, cb, visible, logging_on } => {
                if let Some(old) = self.insts[slot].take() {
                    unsafe { api.fmi2FreeInstance(old.ptr) };
                    self.trace.push(format!("fmi2FreeInstance(slot {slot}) [{:?}]", old.state));
                    self.forget_states_of(old.id);
                }
                let plain = format!("fuzz-{}-{}-{slot}", u.id, self.case_no);
                let name_s: Option<String> = match name {
                    NameSel::Plain => Some(plain),
                    NameSel::Unicode => Some(format!("ïnstance ☃ {slot}")),
                    NameSel::Format => Some("%s%n%p%x%d".to_string()),
                    NameSel::Long => Some("x".repeat(3000)),
                    NameSel::Empty => Some(String::new()),
                    NameSel::Null => None,
                };
                let guid_s: Option<String> = match &guid {
                    GuidSel::Good => Some(u.guid.clone()),
                    GuidSel::Null => None,
                    GuidSel::Empty => Some(String::new()),
                    GuidSel::Braced => Some(format!("{{{}}}", u.guid)),
                    GuidSel::LastCharChanged => {
                        let mut g = u.guid.clone();
                        let last = g.pop().unwrap();
                        g.push(if last == '0' { '1' } else { '0' });
                        Some(g)
                    }
                    GuidSel::Random(s) => Some(s.clone()),
                };
                let resources = u.root.join("resources");
                let res_s: Option<String> = match &res {
                    ResSel::FileUri => Some(file_uri(&resources) + "/"),
                    ResSel::FileUriNoSlash => Some(file_uri(&resources)),
                    ResSel::FileSingleSlash => Some(format!("file:{}", resources.display())),
                    ResSel::FileLocalhost => Some(format!("file://localhost{}", resources.display())),
                    ResSel::FmuRoot => Some(file_uri(&u.root)),
                    ResSel::PlainPath => Some(resources.display().to_string()),
                    ResSel::PercentEncoded => Some(file_uri(&resources).replace("resources", "%72esources")),
                    ResSel::Null => None,
                    ResSel::Empty => Some(String::new()),
                    ResSel::Http => Some("http://example.org/fmu/resources".into()),
                    ResSel::Missing => Some("file:///nonexistent/fmu/resources".into()),
                    ResSel::Random(s) => Some(s.clone()),
                };
                let res_ok = match &res {
                    ResSel::Null | ResSel::Empty | ResSel::Http | ResSel::Missing => Some(false),
                    ResSel::Random(_) => None,
                    _ => Some(true),
                };
                let callbacks = Box::new(match cb {
                    CbSel::NullStruct | CbSel::NoLogger => sys::fmi2CallbackFunctions {
                        logger: None,
                        allocateMemory: None,
                        freeMemory: None,
                        stepFinished: None,
                        componentEnvironment: null_mut(),
                    },
                    CbSel::Logger => sys::fmi2CallbackFunctions {
                        logger: Some(fmi_sys_logger()),
                        allocateMemory: None,
                        freeMemory: None,
                        stepFinished: None,
                        componentEnvironment: null_mut(),
                    },
                    CbSel::LoggerAndGarbage => garbage_callbacks(),
                });
                let cs = |s: &Option<String>| s.as_ref().map(|s| CString::new(s.clone()).unwrap());
                let (n, g, r) = (cs(&name_s), cs(&guid_s), cs(&res_s));
                let ptr = |c: &Option<CString>| c.as_ref().map_or(null(), |c| c.as_ptr());
                let cb_ptr: *const sys::fmi2CallbackFunctions =
                    if matches!(cb, CbSel::NullStruct) { null() } else { &*callbacks };
                take_records();
                let c = unsafe {
                    api.fmi2Instantiate(ptr(&n), ty, ptr(&g), ptr(&r), cb_ptr, visible as c_int, logging_on as c_int)
                };
                let records = take_records();
                let mut expect = Some(
                    !matches!(cb, CbSel::NullStruct)
                        && name_s.as_deref().is_some_and(|s| !s.is_empty())
                        && ty == 1
                        && guid_s.as_deref() == Some(u.guid.as_str()),
                );
                if expect == Some(true) && u.needs_resources {
                    expect = res_ok;
                }
                let what = format!("fmi2Instantiate(slot {slot}, {name:?}, {guid:?}, type {ty}, {res:?}, {cb:?})");
                self.trace.push(format!("{what} -> {}", if c.is_null() { "NULL" } else { "instance" }));
                if let Some(e) = expect {
                    if e == c.is_null() {
                        return self.fail(format!(
                            "{what} returned {}, expected {}; log: {records:?}",
                            if c.is_null() { "NULL" } else { "an instance" },
                            if e { "an instance" } else { "NULL" }
                        ));
                    }
                }
                let has_logger = matches!(cb, CbSel::Logger | CbSel::LoggerAndGarbage);
                if c.is_null() && has_logger && !records.iter().any(|r| r.0 == log::Level::Error) {
                    return self.fail(format!("{what} refused without an error line in the log: {records:?}"));
                }
                if !has_logger && !records.is_empty() {
                    return self.fail(format!("{what} logged {records:?} without a logger"));
                }
                if !c.is_null() {
                    self.insts[slot] = Some(Inst {
                        ptr: c,
                        _callbacks: callbacks,
                        name: name_s,
                        logger: has_logger,
                        state: S::Instantiated,
                        time: 0.0,
                        start: 0.0,
                        stop: None,
                        log_on: [logging_on, true, true, true, logging_on],
                        id: self.next_id,
                        states: 0,
                        forged: false,
                    });
                    self.next_id += 1;
                }
            }
            Op::Free(t) => {
                let p = self.pre(t, Kind::SetDebugLogging);
                unsafe { api.fmi2FreeInstance(p.c) };
                let records = take_records();
                self.trace.push(format!("fmi2FreeInstance({t:?})"));
                if let Some(i) = p.slot {
                    let inst = self.insts[i].take().unwrap();
                    self.forget_states_of(inst.id);
                    if !inst.logger && !records.is_empty() {
                        return self.fail(format!("fmi2FreeInstance logged {records:?} without a logger"));
                    }
                    // With logCalls on, the call's line says how many FMU states it frees.
                    if inst.logger && inst.log_on[4] && inst.state != S::Fatal {
                        let line = records.iter().find(|r| r.2.starts_with("fmi2FreeInstance"));
                        let says = line.map(|r| {
                            r.2.split("frees the ").nth(1).and_then(|t| t.split(' ').next()?.parse().ok()).unwrap_or(0)
                        });
                        if says != Some(inst.states) {
                            return self.fail(format!(
                                "fmi2FreeInstance with {} FMU state(s) not freed logged {line:?}",
                                inst.states
                            ));
                        }
                    }
                } else if !records.is_empty() {
                    return self.fail(format!("fmi2FreeInstance on a null/foreign pointer logged {records:?}"));
                }
            }
            Op::DebugLogging { t, on, cats } => {
                let p = self.pre(t, Kind::SetDebugLogging);
                let strings: Vec<Option<CString>> = cats
                    .iter()
                    .flatten()
                    .map(|c| match c {
                        Cat::Known(k) => Some(CString::new(LOG_CATEGORIES[*k]).unwrap()),
                        Cat::Unknown(s) => Some(CString::new(s.replace('\0', "")).unwrap()),
                        Cat::NullString => None,
                    })
                    .collect();
                let ptrs: Vec<*const c_char> =
                    strings.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
                let (arr, n) = match &cats {
                    Some(_) => (if ptrs.is_empty() { null() } else { ptrs.as_ptr() }, ptrs.len()),
                    None => (null(), 2),
                };
                // The model: null array or null name refuses before anything; otherwise the
                // names apply in order up to the first unknown one.
                let mut expect = set(&[OK]);
                if p.legal {
                    let inst = self.inst(&p);
                    if cats.is_none() || strings.iter().any(|s| s.is_none()) {
                        expect = set(&[ERROR]);
                    } else if strings.is_empty() {
                        inst.log_on = [on; 5];
                    } else {
                        for s in strings.iter().flatten() {
                            match LOG_CATEGORIES.iter().position(|c| c.as_bytes() == s.as_bytes()) {
                                Some(k) => inst.log_on[k] = on,
                                None => {
                                    expect = set(&[ERROR]);
                                    break;
                                }
                            }
                        }
                    }
                }
                let st = unsafe { api.fmi2SetDebugLogging(p.c, on as c_int, n, arr) };
                self.post(&p, &format!("fmi2SetDebugLogging({on}, {cats:?})"), st, expect)?;
            }
            Op::Setup { t, tol, start, stop } => {
                let p = self.pre(t, Kind::SetupExperiment);
                let stop = stop.map(|d| start + d);
                let bad = !start.is_finite()
                    || start.abs() > MAX_ABS_TIME_S
                    || stop.is_some_and(|s| !(s.is_finite() && s >= start) || s.abs() > MAX_ABS_TIME_S)
                    || tol.is_some_and(|x| !(x.is_finite() && x > 0.0));
                let st = unsafe {
                    api.fmi2SetupExperiment(
                        p.c,
                        tol.is_some() as c_int,
                        tol.unwrap_or(0.0),
                        start,
                        stop.is_some() as c_int,
                        stop.unwrap_or(0.0),
                    )
                };
                if self.post(
                    &p,
                    &format!("fmi2SetupExperiment(tol {tol:?}, start {start:e}, stop {stop:?})"),
                    st,
                    set(&[if bad { ERROR } else { OK }]),
                )? {
                    let i = self.inst(&p);
                    i.start = start;
                    i.time = start;
                    i.stop = stop;
                }
            }
            Op::EnterInit(t) => {
                let p = self.pre(t, Kind::EnterInit);
                let st = unsafe { api.fmi2EnterInitializationMode(p.c) };
                if self.post(&p, "fmi2EnterInitializationMode", st, set(&[OK]))? {
                    self.inst(&p).state = S::Init;
                }
            }
            Op::ExitInit(t) => {
                let p = self.pre(t, Kind::ExitInit);
                let st = unsafe { api.fmi2ExitInitializationMode(p.c) };
                if self.post(&p, "fmi2ExitInitializationMode", st, set(&[OK, WARNING, ERROR]))? {
                    let i = self.inst(&p);
                    i.state = S::StepComplete;
                    i.time = i.start;
                    self.check_outputs_finite(&p, "fmi2ExitInitializationMode")?;
                }
            }
            Op::Terminate(t) => {
                let p = self.pre(t, Kind::Terminate);
                let st = unsafe { api.fmi2Terminate(p.c) };
                if self.post(&p, "fmi2Terminate", st, set(&[OK]))? {
                    self.inst(&p).state = S::Terminated;
                }
            }
            Op::Reset(t) => {
                let p = self.pre(t, Kind::Reset);
                let st = unsafe { api.fmi2Reset(p.c) };
                if self.post(&p, "fmi2Reset", st, set(&[OK, ERROR]))? {
                    let i = self.inst(&p);
                    i.state = S::Instantiated;
                    i.time = 0.0;
                    i.start = 0.0;
                    i.stop = None;
                    i.forged = false;
                }
            }
            Op::Get { t, ty, vrs, nulls } => {
                let p = self.pre(t, Kind::GetValues);
                let resolved: Vec<(u32, Option<&Var>)> = vrs.iter().map(|s| self.resolve(ty, *s)).collect();
                let vr: Vec<u32> = resolved.iter().map(|r| r.0).collect();
                let n = vr.len();
                let all_valid = resolved.iter().all(|r| r.1.is_some());
                let has_null = n > 0 && !matches!(nulls, Nulls::None);
                let expect = if has_null {
                    set(&[ERROR])
                } else if n == 0 {
                    set(&[OK])
                } else if p.s0 == S::Init {
                    // Outputs are computed from the parameters first: that may refuse them.
                    if all_valid {
                        set(&[OK, WARNING, ERROR])
                    } else {
                        set(&[ERROR])
                    }
                } else if all_valid {
                    set(&[OK])
                } else {
                    set(&[ERROR])
                };
                let vr_ptr = if matches!(nulls, Nulls::Vr) { null() } else { vr.as_ptr() };
                let what = format!("fmi2Get{ty:?}({vr:?}, {nulls:?})");
                match ty {
                    VT::Real => {
                        let mut out = vec![0.0f64; n];
                        let o = if matches!(nulls, Nulls::Values) { null_mut() } else { out.as_mut_ptr() };
                        let st = unsafe { api.fmi2GetReal(p.c, vr_ptr, n, o) };
                        self.post(&p, &what, st, expect)?;
                    }
                    VT::Integer => {
                        let mut out = vec![0 as c_int; n];
                        let o = if matches!(nulls, Nulls::Values) { null_mut() } else { out.as_mut_ptr() };
                        let st = unsafe { api.fmi2GetInteger(p.c, vr_ptr, n, o) };
                        self.post(&p, &what, st, expect)?;
                    }
                    VT::Boolean => {
                        let mut out = vec![7 as c_int; n];
                        let o = if matches!(nulls, Nulls::Values) { null_mut() } else { out.as_mut_ptr() };
                        let st = unsafe { api.fmi2GetBoolean(p.c, vr_ptr, n, o) };
                        if self.post(&p, &what, st, expect)? && n > 0 {
                            if let Some(b) = out.iter().find(|b| !matches!(**b, 0 | 1)) {
                                return self
                                    .fail(format!("{what} gave the fmi2Boolean {b}, neither fmi2True nor fmi2False"));
                            }
                        }
                    }
                    VT::String => {
                        let mut out: Vec<sys::fmi2String> = vec![null(); n];
                        let o = if matches!(nulls, Nulls::Values) { null_mut() } else { out.as_mut_ptr() };
                        let st = unsafe { api.fmi2GetString(p.c, vr_ptr, n, o) };
                        if self.post(&p, &what, st, expect)? && n > 0 {
                            // each a C string of UTF-8 text (read now: valid until the next fmi2GetString)
                            for (&vr, &ptr) in vr.iter().zip(&out) {
                                if ptr.is_null() {
                                    return self.fail(format!("{what} gave a null string for vr {vr}"));
                                }
                                let bytes = unsafe { std::ffi::CStr::from_ptr(ptr) }.to_bytes();
                                if std::str::from_utf8(bytes).is_err() {
                                    return self.fail(format!(
                                        "{what} gave for vr {vr} {} bytes that are not UTF-8",
                                        bytes.len()
                                    ));
                                }
                            }
                        }
                    }
                }
            }
            Op::SetReal { t, items, nulls } => {
                let p = self.pre(t, Kind::SetValues);
                let mut vr = vec![];
                let mut vals = vec![];
                let mut refused = false;
                for (s, x) in &items {
                    let (r, v) = self.resolve(VT::Real, *s);
                    let x = self.real_value(v, *x);
                    refused |= match v {
                        None => true,
                        Some(v) => {
                            !settable(v, p.s0)
                                || !x.is_finite()
                                || v.min.is_some_and(|m| x < m)
                                || v.max.is_some_and(|m| x > m)
                        }
                    };
                    vr.push(r);
                    vals.push(x);
                }
                let expect = set_expectation(vr.len(), nulls, refused);
                let (a, b) = null_arrays(&vr, &vals, nulls);
                let st = unsafe { api.fmi2SetReal(p.c, a, vr.len(), b) };
                self.post(&p, &format!("fmi2SetReal({vr:?}, {vals:?}, {nulls:?})"), st, expect)?;
            }
            Op::SetInteger { t, items, nulls } => {
                let p = self.pre(t, Kind::SetValues);
                let mut vr = vec![];
                let mut vals: Vec<c_int> = vec![];
                let mut refused = false;
                for (s, x) in &items {
                    let (r, v) = self.resolve(VT::Integer, *s);
                    let (start, min, max) = v.map(|v| (v.start, v.min, v.max)).unwrap_or((0.0, None, None));
                    let x = match x {
                        IntSel::Start => start as i32,
                        IntSel::Min => min.map_or(i32::MIN, |m| m as i32),
                        IntSel::Max => max.map_or(i32::MAX, |m| m as i32),
                        IntSel::Small(k) | IntSel::Any(k) => *k,
                    };
                    refused |= match v {
                        None => true,
                        Some(v) => {
                            !settable(v, p.s0)
                                || v.min.is_some_and(|m| (x as f64) < m)
                                || v.max.is_some_and(|m| x as f64 > m)
                        }
                    };
                    vr.push(r);
                    vals.push(x);
                }
                let expect = set_expectation(vr.len(), nulls, refused);
                let (a, b) = null_arrays(&vr, &vals, nulls);
                let st = unsafe { api.fmi2SetInteger(p.c, a, vr.len(), b) };
                self.post(&p, &format!("fmi2SetInteger({vr:?}, {vals:?}, {nulls:?})"), st, expect)?;
            }
            Op::SetBoolean { t, items, nulls } => {
                let p = self.pre(t, Kind::SetValues);
                let mut vr = vec![];
                let mut vals: Vec<c_int> = vec![];
                let mut refused = false;
                for (s, x) in &items {
                    let (r, v) = self.resolve(VT::Boolean, *s);
                    refused |= v.is_none_or(|v| !settable(v, p.s0)) || !matches!(*x, 0 | 1);
                    vr.push(r);
                    vals.push(*x);
                }
                let expect = set_expectation(vr.len(), nulls, refused);
                let (a, b) = null_arrays(&vr, &vals, nulls);
                let st = unsafe { api.fmi2SetBoolean(p.c, a, vr.len(), b) };
                self.post(&p, &format!("fmi2SetBoolean({vr:?}, {vals:?}, {nulls:?})"), st, expect)?;
            }
            Op::SetString { t, items, nulls } => {
                let p = self.pre(t, Kind::SetValues);
                let mut vr = vec![];
                // the C strings (None: a null pointer) and, for the log of a failure, how each was made
                let mut texts: Vec<Option<CString>> = vec![];
                let mut shown = vec![];
                let mut refused = false;
                for (s, x) in &items {
                    let (r, v) = self.resolve(VT::String, *s);
                    let bytes: Option<Vec<u8>> = match x {
                        StrSel::Start => Some(v.map_or(String::new(), |v| v.start_text.clone()).into_bytes()),
                        StrSel::Text(text) => Some(text.clone().into_bytes()),
                        StrSel::Len(len) => Some(vec![b'x'; *len]),
                        StrSel::Bytes(b) => Some(b.clone()),
                        StrSel::Null => None,
                    };
                    // The layer's checks: type, state, a string, at most 4096 bytes, UTF-8 (the
                    // model's own check_string comes on top).
                    refused |= v.is_none_or(|v| !settable(v, p.s0))
                        || bytes.as_ref().is_none_or(|b| b.len() > MAX_STRING_BYTES || std::str::from_utf8(b).is_err());
                    shown.push(match &bytes {
                        Some(b) if b.len() > 40 => format!("{} bytes", b.len()),
                        Some(b) => format!("{:?}", String::from_utf8_lossy(b)),
                        None => "null".to_string(),
                    });
                    vr.push(r);
                    texts.push(bytes.map(|b| CString::new(b).expect("no NUL in a drawn String value")));
                }
                let ptrs: Vec<sys::fmi2String> =
                    texts.iter().map(|t| t.as_ref().map_or(null(), |t| t.as_ptr())).collect();
                let expect = set_expectation(vr.len(), nulls, refused);
                let (a, b) = null_arrays(&vr, &ptrs, nulls);
                let st = unsafe { api.fmi2SetString(p.c, a, vr.len(), b) };
                self.post(&p, &format!("fmi2SetString({vr:?}, {shown:?}, {nulls:?})"), st, expect)?;
            }
            Op::DoStep { t, at, h, no_prior } => {
                let p = self.pre(t, Kind::DoStep);
                let (time, start, stop) = p.slot.map_or((0.0, 0.0, None), |i| {
                    let i = self.insts[i].as_ref().unwrap();
                    (i.time, i.start, i.stop)
                });
                let tol = 1e-9 * time.abs().max(1.0);
                let tc = match at {
                    TSel::Exact => time,
                    TSel::Tol(k) => time + k * tol,
                    TSel::Abs(d) => time + d,
                    TSel::Nan => f64::NAN,
                    TSel::Inf => f64::INFINITY,
                };
                let refused = !(h.is_finite() && h > 0.0 && tc.is_finite())
                    || (tc - time).abs() > tol
                    || tc < start - 1e-9 * start.abs().max(1.0)
                    || stop.is_some_and(|s| tc + h > s + 1e-9 * s.abs().max(1.0));
                let forged = p.slot.is_some_and(|i| self.insts[i].as_ref().unwrap().forged);
                // After a forged state the model may panic (caught: fmi2Fatal), never hang.
                let expect = match (refused, forged) {
                    (true, _) => set(&[ERROR]),
                    (false, false) => set(&[OK, WARNING, ERROR]),
                    (false, true) => set(&[OK, WARNING, ERROR, FATAL]),
                };
                let what = format!("fmi2DoStep(t {tc:e}, h {h:e}) at time {time:e}");
                let st = unsafe { api.fmi2DoStep(p.c, tc, h, no_prior as c_int) };
                if p.legal && st == FATAL {
                    count_call("panic after a forged state", p.s0, st);
                }
                if self.post(&p, &what, st, expect)? {
                    self.inst(&p).time = tc + h;
                    self.check_outputs_finite(&p, &what)?;
                }
            }
            Op::GetState { t, into, init } => {
                let p = self.pre(t, Kind::FmuState);
                let existing = self.handles[into].map(|h| h.0);
                let mut s: sys::fmi2FMUstate = match init {
                    HInit::Reuse => existing.unwrap_or(null_mut()),
                    HInit::Foreign => foreign(),
                    _ => null_mut(),
                };
                let before = s;
                let sp: *mut sys::fmi2FMUstate = if matches!(init, HInit::NullPointer) { null_mut() } else { &mut s };
                let expect = set(&[if sp.is_null() { ERROR } else { OK }]);
                let st = unsafe { api.fmi2GetFMUstate(p.c, sp) };
                if self.post(&p, &format!("fmi2GetFMUstate(into {into}, {init:?})"), st, expect)? {
                    let snap = self.inst(&p).snap();
                    self.store_handle(&p, into, before, s, snap)?;
                } else if s != before {
                    return self.fail("fmi2GetFMUstate refused but wrote the state pointer".into());
                }
            }
            Op::SetState { t, h } => {
                let p = self.pre(t, Kind::FmuState);
                let (ptr, snap) = self.handle(h, self.owner(&p));
                let st = unsafe { api.fmi2SetFMUstate(p.c, ptr) };
                let expect = match snap {
                    Some(s) if s.forged => set(&[OK, ERROR]),
                    Some(_) => set(&[OK]),
                    None => set(&[ERROR]),
                };
                if self.post(&p, &format!("fmi2SetFMUstate({h:?})"), st, expect)? {
                    let s = snap.unwrap();
                    let i = self.inst(&p);
                    i.state = s.state;
                    i.time = s.time;
                    i.start = s.start;
                    i.stop = s.stop;
                    i.forged = s.forged;
                }
            }
            Op::FreeState { t, h, null_pointer } => {
                let p = self.pre(t, Kind::FmuState);
                let (mut ptr, snap) = self.handle(h, self.owner(&p));
                let sp: *mut sys::fmi2FMUstate = if null_pointer { null_mut() } else { &mut ptr };
                // A state of another instance (or foreign memory) is refused, null is a no-op.
                let expect = set(&[if null_pointer || ptr.is_null() || snap.is_some() { OK } else { ERROR }]);
                let st = unsafe { api.fmi2FreeFMUstate(p.c, sp) };
                if self.post(&p, &format!("fmi2FreeFMUstate({h:?}, null pointer {null_pointer})"), st, expect)?
                    && !null_pointer
                {
                    if let (HSel::Slot(k), Some(_)) = (h, snap) {
                        if !ptr.is_null() {
                            return self.fail("fmi2FreeFMUstate did not set the state to NULL".into());
                        }
                        self.handles[k] = None;
                        self.inst(&p).states -= 1;
                    }
                }
            }
            Op::StateSize { t, h, null_out } => {
                let p = self.pre(t, Kind::FmuState);
                let (ptr, snap) = self.handle(h, self.owner(&p));
                let mut size = 0usize;
                let sp: *mut usize = if null_out { null_mut() } else { &mut size };
                let expect = set(&[if snap.is_some() && !null_out { OK } else { ERROR }]);
                let st = unsafe { api.fmi2SerializedFMUstateSize(p.c, ptr, sp) };
                if self.post(&p, &format!("fmi2SerializedFMUstateSize({h:?})"), st, expect)? && size < 20 {
                    return self.fail(format!("fmi2SerializedFMUstateSize gave {size} bytes"));
                }
            }
            Op::Serialize { t, h, buf, store } => {
                let p = self.pre(t, Kind::FmuState);
                let (ptr, snap) = self.handle(h, self.owner(&p));
                let mut size = 0usize;
                let expect = set(&[if snap.is_some() { OK } else { ERROR }]);
                let st = unsafe { api.fmi2SerializedFMUstateSize(p.c, ptr, &mut size) };
                let known = self.post(&p, &format!("fmi2SerializedFMUstateSize({h:?})"), st, expect)?;
                let p = self.pre(t, Kind::FmuState);
                let n = if known { size } else { 16 };
                let mut data = vec![
                    0u8;
                    match buf {
                        BufSel::Exact | BufSel::Null => n,
                        BufSel::Short(k) => n.saturating_sub(k),
                        BufSel::Long(k) => n + k,
                    }
                ];
                let bp: *mut c_char =
                    if matches!(buf, BufSel::Null) { null_mut() } else { data.as_mut_ptr() as *mut c_char };
                let ok = known && snap.is_some() && matches!(buf, BufSel::Exact | BufSel::Long(_));
                let st = unsafe { api.fmi2SerializeFMUstate(p.c, ptr, bp, data.len()) };
                if self.post(
                    &p,
                    &format!("fmi2SerializeFMUstate({h:?}, {buf:?} of {} bytes)", data.len()),
                    st,
                    set(&[if ok { OK } else { ERROR }]),
                )? {
                    let sp = u.state_pos();
                    if data.len() <= sp
                        || &data[..8] != STATE_MAGIC
                        || data[8..10] != STATE_VERSION.to_le_bytes()
                        || data[STATE_HEADER_LEN] as usize != u.guid.len()
                        || &data[STATE_HEADER_LEN + 1..sp] != u.guid.as_bytes()
                    {
                        return self.fail(format!(
                            "serialised state does not start with the magic, version and GUID: {:?}",
                            &data[..data.len().min(64)]
                        ));
                    }
                    // an importer keeps the `size` bytes the FMU reported, not its whole buffer
                    data.truncate(n);
                    if data[10..14] != crc32fast::hash(&data[STATE_HEADER_LEN..]).to_le_bytes() {
                        return self.fail("serialised state's CRC-32 is not that of its payload".into());
                    }
                    if S::from_code(data[sp]) != Some(snap.unwrap().state) {
                        return self.fail(format!(
                            "serialised state byte {} is not the state {:?}",
                            data[sp],
                            snap.unwrap().state
                        ));
                    }
                    self.bytes[store] = Some((data, snap.unwrap()));
                }
            }
            Op::Deserialize { t, src, into, init } => {
                let p = self.pre(t, Kind::FmuState);
                let sp = u.state_pos();
                // The bytes and, when they must restore, the snapshot they give.
                let (data, restores): (Option<Vec<u8>>, Option<Snap>) = match &src {
                    BytesSel::Stored(i, m) => match &self.bytes[*i] {
                        None => (Some(vec![]), None),
                        Some((d, snap)) => {
                            let mut d = d.clone();
                            let mut snap = Some(*snap);
                            match m {
                                Mutation::None => {}
                                Mutation::Append(extra) => {
                                    d.extend_from_slice(extra);
                                    if !extra.is_empty() {
                                        snap = None; // the checksum covers every byte after the header
                                    }
                                }
                                Mutation::Truncate(k) => {
                                    d.truncate(k.index(d.len()));
                                    snap = None;
                                }
                                Mutation::Flip(k, x) => {
                                    let pos = k.index(sp + 1);
                                    d[pos] ^= x;
                                    if *x != 0 {
                                        snap = None; // header, checksum, GUID or state altered
                                    }
                                }
                                Mutation::SetState(v) => {
                                    if d[sp] != *v {
                                        snap = None; // a rewritten state fails the checksum
                                    }
                                    d[sp] = *v;
                                }
                                Mutation::Forge(k, x) => {
                                    // Past the header fields the model checks (state, times,
                                    // set_up): the values and the model's state.
                                    let stop_len = if d[sp + 17] == 0 { 1 } else { 9 };
                                    let first = sp + 17 + stop_len + 1;
                                    // The Real values (a one-byte length, then 8 bytes each),
                                    // which the export layer checks; with ADCS_FUZZ_FORGE_MODEL=1
                                    // anything up to the end, the model's own state included.
                                    let n_real = u.vars.iter().filter(|v| v.ty == VT::Real).count();
                                    let last = if env_flag("ADCS_FUZZ_FORGE_MODEL") {
                                        d.len()
                                    } else {
                                        (first + if n_real < 128 { 1 } else { 2 } + 8 * n_real).min(d.len())
                                    };
                                    if first < last {
                                        let pos = first + k.index(last - first);
                                        d[pos] ^= x;
                                        let crc = crc32fast::hash(&d[STATE_HEADER_LEN..]).to_le_bytes();
                                        d[10..14].copy_from_slice(&crc);
                                        snap = snap.map(|s| Snap { forged: true, ..s });
                                    }
                                }
                            }
                            (Some(d), snap)
                        }
                    },
                    BytesSel::Random(b) => (Some(b.clone()), None),
                    BytesSel::WithHeader(b) => {
                        // a valid header and checksum over random bytes: the payload must still be refused
                        let mut d = STATE_MAGIC.to_vec();
                        d.extend_from_slice(&STATE_VERSION.to_le_bytes());
                        d.extend_from_slice(&crc32fast::hash(b).to_le_bytes());
                        d.extend_from_slice(b);
                        (Some(d), None)
                    }
                    BytesSel::Empty => (Some(vec![]), None),
                    BytesSel::Null => (None, None),
                };
                let existing = self.handles[into].map(|h| h.0);
                let mut s: sys::fmi2FMUstate = match init {
                    HInit::Reuse => existing.unwrap_or(null_mut()),
                    HInit::Foreign => foreign(),
                    _ => null_mut(),
                };
                let before = s;
                let stp: *mut sys::fmi2FMUstate = if matches!(init, HInit::NullPointer) { null_mut() } else { &mut s };
                let expect = match restores {
                    Some(s) if !stp.is_null() && s.forged => set(&[OK, ERROR]),
                    Some(_) if !stp.is_null() => set(&[OK]),
                    _ => set(&[ERROR]),
                };
                static ONE_BYTE: [u8; 1] = [0];
                let (bp, len) = match &data {
                    Some(d) => (if d.is_empty() { ONE_BYTE.as_ptr() } else { d.as_ptr() }, d.len()),
                    None => (null(), 16),
                };
                let st = unsafe { api.fmi2DeSerializeFMUstate(p.c, bp as *const c_char, len, stp) };
                if self.post(&p, &format!("fmi2DeSerializeFMUstate({src:?}, into {into}, {init:?})"), st, expect)? {
                    let owner = self.owner(&p).unwrap();
                    self.store_handle(&p, into, before, s, Snap { owner, ..restores.unwrap() })?;
                } else if s != before {
                    return self.fail("fmi2DeSerializeFMUstate refused but wrote the state pointer".into());
                }
            }
            Op::Status { t, which, kind, null_out } => {
                let p = self.pre(t, Kind::GetStatus);
                let time = p.slot.map_or(0.0, |i| self.insts[i].as_ref().unwrap().time);
                let what = format!(
                    "fmi2Get{}Status(kind {kind}, null {null_out})",
                    match which {
                        StatusFn::Status => "",
                        StatusFn::Real => "Real",
                        StatusFn::Integer => "Integer",
                        StatusFn::Boolean => "Boolean",
                        StatusFn::String => "String",
                    }
                );
                match which {
                    StatusFn::Status | StatusFn::Integer | StatusFn::String => {
                        let mut a: sys::fmi2Status = 9;
                        let mut b: c_int = 0;
                        let mut c: sys::fmi2String = null();
                        let st = unsafe {
                            match which {
                                StatusFn::Status => api.fmi2GetStatus(p.c, kind, &mut a),
                                StatusFn::Integer => api.fmi2GetIntegerStatus(p.c, kind, &mut b),
                                _ => api.fmi2GetStringStatus(p.c, kind, &mut c),
                            }
                        };
                        self.post(&p, &what, st, set(&[if p.s0 == S::Error { ERROR } else { DISCARD }]))?;
                    }
                    StatusFn::Real => {
                        let mut v = f64::NAN;
                        let vp: *mut f64 = if null_out { null_mut() } else { &mut v };
                        let expect = set(&[if null_out || p.s0 == S::Error {
                            ERROR
                        } else if kind == sys::fmi2StatusKind_fmi2LastSuccessfulTime {
                            OK
                        } else {
                            DISCARD
                        }]);
                        let st = unsafe { api.fmi2GetRealStatus(p.c, kind, vp) };
                        if self.post(&p, &what, st, expect)? && st == OK && v.to_bits() != time.to_bits() {
                            return self.fail(format!("{what} gave the time {v:e}, the model has {time:e}"));
                        }
                    }
                    StatusFn::Boolean => {
                        let mut v: c_int = 7;
                        let vp: *mut c_int = if null_out { null_mut() } else { &mut v };
                        let expect = set(&[if null_out || p.s0 == S::Error {
                            ERROR
                        } else if kind == sys::fmi2StatusKind_fmi2Terminated {
                            OK
                        } else {
                            DISCARD
                        }]);
                        let st = unsafe { api.fmi2GetBooleanStatus(p.c, kind, vp) };
                        if self.post(&p, &what, st, expect)? && st == OK && v != 0 {
                            return self.fail(format!("{what} gave {v}: the FMU never asks to terminate"));
                        }
                    }
                }
            }
            Op::Unsupported { t, which } => {
                let kind = [
                    Kind::GetDirectionalDerivative,
                    Kind::SetRealInputDerivatives,
                    Kind::GetRealOutputDerivatives,
                    Kind::CancelStep,
                ][which as usize];
                let p = self.pre(t, kind);
                let vr = [0u32];
                let ord = [1 as c_int];
                let mut v = [0.0f64];
                let st = unsafe {
                    match which {
                        0 => api.fmi2GetDirectionalDerivative(
                            p.c,
                            vr.as_ptr(),
                            1,
                            vr.as_ptr(),
                            1,
                            v.as_ptr(),
                            v.as_mut_ptr(),
                        ),
                        1 => api.fmi2SetRealInputDerivatives(p.c, vr.as_ptr(), 1, ord.as_ptr(), v.as_ptr()),
                        2 => api.fmi2GetRealOutputDerivatives(p.c, vr.as_ptr(), 1, ord.as_ptr(), v.as_mut_ptr()),
                        _ => api.fmi2CancelStep(p.c),
                    }
                };
                self.post(&p, &format!("{kind:?}"), st, set(&[ERROR]))?;
            }
            Op::ModelExchange { t, which } => {
                let p = self.pre(t, Kind::ModelExchange);
                let mut x = [0.0f64; 4];
                let mut info = sys::fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: 0,
                    nextEventTimeDefined: 0,
                    nextEventTime: 0.0,
                };
                let (mut a, mut b) = (0 as c_int, 0 as c_int);
                let st = unsafe {
                    match which {
                        0 => api.fmi2EnterEventMode(p.c),
                        1 => api.fmi2NewDiscreteStates(p.c, &mut info),
                        2 => api.fmi2EnterContinuousTimeMode(p.c),
                        3 => api.fmi2CompletedIntegratorStep(p.c, 1, &mut a, &mut b),
                        4 => api.fmi2SetTime(p.c, 1.0),
                        5 => api.fmi2SetContinuousStates(p.c, x.as_ptr(), 4),
                        6 => api.fmi2GetDerivatives(p.c, x.as_mut_ptr(), 4),
                        7 => api.fmi2GetEventIndicators(p.c, x.as_mut_ptr(), 4),
                        8 => api.fmi2GetContinuousStates(p.c, x.as_mut_ptr(), 4),
                        _ => api.fmi2GetNominalsOfContinuousStates(p.c, x.as_mut_ptr(), 4),
                    }
                };
                self.post(&p, &format!("Model Exchange function {which}"), st, set(&[ERROR]))?;
            }
        }
        Ok(())
    }

    /// The concrete call of `Op::Legal`.
    /// Long on purpose: the menus of sensible calls of all the states in one `match`, so that
    /// the walk's weights (an entry listed twice is drawn twice as often) read together.
    fn legal_op(&self, slot: usize, pick: Index, arg: Index, x: f64) -> Op {
        let t = Tgt::Slot(slot);
        let Some(inst) = &self.insts[slot] else {
            return Op::Instantiate {
                slot,
                name: NameSel::Plain,
                guid: GuidSel::Good,
                ty: 1,
                res: ResSel::FileUri,
                cb: CbSel::Logger,
                visible: false,
                logging_on: x < 0.1,
            };
        };
        let mine = |k: &usize| self.handles[*k].is_some_and(|h| h.1.owner == inst.id);
        let handle = (0..4).find(|k| mine(k) && self.handles[*k].is_some_and(|h| h.1.state == S::StepComplete));
        let any_handle = (0..4).filter(mine).nth(arg.index(4) % 4).or(handle);
        let any_bytes = (0..3).find(|k| self.bytes[*k].is_some());
        // Before the end of initialisation parameters and inputs, afterwards inputs only.
        let set_near = |inputs: bool| Op::SetReal {
            t,
            items: (0..1 + arg.index(3))
                .map(|k| {
                    let n = arg.index(1 << 20) + 7919 * k;
                    if inputs {
                        (VrSel::InputAt(n), if k % 2 == 0 { RealSel::Frac(x) } else { RealSel::Near(x) })
                    } else {
                        (VrSel::SettableAt(n), RealSel::Near(x))
                    }
                })
                .collect(),
            nulls: Nulls::None,
        };
        let get = |ty| Op::Get {
            t,
            ty,
            vrs: (0..1 + arg.index(8)).map(|k| VrSel::TypedAt(arg.index(1 << 20) + 104_729 * k)).collect(),
            nulls: Nulls::None,
        };
        // A String parameter or input set to its start value (which its unit takes), for the
        // units that have String variables (the walk of the others stays as it was).
        let set_start_text = |inputs: bool| Op::SetString {
            t,
            items: vec![(
                if inputs { VrSel::InputAt(arg.index(1 << 20)) } else { VrSel::SettableAt(arg.index(1 << 20)) },
                StrSel::Start,
            )],
            nulls: Nulls::None,
        };
        let strings = !self.u.of_type(VT::String).is_empty();
        let string_inputs = self.u.vars.iter().any(|v| v.ty == VT::String && v.causality == Causality::Input);
        let h = [0.1, 0.1, 0.05, 0.2, 0.3, 1e-3, 1.0, 0.1 + x][arg.index(8)];
        let step = Op::DoStep { t, at: TSel::Exact, h, no_prior: false };
        let mut choices: Vec<Op> = match inst.state {
            S::Instantiated => vec![
                Op::Setup { t, tol: None, start: if x < 0.7 { 0.0 } else { 100.0 * x }, stop: None },
                Op::EnterInit(t),
                Op::EnterInit(t),
                set_near(false),
            ],
            S::Init => vec![Op::ExitInit(t), Op::ExitInit(t), Op::ExitInit(t), set_near(false), get(VT::Real)],
            S::StepComplete => vec![
                step.clone(),
                step.clone(),
                step.clone(),
                step,
                set_near(true),
                set_near(true),
                get(VT::Real),
                get(VT::Integer),
                get(VT::Boolean),
                Op::GetState { t, into: arg.index(4), init: HInit::Reuse },
                match any_handle {
                    Some(k) => Op::Serialize { t, h: HSel::Slot(k), buf: BufSel::Exact, store: arg.index(3) },
                    None => Op::GetState { t, into: arg.index(4), init: HInit::Null },
                },
                match any_bytes {
                    Some(k) => Op::Deserialize {
                        t,
                        src: BytesSel::Stored(k, Mutation::None),
                        into: arg.index(4),
                        init: HInit::Reuse,
                    },
                    None => Op::GetState { t, into: arg.index(4), init: HInit::Null },
                },
                match any_handle {
                    Some(k) => Op::SetState { t, h: HSel::Slot(k) },
                    None => Op::Status { t, which: StatusFn::Real, kind: 2, null_out: false },
                },
                // Restore a serialised state whose state field says otherwise (0..=5 are
                // the states, error and fatal included; 6 is refused).
                Op::Seq(vec![
                    Op::GetState { t, into: 3, init: HInit::Null },
                    Op::Serialize { t, h: HSel::Slot(3), buf: BufSel::Exact, store: 2 },
                    Op::Deserialize {
                        t,
                        src: BytesSel::Stored(2, Mutation::SetState(arg.index(7) as u8)),
                        into: 3,
                        init: HInit::Reuse,
                    },
                    Op::SetState { t, h: HSel::Slot(3) },
                ]),
                // Restore a serialised state with one byte of its values or its model's state
                // altered and the CRC-32 recomputed, then step it.
                Op::Seq(vec![
                    Op::GetState { t, into: 3, init: HInit::Null },
                    Op::Serialize { t, h: HSel::Slot(3), buf: BufSel::Exact, store: 2 },
                    Op::Deserialize {
                        t,
                        src: BytesSel::Stored(2, Mutation::Forge(arg, (x * 255.0) as u8 | 1)),
                        into: 3,
                        init: HInit::Reuse,
                    },
                    Op::SetState { t, h: HSel::Slot(3) },
                    Op::DoStep { t, at: TSel::Exact, h: 0.1, no_prior: false },
                    Op::DoStep { t, at: TSel::Exact, h: 0.1, no_prior: false },
                ]),
                Op::Status { t, which: StatusFn::Real, kind: 2, null_out: false },
            ],
            S::Terminated => {
                vec![Op::Reset(t), get(VT::Real), Op::GetState { t, into: arg.index(4), init: HInit::Null }]
            }
            S::Error => match handle {
                Some(k) => {
                    vec![Op::Reset(t), Op::SetState { t, h: HSel::Slot(k) }, Op::SetState { t, h: HSel::Slot(k) }]
                }
                None => vec![Op::Reset(t)],
            },
            S::Fatal => vec![Op::Free(t)],
        };
        match inst.state {
            S::Instantiated | S::Init if strings => choices.push(set_start_text(false)),
            S::StepComplete if strings => {
                choices.push(get(VT::String));
                if string_inputs {
                    choices.push(set_start_text(true));
                }
            }
            _ => {}
        }
        if inst.state == S::StepComplete && x < 0.02 {
            choices = vec![Op::Terminate(t)];
        }
        let k = pick.index(choices.len());
        choices.swap_remove(k)
    }

    /// The pointer of handle `h` and, if it is a live state of instance `owner`, its snapshot.
    fn handle(&self, h: HSel, owner: Option<u64>) -> (sys::fmi2FMUstate, Option<Snap>) {
        match h {
            HSel::Slot(k) => match self.handles[k] {
                Some((p, s)) => (p, (Some(s.owner) == owner).then_some(s)),
                None => (null_mut(), None),
            },
            HSel::Null => (null_mut(), None),
            HSel::Foreign => (foreign(), None),
        }
    }

    /// After a successful get or deserialise into handle slot `into`.
    /// A given state of the instance itself is reused; anything else (null, foreign, another
    /// instance's) gets a new state, which the instance owns (and frees at fmi2FreeInstance).
    fn store_handle(
        &mut self,
        p: &Pre,
        into: usize,
        before: sys::fmi2FMUstate,
        after: sys::fmi2FMUstate,
        snap: Snap,
    ) -> Result<(), TestCaseError> {
        if after.is_null() || after == foreign() {
            return self.fail(format!("the FMU gave the FMU state {after:?}"));
        }
        let own = self.handles.iter().flatten().any(|h| h.0 == before && h.1.owner == snap.owner);
        if !before.is_null() && own && after != before {
            return self.fail("the FMU allocated a new FMU state instead of reusing the one given".into());
        }
        if !(own && after == before) {
            self.inst(p).states += 1;
        }
        // A handle of the same pointer elsewhere in the table is this state too.
        for h in self.handles.iter_mut() {
            if h.is_some_and(|h| h.0 == after) {
                *h = None;
            }
        }
        self.handles[into] = Some((after, snap));
        Ok(())
    }
}

fn settable(v: &Var, s: S) -> bool {
    match v.causality {
        Causality::Parameter => matches!(s, S::Instantiated | S::Init),
        Causality::Input => true,
        _ => false,
    }
}

fn set_expectation(n: usize, nulls: Nulls, refused: bool) -> u8 {
    if n > 0 && !matches!(nulls, Nulls::None) {
        set(&[ERROR])
    } else if n == 0 {
        set(&[OK])
    } else if refused {
        set(&[ERROR])
    } else {
        // The model's own check of a value (check_value, e.g. a period out of its range) may refuse it.
        set(&[OK, ERROR])
    }
}

fn null_arrays<T>(vr: &[u32], vals: &[T], nulls: Nulls) -> (*const u32, *const T) {
    (
        if matches!(nulls, Nulls::Vr) { null() } else { vr.as_ptr() },
        if matches!(nulls, Nulls::Values) { null() } else { vals.as_ptr() },
    )
}

fn file_uri(p: &Path) -> String {
    let s = p.display().to_string().replace('%', "%25").replace(' ', "%20");
    format!("file://{s}")
}

// ------------------------------------------------------------------------------------------
// The tests: one per unit.

fn config(test_name: &'static str) -> Config {
    let cases = std::env::var("ADCS_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1024);
    let seed = match std::env::var("ADCS_FUZZ_SEED").ok().as_deref() {
        Some("random") => RngSeed::Random,
        Some(s) => RngSeed::Fixed(s.parse().expect("ADCS_FUZZ_SEED is a number or `random`")),
        None => RngSeed::Fixed(0x4144_4353),
    };
    Config {
        cases,
        failure_persistence: None,
        test_name: Some(test_name),
        fork: true,
        timeout: std::env::var("ADCS_FUZZ_TIMEOUT_MS").ok().and_then(|s| s.parse().ok()).unwrap_or(60_000),
        max_shrink_time: 120_000,
        rng_seed: seed,
        ..Config::default()
    }
}

fn stderr_file(id: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz_c_api-stderr-{id}.txt"))
}

/// In the child process that runs the cases: the FMU writes a line to standard error for every
/// call on a null or foreign pointer (thousands here), so its file descriptor 2 goes to a file.
fn redirect_stderr(id: &str) {
    extern "C" {
        fn dup2(old: c_int, new: c_int) -> c_int;
    }
    use std::os::fd::AsRawFd;
    if let Ok(f) = std::fs::File::create(stderr_file(id)) {
        // SAFETY: plain POSIX call on two valid descriptors; the file stays open (leaked).
        unsafe { dup2(f.as_raw_fd(), 2) };
        std::mem::forget(f);
    }
}

fn stats_file(id: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz_c_api-stats-{id}.txt"))
}

fn fuzz(id: &'static str, test_name: &'static str) {
    init_logger();
    let u = unit(id);
    // The FMU reports the types platform and version of the standard.
    unsafe {
        assert_eq!(std::ffi::CStr::from_ptr(u.api.fmi2GetTypesPlatform()).to_str(), Ok("default"));
        assert_eq!(std::ffi::CStr::from_ptr(u.api.fmi2GetVersion()).to_str(), Ok("2.0"));
    }
    let case_no = std::cell::Cell::new(0usize);
    let mut runner = TestRunner::new(config(test_name));
    let result = runner.run(&case(), |ops| {
        if case_no.get() == 0 {
            redirect_stderr(id);
        }
        case_no.set(case_no.get() + 1);
        let r = Harness::new(u, case_no.get()).run(&ops);
        if env_flag("ADCS_FUZZ_STATS") {
            // Written after every case: the cases run in a child process that just exits.
            STATS.with(|m| {
                let lines: Vec<String> =
                    m.borrow().iter().map(|((f, s, st), n)| format!("{f:<34} {s:<13} {st:<12} {n}\n")).collect();
                let _ = std::fs::write(stats_file(id), lines.concat());
            });
        }
        r
    });
    if env_flag("ADCS_FUZZ_STATS") {
        eprintln!("{id}: call statistics in {}", stats_file(id).display());
    }
    if let Err(e) = result {
        panic!("{id}: {e}\n(the FMU's standard error is in {})", stderr_file(id).display());
    }
    // Every case passed: no crash (signal), no hang (time-out), no non-finite output with fmi2OK.
    eprintln!("{id}: {} cases passed: 0 crashes, 0 hangs, 0 non-finite outputs answered fmi2OK", runner.config().cases);
}

#[test]
fn fuzz_plant() {
    fuzz("adcs_plant", concat!(module_path!(), "::fuzz_plant"));
}

#[test]
fn fuzz_sensors() {
    fuzz("adcs_sensors", concat!(module_path!(), "::fuzz_sensors"));
}

#[test]
fn fuzz_gnc() {
    fuzz("adcs_gnc", concat!(module_path!(), "::fuzz_gnc"));
}
