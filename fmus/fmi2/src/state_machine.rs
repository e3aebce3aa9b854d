//! The FMI 2.0 Co-Simulation state machine in one table (FMI 2.0.4, section 4.2.4).

use serde::{Deserialize, Serialize};

/// States of an instance. `fmi2StepInProgress`, `StepFailed` and `StepCanceled` cannot occur:
/// `fmi2DoStep` is always synchronous here and a failed step is an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    Fatal,
}

impl State {
    /// Every state, in the standard's order.
    pub const ALL: [State; 6] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub(crate) const fn bit(self) -> u8 {
        match self {
            State::Instantiated => 1,
            State::InitializationMode => 2,
            State::StepComplete => 4,
            State::Terminated => 8,
            State::Error => 16,
            State::Fatal => 32,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }
}

const I: u8 = State::Instantiated.bit();
const INIT: u8 = State::InitializationMode.bit();
const SC: u8 = State::StepComplete.bit();
const T: u8 = State::Terminated.bit();
const E: u8 = State::Error.bit();
const F: u8 = State::Fatal.bit();

/// Every call an instance can receive, for the table below.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    FreeInstance,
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

impl Call {
    /// States in which the call is legal.
    pub const fn allowed_in(self) -> u8 {
        match self {
            Call::SetDebugLogging => I | INIT | SC | T | E,
            Call::SetupExperiment => I,
            Call::EnterInitializationMode => I,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => SC,
            Call::Reset => I | INIT | SC | T | E,
            Call::FreeInstance => I | INIT | SC | T | E | F,
            Call::GetValues => INIT | SC | T | E,
            Call::SetValues => I | INIT | SC,
            Call::FmuState => I | INIT | SC | T | E,
            Call::GetDirectionalDerivative => INIT | SC | T | E,
            Call::SetRealInputDerivatives => I | INIT | SC,
            Call::GetRealOutputDerivatives => SC | T | E,
            Call::DoStep => SC,
            // Only legal while a step is pending, which never happens here.
            Call::CancelStep => 0,
            Call::GetStatus => SC | T | E,
            // A Co-Simulation-only FMU: never legal.
            Call::ModelExchange => 0,
        }
    }

    pub fn is_allowed(self, s: State) -> bool {
        self.allowed_in() & s.bit() != 0
    }

    /// The states of the mask, for messages.
    pub fn allowed_states(self) -> String {
        let names: Vec<&str> = State::ALL.iter().filter(|s| self.is_allowed(**s)).map(|s| s.name()).collect();
        if names.is_empty() {
            "no state of this FMU".to_string()
        } else {
            names.join(", ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_instance_always_works_and_do_step_only_when_stepping() {
        for s in State::ALL {
            assert!(Call::FreeInstance.is_allowed(s));
            assert_eq!(Call::DoStep.is_allowed(s), s == State::StepComplete);
            assert!(!Call::ModelExchange.is_allowed(s));
        }
        assert!(!Call::GetValues.is_allowed(State::Instantiated));
        assert!(!Call::SetValues.is_allowed(State::Terminated));
        assert_eq!(Call::Terminate.allowed_states(), "StepComplete");
    }
}
