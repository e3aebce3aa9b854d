//! String variables end to end, through the layer's C entry points (`ffi::*`, what
//! `export_fmi2!` exports) with a small model that declares String parameters (a TLE's two
//! lines, one with a non-empty default), a String input, a String local and a String output:
//! start values from the parameters' default, set/get round trips, the refusals of
//! `fmi2SetString` (type, value reference, null pointers, UTF-8, length, state, the model's
//! `check_string`) and their messages, `fmi2GetString`'s pointers, FMU states (get/set,
//! serialise/deserialise, forged strings), `logCalls` lines, `params_from_named` and the model
//! description.

use adcs_fmi2::ffi;
use adcs_fmi2::fmi_sys::fmi2 as sys;
use adcs_fmi2::instance::Instance;
use adcs_fmi2::vars::{Start, MAX_STRING_BYTES};
use adcs_fmi2::{InstantiateContext, Log, Model, ModelInfo, Real, Str, Values, VarTable};
use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};

mod common;
use common::{capture_log, take_lines};

/// A TLE of the ISS (2008), 69 characters a line.
const ISS_LINE1: &str = "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927";
const ISS_LINE2: &str = "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537";
/// A default with a line 1 only would be no TLE the physics takes; the table does not care.
const DEFAULT_LINE1: &str = "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";

#[derive(Debug, PartialEq, serde::Serialize)]
struct TleParams {
    line1: String,
    line2: String,
}

#[derive(Debug, PartialEq, serde::Serialize)]
struct StrParams {
    gain: f64,
    tle: TleParams,
}

impl Default for StrParams {
    fn default() -> Self {
        StrParams { gain: 1.0, tle: TleParams { line1: DEFAULT_LINE1.to_string(), line2: String::new() } }
    }
}

struct Outputs {
    y: f64,
    summary: String,
}

adcs_fmi2::variables! {
    struct Vars;
    params p: StrParams;
    outputs o: &Outputs;
    gain: Real = "gain", Parameter(p.gain) unit "1" min 0.0 max 10.0, "gain";
    tle_line1: Str = "tle_line1", Parameter(p.tle.line1), "TLE line 1 (empty: no TLE)";
    tle_line2: Str = "tle_line2", Parameter(p.tle.line2), "TLE line 2 (empty: no TLE)";
    label: Str = "label", Input(start "idle"), "a label the output repeats";
    note: Str = "note", Local(start "a <note> & \"quotes\" 'too'"), "a local with XML in its start";
    y: Real = "y", Output(o.y) unit "1", "y(t + h) = y(t) + gain h";
    summary: Str = "summary", Output(o.summary), "what the model was given";
}

/// Integrates `gain`; `summary` says whether a TLE was given and repeats `label`.
struct StrModel {
    y: f64,
}

fn summary(params: &StrParams, label: &str) -> String {
    let tle = if params.tle.line1.is_empty() { "no TLE" } else { &params.tle.line1[2..7] };
    format!("{tle}, label {label}")
}

impl Model for StrModel {
    type Vars = Vars;
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "strings",
            description: "String variables",
            version: "1",
            default_step_s: 0.1,
            default_stop_s: 1.0,
        }
    }
    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(StrModel { y: 0.0 })
    }
    /// A TLE line is empty (no TLE) or 69 characters starting with its number.
    fn check_string(_vars: &Vars, name: &str, value: &str) -> Result<(), String> {
        let number = match name {
            "tle_line1" => '1',
            "tle_line2" => '2',
            _ => return Ok(()),
        };
        let n = value.chars().count();
        if value.is_empty() || (n == 69 && value.starts_with(number) && value[1..].starts_with(' ')) {
            return Ok(());
        }
        Err(format!(
            "a TLE line {number} is empty (no TLE) or 69 characters starting with \"{number} \"; this one has {n}"
        ))
    }
    fn setup(&mut self, v: &Vars, values: &mut Values, _t: f64, _log: &mut Log) -> Result<(), String> {
        let params = v.read_params(values)?;
        self.y = 0.0;
        let out = Outputs { y: self.y, summary: summary(&params, values.str(v.label)) };
        v.write_outputs(values, &out);
        Ok(())
    }
    fn do_step(&mut self, v: &Vars, values: &mut Values, _t: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        let params = v.read_params(values)?;
        self.y += params.gain * h;
        let out = Outputs { y: self.y, summary: summary(&params, values.str(v.label)) };
        v.write_outputs(values, &out);
        Ok(())
    }
    fn save_state(&self) -> Result<Vec<u8>, String> {
        adcs_fmi2::encode(&self.y)
    }
    fn restore_state(&mut self, b: &[u8]) -> Result<(), String> {
        self.y = adcs_fmi2::decode(b)?;
        Ok(())
    }
}

type M = StrModel;
const OK: u32 = sys::fmi2Status_fmi2OK;
const ERROR: u32 = sys::fmi2Status_fmi2Error;
const VR_GAIN: u32 = 0;
const VR_LINE1: u32 = 1;
const VR_LINE2: u32 = 2;
const VR_LABEL: u32 = 3;
const VR_NOTE: u32 = 4;
const VR_Y: u32 = 5;
const VR_SUMMARY: u32 = 6;

/// An instance with the logger (`logCalls` on when `log_calls`), not yet set up.
fn instantiate(log_calls: bool) -> sys::fmi2Component {
    capture_log();
    let cb = sys::fmi2CallbackFunctions {
        logger: Some(sys::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let name = CString::new("strings1").unwrap();
    let guid = CString::new(adcs_fmi2::model_description::guid(&M::info(), &ffi::declarations::<M>())).unwrap();
    // the callbacks are copied at fmi2Instantiate
    let c = unsafe { ffi::instantiate::<M>(name.as_ptr(), 1, guid.as_ptr(), null(), &cb, 0, log_calls as i32) };
    assert!(!c.is_null());
    take_lines();
    c
}

fn init(c: sys::fmi2Component) {
    unsafe {
        assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
    }
}

/// `fmi2SetString` of one value given as bytes (a NUL is appended).
fn set_bytes(c: sys::fmi2Component, vr: u32, bytes: &[u8]) -> u32 {
    let text = CString::new(bytes).expect("no NUL in a test value");
    let p = text.as_ptr();
    unsafe { ffi::set_string::<M>(c, &vr, 1, &p) }
}

fn set_str(c: sys::fmi2Component, vr: u32, text: &str) -> u32 {
    set_bytes(c, vr, text.as_bytes())
}

/// `fmi2GetString` of one value, copied.
fn get_str(c: sys::fmi2Component, vr: u32) -> String {
    let mut p: sys::fmi2String = null();
    unsafe {
        assert_eq!(ffi::get_string::<M>(c, &vr, 1, &mut p), OK, "fmi2GetString vr {vr}");
        CStr::from_ptr(p).to_str().unwrap().to_string()
    }
}

fn get_real(c: sys::fmi2Component, vr: u32) -> f64 {
    let mut x = f64::NAN;
    unsafe { assert_eq!(ffi::get_real::<M>(c, &vr, 1, &mut x), OK) };
    x
}

/// The error lines logged since the last call contain `want`.
fn assert_logged(want: &str) {
    let lines = take_lines();
    assert!(lines.iter().any(|l| l.contains(want)), "no line with\n  {want}\nin\n  {lines:#?}");
}

unsafe fn instance<'a>(c: sys::fmi2Component) -> &'a mut Instance<M> {
    &mut *(c as *mut Instance<M>)
}

/// A serialised copy of the current state of `c`.
fn serialised_state(c: sys::fmi2Component) -> Vec<u8> {
    unsafe {
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<M>(c, s, &mut size), OK);
        let mut buf = vec![0u8; size];
        assert_eq!(ffi::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr() as *mut c_char, size), OK);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut s), OK);
        buf
    }
}

/// `fmi2DeSerializeFMUstate` of `bytes` and, when it is accepted, `fmi2SetFMUstate` of it.
fn restore_serialised(c: sys::fmi2Component, bytes: &[u8]) -> u32 {
    unsafe {
        let mut s: sys::fmi2FMUstate = null_mut();
        let st = ffi::deserialize_fmu_state::<M>(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s);
        if st != OK {
            return st;
        }
        let st = ffi::set_fmu_state::<M>(c, s);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut s), OK);
        st
    }
}

#[test]
fn start_values_come_from_the_parameters_default_and_the_table() {
    adcs_fmi2::check_table::<Vars>();
    let d = ffi::declarations::<M>();
    let starts: Vec<Option<Start>> = d.vars.iter().map(|v| v.start.clone()).collect();
    assert_eq!(starts[1], Some(Start::String(DEFAULT_LINE1.into())));
    assert_eq!(starts[2], Some(Start::String("".into())));
    assert_eq!(starts[3], Some(Start::String("idle".into())));
    assert_eq!(starts[6], None);
    assert_eq!(adcs_fmi2::params_from_named::<M>(&[]), Ok(StrParams::default()));
    let c = instantiate(false);
    init(c);
    assert_eq!(get_str(c, VR_LINE1), DEFAULT_LINE1);
    assert_eq!(get_str(c, VR_LINE2), "");
    assert_eq!(get_str(c, VR_LABEL), "idle");
    assert_eq!(get_str(c, VR_NOTE), "a <note> & \"quotes\" 'too'");
    assert_eq!(get_str(c, VR_SUMMARY), "00005, label idle");
    unsafe { ffi::free_instance::<M>(c) };
}

#[test]
fn strings_set_before_initialisation_reach_the_model_and_come_back() {
    assert_eq!((ISS_LINE1.len(), ISS_LINE2.len()), (69, 69));
    let c = instantiate(false);
    unsafe {
        let vrs = [VR_LINE1, VR_LINE2, VR_LABEL];
        let texts: Vec<CString> = [ISS_LINE1, ISS_LINE2, "ïnstance ☃"].map(|t| CString::new(t).unwrap()).into();
        let ptrs: Vec<sys::fmi2String> = texts.iter().map(|t| t.as_ptr()).collect();
        assert_eq!(ffi::set_string::<M>(c, vrs.as_ptr(), 3, ptrs.as_ptr()), OK);
        assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        // in initialization mode the outputs are computed from the values set
        assert_eq!(get_str(c, VR_SUMMARY), "25544, label ïnstance ☃");
        assert_eq!(set_str(c, VR_LINE1, ""), OK);
        assert_eq!(get_str(c, VR_SUMMARY), "no TLE, label ïnstance ☃");
        assert_eq!(set_str(c, VR_LINE1, ISS_LINE1), OK);
        assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
        let mut out = [null(); 3];
        assert_eq!(ffi::get_string::<M>(c, vrs.as_ptr(), 3, out.as_mut_ptr()), OK);
        let got: Vec<&str> = out.iter().map(|&p| CStr::from_ptr(p).to_str().unwrap()).collect();
        assert_eq!(got, [ISS_LINE1, ISS_LINE2, "ïnstance ☃"]);
        // an input any time it may be set; the step sees it
        assert_eq!(set_str(c, VR_LABEL, ""), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 0), OK);
        assert_eq!(get_str(c, VR_SUMMARY), "25544, label ");
        assert_eq!(get_real(c, VR_Y), 0.1);
        // fmi2Reset: the start values again
        assert_eq!(ffi::reset::<M>(c), OK);
        init(c);
        assert_eq!((get_str(c, VR_LINE1), get_str(c, VR_LABEL)), (DEFAULT_LINE1.to_string(), "idle".to_string()));
        // no value: fmi2OK, nothing read
        assert_eq!(ffi::set_string::<M>(c, null(), 0, null()), OK);
        assert_eq!(ffi::get_string::<M>(c, null(), 0, null_mut()), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn refused_strings_answer_error_with_a_message_naming_the_variable_the_value_and_what_is_allowed() {
    /// What is refused, the call that must answer fmi2Error, the message it must log.
    type Refusal = (&'static str, Box<dyn Fn(sys::fmi2Component) -> u32>, String);
    let refusals: Vec<Refusal> = vec![
        (
            "wrong type",
            Box::new(|c| set_str(c, VR_GAIN, "1")),
            "fmi2SetString: value reference 0 is Real \"gain\", not a String variable".into(),
        ),
        (
            "a Real setter on a String",
            Box::new(|c| unsafe { ffi::set_real::<M>(c, &VR_LABEL, 1, &1.0) }),
            "fmi2SetReal: value reference 3 is String \"label\", not a Real variable".into(),
        ),
        (
            "unknown value reference",
            Box::new(|c| set_str(c, 7, "x")),
            "fmi2SetString: unknown value reference 7; this FMU has value references 0..6".into(),
        ),
        (
            "null value array",
            Box::new(|c| unsafe { ffi::set_string::<M>(c, &VR_LABEL, 1, null()) }),
            "fmi2SetString: null array pointer with nvr = 1".into(),
        ),
        (
            "null value reference array",
            Box::new(|c| {
                init(c);
                unsafe { ffi::get_string::<M>(c, null(), 1, [null(); 1].as_mut_ptr()) }
            }),
            "fmi2GetString: null array pointer with nvr = 1".into(),
        ),
        (
            "null string",
            Box::new(|c| unsafe {
                let a = CString::new("a").unwrap();
                ffi::set_string::<M>(c, [VR_LABEL, VR_LINE2].as_ptr(), 2, [a.as_ptr(), null()].as_ptr())
            }),
            "fmi2SetString: value[1] for \"tle_line2\" (vr 2) is a null pointer; a String value is a NUL-terminated \
             string (\"\" for an empty one)"
                .into(),
        ),
        (
            "not UTF-8",
            Box::new(|c| set_bytes(c, VR_LABEL, b"ab\xffc")),
            "fmi2SetString: \"label\" = \"ab\u{fffd}c\" refused: not valid UTF-8 from byte 2 on; a String value is \
             UTF-8 text"
                .into(),
        ),
        (
            "too long",
            Box::new(|c| set_bytes(c, VR_LABEL, &[b'x'; MAX_STRING_BYTES + 1])),
            format!(
                "fmi2SetString: \"label\" = \"{}\"… (4097 bytes) refused: 4097 bytes; a String value is at most 4096 \
                 bytes",
                "x".repeat(80)
            ),
        ),
        (
            "refused by the model",
            Box::new(|c| set_str(c, VR_LINE1, "1 25544U")),
            "fmi2SetString: \"tle_line1\" = \"1 25544U\" refused: a TLE line 1 is empty (no TLE) or 69 characters \
             starting with \"1 \"; this one has 8"
                .into(),
        ),
        (
            "refused by the model, long",
            Box::new(|c| set_str(c, VR_LINE2, &ISS_LINE2.repeat(2))),
            format!(
                "fmi2SetString: \"tle_line2\" = \"{}\"… (138 bytes) refused: a TLE line 2 is empty (no TLE) or 69 \
                 characters starting with \"2 \"; this one has 138",
                &ISS_LINE2.repeat(2)[..80]
            ),
        ),
        (
            "a local",
            Box::new(|c| set_str(c, VR_NOTE, "x")),
            "fmi2SetString: \"note\" (vr 4, causality local) cannot be set in state Instantiated: only parameters \
             and inputs can be set"
                .into(),
        ),
        (
            "an output",
            Box::new(|c| set_str(c, VR_SUMMARY, "x")),
            "fmi2SetString: \"summary\" (vr 6, causality output) cannot be set in state Instantiated".into(),
        ),
    ];
    for (what, call, message) in refusals {
        let c = instantiate(false);
        assert_eq!(call(c), ERROR, "{what}");
        assert_logged(&message);
        // the error state, as for every refusal
        assert_eq!(set_str(c, VR_LABEL, "ok"), ERROR, "{what}: the error state");
        unsafe { ffi::free_instance::<M>(c) };
    }
    // at the limit and the model's own values: taken
    let c = instantiate(false);
    assert_eq!(set_bytes(c, VR_LABEL, &[b'x'; MAX_STRING_BYTES]), OK);
    assert_eq!(set_str(c, VR_LINE1, ISS_LINE1), OK);
    assert_eq!(set_str(c, VR_LINE2, ""), OK);
    init(c);
    assert_eq!(get_str(c, VR_LABEL).len(), MAX_STRING_BYTES);
    unsafe { ffi::free_instance::<M>(c) };
}

#[test]
fn a_string_parameter_cannot_be_set_after_initialisation_an_input_can() {
    let c = instantiate(false);
    init(c);
    assert_eq!(set_str(c, VR_LABEL, "stepping"), OK);
    assert_eq!(set_str(c, VR_LINE1, ISS_LINE1), ERROR);
    assert_logged(
        "fmi2SetString: \"tle_line1\" (vr 1, causality parameter) cannot be set in state StepComplete: a parameter \
         can be set only before fmi2ExitInitializationMode",
    );
    unsafe {
        assert_eq!(ffi::reset::<M>(c), OK);
        init(c);
        assert_eq!(ffi::terminate::<M>(c), OK);
        assert_eq!(set_str(c, VR_LABEL, "x"), ERROR);
        assert_logged("fmi2SetString: illegal call sequence: called in state Terminated");
        ffi::free_instance::<M>(c);
    }
}

/// FMI 2.0: the strings `fmi2GetString` hands out may be reused by its next call; here they stay
/// valid (and unchanged) until then, whatever else is called in between.
#[test]
fn get_string_pointers_stay_valid_until_the_next_get_string() {
    let c = instantiate(false);
    init(c);
    unsafe {
        let vrs = [VR_LABEL, VR_LINE1, VR_LABEL];
        let mut first = [null(); 3];
        assert_eq!(ffi::get_string::<M>(c, vrs.as_ptr(), 3, first.as_mut_ptr()), OK);
        assert_eq!(set_str(c, VR_LABEL, "changed"), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 0), OK);
        let _ = get_real(c, VR_Y);
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut s), OK);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut s), OK);
        let read = |ps: &[sys::fmi2String]| -> Vec<String> {
            ps.iter().map(|&p| CStr::from_ptr(p).to_str().unwrap().to_string()).collect()
        };
        assert_eq!(read(&first), ["idle", DEFAULT_LINE1, "idle"]);
        let mut second = [null(); 3];
        assert_eq!(ffi::get_string::<M>(c, vrs.as_ptr(), 3, second.as_mut_ptr()), OK);
        assert_eq!(read(&second), ["changed", DEFAULT_LINE1, "changed"]);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn fmu_states_carry_the_strings() {
    let c = instantiate(false);
    unsafe {
        assert_eq!(set_str(c, VR_LINE1, ISS_LINE1), OK);
        assert_eq!(set_str(c, VR_LINE2, ISS_LINE2), OK);
        init(c);
        assert_eq!(set_str(c, VR_LABEL, "saved"), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 0), OK);
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut s), OK);
        let bytes = serialised_state(c);
        assert_eq!(&bytes[8..10], &3u16.to_le_bytes(), "format version 3");
        assert_eq!(set_str(c, VR_LABEL, "later"), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.1, 0.1, 0), OK);
        assert_eq!(get_str(c, VR_SUMMARY), "25544, label later");
        assert_eq!(ffi::set_fmu_state::<M>(c, s), OK);
        assert_eq!((get_str(c, VR_LABEL), get_str(c, VR_SUMMARY)), ("saved".into(), "25544, label saved".into()));
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut s), OK);
        ffi::free_instance::<M>(c);

        // another instance (another process would do the same) restores the serialised strings
        let c2 = instantiate(false);
        init(c2);
        assert_eq!(restore_serialised(c2, &bytes), OK);
        let got = [VR_LINE1, VR_LINE2, VR_LABEL, VR_SUMMARY].map(|vr| get_str(c2, vr));
        assert_eq!(got, [ISS_LINE1, ISS_LINE2, "saved", "25544, label saved"]);
        assert_eq!(get_real(c2, VR_Y), 0.1);
        assert_eq!(ffi::do_step::<M>(c2, 0.1, 0.1, 0), OK);
        ffi::free_instance::<M>(c2);
    }
}

/// A serialised state with its CRC-32 recomputed over altered strings: a TLE line the model's
/// `check_string` refuses and bytes that are not UTF-8 are refused, as the setter refuses them.
#[test]
fn a_forged_state_is_checked_like_the_string_setter() {
    let c = instantiate(false);
    assert_eq!(set_str(c, VR_LINE1, ISS_LINE1), OK);
    init(c);
    let bytes = serialised_state(c);
    let pos = bytes.windows(ISS_LINE1.len()).position(|w| w == ISS_LINE1.as_bytes()).expect("the TLE in the state");
    let forge = |k: usize, b: u8| {
        let mut d = bytes.clone();
        d[pos + k] = b;
        let crc = crc32(&d[14..]);
        d[10..14].copy_from_slice(&crc.to_le_bytes());
        d
    };
    assert_eq!(restore_serialised(c, &forge(5, b'9')), OK, "another valid line 1");
    let mut other_line1 = ISS_LINE1.to_string();
    other_line1.replace_range(5..6, "9");
    assert_eq!(get_str(c, VR_LINE1), other_line1);
    assert_eq!(restore_serialised(c, &forge(0, b'2')), ERROR);
    assert_logged(
        "fmi2DeSerializeFMUstate: state refused: \"tle_line1\" = \"2 25544U 98067A   08264.51782528 -.00002182  00000-0 \
         -11606-4 0  2927\" refused: a TLE line 1 is empty (no TLE) or 69 characters starting with \"1 \"; this one \
         has 69",
    );
    unsafe { assert_eq!(ffi::reset::<M>(c), OK) };
    init(c);
    assert_eq!(restore_serialised(c, &forge(3, 0xff)), ERROR);
    assert_logged("fmi2DeSerializeFMUstate: serialised FMU state is corrupt");
    unsafe { ffi::free_instance::<M>(c) };
}

/// What `fmi2SetFMUstate` checks of the strings of a state before the model sees it: their
/// count, their length and the model's check.
#[test]
fn check_snapshot_refuses_a_string_table_of_another_size_and_strings_too_long() {
    let c = instantiate(false);
    init(c);
    let inst = unsafe { instance(c) };
    let good = inst.snapshot().unwrap();
    assert_eq!(inst.check_snapshot(&good), Ok(()));
    let mut fewer = good.clone();
    fewer.values.string.pop();
    assert_eq!(
        inst.check_snapshot(&fewer),
        Err("the state's value table does not match this FMU: it has 2, 0, 0, 4 Real, Integer, Boolean and String \
             values, this FMU 2, 0, 0, 5"
            .into())
    );
    let mut long = good.clone();
    long.values.string[2] = "y".repeat(MAX_STRING_BYTES + 1);
    let e = inst.check_snapshot(&long).unwrap_err();
    assert!(
        e.starts_with("\"label\" = \"yyyy") && e.ends_with("refused: 4097 bytes; a String value is at most 4096 bytes")
    );
    let mut nul = good.clone();
    nul.values.string[2] = "a\0b".into();
    assert_eq!(
        inst.check_snapshot(&nul),
        Err("\"label\" = \"a\\0b\" refused: NUL character at byte 1; a String value has none".into())
    );
    // a String output or local is the model's: not checked
    let mut output = good;
    output.values.string[4] = "z".repeat(MAX_STRING_BYTES + 1);
    assert_eq!(inst.check_snapshot(&output), Ok(()));
    unsafe { ffi::free_instance::<M>(c) };
}

#[test]
fn log_calls_lines_quote_the_strings_and_cut_long_ones_short() {
    let c = instantiate(true);
    unsafe {
        let a = CString::new("a \"b\"").unwrap();
        let long = CString::new("z".repeat(200)).unwrap();
        let vrs = [VR_LABEL, VR_LINE1];
        assert_eq!(ffi::set_string::<M>(c, vrs.as_ptr(), 2, [a.as_ptr(), null()].as_ptr()), ERROR);
        let lines = take_lines();
        assert_eq!(lines[0], "fmi2SetString(nvr = 2, vr = [3, 1], value = [\"a \\\"b\\\"\", (null)])");
        assert_eq!(ffi::reset::<M>(c), OK);
        take_lines();
        assert_eq!(ffi::set_string::<M>(c, &VR_LABEL, 1, &long.as_ptr()), OK);
        assert_eq!(
            take_lines(),
            [format!("fmi2SetString(nvr = 1, vr = [3], value = [\"{}\"… (200 bytes)])", "z".repeat(80))]
        );
        init(c);
        take_lines();
        let mut out = [null(); 2];
        assert_eq!(ffi::get_string::<M>(c, [VR_LINE2, VR_SUMMARY].as_ptr(), 2, out.as_mut_ptr()), OK);
        assert_eq!(
            take_lines(),
            [
                "fmi2GetString(nvr = 2, vr = [2, 6])".to_string(),
                format!(
                    "fmi2GetString: value = [\"\", \"00005, label {}\"… ({} bytes)]",
                    "z".repeat(80 - "00005, label ".len()),
                    "00005, label ".len() + 200
                ),
            ]
        );
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn named_strings_fill_the_params_with_the_setters_checks() {
    use adcs_fmi2::params_from_named;
    use adcs_fmi2::NamedValue::{Real, String as Text};
    let p = params_from_named::<M>(&[("tle_line1", Text(ISS_LINE1.into())), ("tle_line2", Text(ISS_LINE2.into()))]);
    let want = StrParams { gain: 1.0, tle: TleParams { line1: ISS_LINE1.into(), line2: ISS_LINE2.into() } };
    assert_eq!(p, Ok(want));
    let refused = |name, value| params_from_named::<M>(&[(name, value)]).unwrap_err();
    assert_eq!(
        refused("tle_line1", Text("1 2".into())),
        "\"tle_line1\" = \"1 2\" refused: a TLE line 1 is empty (no TLE) or 69 characters starting with \"1 \"; this \
         one has 3"
    );
    assert_eq!(refused("tle_line1", Real(1.0)), "\"tle_line1\" = 1 refused: the variable is String, the value Real");
    assert_eq!(refused("gain", Text("2".into())), "\"gain\" = \"2\" refused: the variable is Real, the value String");
    assert_eq!(
        refused("label", Text("x".into())),
        "\"label\" = \"x\" refused: it has causality input; only parameters can be given"
    );
    assert!(refused("tle_line2", Text("2".repeat(5000)))
        .ends_with("refused: 5000 bytes; a String value is at most 4096 bytes"));
    assert_eq!(
        refused("tle_line2", Text("a\0".into())),
        "\"tle_line2\" = \"a\\0\" refused: NUL character at byte 1; a String value has none"
    );
}

#[test]
fn the_model_description_declares_the_strings() {
    let d = ffi::declarations::<M>();
    let xml = adcs_fmi2::model_description::generate(&M::info(), &d);
    let doc = roxmltree::Document::parse(&xml).expect("the model description parses");
    let var = |name: &str| {
        doc.descendants().find(|n| n.has_tag_name("ScalarVariable") && n.attribute("name") == Some(name)).unwrap()
    };
    let attrs = |name: &str| {
        let sv = var(name);
        let t = sv.children().find(|c| c.is_element()).unwrap();
        let a = |n: &roxmltree::Node, k| n.attribute(k).map(str::to_string);
        (
            t.tag_name().name().to_string(),
            a(&sv, "causality"),
            a(&sv, "variability"),
            a(&sv, "initial"),
            a(&t, "start"),
            t.attributes().count(),
        )
    };
    let some = |s: &str| Some(s.to_string());
    let string = "String".to_string();
    assert_eq!(
        attrs("tle_line1"),
        (string.clone(), some("parameter"), some("fixed"), some("exact"), some(DEFAULT_LINE1), 1)
    );
    assert_eq!(attrs("tle_line2"), (string.clone(), some("parameter"), some("fixed"), some("exact"), some(""), 1));
    assert_eq!(attrs("label"), (string.clone(), some("input"), some("discrete"), None, some("idle"), 1));
    let note = "a <note> & \"quotes\" 'too'";
    assert_eq!(attrs("note"), (string.clone(), some("local"), some("discrete"), some("exact"), some(note), 1));
    assert_eq!(attrs("summary"), (string, some("output"), some("discrete"), some("calculated"), None, 0));
    assert!(xml.contains(r#"<String start="a &lt;note&gt; &amp; &quot;quotes&quot; &apos;too&apos;"/>"#), "{xml}");
    assert!(xml.contains(&format!(
        "<ScalarVariable name=\"tle_line1\" valueReference=\"1\" description=\"TLE line 1 (empty: no TLE)\" \
         causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n      <String start=\"{DEFAULT_LINE1}\"/>"
    )));
    // the String parameters are knowns of the initial unknowns, like every parameter
    let summary_deps = doc
        .descendants()
        .filter(|n| n.has_tag_name("Unknown") && n.attribute("index") == Some("7"))
        .map(|n| n.attribute("dependencies").unwrap().to_string())
        .collect::<Vec<_>>();
    assert_eq!(summary_deps, ["", "1 2 3"]);
    // the GUID follows the String start values too
    let mut other = ffi::declarations::<M>();
    other.vars[1].start = Some(Start::String(ISS_LINE1.into()));
    assert_ne!(
        adcs_fmi2::model_description::guid(&M::info(), &other),
        adcs_fmi2::model_description::guid(&M::info(), &d)
    );
}

/// A String declaration with a unit, a min or a start value the model description cannot carry
/// exactly is refused when the table is declared.
#[test]
fn string_declarations_without_numeric_attributes_and_with_text_starts() {
    use adcs_fmi2::{Attr, Causality, Declarations};
    let declare = |start: &'static str, attr: Attr| {
        std::panic::catch_unwind(move || {
            let mut d = Declarations::default();
            let _: Str = d.declare("s", Causality::Input, Some(vec![Start::String(start.into())]), attr, "");
        })
        .map_err(|p| p.downcast_ref::<String>().cloned().unwrap_or_default())
    };
    assert_eq!(declare("fine", Attr::default()), Ok(()));
    assert_eq!(
        declare("x", Attr::default().min(0.0)),
        Err("s: a String variable has no unit, display unit, min or max".into())
    );
    assert_eq!(
        declare("a\nb", Attr::default()),
        Err("s: start value \"a\\nb\" refused: at most 4096 bytes and no control characters".into())
    );
}

/// CRC-32 (IEEE), as the layer's state format uses it.
fn crc32(d: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in d {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}
