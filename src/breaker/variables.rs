//! The variable table: the single source of truth for the FMU's interface (DESIGN 4.3, STYLE rule 5).
//! `modelDescription.xml`, the documentation page, `flextrip describe` and the get/set dispatch of
//! the FMI layer are all generated from [`VARIABLES`].
//!
//! Value references are allocated in ranges per subsystem and never reused: 1 input; 100-199 forces;
//! 200-299 electrical; 300-399 temperatures; 400-499 trip state; 500-599 solver statistics;
//! 1000-1999 parameters; 2000-2999 calculated parameters.

use super::model::Breaker;
use super::params::Params;
use crate::physics::thermal::{BIMETAL, CASE, CONDUCTOR, HANDLE};

/// A value of one of the three types the FMU uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
}

/// The type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    /// Real.
    Real,
    /// Integer.
    Integer,
    /// Boolean.
    Boolean,
}

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// A parameter set by the user.
    Parameter,
    /// Computed from parameters at initialization.
    CalculatedParameter,
    /// An input.
    Input,
    /// An output.
    Output,
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization.
    Fixed,
    /// Changeable between steps.
    Tunable,
    /// Changes only at events.
    Discrete,
    /// Changes continuously.
    Continuous,
}

/// Which values a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Any finite value.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite in [lo, hi] (written as min/max into the model description).
    Closed(f64, f64),
}

/// How a variable's value is read and written.
#[derive(Clone, Copy)]
pub enum Access {
    /// The input current, held in the model state.
    Input,
    /// An output or calculated parameter computed from the model.
    Computed(fn(&Breaker) -> Value),
    /// A parameter held in [`Params`].
    Param {
        /// Reads it.
        get: fn(&Params) -> f64,
        /// Writes it (the value has passed the range check).
        set: fn(&mut Params, f64),
        /// Accepted values.
        range: Range,
    },
}

/// One row of the variable table.
#[derive(Clone, Copy)]
pub struct Variable {
    /// The contract name.
    pub name: &'static str,
    /// Value reference, unique over all types.
    pub vr: u32,
    /// Its type.
    pub ty: ValueType,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// SI unit name as declared in UnitDefinitions, if any.
    pub unit: Option<&'static str>,
    /// Meaning, with the paper's equation where there is one.
    pub description: &'static str,
    /// Read/write dispatch.
    pub access: Access,
    /// The output depends directly (algebraically) on the input `current`.
    pub depends_on_current: bool,
}

impl Variable {
    /// Whether the value may be changed after initialization.
    #[must_use]
    pub fn tunable(&self) -> bool {
        matches!(self.variability, Variability::Tunable)
    }

    /// The start value written into the model description (inputs and parameters only).
    #[must_use]
    pub fn start(&self) -> Option<Value> {
        match self.access {
            Access::Input => Some(Value::Real(0.0)),
            Access::Param { get, .. } => Some(Value::Real(get(&Params::default()))),
            Access::Computed(_) => None,
        }
    }
}

const fn output(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    description: &'static str,
    get: fn(&Breaker) -> Value,
    depends_on_current: bool,
) -> Variable {
    Variable {
        name,
        vr,
        ty: ValueType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit,
        description,
        access: Access::Computed(get),
        depends_on_current,
    }
}

const fn discrete(
    name: &'static str,
    vr: u32,
    ty: ValueType,
    unit: Option<&'static str>,
    description: &'static str,
    get: fn(&Breaker) -> Value,
) -> Variable {
    Variable {
        name,
        vr,
        ty,
        causality: Causality::Output,
        variability: Variability::Discrete,
        unit,
        description,
        access: Access::Computed(get),
        depends_on_current: false,
    }
}

const fn param(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    description: &'static str,
    get: fn(&Params) -> f64,
    set: fn(&mut Params, f64),
    range: Range,
) -> Variable {
    Variable {
        name,
        vr,
        ty: ValueType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        unit,
        description,
        access: Access::Param { get, set, range },
        depends_on_current: false,
    }
}

const fn calculated(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    description: &'static str,
    get: fn(&Breaker) -> Value,
) -> Variable {
    Variable {
        name,
        vr,
        ty: ValueType::Real,
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        unit,
        description,
        access: Access::Computed(get),
        depends_on_current: false,
    }
}

use Range::{Closed, Positive};
use Value::{Boolean, Integer, Real};

/// The variable table, sorted by value reference (one row per line: read it as a table).
#[rustfmt::skip]
pub static VARIABLES: &[Variable] = &[
    Variable {
        name: "current",
        vr: 1,
        ty: ValueType::Real,
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some("A"),
        description: "Instantaneous pole current (AC or DC, either sign)",
        access: Access::Input,
        depends_on_current: false,
    },
    output("force.holm", 101, Some("N"), "Holm constriction repulsion at the closed contacts, Eq. (15)", |b| Real(b.holm_force()), true),
    output("force.electromagnet", 102, Some("N"), "Armature pull of the magnetic release at its rest gap, Eq. (10)", |b| Real(b.electromagnet_force()), true),
    output("force.bimetal", 103, Some("N"), "Push of the thermobimetal on the trip bar, Eq. (11) against the calibrated gap", |b| Real(b.bimetal_force()), false),
    output("voltage", 201, Some("V"), "Voltage across the pole: i (R_path + R_contact + R_bimetal) while closed", |b| Real(b.voltage()), true),
    output("resistance", 202, Some("Ohm"), "Equivalent pole resistance u/i (for implicit coupling by the master)", |b| Real(b.resistance()), false),
    output("i2t", 203, Some("A2.s"), "Joule integral of the current since the start", |b| Real(b.state.i2t), false),
    output("temperature.conductor", 301, Some("K"), "Temperature of the conductor path (terminals, busbars, heater, contacts)", |b| Real(b.state.temperatures[CONDUCTOR]), false),
    output("temperature.bimetal", 302, Some("K"), "Temperature of the thermobimetal", |b| Real(b.state.temperatures[BIMETAL]), false),
    output("temperature.case", 303, Some("K"), "Temperature of the moulded case", |b| Real(b.state.temperatures[CASE]), false),
    output("temperature.handle", 304, Some("K"), "Temperature of the operating handle", |b| Real(b.state.temperatures[HANDLE]), false),
    discrete("trip.latched", 401, ValueType::Boolean, None, "The latch still holds the cradle", |b| Boolean(!b.state.tripped)),
    discrete("trip.tripped", 402, ValueType::Boolean, None, "The latch has released (stays true until reset)", |b| Boolean(b.state.tripped)),
    discrete("trip.time", 403, ValueType::Real, Some("s"), "Time of latch release; -1 before", |b| Real(b.state.trip_time)),
    discrete("trip.cause", 404, ValueType::Integer, None, "0 none, 1 magnetic, 2 thermal, 3 electrodynamic blow-open only", |b| Integer(b.state.trip_cause as i32)),
    discrete("solver.steps", 501, ValueType::Integer, None, "Accepted internal steps since the start", |b| Integer(saturating_i32(b.state.steps))),
    discrete("solver.rejected", 502, ValueType::Integer, None, "Rejected internal steps since the start", |b| Integer(saturating_i32(b.state.rejected))),
    param("rated_current", 1001, Some("A"), "Rated current In", |p| p.rated_current, |p, v| p.rated_current = v, Positive),
    param("setting.thermal", 1002, None, "Thermal setting Ir as a fraction of In (rms)", |p| p.setting_thermal, |p, v| p.setting_thermal = v, Closed(0.7, 1.0)),
    param("setting.instantaneous", 1003, None, "Instantaneous setting Ii as a multiple of In (rms at 50 Hz)", |p| p.setting_instantaneous, |p, v| p.setting_instantaneous = v, Closed(2.0, 20.0)),
    Variable {
        variability: Variability::Tunable,
        ..param("ambient_temperature", 1004, Some("K"), "Ambient temperature around the breaker", |p| p.ambient_temperature, |p, v| p.ambient_temperature = v, Closed(223.15, 373.15))
    },
    param("calibration.temperature", 1005, Some("K"), "Ambient temperature at which the settings are calibrated (IEC 60947-2: 40 degC)", |p| p.calibration_temperature, |p, v| p.calibration_temperature = v, Closed(223.15, 373.15)),
    param("calibration.steady_trip_ratio", 1006, None, "Multiple of Ir at which the bimetal releases in steady state at the calibration temperature", |p| p.steady_trip_ratio, |p, v| p.steady_trip_ratio = v, Closed(1.05, 1.3)),
    param("contact.force", 1010, Some("N"), "Contact force F_K of the closed contacts (paper: 19 N)", |p| p.contact_force, |p, v| p.contact_force = v, Positive),
    param("contact.xi", 1011, None, "Contact coefficient xi of Eq. (15) (paper: 0.46)", |p| p.contact.xi, |p, v| p.contact.xi = v, Closed(0.05, 1.0)),
    param("contact.hardness", 1012, Some("Pa"), "Brinell hardness H_B of the contact material (paper: 900 N/mm2)", |p| p.contact.hardness, |p, v| p.contact.hardness = v, Positive),
    param("contact.area", 1013, Some("m2"), "Apparent contact area S at point K", |p| p.contact.apparent_area, |p, v| p.contact.apparent_area = v, Positive),
    param("contact.resistivity", 1014, Some("Ohm.m"), "Resistivity of the contact material (paper: 3e-7 Ohm m)", |p| p.contact.resistivity, |p, v| p.contact.resistivity = v, Positive),
    param("holm.factor", 1015, None, "Calibration factor on the Holm force", |p| p.contact.holm_factor, |p, v| p.contact.holm_factor = v, Closed(0.0, 10.0)),
    param("path.resistance", 1020, Some("Ohm"), "Resistance of terminals, busbars and braid at 20 degC", |p| p.path_resistance, |p, v| p.path_resistance = v, Positive),
    param("bimetal.resistance", 1021, Some("Ohm"), "Resistance of the directly heated bimetal at 20 degC", |p| p.bimetal_resistance, |p, v| p.bimetal_resistance = v, Closed(0.0, 1.0)),
    param("resistance.tempco", 1022, Some("1/K"), "Temperature coefficient of path and bimetal resistance", |p| p.resistance_tempco, |p, v| p.resistance_tempco = v, Closed(0.0, 0.01)),
    param("bimetal.length", 1030, Some("m"), "Free length l of the bimetal strip", |p| p.bimetal.length, |p, v| p.bimetal.length = v, Positive),
    param("bimetal.width", 1031, Some("m"), "Width b of the bimetal strip", |p| p.bimetal.width, |p, v| p.bimetal.width = v, Positive),
    param("bimetal.thickness", 1032, Some("m"), "Thickness delta of the bimetal strip", |p| p.bimetal.thickness, |p, v| p.bimetal.thickness = v, Positive),
    param("bimetal.specific_deflection", 1033, Some("1/K"), "Specific thermal deflection k, Eq. (11)", |p| p.bimetal.specific_deflection, |p, v| p.bimetal.specific_deflection = v, Positive),
    param("bimetal.youngs_modulus", 1034, Some("Pa"), "Young's modulus E of the bimetal strip", |p| p.bimetal.youngs_modulus, |p, v| p.bimetal.youngs_modulus = v, Positive),
    param("bimetal.flat_temperature", 1035, Some("K"), "Temperature at which the strip is flat", |p| p.bimetal.flat_temperature, |p, v| p.bimetal.flat_temperature = v, Closed(173.15, 473.15)),
    param("latch.release_force", 1040, Some("N"), "Load at the trip bar that releases the latch", |p| p.latch_release_force, |p, v| p.latch_release_force = v, Positive),
    param("magnet.turns", 1050, None, "Turns of the release winding (1: the busbar passes once)", |p| p.magnet.turns, |p, v| p.magnet.turns = v, Closed(1.0, 100.0)),
    param("magnet.pole_area", 1051, Some("m2"), "Area S of each pole face, Eq. (10)", |p| p.magnet.pole_area, |p, v| p.magnet.pole_area = v, Positive),
    param("magnet.iron_length", 1052, Some("m"), "Mean iron path length of core and armature", |p| p.magnet.iron_length, |p, v| p.magnet.iron_length = v, Positive),
    param("magnet.mu_r", 1053, None, "Initial relative permeability of the iron (paper: 1000)", |p| p.magnet.mu_r, |p, v| p.magnet.mu_r = v, Closed(1.0, 1e6)),
    param("magnet.saturation", 1054, Some("T"), "Saturation polarisation of the iron", |p| p.magnet.saturation, |p, v| p.magnet.saturation = v, Positive),
    param("armature.gap", 1055, Some("m"), "Each of the two armature air gaps at rest", |p| p.armature_gap, |p, v| p.armature_gap = v, Positive),
    param("thermal.capacity.conductor", 1060, Some("J/K"), "Heat capacity of the conductor node", |p| p.thermal.capacity[CONDUCTOR], |p, v| p.thermal.capacity[CONDUCTOR] = v, Positive),
    param("thermal.capacity.bimetal", 1061, Some("J/K"), "Heat capacity of the bimetal node", |p| p.thermal.capacity[BIMETAL], |p, v| p.thermal.capacity[BIMETAL] = v, Positive),
    param("thermal.capacity.case", 1062, Some("J/K"), "Heat capacity of the case node", |p| p.thermal.capacity[CASE], |p, v| p.thermal.capacity[CASE] = v, Positive),
    param("thermal.capacity.handle", 1063, Some("J/K"), "Heat capacity of the handle node", |p| p.thermal.capacity[HANDLE], |p, v| p.thermal.capacity[HANDLE] = v, Positive),
    param("thermal.conductance.conductor_bimetal", 1070, Some("W/K"), "Conductance heater/conductor to bimetal", |p| p.thermal.links[0].2, |p, v| p.thermal.links[0].2 = v, Positive),
    param("thermal.conductance.conductor_case", 1071, Some("W/K"), "Conductance conductor to case", |p| p.thermal.links[1].2, |p, v| p.thermal.links[1].2 = v, Positive),
    param("thermal.conductance.bimetal_case", 1072, Some("W/K"), "Conductance bimetal to case", |p| p.thermal.links[2].2, |p, v| p.thermal.links[2].2 = v, Positive),
    param("thermal.conductance.case_handle", 1073, Some("W/K"), "Conductance case to handle", |p| p.thermal.links[3].2, |p, v| p.thermal.links[3].2 = v, Positive),
    param("thermal.to_ambient.conductor", 1074, Some("W/K"), "Conductance conductor to ambient (through the cables)", |p| p.thermal.to_ambient[CONDUCTOR], |p, v| p.thermal.to_ambient[CONDUCTOR] = v, Closed(0.0, 1e3)),
    param("thermal.to_ambient.case", 1075, Some("W/K"), "Conductance case to ambient", |p| p.thermal.to_ambient[CASE], |p, v| p.thermal.to_ambient[CASE] = v, Closed(0.0, 1e3)),
    param("thermal.to_ambient.handle", 1076, Some("W/K"), "Conductance handle to ambient", |p| p.thermal.to_ambient[HANDLE], |p, v| p.thermal.to_ambient[HANDLE] = v, Closed(0.0, 1e3)),
    calculated("calibration.tripbar_gap", 2001, Some("m"), "Dial gap between bimetal tip and trip bar, calibrated from Ir", |b| Real(b.calibration().tripbar_gap)),
    calculated("calibration.armature_preload", 2002, Some("N"), "Preload of the armature return spring, calibrated from Ii", |b| Real(b.calibration().armature_preload)),
    calculated("calibration.magnetic_threshold", 2003, Some("A"), "Peak current at which the armature moves (sqrt(2) Ii)", |b| Real(b.calibration().magnetic_threshold)),
    calculated("calibration.bimetal_trip_temperature", 2004, Some("K"), "Bimetal temperature at which the thermal release acts", |b| Real(b.calibration().bimetal_trip_temperature)),
];

fn saturating_i32(n: u64) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX)
}

/// The row for a value reference, if any.
#[must_use]
pub fn by_vr(vr: u32) -> Option<&'static Variable> {
    VARIABLES
        .binary_search_by_key(&vr, |v| v.vr)
        .ok()
        .map(|k| &VARIABLES[k])
}

/// The row for a name, if any.
#[must_use]
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// Value reference of the input `current`.
pub const VR_CURRENT: u32 = 1;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_sorted_by_unique_value_reference_and_names_are_unique() {
        for w in VARIABLES.windows(2) {
            assert!(w[0].vr < w[1].vr, "{} / {}", w[0].name, w[1].name);
        }
        let mut names: Vec<_> = VARIABLES.iter().map(|v| v.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), VARIABLES.len());
        assert_eq!(by_vr(VR_CURRENT).unwrap().name, "current");
    }

    #[test]
    fn every_parameter_start_value_is_in_its_range() {
        for v in VARIABLES {
            if let Access::Param { range, get, .. } = v.access {
                let x = get(&Params::default());
                let ok = match range {
                    Range::Finite => x.is_finite(),
                    Positive => x > 0.0,
                    Closed(lo, hi) => (lo..=hi).contains(&x),
                };
                assert!(ok, "{} = {x}", v.name);
            }
        }
    }

    #[test]
    fn parameter_setters_write_what_getters_read() {
        for v in VARIABLES {
            if let Access::Param { get, set, .. } = v.access {
                let mut p = Params::default();
                let x = get(&p) * 1.01 + 1e-9;
                set(&mut p, x);
                assert_eq!(get(&p), x, "{}", v.name);
            }
        }
    }
}
