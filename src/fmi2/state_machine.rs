//! The state machine of an FMI 2.0 Co-Simulation instance: its states, and for each
//! function that takes an instance the mask of the states in which it may be called.
#![deny(unsafe_code)]

/// States of a Co-Simulation instance (FMI 2.0 section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
}

impl State {
    /// The state's name in the messages of `function`'s standard (FMI 3.0 calls
    /// StepComplete Step Mode and StepFailed Step Discarded).
    pub fn name_for(self, function: Function) -> String {
        match (function.is_fmi3(), self) {
            (true, State::StepComplete) => "StepMode".into(),
            (true, State::StepFailed) => "StepDiscarded".into(),
            _ => format!("{self:?}"),
        }
    }
}

/// Masks of the states in which each function may be called (Reference-FMUs' masks
/// restricted to Co-Simulation; fmi2Instantiate has no instance yet).
pub mod mask {
    use super::State::*;
    const fn m(states: &[super::State]) -> u32 {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i] as u32;
            i += 1;
        }
        bits
    }
    pub const ANY: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
    ]);
    pub const SET_DEBUG_LOGGING: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const FREE_INSTANCE: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
    ]);
    pub const SETUP_EXPERIMENT: u32 = m(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    pub const TERMINATE: u32 = m(&[StepComplete, StepFailed]);
    pub const RESET: u32 = m(&[
        Instantiated,
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const GET: u32 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const SET: u32 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const FMU_STATE: u32 = RESET;
    pub const DIRECTIONAL_DERIVATIVE: u32 = GET;
    pub const SET_REAL_INPUT_DERIVATIVES: u32 =
        m(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_REAL_OUTPUT_DERIVATIVES: u32 =
        m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    pub const DO_STEP: u32 = m(&[StepComplete]);
    pub const CANCEL_STEP: u32 = m(&[StepInProgress]);
    pub const GET_STATUS: u32 = m(&[StepComplete, StepInProgress, StepFailed, Terminated]);

    // FMI 3.0 Co-Simulation without event mode (section 4.2): Step Mode is StepComplete,
    // Step Discarded is StepFailed; there are no asynchronous steps.
    pub const FMI3_TERMINATE: u32 = TERMINATE;
    pub const FMI3_GET: u32 = m(&[
        InitializationMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    /// The functions of features this FMU does not have: callable in every state but Fatal
    /// (they refuse with the reason).
    pub const FMI3_NOT_PROVIDED: u32 = SET_DEBUG_LOGGING;
}

/// Declares the FMI functions that take an instance, each with the mask of the states in
/// which it may be called: one token (`fmi2DoStep`) gives the function's name in every
/// message and its state check (`Instance::allowed`), in the FFI boundary and here.
macro_rules! functions {
    ($($id:ident => $mask:ident),* $(,)?) => {
        /// An FMI 2.0 or FMI 3.0 function that takes an instance.
        #[allow(non_camel_case_types)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function {
            $($id),*
        }

        impl Function {
            /// Its C name, as the messages print it.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Function::$id => stringify!($id)),*
                }
            }

            /// The states in which it may be called ([`mask`]).
            #[inline(always)]
            pub const fn mask(self) -> u32 {
                match self {
                    $(Function::$id => mask::$mask),*
                }
            }

            /// The function of a C name.
            pub fn named(name: &str) -> Option<Function> {
                [$(Function::$id),*].into_iter().find(|f| f.name() == name)
            }

            /// Whether it is a function of FMI 3.0 (the messages then name the states as
            /// FMI 3.0 does).
            pub fn is_fmi3(self) -> bool {
                self.name().starts_with("fmi3")
            }
        }
    };
}

functions! {
    fmi2SetDebugLogging => SET_DEBUG_LOGGING,
    fmi2FreeInstance => FREE_INSTANCE,
    fmi2SetupExperiment => SETUP_EXPERIMENT,
    fmi2EnterInitializationMode => ENTER_INITIALIZATION_MODE,
    fmi2ExitInitializationMode => EXIT_INITIALIZATION_MODE,
    fmi2Terminate => TERMINATE,
    fmi2Reset => RESET,
    fmi2GetReal => GET,
    fmi2GetInteger => GET,
    fmi2GetBoolean => GET,
    fmi2GetString => GET,
    fmi2SetReal => SET,
    fmi2SetInteger => SET,
    fmi2SetBoolean => SET,
    fmi2SetString => SET,
    fmi2GetFMUstate => FMU_STATE,
    fmi2SetFMUstate => FMU_STATE,
    fmi2FreeFMUstate => FMU_STATE,
    fmi2SerializedFMUstateSize => FMU_STATE,
    fmi2SerializeFMUstate => FMU_STATE,
    fmi2DeSerializeFMUstate => FMU_STATE,
    fmi2GetDirectionalDerivative => DIRECTIONAL_DERIVATIVE,
    fmi2SetRealInputDerivatives => SET_REAL_INPUT_DERIVATIVES,
    fmi2GetRealOutputDerivatives => GET_REAL_OUTPUT_DERIVATIVES,
    fmi2DoStep => DO_STEP,
    fmi2CancelStep => CANCEL_STEP,
    fmi2GetStatus => GET_STATUS,
    fmi2GetRealStatus => GET_STATUS,
    fmi2GetIntegerStatus => GET_STATUS,
    fmi2GetBooleanStatus => GET_STATUS,
    fmi2GetStringStatus => GET_STATUS,
    fmi3SetDebugLogging => SET_DEBUG_LOGGING,
    fmi3FreeInstance => FREE_INSTANCE,
    fmi3EnterInitializationMode => ENTER_INITIALIZATION_MODE,
    fmi3ExitInitializationMode => EXIT_INITIALIZATION_MODE,
    fmi3Terminate => FMI3_TERMINATE,
    fmi3Reset => RESET,
    fmi3GetFloat64 => FMI3_GET,
    fmi3GetUInt64 => FMI3_GET,
    fmi3GetBoolean => FMI3_GET,
    fmi3GetString => FMI3_GET,
    fmi3SetFloat64 => SET,
    fmi3SetUInt64 => SET,
    fmi3SetBoolean => SET,
    fmi3SetString => SET,
    fmi3GetFloat32 => FMI3_GET,
    fmi3GetInt8 => FMI3_GET,
    fmi3GetUInt8 => FMI3_GET,
    fmi3GetInt16 => FMI3_GET,
    fmi3GetUInt16 => FMI3_GET,
    fmi3GetInt32 => FMI3_GET,
    fmi3GetUInt32 => FMI3_GET,
    fmi3GetInt64 => FMI3_GET,
    fmi3GetBinary => FMI3_GET,
    fmi3GetClock => FMI3_GET,
    fmi3SetFloat32 => SET,
    fmi3SetInt8 => SET,
    fmi3SetUInt8 => SET,
    fmi3SetInt16 => SET,
    fmi3SetUInt16 => SET,
    fmi3SetInt32 => SET,
    fmi3SetUInt32 => SET,
    fmi3SetInt64 => SET,
    fmi3SetBinary => SET,
    fmi3SetClock => SET,
    fmi3GetIntervalDecimal => FMI3_NOT_PROVIDED,
    fmi3GetIntervalFraction => FMI3_NOT_PROVIDED,
    fmi3GetShiftDecimal => FMI3_NOT_PROVIDED,
    fmi3GetShiftFraction => FMI3_NOT_PROVIDED,
    fmi3SetIntervalDecimal => FMI3_NOT_PROVIDED,
    fmi3SetIntervalFraction => FMI3_NOT_PROVIDED,
    fmi3SetShiftDecimal => FMI3_NOT_PROVIDED,
    fmi3SetShiftFraction => FMI3_NOT_PROVIDED,
    fmi3GetFMUState => FMU_STATE,
    fmi3SetFMUState => FMU_STATE,
    fmi3FreeFMUState => FMU_STATE,
    fmi3SerializedFMUStateSize => FMU_STATE,
    fmi3SerializeFMUState => FMU_STATE,
    fmi3DeserializeFMUState => FMU_STATE,
    fmi3DoStep => DO_STEP,
    fmi3EnterEventMode => FMI3_NOT_PROVIDED,
    fmi3EnterStepMode => FMI3_NOT_PROVIDED,
    fmi3EvaluateDiscreteStates => FMI3_NOT_PROVIDED,
    fmi3UpdateDiscreteStates => FMI3_NOT_PROVIDED,
    fmi3EnterConfigurationMode => FMI3_NOT_PROVIDED,
    fmi3ExitConfigurationMode => FMI3_NOT_PROVIDED,
    fmi3GetNumberOfVariableDependencies => FMI3_NOT_PROVIDED,
    fmi3GetVariableDependencies => FMI3_NOT_PROVIDED,
    fmi3GetDirectionalDerivative => FMI3_NOT_PROVIDED,
    fmi3GetAdjointDerivative => FMI3_NOT_PROVIDED,
    fmi3GetOutputDerivatives => FMI3_NOT_PROVIDED,
    fmi3EnterContinuousTimeMode => FMI3_NOT_PROVIDED,
    fmi3CompletedIntegratorStep => FMI3_NOT_PROVIDED,
    fmi3SetTime => FMI3_NOT_PROVIDED,
    fmi3SetContinuousStates => FMI3_NOT_PROVIDED,
    fmi3GetContinuousStateDerivatives => FMI3_NOT_PROVIDED,
    fmi3GetEventIndicators => FMI3_NOT_PROVIDED,
    fmi3GetContinuousStates => FMI3_NOT_PROVIDED,
    fmi3GetNominalsOfContinuousStates => FMI3_NOT_PROVIDED,
    fmi3GetNumberOfEventIndicators => FMI3_NOT_PROVIDED,
    fmi3GetNumberOfContinuousStates => FMI3_NOT_PROVIDED,
    fmi3ActivateModelPartition => FMI3_NOT_PROVIDED,
}

impl AsRef<str> for Function {
    fn as_ref(&self) -> &str {
        self.name()
    }
}

impl std::fmt::Display for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
