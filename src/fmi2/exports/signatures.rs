//! Compile-time check of every export against the standard's function types: a signature that
//! drifts from fmi2FunctionTypes.h stops the build.

use crate::fmi2::types::*;

const _: fmi2GetTypesPlatformTYPE = super::common::fmi2GetTypesPlatform;
const _: fmi2GetVersionTYPE = super::common::fmi2GetVersion;
const _: fmi2SetDebugLoggingTYPE = super::common::fmi2SetDebugLogging;
const _: fmi2InstantiateTYPE = super::common::fmi2Instantiate;
const _: fmi2FreeInstanceTYPE = super::common::fmi2FreeInstance;
const _: fmi2SetupExperimentTYPE = super::common::fmi2SetupExperiment;
const _: fmi2EnterInitializationModeTYPE = super::common::fmi2EnterInitializationMode;
const _: fmi2ExitInitializationModeTYPE = super::common::fmi2ExitInitializationMode;
const _: fmi2TerminateTYPE = super::common::fmi2Terminate;
const _: fmi2ResetTYPE = super::common::fmi2Reset;
const _: fmi2GetRealTYPE = super::values::fmi2GetReal;
const _: fmi2GetIntegerTYPE = super::values::fmi2GetInteger;
const _: fmi2GetBooleanTYPE = super::values::fmi2GetBoolean;
const _: fmi2GetStringTYPE = super::values::fmi2GetString;
const _: fmi2SetRealTYPE = super::values::fmi2SetReal;
const _: fmi2SetIntegerTYPE = super::values::fmi2SetInteger;
const _: fmi2SetBooleanTYPE = super::values::fmi2SetBoolean;
const _: fmi2SetStringTYPE = super::values::fmi2SetString;
const _: fmi2GetDirectionalDerivativeTYPE = super::values::fmi2GetDirectionalDerivative;
const _: fmi2GetFMUstateTYPE = super::fmu_state::fmi2GetFMUstate;
const _: fmi2SetFMUstateTYPE = super::fmu_state::fmi2SetFMUstate;
const _: fmi2FreeFMUstateTYPE = super::fmu_state::fmi2FreeFMUstate;
const _: fmi2SerializedFMUstateSizeTYPE = super::fmu_state::fmi2SerializedFMUstateSize;
const _: fmi2SerializeFMUstateTYPE = super::fmu_state::fmi2SerializeFMUstate;
const _: fmi2DeSerializeFMUstateTYPE = super::fmu_state::fmi2DeSerializeFMUstate;
const _: fmi2EnterEventModeTYPE = super::model_exchange::fmi2EnterEventMode;
const _: fmi2NewDiscreteStatesTYPE = super::model_exchange::fmi2NewDiscreteStates;
const _: fmi2EnterContinuousTimeModeTYPE = super::model_exchange::fmi2EnterContinuousTimeMode;
const _: fmi2CompletedIntegratorStepTYPE = super::model_exchange::fmi2CompletedIntegratorStep;
const _: fmi2SetTimeTYPE = super::model_exchange::fmi2SetTime;
const _: fmi2SetContinuousStatesTYPE = super::model_exchange::fmi2SetContinuousStates;
const _: fmi2GetDerivativesTYPE = super::model_exchange::fmi2GetDerivatives;
const _: fmi2GetEventIndicatorsTYPE = super::model_exchange::fmi2GetEventIndicators;
const _: fmi2GetContinuousStatesTYPE = super::model_exchange::fmi2GetContinuousStates;
const _: fmi2GetNominalsOfContinuousStatesTYPE =
    super::model_exchange::fmi2GetNominalsOfContinuousStates;
const _: fmi2SetRealInputDerivativesTYPE = super::cosimulation::fmi2SetRealInputDerivatives;
const _: fmi2GetRealOutputDerivativesTYPE = super::cosimulation::fmi2GetRealOutputDerivatives;
const _: fmi2DoStepTYPE = super::cosimulation::fmi2DoStep;
const _: fmi2CancelStepTYPE = super::cosimulation::fmi2CancelStep;
const _: fmi2GetStatusTYPE = super::cosimulation::fmi2GetStatus;
const _: fmi2GetRealStatusTYPE = super::cosimulation::fmi2GetRealStatus;
const _: fmi2GetIntegerStatusTYPE = super::cosimulation::fmi2GetIntegerStatus;
const _: fmi2GetBooleanStatusTYPE = super::cosimulation::fmi2GetBooleanStatus;
const _: fmi2GetStringStatusTYPE = super::cosimulation::fmi2GetStringStatus;

/// The names of all 44 exported functions (the tests check `nm -D` against this list).
#[allow(dead_code)]
pub const EXPORTED: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
