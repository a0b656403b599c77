//! `modelDescription.xml`, generated from the variable table with serde + quick-xml (FMI 2.0
//! standard, section 2.2). The GUID is the SHA-256 fingerprint of the description written with a null
//! GUID, so any change of the interface changes it.

use crate::breaker::variables::{
    Access, Causality, VARIABLES, Value, ValueType, Variability, Variable,
};
use serde::Serialize;
use sha2::{Digest, Sha256};

/// Log categories of the FMU: (name, description). `fmi2SetDebugLogging` accepts exactly these.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Latch release, trips and other discrete events",
    ),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    ("logStatusDiscard", "Messages with status fmi2Discard"),
    ("logStatusError", "Messages with status fmi2Error"),
    ("logStatusFatal", "Messages with status fmi2Fatal"),
    (
        "logModel",
        "The model as built at initialization: the flexible bodies' retained modes and which of them the integrator's steps resolve",
    ),
    ("logAll", "All messages"),
];

/// Units: (name, SI base-unit exponents kg m s A K, display units (name, factor, offset)); `rad` gets
/// the base unit rad = 1.
type UnitRow = (&'static str, [i32; 5], &'static [(&'static str, f64, f64)]);
const UNITS: &[UnitRow] = &[
    ("A", [0, 0, 0, 1, 0], &[("kA", 1e-3, 0.0)]),
    ("A2.s", [0, 0, 1, 2, 0], &[("kA2.s", 1e-6, 0.0)]),
    ("J", [1, 2, -2, 0, 0], &[]),
    ("J/K", [1, 2, -2, 0, -1], &[]),
    ("K", [0, 0, 0, 0, 1], &[("degC", 1.0, -273.15)]),
    ("m", [0, 1, 0, 0, 0], &[("mm", 1e3, 0.0)]),
    ("m/s", [0, 1, -1, 0, 0], &[]),
    ("m/s2", [0, 1, -2, 0, 0], &[]),
    ("m2", [0, 2, 0, 0, 0], &[("mm2", 1e6, 0.0)]),
    ("N", [1, 1, -2, 0, 0], &[]),
    ("N.m", [1, 2, -2, 0, 0], &[]),
    ("N.m/rad", [1, 2, -2, 0, 0], &[]),
    ("N.s/m", [1, 0, -1, 0, 0], &[]),
    ("N/m", [1, 0, -2, 0, 0], &[("N/mm", 1e-3, 0.0)]),
    ("Ohm", [1, 2, -3, -2, 0], &[("mOhm", 1e3, 0.0)]),
    ("Ohm.m", [1, 3, -3, -2, 0], &[]),
    ("Pa", [1, -1, -2, 0, 0], &[("N/mm2", 1e-6, 0.0)]),
    (
        "rad",
        [0, 0, 0, 0, 0],
        &[("deg", 57.295_779_513_082_32, 0.0)],
    ),
    ("s", [0, 0, 1, 0, 0], &[("ms", 1e3, 0.0)]),
    ("T", [1, 0, -2, -1, 0], &[]),
    ("V", [1, 2, -3, -1, 0], &[]),
    ("V/m", [1, 1, -3, -1, 0], &[]),
    ("V/s", [1, 2, -4, -1, 0], &[]),
    ("W/K", [1, 2, -3, 0, -1], &[]),
    ("1/K", [0, 0, 0, 0, -1], &[]),
];

/// The display unit a variable of `unit` shows by default.
fn default_display_unit(unit: &str) -> Option<&'static str> {
    match unit {
        "K" => Some("degC"),
        "m" => Some("mm"),
        "rad" => Some("deg"),
        _ => None,
    }
}

/// The simple type (declaredType) for a unit: (type name, quantity).
fn simple_type(unit: &str) -> Option<(&'static str, &'static str)> {
    Some(match unit {
        "A" => ("ElectricCurrent", "ElectricCurrent"),
        "V" => ("ElectricPotential", "ElectricPotential"),
        "Ohm" => ("Resistance", "Resistance"),
        "N" => ("Force", "Force"),
        "K" => ("Temperature", "ThermodynamicTemperature"),
        "m" => ("Length", "Length"),
        "s" => ("Time", "Time"),
        "rad" => ("Angle", "Angle"),
        "m/s" => ("Velocity", "Velocity"),
        "m/s2" => ("Acceleration", "Acceleration"),
        "N.m" => ("Torque", "Torque"),
        "J" => ("Energy", "Energy"),
        _ => return None,
    })
}

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    units: UnitDefinitions,
    #[serde(rename = "TypeDefinitions")]
    types: TypeDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
struct Unit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base: BaseUnit,
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    display: Vec<DisplayUnit>,
}

#[derive(Serialize)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    k: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct DisplayUnit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: f64,
    #[serde(rename = "@offset")]
    offset: f64,
}

#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType")]
    types: Vec<SimpleType>,
}

#[derive(Serialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "Real")]
    real: RealType,
}

#[derive(Serialize)]
struct RealType {
    #[serde(rename = "@quantity")]
    quantity: &'static str,
    #[serde(rename = "@unit")]
    unit: &'static str,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start: f64,
    #[serde(rename = "@stopTime")]
    stop: f64,
    #[serde(rename = "@stepSize")]
    step: f64,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<RealAttrs>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<IntegerAttrs>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<StartAttr<bool>>,
}

#[derive(Serialize)]
struct RealAttrs {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<&'static str>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<f64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<f64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<f64>,
}

#[derive(Serialize)]
struct IntegerAttrs {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct StartAttr<T> {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<T>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<UnknownRow>,
}

#[derive(Serialize)]
struct UnknownRow {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    kinds: Option<String>,
}

fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn scalar(v: &Variable) -> ScalarVariable {
    let (min, max) = match v.access {
        Access::Param {
            range: crate::breaker::variables::Range::Closed(lo, hi),
            ..
        } => (Some(lo), Some(hi)),
        _ => (None, None),
    };
    let start = v.start();
    let mut sv = ScalarVariable {
        name: v.name,
        vr: v.vr,
        description: v.description,
        causality: causality(v.causality),
        variability: variability(v.variability),
        real: None,
        integer: None,
        boolean: None,
    };
    match v.ty {
        ValueType::Real => {
            sv.real = Some(RealAttrs {
                declared_type: v.unit.and_then(simple_type).map(|t| t.0),
                unit: v.unit,
                display_unit: v.unit.and_then(default_display_unit),
                min,
                max,
                start: match start {
                    Some(Value::Real(x)) => Some(x),
                    _ => None,
                },
            });
        }
        ValueType::Integer => {
            // the range the FMU enforces (integer bounds of a Closed range)
            sv.integer = Some(IntegerAttrs {
                min: min.map(|x| x as i32),
                max: max.map(|x| x as i32),
                start: match start {
                    Some(Value::Integer(x)) => Some(x),
                    _ => None,
                },
            });
        }
        ValueType::Boolean => {
            sv.boolean = Some(StartAttr {
                start: match start {
                    Some(Value::Boolean(x)) => Some(x),
                    _ => None,
                },
            });
        }
    }
    sv
}

fn describe(guid: String) -> ModelDescription {
    let input_index = VARIABLES
        .iter()
        .position(|v| v.causality == Causality::Input)
        .map(|k| k + 1)
        .unwrap_or(0);
    let mut outputs = Vec::new();
    let mut initial = Vec::new();
    for (k, v) in VARIABLES.iter().enumerate() {
        let index = k + 1;
        if v.causality == Causality::Output {
            let (deps, kinds) = if v.depends_on_current {
                (input_index.to_string(), "dependent".to_string())
            } else {
                (String::new(), String::new())
            };
            outputs.push(UnknownRow {
                index,
                dependencies: Some(deps),
                kinds: Some(kinds),
            });
        }
        if matches!(
            v.causality,
            Causality::Output | Causality::CalculatedParameter
        ) {
            initial.push(UnknownRow {
                index,
                dependencies: None,
                kinds: None,
            });
        }
    }
    let mut types: Vec<SimpleType> = UNITS
        .iter()
        .filter_map(|u| {
            simple_type(u.0).map(|(name, quantity)| SimpleType {
                name,
                real: RealType {
                    quantity,
                    unit: u.0,
                    display_unit: default_display_unit(u.0),
                },
            })
        })
        .collect();
    types.sort_by_key(|t| t.name);
    ModelDescription {
        fmi_version: "2.0",
        model_name: "FlexTrip",
        guid,
        description: "Trip mechanism of a 160 A moulded-case circuit breaker pole: electro-thermal-magnetic release \
                      physics, current in, forces, temperatures, voltage and trip state out",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: format!("flextrip {}", env!("CARGO_PKG_VERSION")),
        naming: "structured",
        event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: "FlexTrip",
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: true,
            max_output_derivative_order: 0,
            asynchronous: false,
            once_per_process: false,
            no_memory_functions: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: true,
        },
        units: UnitDefinitions {
            units: UNITS
                .iter()
                .map(|&(name, e, display)| Unit {
                    name,
                    base: BaseUnit {
                        kg: e[0],
                        m: e[1],
                        s: e[2],
                        a: e[3],
                        k: e[4],
                        rad: i32::from(name == "rad"),
                    },
                    display: display
                        .iter()
                        .map(|&(name, factor, offset)| DisplayUnit {
                            name,
                            factor,
                            offset,
                        })
                        .collect(),
                })
                .collect(),
        },
        types: TypeDefinitions { types },
        log_categories: LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|&(name, description)| Category { name, description })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start: 0.0,
            stop: 0.1,
            step: 1e-4,
        },
        variables: ModelVariables {
            variables: VARIABLES.iter().map(scalar).collect(),
        },
        structure: ModelStructure {
            outputs: Unknowns { unknowns: outputs },
            initial_unknowns: Unknowns { unknowns: initial },
        },
    }
}

fn render(guid: String) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    // The description is built from static data that always serializes; a failure is a bug here.
    describe(guid)
        .serialize(ser)
        .expect("model description serializes");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// The GUID: SHA-256 of the description rendered with a null GUID, formatted as a UUID.
#[must_use]
pub fn guid() -> String {
    let digest = Sha256::digest(render("{00000000-0000-0000-0000-000000000000}".into()).as_bytes());
    let h: String = digest.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The complete `modelDescription.xml`.
#[must_use]
pub fn model_description_xml() -> String {
    render(guid())
}
