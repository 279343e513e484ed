//! The FMI 2.0 Co-Simulation state machine (FMI 2.0.4, section 4.2.4, the
//! table of allowed calls), in one place.

/// States of a Co-Simulation slave. `StepInProgress` and `StepCanceled` are
/// never entered: `fmi2DoStep` runs synchronously.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelState {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepFailed = 1 << 3,
    Terminated = 1 << 4,
    Error = 1 << 5,
}

impl ModelState {
    pub const ALL: [ModelState; 6] = [
        ModelState::Instantiated,
        ModelState::InitializationMode,
        ModelState::StepComplete,
        ModelState::StepFailed,
        ModelState::Terminated,
        ModelState::Error,
    ];

    /// Name as in the standard, for messages.
    pub fn name(self) -> &'static str {
        match self {
            ModelState::Instantiated => "instantiated",
            ModelState::InitializationMode => "initializationMode",
            ModelState::StepComplete => "stepComplete",
            ModelState::StepFailed => "stepFailed",
            ModelState::Terminated => "terminated",
            ModelState::Error => "error",
        }
    }
}

/// An API function that operates on an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const INSTANTIATED: u32 = ModelState::Instantiated as u32;
const INIT: u32 = ModelState::InitializationMode as u32;
const COMPLETE: u32 = ModelState::StepComplete as u32;
const FAILED: u32 = ModelState::StepFailed as u32;
const TERMINATED: u32 = ModelState::Terminated as u32;
const ERROR: u32 = ModelState::Error as u32;
const ANY: u32 = INSTANTIATED | INIT | COMPLETE | FAILED | TERMINATED | ERROR;
/// States in which values can be inspected.
const READABLE: u32 = INIT | COMPLETE | FAILED | TERMINATED | ERROR;

impl Call {
    /// Every call, in declaration order.
    pub const ALL: [Call; 31] = {
        use Call::*;
        [
            SetDebugLogging,
            FreeInstance,
            SetupExperiment,
            EnterInitializationMode,
            ExitInitializationMode,
            Terminate,
            Reset,
            GetReal,
            GetInteger,
            GetBoolean,
            GetString,
            SetReal,
            SetInteger,
            SetBoolean,
            SetString,
            GetFmuState,
            SetFmuState,
            FreeFmuState,
            SerializedFmuStateSize,
            SerializeFmuState,
            DeSerializeFmuState,
            GetDirectionalDerivative,
            SetRealInputDerivatives,
            GetRealOutputDerivatives,
            DoStep,
            CancelStep,
            GetStatus,
            GetRealStatus,
            GetIntegerStatus,
            GetBooleanStatus,
            GetStringStatus,
        ]
    };

    /// The C function name, for messages.
    pub fn name(self) -> &'static str {
        use Call::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFmuState => "fmi2GetFMUstate",
            SetFmuState => "fmi2SetFMUstate",
            FreeFmuState => "fmi2FreeFMUstate",
            SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            SerializeFmuState => "fmi2SerializeFMUstate",
            DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// Bit set of the states in which the standard allows this call.
    fn allowed_states(self) -> u32 {
        use Call::*;
        match self {
            SetDebugLogging | FreeInstance | Reset => ANY,
            SetupExperiment | EnterInitializationMode => INSTANTIATED,
            ExitInitializationMode => INIT,
            Terminate => COMPLETE | FAILED,
            GetReal | GetInteger | GetBoolean | GetString => READABLE,
            SetReal | SetInteger | SetBoolean | SetString => INSTANTIATED | INIT | COMPLETE,
            GetFmuState
            | SetFmuState
            | FreeFmuState
            | SerializedFmuStateSize
            | SerializeFmuState
            | DeSerializeFmuState => ANY,
            GetDirectionalDerivative => READABLE,
            SetRealInputDerivatives => INSTANTIATED | INIT | COMPLETE,
            GetRealOutputDerivatives => COMPLETE | FAILED | TERMINATED | ERROR,
            DoStep => COMPLETE,
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                COMPLETE | FAILED | TERMINATED
            }
        }
    }

    /// `Ok` when the call is allowed in `state`, else the message for the master.
    pub fn check(self, state: ModelState) -> Result<(), String> {
        if self.allowed_states() & state as u32 != 0 {
            return Ok(());
        }
        let allowed: Vec<_> = ModelState::ALL
            .into_iter()
            .filter(|s| self.allowed_states() & *s as u32 != 0)
            .map(ModelState::name)
            .collect();
        Err(if allowed.is_empty() {
            format!("{} is never allowed for this FMU", self.name())
        } else {
            format!(
                "{} is not allowed in state {}; it is allowed in: {}",
                self.name(),
                state.name(),
                allowed.join(", ")
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn do_step_only_after_initialization() {
        assert!(Call::DoStep.check(ModelState::StepComplete).is_ok());
        let e = Call::DoStep.check(ModelState::Instantiated).unwrap_err();
        assert!(
            e.contains("fmi2DoStep") && e.contains("instantiated") && e.contains("stepComplete")
        );
    }

    #[test]
    fn error_state_allows_only_inspection_and_recovery() {
        for call in [Call::GetReal, Call::Reset, Call::FreeInstance, Call::SetDebugLogging] {
            assert!(call.check(ModelState::Error).is_ok(), "{call:?}");
        }
        for call in [Call::DoStep, Call::SetReal, Call::Terminate, Call::SetupExperiment] {
            assert!(call.check(ModelState::Error).is_err(), "{call:?}");
        }
    }
}
