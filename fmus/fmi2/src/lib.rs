//! The one FMI 2.0 Co-Simulation export layer shared by every ADCS unit.
//!
//! A unit declares its variables once with [`variables!`] and implements [`Model`] (its set-up
//! and step) in its model crate (an rlib), and invokes [`export_fmi2!`] in its cdylib crate;
//! everything else — the C symbols, the state machine, checked get/set, logging, FMU states, the
//! model description and the GUID — lives here once. [`params_from_named`] builds a unit's
//! parameters from named values without an FMU, with the setters' checks.

pub mod ffi;
mod field_paths;
pub mod handles;
pub mod instance;
pub mod model;
pub mod model_description;
pub mod resources;
pub mod state_machine;
pub mod table;
pub mod vars;

pub use fmi_sys;
pub use handles::{Bool, Handle, Int, IntVec, Real, RealMat, RealVec, StartValue, Str, VarValue};
pub use model::{decode, encode, InstantiateContext, Log, Model, StepStatus};
pub use model_description::ModelInfo;
pub use table::{check_table, choose, params_from_named, NamedValue, VarTable};
pub use vars::{Attr, Causality, Declarations, Values};

/// What a unit's model crate uses: `use adcs_fmi2::prelude::*;`.
pub mod prelude {
    pub use crate::{
        choose, decode, encode, export_fmi2, variables, Bool, InstantiateContext, Int, IntVec, Log, Model, ModelInfo,
        Real, RealMat, RealVec, Str, Values, VarTable,
    };
}

/// Exports every FMI 2.0 function (Co-Simulation, the common ones, and the Model Exchange
/// ones answering `fmi2Error`) for the model type, plus `adcs_fmi2_model_description`.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::ffi::{c_char, c_int};
            use $crate::ffi;
            use $crate::fmi_sys::fmi2 as sys;
            use $crate::state_machine::Call;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                c"default".as_ptr()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                c"2.0".as_ptr()
            }
            #[no_mangle]
            pub unsafe extern "C" fn adcs_fmi2_model_description(buf: *mut c_char, len: usize) -> usize {
                ffi::model_description::<M>(buf, len)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: sys::fmi2Component,
                on: sys::fmi2Boolean,
                n: usize,
                cats: *const sys::fmi2String,
            ) -> sys::fmi2Status {
                ffi::set_debug_logging::<M>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: sys::fmi2String,
                ty: sys::fmi2Type,
                guid: sys::fmi2String,
                res: sys::fmi2String,
                f: *const sys::fmi2CallbackFunctions,
                visible: sys::fmi2Boolean,
                log: sys::fmi2Boolean,
            ) -> sys::fmi2Component {
                ffi::instantiate::<M>(name, ty, guid, res, f, visible, log)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: sys::fmi2Component) {
                ffi::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: sys::fmi2Component,
                tol_def: sys::fmi2Boolean,
                tol: f64,
                start: f64,
                stop_def: sys::fmi2Boolean,
                stop: f64,
            ) -> sys::fmi2Status {
                ffi::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::enter_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::exit_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::reset::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut f64,
            ) -> sys::fmi2Status {
                ffi::get_real::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut c_int,
            ) -> sys::fmi2Status {
                ffi::get_integer::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut c_int,
            ) -> sys::fmi2Status {
                ffi::get_boolean::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *mut sys::fmi2String,
            ) -> sys::fmi2Status {
                ffi::get_string::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const f64,
            ) -> sys::fmi2Status {
                ffi::set_real::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const c_int,
            ) -> sys::fmi2Status {
                ffi::set_integer::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const c_int,
            ) -> sys::fmi2Status {
                ffi::set_boolean::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: sys::fmi2Component,
                vr: *const u32,
                n: usize,
                v: *const sys::fmi2String,
            ) -> sys::fmi2Status {
                ffi::set_string::<M>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: sys::fmi2Component,
                s: *mut sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                ffi::get_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: sys::fmi2Component, s: sys::fmi2FMUstate) -> sys::fmi2Status {
                ffi::set_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: sys::fmi2Component,
                s: *mut sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                ffi::free_fmu_state::<M>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: sys::fmi2Component,
                s: sys::fmi2FMUstate,
                size: *mut usize,
            ) -> sys::fmi2Status {
                ffi::serialized_fmu_state_size::<M>(c, s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: sys::fmi2Component,
                s: sys::fmi2FMUstate,
                bytes: *mut sys::fmi2Byte,
                size: usize,
            ) -> sys::fmi2Status {
                ffi::serialize_fmu_state::<M>(c, s, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: sys::fmi2Component,
                bytes: *const sys::fmi2Byte,
                size: usize,
                s: *mut sys::fmi2FMUstate,
            ) -> sys::fmi2Status {
                ffi::deserialize_fmu_state::<M>(c, bytes, size, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: sys::fmi2Component,
                _u: *const u32,
                _nu: usize,
                _z: *const u32,
                _nz: usize,
                _dv: *const f64,
                _dz: *mut f64,
            ) -> sys::fmi2Status {
                ffi::unsupported::<M>(
                    c,
                    Call::GetDirectionalDerivative,
                    "fmi2GetDirectionalDerivative",
                    "providesDirectionalDerivative is false",
                )
            }
            // ---- Co-Simulation
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: sys::fmi2Component,
                _vr: *const u32,
                _n: usize,
                _o: *const c_int,
                _v: *const f64,
            ) -> sys::fmi2Status {
                ffi::unsupported::<M>(
                    c,
                    Call::SetRealInputDerivatives,
                    "fmi2SetRealInputDerivatives",
                    "canInterpolateInputs is false",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: sys::fmi2Component,
                _vr: *const u32,
                _n: usize,
                _o: *const c_int,
                _v: *mut f64,
            ) -> sys::fmi2Status {
                ffi::unsupported::<M>(
                    c,
                    Call::GetRealOutputDerivatives,
                    "fmi2GetRealOutputDerivatives",
                    "maxOutputDerivativeOrder is 0",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: sys::fmi2Component,
                t: f64,
                h: f64,
                no_prior: sys::fmi2Boolean,
            ) -> sys::fmi2Status {
                ffi::do_step::<M>(c, t, h, no_prior)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::unsupported::<M>(c, Call::CancelStep, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: sys::fmi2Component,
                k: sys::fmi2StatusKind,
                _v: *mut sys::fmi2Status,
            ) -> sys::fmi2Status {
                ffi::get_status::<M>(c, k, "fmi2GetStatus")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: sys::fmi2Component,
                k: sys::fmi2StatusKind,
                v: *mut f64,
            ) -> sys::fmi2Status {
                ffi::get_real_status::<M>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: sys::fmi2Component,
                k: sys::fmi2StatusKind,
                _v: *mut c_int,
            ) -> sys::fmi2Status {
                ffi::get_status::<M>(c, k, "fmi2GetIntegerStatus")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: sys::fmi2Component,
                k: sys::fmi2StatusKind,
                v: *mut c_int,
            ) -> sys::fmi2Status {
                ffi::get_boolean_status::<M>(c, k, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: sys::fmi2Component,
                k: sys::fmi2StatusKind,
                _v: *mut sys::fmi2String,
            ) -> sys::fmi2Status {
                ffi::get_status::<M>(c, k, "fmi2GetStringStatus")
            }
            // ---- Model Exchange: exported for importers that resolve every symbol; never legal here.
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2EnterEventMode")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: sys::fmi2Component,
                _e: *mut sys::fmi2EventInfo,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2NewDiscreteStates")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: sys::fmi2Component) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2EnterContinuousTimeMode")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: sys::fmi2Component,
                _n: sys::fmi2Boolean,
                _e: *mut sys::fmi2Boolean,
                _t: *mut sys::fmi2Boolean,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2CompletedIntegratorStep")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: sys::fmi2Component, _t: f64) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2SetTime")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: sys::fmi2Component,
                _x: *const f64,
                _n: usize,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2SetContinuousStates")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: sys::fmi2Component,
                _x: *mut f64,
                _n: usize,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2GetDerivatives")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: sys::fmi2Component,
                _x: *mut f64,
                _n: usize,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2GetEventIndicators")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: sys::fmi2Component,
                _x: *mut f64,
                _n: usize,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2GetContinuousStates")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: sys::fmi2Component,
                _x: *mut f64,
                _n: usize,
            ) -> sys::fmi2Status {
                ffi::model_exchange::<M>(c, "fmi2GetNominalsOfContinuousStates")
            }
        }
    };
}
