//! The export layer driven through its C entry points with a toy model: null pointers,
//! state-machine refusals, a panic inside the model (must become fmi2Fatal, never an abort),
//! FMU-state round trips, and instances on other threads.

use adcs_fmi2::ffi;
use adcs_fmi2::fmi_sys::fmi2 as sys;
use adcs_fmi2::{InstantiateContext, Log, Model, ModelInfo, Real, Values, VarTable};
use std::ffi::CString;
use std::ptr::null_mut;

mod common;
use common::{capture_log, take_lines};

/// What the parameters fill (the model reads its values directly; the table is tested below).
#[derive(Debug, PartialEq, serde::Serialize)]
struct ToyParams {
    gain: f64,
    panic_at: f64,
    mode: Mode,
}

impl Default for ToyParams {
    fn default() -> Self {
        ToyParams { gain: 2.0, panic_at: -1.0, mode: Mode::Hold }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
enum Mode {
    Hold,
    Add,
}

fn mode(code: i32) -> Result<Mode, String> {
    adcs_fmi2::choose(code, &[(Mode::Hold, "hold"), (Mode::Add, "add")])
}

adcs_fmi2::variables! {
    struct Vars;
    params p: ToyParams;
    outputs state: &f64;
    gain: Real = "gain", Parameter(p.gain) unit "1" min 0.0 max 10.0, "gain";
    panic_at: Real = "panic_at", Parameter(p.panic_at) unit "s", "panic when t reaches this";
    u: Real = "u", Input(start 1.0) unit "1", "input";
    y: Real = "y", Output(*state) unit "1", "state";
    mode: adcs_fmi2::Int = "mode", Parameter(p.mode via mode, start 0) min 0 max 1, "0 hold, 1 add";
}

/// y(t+h) = y(t) + gain·u·h; panics when t reaches `panic_at` (> 0).
struct Toy {
    y: f64,
}

impl Model for Toy {
    type Vars = Vars;
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "toy",
            description: "integrator",
            version: "1",
            default_step_s: 0.1,
            default_stop_s: 1.0,
        }
    }
    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Toy { y: 0.0 })
    }
    fn setup(&mut self, v: &Vars, values: &mut Values, _t: f64, _log: &mut Log) -> Result<(), String> {
        self.y = 0.0;
        v.write_outputs(values, &self.y);
        Ok(())
    }
    fn do_step(&mut self, v: &Vars, values: &mut Values, t: f64, h: f64, _log: &mut Log) -> Result<(), String> {
        let p: f64 = values.get(v.panic_at);
        if p > 0.0 && t + 1e-12 >= p {
            panic!("toy model panics at t = {t}");
        }
        self.y += values.get::<_, f64>(v.gain) * values.get::<_, f64>(v.u) * h;
        v.write_outputs(values, &self.y);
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

const OK: u32 = sys::fmi2Status_fmi2OK;
const ERROR: u32 = sys::fmi2Status_fmi2Error;
const FATAL: u32 = sys::fmi2Status_fmi2Fatal;

fn guid() -> CString {
    let d = ffi::declarations::<Toy>();
    CString::new(adcs_fmi2::model_description::guid(&Toy::info(), &d)).unwrap()
}

fn callbacks() -> sys::fmi2CallbackFunctions {
    sys::fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

/// A thin wrapper so that the instance pointer can cross threads in the test.
struct Handle(sys::fmi2Component);
unsafe impl Send for Handle {}
impl Handle {
    fn into_inner(self) -> sys::fmi2Component {
        self.0
    }
}

fn instantiate(cb: &sys::fmi2CallbackFunctions) -> sys::fmi2Component {
    let name = CString::new("toy1").unwrap();
    let g = guid();
    unsafe {
        ffi::instantiate::<Toy>(name.as_ptr(), sys::fmi2Type_fmi2CoSimulation, g.as_ptr(), std::ptr::null(), cb, 0, 0)
    }
}

fn init(c: sys::fmi2Component) {
    unsafe {
        assert_eq!(ffi::setup_experiment::<Toy>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<Toy>(c), OK);
        assert_eq!(ffi::exit_initialization_mode::<Toy>(c), OK);
    }
}

fn get(c: sys::fmi2Component, vr: u32) -> f64 {
    let mut v = 0.0;
    unsafe { assert_eq!(ffi::get_real::<Toy>(c, &vr, 1, &mut v), OK) };
    v
}

#[test]
fn null_instance_and_null_arrays_are_errors_not_crashes() {
    unsafe {
        assert_eq!(ffi::do_step::<Toy>(null_mut(), 0.0, 0.1, 0), ERROR);
        assert_eq!(ffi::get_real::<Toy>(null_mut(), std::ptr::null(), 0, null_mut()), ERROR);
        ffi::free_instance::<Toy>(null_mut());
        assert!(ffi::instantiate::<Toy>(
            std::ptr::null(),
            1,
            std::ptr::null(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        let cb = callbacks();
        let c = instantiate(&cb);
        assert!(!c.is_null());
        init(c);
        assert_eq!(ffi::get_real::<Toy>(c, std::ptr::null(), 2, null_mut()), ERROR);
        ffi::free_instance::<Toy>(c);
    }
}

#[test]
fn wrong_guid_and_model_exchange_are_refused() {
    let cb = callbacks();
    let name = CString::new("x").unwrap();
    let bad = CString::new("{nope}").unwrap();
    let g = guid();
    unsafe {
        assert!(ffi::instantiate::<Toy>(name.as_ptr(), 1, bad.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        assert!(ffi::instantiate::<Toy>(
            name.as_ptr(),
            sys::fmi2Type_fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0
        )
        .is_null());
    }
}

#[test]
fn a_panic_in_the_model_becomes_fatal_and_free_still_works() {
    let cb = callbacks();
    let c = instantiate(&cb);
    unsafe {
        let vr_panic = 1u32;
        let t = 0.25;
        assert_eq!(ffi::set_real::<Toy>(c, &vr_panic, 1, &t), OK);
        init(c);
        assert_eq!(ffi::do_step::<Toy>(c, 0.0, 0.1, 0), OK);
        assert_eq!(ffi::do_step::<Toy>(c, 0.1, 0.1, 0), OK);
        assert_eq!(ffi::do_step::<Toy>(c, 0.2, 0.1, 0), OK); // t = 0.2 < 0.25
        assert_eq!(ffi::do_step::<Toy>(c, 0.30000000000000004, 0.1, 0), FATAL);
        // in the fatal state everything but fmi2FreeInstance is refused
        let mut v = 0.0;
        let vr_y = 3u32;
        assert_eq!(ffi::get_real::<Toy>(c, &vr_y, 1, &mut v), FATAL);
        assert_eq!(ffi::reset::<Toy>(c), FATAL);
        ffi::free_instance::<Toy>(c);
    }
}

#[test]
fn values_out_of_range_and_illegal_sets_are_refused() {
    let cb = callbacks();
    let c = instantiate(&cb);
    unsafe {
        let vr_gain = 0u32;
        assert_eq!(ffi::set_real::<Toy>(c, &vr_gain, 1, &11.0), ERROR);
        assert_eq!(ffi::reset::<Toy>(c), OK);
        init(c);
        // a parameter after initialisation, an output at any time
        assert_eq!(ffi::set_real::<Toy>(c, &vr_gain, 1, &1.0), ERROR);
        ffi::free_instance::<Toy>(c);
        let c = instantiate(&cb);
        init(c);
        let vr_y = 3u32;
        assert_eq!(ffi::set_real::<Toy>(c, &vr_y, 1, &1.0), ERROR);
        ffi::free_instance::<Toy>(c);
    }
}

#[test]
fn state_round_trip_and_serialisation() {
    let cb = callbacks();
    let c = instantiate(&cb);
    init(c);
    unsafe {
        assert_eq!(ffi::do_step::<Toy>(c, 0.0, 0.1, 0), OK);
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::get_fmu_state::<Toy>(c, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<Toy>(c, s, &mut size), OK);
        let mut buf = vec![0 as std::ffi::c_char; size];
        assert_eq!(ffi::serialize_fmu_state::<Toy>(c, s, buf.as_mut_ptr(), size), OK);
        assert_eq!(ffi::do_step::<Toy>(c, 0.1, 0.1, 0), OK);
        let y2 = get(c, 3);
        let mut s2: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::deserialize_fmu_state::<Toy>(c, buf.as_ptr(), size, &mut s2), OK);
        assert_eq!(ffi::set_fmu_state::<Toy>(c, s2), OK);
        assert_eq!(get(c, 3), 0.2);
        assert_eq!(ffi::do_step::<Toy>(c, 0.1, 0.1, 0), OK);
        assert_eq!(get(c, 3).to_bits(), y2.to_bits());
        assert_eq!(ffi::free_fmu_state::<Toy>(c, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(ffi::free_fmu_state::<Toy>(c, &mut s2), OK);
        // a truncated buffer is refused
        let mut s3: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::deserialize_fmu_state::<Toy>(c, buf.as_ptr(), size / 2, &mut s3), ERROR);
        ffi::free_instance::<Toy>(c);
    }
}

#[test]
fn instances_move_between_threads() {
    let cb = Box::new(callbacks());
    let handles: Vec<Handle> = (0..4).map(|_| Handle(instantiate(&cb))).collect();
    let joins: Vec<_> = handles
        .into_iter()
        .map(|h| {
            std::thread::spawn(move || {
                let c = h.into_inner();
                init(c);
                let mut t = 0.0;
                for _ in 0..100 {
                    unsafe { assert_eq!(ffi::do_step::<Toy>(c, t, 0.01, 0), OK) };
                    t += 0.01;
                }
                let y = get(c, 3);
                unsafe { ffi::free_instance::<Toy>(c) };
                y
            })
        })
        .collect();
    let ys: Vec<f64> = joins.into_iter().map(|j| j.join().unwrap()).collect();
    assert!(ys.iter().all(|y| y.to_bits() == ys[0].to_bits()));
    assert!((ys[0] - 2.0).abs() < 1e-12);
}

#[test]
fn the_table_declares_in_order_and_fills_the_params() {
    adcs_fmi2::check_table::<Vars>();
    let d = ffi::declarations::<Toy>();
    let names: Vec<&str> = d.vars.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["gain", "panic_at", "u", "y", "mode"]);
    assert_eq!((d.vars[0].min, d.vars[0].max, d.vars[4].max), (Some(0.0), Some(10.0), Some(1.0)));
    assert!(d.vars[3].start.is_none());
    let mut decl = adcs_fmi2::Declarations::default();
    let v = Vars::declare(&mut decl);
    let mut values = decl.initial_values();
    values.set(v.mode, &1);
    values.set(v.gain, &3.5);
    assert_eq!(v.read_params(&values), Ok(ToyParams { gain: 3.5, panic_at: -1.0, mode: Mode::Add }));
    values.set(v.mode, &2);
    assert_eq!(v.read_params(&values), Err("mode = 2 refused: allowed are 0 (hold) and 1 (add)".to_string()));
}

/// `params_from_named` starts from the start values, applies each value as the setter would
/// (conversions included: `mode` 1 is `Mode::Add`) and refuses what the setter refuses, and
/// anything that is not a parameter, with the variable, the value and what is allowed.
#[test]
fn named_values_fill_the_params_with_the_setters_checks() {
    use adcs_fmi2::params_from_named;
    use adcs_fmi2::NamedValue::{Boolean, Integer, Real};
    assert_eq!(params_from_named::<Toy>(&[]), Ok(ToyParams::default()));
    let p = params_from_named::<Toy>(&[("gain", Real(3.5)), ("mode", Integer(1)), ("gain", Real(4.0))]);
    assert_eq!(p, Ok(ToyParams { gain: 4.0, panic_at: -1.0, mode: Mode::Add }));
    let refused = |name, value| params_from_named::<Toy>(&[(name, value)]).unwrap_err();
    assert_eq!(
        refused("gian", Real(1.0)),
        "\"gian\" = 1 refused: toy has no variable of that name (see its modelDescription.xml for the names)"
    );
    assert_eq!(refused("gain", Real(11.0)), "\"gain\" = 11 1 refused: allowed range is [0, 10] 1");
    assert_eq!(refused("gain", Real(f64::NAN)), "\"gain\" = NaN refused: the value must be a finite number");
    assert_eq!(refused("mode", Integer(2)), "\"mode\" = 2 refused: allowed range is [0, 1]");
    assert_eq!(refused("gain", Integer(1)), "\"gain\" = 1 refused: the variable is Real, the value Integer");
    assert_eq!(refused("mode", Boolean(true)), "\"mode\" = true refused: the variable is Integer, the value Boolean");
    assert_eq!(refused("u", Real(2.0)), "\"u\" = 2 refused: it has causality input; only parameters can be given");
    assert_eq!(refused("y", Real(2.0)), "\"y\" = 2 refused: it has causality output; only parameters can be given");
}

/// Issue 15, the output guard: y += gain·u·h (1e307 a step for u = 5e307) overflows to +inf
/// after about 18 steps; that step answers fmi2Error (never fmi2OK with a non-finite output)
/// and the instance is in the error state.
#[test]
fn a_non_finite_output_is_never_answered_ok() {
    let cb = callbacks();
    let c = instantiate(&cb);
    init(c);
    unsafe {
        let vr_u = 2u32;
        assert_eq!(ffi::set_real::<Toy>(c, &vr_u, 1, &5e307), OK);
        let (mut t, mut st, mut steps) = (0.0, OK, 0);
        while st == OK && steps < 40 {
            st = ffi::do_step::<Toy>(c, t, 0.1, 0);
            if st == OK {
                assert!(get(c, 3).is_finite());
            }
            t += 0.1;
            steps += 1;
        }
        assert_eq!((st, steps > 10), (ERROR, true));
        assert_eq!(ffi::do_step::<Toy>(c, t, 0.1, 0), ERROR); // the error state
        ffi::free_instance::<Toy>(c);
    }
}

/// Issue 15, minor defects: fmi2Booleans other than 0 and 1, noSetFMUStatePriorToCurrentPoint
/// other than 0 and 1, a startTime or stopTime beyond 1e8 s are refused; the status functions
/// answer fmi2Error in the error state.
#[test]
fn booleans_no_prior_start_times_and_status_in_the_error_state() {
    let cb = callbacks();
    unsafe {
        for (start, stop_defined, stop, want) in [(1e22, 0, 0.0, ERROR), (0.0, 1, 1e9, ERROR), (-1e8, 1, 1e8, OK)] {
            let c = instantiate(&cb);
            assert_eq!(ffi::setup_experiment::<Toy>(c, 0, 0.0, start, stop_defined, stop), want, "{start} {stop}");
            ffi::free_instance::<Toy>(c);
        }

        let c = instantiate(&cb);
        init(c);
        assert_eq!(ffi::do_step::<Toy>(c, 0.0, 0.1, 1), OK);
        assert_eq!(ffi::do_step::<Toy>(c, 0.1, 0.1, 2), ERROR);
        let mut t = -1.0;
        assert_eq!(ffi::get_real_status::<Toy>(c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t), ERROR);
        let mut b = 7;
        assert_eq!(ffi::get_boolean_status::<Toy>(c, sys::fmi2StatusKind_fmi2Terminated, &mut b), ERROR);
        assert_eq!(ffi::get_status::<Toy>(c, sys::fmi2StatusKind_fmi2DoStepStatus, "fmi2GetIntegerStatus"), ERROR);
        ffi::free_instance::<Toy>(c);
    }
}

/// A toy with a Boolean input: 2, -1 and 255 are refused, 0 and 1 taken.
mod booleans {
    use super::*;
    adcs_fmi2::variables! {
        struct BVars;
        params p: ();
        outputs state: &f64;
        flag: adcs_fmi2::Bool = "flag", Input(start false), "a flag";
        y: Real = "y", Output(*state) unit "1", "y";
    }
    struct B;
    impl Model for B {
        type Vars = BVars;
        fn info() -> ModelInfo {
            ModelInfo {
                model_identifier: "b",
                description: "b",
                version: "1",
                default_step_s: 0.1,
                default_stop_s: 1.0,
            }
        }
        fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
            Ok(B)
        }
        fn setup(&mut self, v: &BVars, values: &mut Values, _t: f64, _log: &mut Log) -> Result<(), String> {
            v.write_outputs(values, &0.0);
            Ok(())
        }
        fn do_step(&mut self, v: &BVars, values: &mut Values, _t: f64, _h: f64, _l: &mut Log) -> Result<(), String> {
            v.write_outputs(values, &0.0);
            Ok(())
        }
        fn save_state(&self) -> Result<Vec<u8>, String> {
            Ok(vec![])
        }
        fn restore_state(&mut self, _b: &[u8]) -> Result<(), String> {
            Ok(())
        }
    }

    #[test]
    fn booleans_other_than_0_and_1_are_refused() {
        let cb = callbacks();
        let d = ffi::declarations::<B>();
        let g = CString::new(adcs_fmi2::model_description::guid(&B::info(), &d)).unwrap();
        let name = CString::new("b").unwrap();
        for (x, want) in [(0, OK), (1, OK), (2, ERROR), (-1, ERROR), (255, ERROR)] {
            unsafe {
                let c = ffi::instantiate::<B>(name.as_ptr(), 1, g.as_ptr(), std::ptr::null(), &cb, 0, 0);
                assert_eq!(ffi::set_boolean::<B>(c, &0u32, 1, &x), want, "fmi2SetBoolean {x}");
                ffi::free_instance::<B>(c);
            }
        }
    }
}

/// Issue 15, states: a state is one of the instance's own (another instance's, a freed one
/// and foreign memory are refused without being read); fmi2FreeInstance frees those left.
#[test]
fn states_belong_to_their_instance_and_free_instance_frees_them() {
    let cb = callbacks();
    unsafe {
        let a = instantiate(&cb);
        let b = instantiate(&cb);
        init(a);
        init(b);
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::get_fmu_state::<Toy>(a, &mut s), OK);
        assert_eq!(ffi::set_fmu_state::<Toy>(b, s), ERROR); // not b's
        let mut s_b = s;
        assert_eq!(ffi::free_fmu_state::<Toy>(b, &mut s_b), ERROR);
        let mut junk = [0u64; 8];
        assert_eq!(ffi::set_fmu_state::<Toy>(a, junk.as_mut_ptr() as sys::fmi2FMUstate), ERROR);
        ffi::free_instance::<Toy>(b);
        let mut freed = s;
        let a2 = instantiate(&cb);
        assert_eq!(ffi::free_fmu_state::<Toy>(a2, &mut freed), ERROR);
        ffi::free_instance::<Toy>(a2);
        assert_eq!(ffi::set_fmu_state::<Toy>(a, s), OK);
        assert_eq!(ffi::free_fmu_state::<Toy>(a, &mut s), OK);
        assert!(s.is_null());
        let mut s2: sys::fmi2FMUstate = freed;
        assert_eq!(ffi::set_fmu_state::<Toy>(a, s2), ERROR); // freed
                                                             // states not freed by the importer go with the instance (checked for leaks by the
                                                             // count the instance keeps; the packaged FMUs' resident memory: tests/test_robustness.py)
        for _ in 0..3 {
            s2 = null_mut();
            assert_eq!(ffi::get_fmu_state::<Toy>(a, &mut s2), OK);
        }
        assert_eq!((*(a as *mut adcs_fmi2::instance::Instance<Toy>)).state_count(), 3);
        ffi::free_instance::<Toy>(a);
    }
}

/// A serialised state with its CRC-32 recomputed over an altered payload: the layer checks
/// the values as the setters do (gain = 11 > max 10 is refused, as fmi2SetReal refuses it).
#[test]
fn a_forged_state_with_a_valid_checksum_is_checked_like_the_setters() {
    let cb = callbacks();
    let c = instantiate(&cb);
    init(c);
    unsafe {
        let mut s: sys::fmi2FMUstate = null_mut();
        assert_eq!(ffi::get_fmu_state::<Toy>(c, &mut s), OK);
        let mut size = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<Toy>(c, s, &mut size), OK);
        let mut buf = vec![0u8; size];
        assert_eq!(ffi::serialize_fmu_state::<Toy>(c, s, buf.as_mut_ptr() as *mut std::ffi::c_char, size), OK);
        let pos = buf.windows(8).position(|w| w == 2.0f64.to_le_bytes()).expect("gain = 2 in the state");
        let forge = |x: f64| {
            let mut d = buf.clone();
            d[pos..pos + 8].copy_from_slice(&x.to_le_bytes());
            let crc = crc32fast_hash(&d[14..]);
            d[10..14].copy_from_slice(&crc.to_le_bytes());
            d
        };
        for (x, want) in [(3.0, OK), (11.0, ERROR), (f64::NAN, ERROR)] {
            let d = forge(x);
            let mut s2: sys::fmi2FMUstate = null_mut();
            let st = ffi::deserialize_fmu_state::<Toy>(c, d.as_ptr() as *const std::ffi::c_char, d.len(), &mut s2);
            assert_eq!(st, want, "gain = {x}");
            if st == OK {
                assert_eq!(ffi::set_fmu_state::<Toy>(c, s2), OK);
            } else {
                assert!(s2.is_null());
                assert_eq!(ffi::reset::<Toy>(c), OK);
                init(c);
            }
        }
        ffi::free_instance::<Toy>(c);
    }
}

/// CRC-32 (IEEE), as the layer's state format uses it.
fn crc32fast_hash(d: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in d {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// Issue 15: messages print huge and tiny doubles in `{:e}` form (not 300 digits); `logCalls`
/// logs each call with its arguments; the output guard's message names the variable, its
/// value and the time.
#[test]
fn messages_print_doubles_short_and_log_calls_have_their_arguments() {
    capture_log();
    let mut cb = callbacks();
    cb.logger = Some(adcs_fmi2::fmi_sys::fmi2::logger::callback_logger_handler);
    let name = CString::new("toy1").unwrap();
    let g = guid();
    let take = take_lines;
    unsafe {
        let c = ffi::instantiate::<Toy>(name.as_ptr(), 1, g.as_ptr(), std::ptr::null(), &cb, 0, 1);
        take();
        let vrs = [0u32, 2];
        assert_eq!(ffi::set_real::<Toy>(c, vrs.as_ptr(), 2, [1.5, 0.25].as_ptr()), OK);
        assert_eq!(take(), ["fmi2SetReal(nvr = 2, vr = [0, 2], value = [1.5, 0.25])"]);
        assert_eq!(ffi::set_real::<Toy>(c, &0u32, 1, &1e308), ERROR);
        let lines = take();
        assert!(
            lines.iter().any(|l| l.contains("\"gain\" = 1e308 1 refused: allowed range is [0, 10] 1")),
            "{lines:?}"
        );
        assert_eq!(ffi::reset::<Toy>(c), OK);
        init(c);
        take();
        assert_eq!(ffi::do_step::<Toy>(c, 0.0, 0.1, 0), OK);
        assert_eq!(
            take(),
            ["fmi2DoStep(currentCommunicationPoint = 0, communicationStepSize = 0.1, noSetFMUStatePriorToCurrentPoint = 0)"]
        );
        assert_eq!(ffi::do_step::<Toy>(c, 5e-324, 0.1, 0), ERROR);
        let lines = take();
        assert!(
            lines.iter().any(|l| l.contains("expected currentCommunicationPoint = 0.1000000000000000 but was 5e-324")),
            "{lines:?}"
        );
        ffi::free_instance::<Toy>(c);

        let c = ffi::instantiate::<Toy>(name.as_ptr(), 1, g.as_ptr(), std::ptr::null(), &cb, 0, 0);
        init(c);
        assert_eq!(ffi::set_real::<Toy>(c, &2u32, 1, &f64::MAX), OK);
        let (mut t, mut st) = (0.0, OK);
        while st == OK {
            st = ffi::do_step::<Toy>(c, t, 0.1, 0);
            t += 0.1;
        }
        let lines = take();
        assert!(
            lines.iter().any(
                |l| l.starts_with("fmi2DoStep at t = 0 s, step 0.1 s: output y = inf (not finite); the unit stops")
            ),
            "{lines:?}"
        );
        ffi::free_instance::<Toy>(c);
    }
}
