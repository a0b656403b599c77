//! The FMI 2.0 Co-Simulation state machine (standard section 4.2.4) as one mask table: each function
//! names the set of states in which it may be called.

/// A state of the instance, as a bit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum State {
    /// Created, before fmi2EnterInitializationMode.
    Instantiated = 1 << 1,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 1 << 2,
    /// Ready for fmi2DoStep.
    StepComplete = 1 << 3,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed = 1 << 5,
    /// After fmi2Terminate.
    Terminated = 1 << 7,
    /// After fmi2Error.
    Error = 1 << 8,
    /// After fmi2Fatal (a caught panic): only fmi2FreeInstance.
    Fatal = 1 << 9,
}

impl State {
    /// The name used in log messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "instantiated",
            Self::InitializationMode => "initializationMode",
            Self::StepComplete => "stepComplete",
            Self::StepFailed => "stepFailed",
            Self::Terminated => "terminated",
            Self::Error => "error",
            Self::Fatal => "fatal",
        }
    }
}

const INS: u32 = State::Instantiated as u32;
const INI: u32 = State::InitializationMode as u32;
const STC: u32 = State::StepComplete as u32;
const STF: u32 = State::StepFailed as u32;
const TRM: u32 = State::Terminated as u32;
const ERR: u32 = State::Error as u32;
const FAT: u32 = State::Fatal as u32;

/// Allowed-state masks per function.
pub mod mask {
    use super::*;
    /// Every state but Fatal.
    pub const ANY: u32 = INS | INI | STC | STF | TRM | ERR;
    /// fmi2SetDebugLogging.
    pub const SET_DEBUG_LOGGING: u32 = ANY;
    /// fmi2FreeInstance: in every state, Fatal included.
    pub const FREE_INSTANCE: u32 = ANY | FAT;
    /// fmi2SetupExperiment.
    pub const SETUP_EXPERIMENT: u32 = INS;
    /// fmi2EnterInitializationMode.
    pub const ENTER_INITIALIZATION_MODE: u32 = INS;
    /// fmi2ExitInitializationMode.
    pub const EXIT_INITIALIZATION_MODE: u32 = INI;
    /// fmi2Terminate.
    pub const TERMINATE: u32 = STC | STF;
    /// fmi2Reset.
    pub const RESET: u32 = ANY;
    /// fmi2Get{Real,Integer,Boolean,String}.
    pub const GET: u32 = INI | STC | STF | TRM | ERR;
    /// fmi2Set{Real,Integer,Boolean,String}: inputs, and parameters as their variability allows.
    pub const SET: u32 = INS | INI | STC;
    /// fmi2GetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate.
    pub const GET_FMU_STATE: u32 = INS | INI | STC | STF | TRM | ERR;
    /// fmi2SetFMUstate, fmi2DeSerializeFMUstate (restoring recovers from Error).
    pub const SET_FMU_STATE: u32 = INS | INI | STC | STF | TRM | ERR;
    /// fmi2GetDirectionalDerivative.
    pub const DIRECTIONAL_DERIVATIVE: u32 = INI | STC | STF | TRM | ERR;
    /// fmi2SetRealInputDerivatives.
    pub const SET_INPUT_DERIVATIVES: u32 = INS | INI | STC;
    /// fmi2GetRealOutputDerivatives.
    pub const GET_OUTPUT_DERIVATIVES: u32 = STC | STF | TRM | ERR;
    /// fmi2DoStep.
    pub const DO_STEP: u32 = STC;
    /// fmi2CancelStep: no asynchronous steps, so never legal (there is no stepInProgress state).
    pub const CANCEL_STEP: u32 = 0;
    /// fmi2Get*Status.
    pub const GET_STATUS: u32 = STC | STF | TRM | ERR;
    /// Model Exchange functions: never (they report the error in any state but Fatal).
    pub const MODEL_EXCHANGE: u32 = ANY;
}
