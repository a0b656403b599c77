//! The variable table: the single source of truth for the FMU's interface (DESIGN 4.3, STYLE rule 5).
//! `modelDescription.xml`, the documentation page, `flextrip describe` and the get/set dispatch of
//! the FMI layer are all generated from [`VARIABLES`].
//!
//! Value references are allocated in ranges per subsystem and never reused: 1 input; 100-199 forces;
//! 200-299 electrical; 300-399 temperatures; 400-499 trip state; 500-599 solver statistics; 600-699
//! contact kinematics and flexibility; 700-799 arc; 1000-1999 parameters (1200-1299 the mechanism's
//! springs); 2000-2999 calculated
//! parameters. Retired references (not reused): 1010 (`contact.force` was a parameter; F_K now comes
//! from the mechanism, output 607), 1030 and 1055 (`bimetal.length`, `armature.gap` are geometry of the
//! mechanism model, now calculated parameters 2006 and 2007).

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
            Access::Param { get, .. } => Some(self.value_of(get(&Params::default()))),
            Access::Computed(_) => None,
        }
    }

    /// A parameter's stored number as a value of this variable's type.
    #[must_use]
    pub fn value_of(&self, x: f64) -> Value {
        match self.ty {
            ValueType::Real => Value::Real(x),
            // parameters are integral by their range check
            ValueType::Integer => Value::Integer(x as i32),
            ValueType::Boolean => Value::Boolean(x != 0.0),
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

const fn typed_param(
    name: &'static str,
    vr: u32,
    ty: ValueType,
    description: &'static str,
    get: fn(&Params) -> f64,
    set: fn(&mut Params, f64),
    range: Range,
) -> Variable {
    Variable {
        ty,
        ..param(name, vr, None, description, get, set, range)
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
    output("force.holm", 101, Some("N"), "Holm constriction repulsion at the closed contacts, Eq. (15), with the contact force F_K of the mechanism (0 when apart)", |b| Real(b.holm_force()), true),
    output("force.electromagnet", 102, Some("N"), "Armature pull of the magnetic release at the armature's present air gap, Eq. (10)", |b| Real(b.electromagnet_force()), true),
    output("force.bimetal", 103, Some("N"), "Push of the thermobimetal tip on the trip bar (contact force of the bent cantilever, Eq. (11))", |b| Real(b.bimetal_force()), false),
    output("force.lorentz", 104, Some("N"), "Loop (Lorentz) repulsion on the moving contact, Eq. (16), Biot-Savart over the conductor path, referred to K (torque about the pivot / r_K)", |b| Real(b.lorentz_force()), true),
    output("force.electrodynamic", 105, Some("N"), "F_ed = F_Holm + F_Lorentz, Eq. (14), at K", |b| Real(b.electrodynamic_force()), true),
    output("voltage", 201, Some("V"), "Voltage across the pole: i (R_path + R_contact + R_bimetal) while closed, arc voltage + path drop while arcing, i R_open when open", |b| Real(b.voltage()), true),
    output("resistance", 202, Some("Ohm"), "Equivalent pole resistance u/i (for implicit coupling by the master)", |b| Real(b.resistance()), true),
    output("i2t", 203, Some("A2.s"), "Joule integral of the current since the start", |b| Real(b.state.i2t), false),
    output("temperature.conductor", 301, Some("K"), "Temperature of the conductor path (terminals, busbars, heater, contacts)", |b| Real(b.state.temperatures[CONDUCTOR]), false),
    output("temperature.bimetal", 302, Some("K"), "Temperature of the thermobimetal", |b| Real(b.state.temperatures[BIMETAL]), false),
    output("temperature.case", 303, Some("K"), "Temperature of the moulded case", |b| Real(b.state.temperatures[CASE]), false),
    output("temperature.handle", 304, Some("K"), "Temperature of the operating handle", |b| Real(b.state.temperatures[HANDLE]), false),
    discrete("trip.latched", 401, ValueType::Boolean, None, "The latch still holds the cradle", |b| Boolean(!b.state.tripped)),
    discrete("trip.tripped", 402, ValueType::Boolean, None, "The latch has released (stays true until reset)", |b| Boolean(b.state.tripped)),
    discrete("trip.time", 403, ValueType::Real, Some("s"), "Time of latch release; -1 before", |b| Real(b.state.trip_time)),
    discrete("trip.cause", 404, ValueType::Integer, None, "0 none, 1 magnetic, 2 thermal, 3 electrodynamic blow-open only (contacts blown open, latch holding)", |b| Integer(b.state.trip_cause as i32)),
    discrete("solver.steps", 501, ValueType::Integer, None, "Accepted internal steps since the start (thermal network and mechanism)", |b| Integer(saturating_i32(b.state.steps + b.mechanism().stats()[0]))),
    discrete("solver.rejected", 502, ValueType::Integer, None, "Rejected internal steps since the start (thermal network and mechanism)", |b| Integer(saturating_i32(b.state.rejected + b.mechanism().stats()[1]))),
    discrete("solver.newton_iterations", 503, ValueType::Integer, None, "Newton iterations of the mechanism integrator since the start", |b| Integer(saturating_i32(b.mechanism().stats()[2]))),
    output("contact.angle", 601, Some("rad"), "Opening angle theta_K of the moving contact about its pivot, 0 = closed", |b| Real(b.mechanism().st.kin.angle), false),
    output("contact.gap", 602, Some("m"), "Distance between the contact surfaces, 0 while touching", |b| Real(b.mechanism().st.kin.gap), false),
    output("contact.displacement", 603, Some("m"), "Displacement S_K of the contact point K from its closed position", |b| Real(b.mechanism().st.kin.displacement), false),
    output("contact.velocity", 604, Some("m/s"), "Speed v_K of the contact point K", |b| Real(b.mechanism().st.kin.velocity), false),
    output("contact.acceleration", 605, Some("m/s2"), "Magnitude of the acceleration a_K of the contact point K", |b| Real(b.mechanism().st.kin.acceleration), false),
    output("contact.torque", 606, Some("N.m"), "Torque M_K of the electrodynamic force on the moving contact about its pivot", |b| Real(b.contact_torque()), true),
    output("contact.force", 607, Some("N"), "Contact pressure force F_K between fixed and moving contact (0 when apart)", |b| Real(b.contact_force()), true),
    output("flex.tip_deflection", 610, Some("m"), "Elastic deflection of the contact point K normal to the moving contact arm (0 in rigid mode)", |b| Real(b.mechanism().st.kin.tip_deflection), false),
    discrete("arc.active", 701, ValueType::Boolean, None, "An arc burns between the contacts", |b| Boolean(b.state.arc.is_burning())),
    output("arc.energy", 702, Some("J"), "Arc energy: integral of u i while arcing", |b| Real(b.state.arc.energy), false),
    output("arc.duration", 703, Some("s"), "Total arcing time so far", |b| Real(b.state.arc.duration), false),
    param("rated_current", 1001, Some("A"), "Rated current In", |p| p.rated_current, |p, v| p.rated_current = v, Positive),
    param("setting.thermal", 1002, None, "Thermal setting Ir as a fraction of In (rms)", |p| p.setting_thermal, |p, v| p.setting_thermal = v, Closed(0.7, 1.0)),
    param("setting.instantaneous", 1003, None, "Instantaneous setting Ii as a multiple of In (rms at 50 Hz)", |p| p.setting_instantaneous, |p, v| p.setting_instantaneous = v, Closed(2.0, 20.0)),
    Variable {
        variability: Variability::Tunable,
        ..param("ambient_temperature", 1004, Some("K"), "Ambient temperature around the breaker", |p| p.ambient_temperature, |p, v| p.ambient_temperature = v, Closed(223.15, 373.15))
    },
    param("calibration.temperature", 1005, Some("K"), "Ambient temperature at which the settings are calibrated (IEC 60947-2: 40 degC)", |p| p.calibration_temperature, |p, v| p.calibration_temperature = v, Closed(223.15, 373.15)),
    param("calibration.steady_trip_ratio", 1006, None, "Multiple of Ir at which the bimetal releases in steady state at the calibration temperature", |p| p.steady_trip_ratio, |p, v| p.steady_trip_ratio = v, Closed(1.05, 1.3)),
    param("contact.xi", 1011, None, "Contact coefficient xi of Eq. (15) (paper: 0.46)", |p| p.contact.xi, |p, v| p.contact.xi = v, Closed(0.05, 1.0)),
    param("contact.hardness", 1012, Some("Pa"), "Brinell hardness H_B of the contact material (paper: 900 N/mm2)", |p| p.contact.hardness, |p, v| p.contact.hardness = v, Positive),
    param("contact.area", 1013, Some("m2"), "Apparent contact area S at point K", |p| p.contact.apparent_area, |p, v| p.contact.apparent_area = v, Positive),
    param("contact.resistivity", 1014, Some("Ohm.m"), "Resistivity of the contact material (paper: 3e-7 Ohm m)", |p| p.contact.resistivity, |p, v| p.contact.resistivity = v, Positive),
    param("holm.factor", 1015, None, "Calibration factor on the Holm force", |p| p.contact.holm_factor, |p, v| p.contact.holm_factor = v, Closed(0.0, 10.0)),
    param("path.resistance", 1020, Some("Ohm"), "Resistance of terminals, busbars and braid at 20 degC", |p| p.path_resistance, |p, v| p.path_resistance = v, Positive),
    param("bimetal.resistance", 1021, Some("Ohm"), "Resistance of the directly heated bimetal at 20 degC", |p| p.bimetal_resistance, |p, v| p.bimetal_resistance = v, Closed(0.0, 1.0)),
    param("resistance.tempco", 1022, Some("1/K"), "Temperature coefficient of path and bimetal resistance", |p| p.resistance_tempco, |p, v| p.resistance_tempco = v, Closed(0.0, 0.01)),
    param("bimetal.width", 1031, Some("m"), "Width b of the bimetal strip", |p| p.bimetal.width, |p, v| p.bimetal.width = v, Positive),
    param("bimetal.thickness", 1032, Some("m"), "Thickness delta of the bimetal strip", |p| p.bimetal.thickness, |p, v| p.bimetal.thickness = v, Positive),
    param("bimetal.specific_deflection", 1033, Some("1/K"), "Specific thermal deflection k, Eq. (11)", |p| p.bimetal.specific_deflection, |p, v| p.bimetal.specific_deflection = v, Positive),
    param("bimetal.youngs_modulus", 1034, Some("Pa"), "Young's modulus E of the bimetal strip", |p| p.bimetal.youngs_modulus, |p, v| p.bimetal.youngs_modulus = v, Positive),
    param("bimetal.flat_temperature", 1035, Some("K"), "Temperature at which the strip is flat", |p| p.bimetal.flat_temperature, |p, v| p.bimetal.flat_temperature = v, Closed(173.15, 473.15)),
    param("magnet.turns", 1050, None, "Turns of the release winding (1: the busbar passes once)", |p| p.magnet.turns, |p, v| p.magnet.turns = v, Closed(1.0, 100.0)),
    param("magnet.pole_area", 1051, Some("m2"), "Area S of each pole face, Eq. (10)", |p| p.magnet.pole_area, |p, v| p.magnet.pole_area = v, Positive),
    param("magnet.iron_length", 1052, Some("m"), "Mean iron path length of core and armature", |p| p.magnet.iron_length, |p, v| p.magnet.iron_length = v, Positive),
    param("magnet.mu_r", 1053, None, "Initial relative permeability of the iron (paper: 1000)", |p| p.magnet.mu_r, |p, v| p.magnet.mu_r = v, Closed(1.0, 1e6)),
    param("magnet.saturation", 1054, Some("T"), "Saturation polarisation of the iron", |p| p.magnet.saturation, |p, v| p.magnet.saturation = v, Positive),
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
    typed_param("flexible", 1100, ValueType::Boolean, "Flexible bodies as in the mechanism model (true: the paper's 'considering structure flexibility'); false makes every body rigid except the bimetal", |p| if p.flexible { 1.0 } else { 0.0 }, |p, v| p.flexible = v != 0.0, Closed(0.0, 1.0)),
    typed_param("flex.modes", 1101, ValueType::Integer, "Retained fixed-interface (Craig-Bampton) modes of every flexible beam (replaces the model file's counts)", |p| f64::from(p.flex_modes), |p, v| p.flex_modes = v as u32, Closed(1.0, 12.0)),
    param("solver.rtol", 1102, None, "Relative tolerance of the mechanism integrator's error control", |p| p.solver_rtol, |p, v| p.solver_rtol = v, Closed(1e-10, 1e-2)),
    param("solver.rho_inf", 1103, None, "Spectral radius at infinity of the generalized-alpha integrator (1: no numerical damping; 0.6 damps the vibrations a step does not resolve faster, for about 0.9 x the work of the default 0.8: README, Known limits)", |p| p.solver_rho_inf, |p, v| p.solver_rho_inf = v, Closed(0.0, 1.0)),
    param("arc.electrode_voltage", 1110, Some("V"), "Sum of anode and cathode falls at the contact roots (DESIGN 5.6: 20 V)", |p| p.arc.u_electrode, |p, v| p.arc.u_electrode = v, Closed(0.0, 200.0)),
    param("arc.column_field", 1111, Some("V/m"), "Field strength of the arc column", |p| p.arc.e_column, |p, v| p.arc.e_column = v, Closed(0.0, 1e5)),
    param("arc.plate_voltage", 1112, Some("V"), "Voltage added by each splitter-plate gap (DESIGN 5.6: 25 V)", |p| p.arc.u_plate, |p, v| p.arc.u_plate = v, Closed(0.0, 200.0)),
    typed_param("arc.plates", 1113, ValueType::Integer, "Number of splitter-plate gaps the arc is divided into (DESIGN 5.6: 10-12)", |p| f64::from(p.arc.plates), |p, v| p.arc.plates = v as u32, Closed(0.0, 40.0)),
    param("arc.time_constant", 1114, Some("s"), "Time constant of the first-order lag of the arc voltage", |p| p.arc.tau, |p, v| p.arc.tau = v, Closed(1e-7, 1e-2)),
    param("arc.min_gap", 1115, Some("m"), "Minimum contact gap for extinction at a current zero", |p| p.arc.min_gap, |p, v| p.arc.min_gap = v, Closed(0.0, 0.05)),
    param("arc.min_current", 1116, Some("A"), "Minimum arc current: no arc below it, re-strike above it through an open pole", |p| p.arc.min_arc_current, |p, v| p.arc.min_arc_current = v, Closed(1e-3, 100.0)),
    typed_param("arc.law", 1117, ValueType::Integer, "Arc voltage law: 0 the lagged electrode, column and splitter-plate law (DESIGN 5.6), 1 Modelica OpenerWithArc, u = min(Vmax, V0 + dVdt (t - t_separation)) sign(i) until the current zero (arc.opener.*)", |p| f64::from(p.arc_law), |p, v| p.arc_law = v as u32, Closed(0.0, 1.0)),
    param("arc.opener.v0", 1118, Some("V"), "OpenerWithArc law: arc voltage V0 at the separation (Modelica: 30 V)", |p| p.opener[0], |p, v| p.opener[0] = v, Closed(0.0, 1e4)),
    param("arc.opener.dvdt", 1119, Some("V/s"), "OpenerWithArc law: rise dVdt of the arc voltage (Modelica: 10e3 V/s)", |p| p.opener[1], |p, v| p.opener[1] = v, Positive),
    param("arc.opener.vmax", 1120, Some("V"), "OpenerWithArc law: largest arc voltage Vmax, at least V0 (Modelica: 60 V)", |p| p.opener[2], |p, v| p.opener[2] = v, Closed(0.0, 1e4)),
    param("spring.main.stiffness", 1201, Some("N/m"), "Rate of the main spring J-B (paper: k_main = 14.4 N/mm); replaces the model file's main_spring stiffness", |p| p.springs.main_stiffness, |p, v| p.springs.main_stiffness = v, Positive),
    param("spring.main.initial_tension", 1202, Some("N"), "Initial tension of the main spring (its tension at the free length; 0 for the default spring, positive for a close-wound one); replaces the model file's main_spring preload", |p| p.springs.main_initial_tension, |p, v| p.springs.main_initial_tension = v, Closed(0.0, 1000.0)),
    param("spring.main.damping", 1203, Some("N.s/m"), "Damping of the main spring (paper: 1.1e-4 N s/mm)", |p| p.springs.main_damping, |p, v| p.springs.main_damping = v, Closed(0.0, 100.0)),
    param("spring.contact.stiffness", 1204, Some("N.m/rad"), "Rate of the contact spring between main shaft and contact arm", |p| p.springs.contact_stiffness, |p, v| p.springs.contact_stiffness = v, Positive),
    param("spring.contact.preload", 1205, Some("N.m"), "Contact-spring torque at the arm stop; with the 3 deg over-travel it sets the closed contact force (calibration.contact_force, default 19 N)", |p| p.springs.contact_preload, |p, v| p.springs.contact_preload = v, Closed(0.0, 10.0)),
    calculated("calibration.tripbar_gap", 2001, Some("m"), "Dial gap between bimetal tip and trip bar, calibrated from Ir", |b| Real(b.calibration().tripbar_gap)),
    calculated("calibration.armature_preload", 2002, Some("N"), "Preload of the armature return spring, calibrated from Ii", |b| Real(b.calibration().armature_preload)),
    calculated("calibration.magnetic_threshold", 2003, Some("A"), "Peak current at which the armature moves (sqrt(2) Ii)", |b| Real(b.calibration().magnetic_threshold)),
    calculated("calibration.bimetal_trip_temperature", 2004, Some("K"), "Bimetal temperature at which the thermal release acts", |b| Real(b.calibration().bimetal_trip_temperature)),
    calculated("calibration.contact_force", 2005, Some("N"), "Contact force F_K of the closed mechanism without current (contact-spring over-travel; paper: 19 N)", |b| Real(b.mechanism().closed_contact_force())),
    calculated("bimetal.length", 2006, Some("m"), "Free length l of the bimetal strip (geometry of the mechanism model)", |b| Real(b.params().bimetal.length)),
    calculated("armature.gap", 2007, Some("m"), "Each of the two armature air gaps at rest (geometry of the mechanism model)", |b| Real(b.params().armature_gap)),
    calculated("calibration.blow_open_current", 2008, Some("A"), "Current above which the electrodynamic force reaches half the closed contact force and the mechanism is integrated", |b| Real(b.blow_open_current())),
    calculated("latch.release_force", 2009, Some("N"), "Bimetal push on the trip bar at which the latch releases in quasi-static creep (measured on the mechanism: the limit point of the latched creep path)", |b| Real(b.params().latch_release_force)),
    calculated("latch.release_travel", 2010, Some("m"), "Travel of the bimetal tip from first touch of the trip bar to the latch release (measured with latch.release_force)", |b| Real(b.params().latch_release_travel)),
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
                let x = match v.ty {
                    ValueType::Real => get(&p) * 1.01 + 1e-9,
                    // Boolean: the other value; Integer: one more
                    ValueType::Boolean => 1.0 - get(&p),
                    ValueType::Integer => get(&p) + 1.0,
                };
                set(&mut p, x);
                assert_eq!(get(&p), x, "{}", v.name);
            }
        }
    }
}
