//! Co-simulation driver: owns time, the parameters and the model; checks and performs communication
//! steps (landing exactly on t + h with the model's internal sub-steps); handles the input and its
//! first-order derivative, directional derivatives, snapshots and their portable serialization.
//! Nothing here knows about FMI types; the FMI layer maps [`CosimError`] to statuses and log lines.

mod builds;
pub mod serialize;

use crate::breaker::variables::{Access, Range, VARIABLES, VR_CURRENT, Value, ValueType, by_vr};
use crate::breaker::{AdvanceError, Breaker, BuildError, Event, Params};
use crate::mbd::model_file::ModelFile;
use builds::Built;
use std::path::Path;
use std::sync::Arc;

/// A number as a message shows it: the shortest decimal that reads back to the same value, in
/// exponent notation outside [1e-4, 1e9) (so that 1e300 or 1e-300 from a caller does not print as
/// 300 digits).
struct Num(f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// File name of the mechanism model in the FMU's `resources/`.
pub const MODEL_FILE: &str = "mccb.toml";

/// The default mechanism model compiled into the library (the same file as `resources/mccb.toml` of
/// the packaged FMU), used when no resource location is given.
pub const DEFAULT_MODEL: &str = include_str!("../../fmu/resources/mccb.toml");

/// The mechanism model: `resources/mccb.toml` under `resources` when given, else the built-in default
/// (the second value then says why, for a log line).
///
/// # Errors
/// [`CosimError::Build`]-like [`CosimError::BadState`] never; [`CosimError::Unsupported`] with the
/// parse error when the file exists but is invalid or unreadable.
pub fn load_model(
    resources: Option<&Path>,
) -> Result<(Arc<ModelFile>, Option<String>), CosimError> {
    let bad = |what: String| CosimError::Unsupported(what);
    match resources {
        Some(dir) if dir.join(MODEL_FILE).is_file() => {
            let path = dir.join(MODEL_FILE);
            let mut m = ModelFile::load(&path.to_string_lossy())
                .map_err(|e| bad(format!("mechanism model {}: {e}", path.display())))?;
            if builds::shareable(&m) {
                // the directory resolves superelement files only: without them the model is the
                // same wherever the FMU was unpacked, and its builds are shared (`builds`)
                m.base_dir = None;
            }
            Ok((Arc::new(m), None))
        }
        other => {
            let m = ModelFile::parse(DEFAULT_MODEL)
                .map_err(|e| bad(format!("built-in mechanism model: {e}")))?;
            let why = match other {
                Some(dir) => format!(
                    "no {MODEL_FILE} in the resource directory {}: using the built-in default mechanism",
                    dir.display()
                ),
                None => "no resource location given: using the built-in default mechanism".into(),
            };
            Ok((Arc::new(m), Some(why)))
        }
    }
}

/// The phase of the instance, which decides what may be set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated, before initialization mode.
    Instantiated,
    /// Initialization mode.
    Initialization,
    /// After initialization (stepping).
    Stepping,
}

/// What went wrong, with enough context for a log line.
#[derive(Clone, Debug, PartialEq)]
pub enum CosimError {
    /// No variable has this value reference (of this type).
    UnknownVr {
        /// The value reference.
        vr: u32,
        /// The type the caller asked for.
        ty: ValueType,
    },
    /// The variable exists but cannot be set now.
    NotSettable {
        /// Its name.
        name: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// The value is not acceptable.
    BadValue {
        /// Variable name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is accepted.
        expected: String,
    },
    /// The model could not be built (invalid parameter combination).
    Build(BuildError),
    /// A doStep argument is wrong.
    BadStep(String),
    /// The model left its validity during a step; the state is valid at `time`.
    Advance(AdvanceError),
    /// A serialized state could not be read.
    BadState(String),
    /// Something not supported by this FMU.
    Unsupported(String),
}

impl std::fmt::Display for CosimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::UnknownVr { vr, ty } => write!(f, "unknown value reference {vr} for type {ty:?}"),
            Self::NotSettable { name, reason } => {
                write!(f, "variable '{name}' cannot be set: {reason}")
            }
            Self::BadValue {
                name,
                value,
                expected,
            } => {
                write!(
                    f,
                    "variable '{name}': value {} rejected, expected {expected}",
                    Num(*value)
                )
            }
            Self::Build(e) => write!(f, "invalid parameters: {e}"),
            Self::BadStep(m) | Self::BadState(m) | Self::Unsupported(m) => f.write_str(m),
            Self::Advance(e) => e.fmt(f),
        }
    }
}

/// The driver of one FMU instance.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The mechanism model the breaker is built from.
    model: Arc<ModelFile>,
    /// Parameters as set by the user (applied to the model at the end of initialization).
    params: Params,
    /// The model; rebuilt from `params` whenever they change before stepping.
    breaker: Breaker,
    /// `params` changed since `breaker` was built.
    dirty: bool,
    /// The breaker as this instance last built or copied it, before any step, with the parameters
    /// it was built from: a build from the same parameters is a copy of it ([`builds`]). Shared by
    /// copies of the instance.
    built: Arc<Built>,
    /// The phase of the instance.
    phase: Phase,
    /// Current time, s.
    time: f64,
    /// Stop time from setupExperiment, s, if defined.
    stop_time: Option<f64>,
    /// The model can no longer be stepped (it left its validity).
    terminated: bool,
    /// Time up to which the last doStep succeeded, s.
    last_successful_time: f64,
}

/// Relative tolerance on comparing communication points with the internal time.
const TIME_TOLERANCE: f64 = 1e-9;

impl Simulation {
    /// A new instance of `model` with default parameters at t = 0.
    ///
    /// # Errors
    /// [`CosimError::Build`] when the model does not give a valid breaker with the default parameters.
    pub fn new(model: Arc<ModelFile>) -> Result<Self, CosimError> {
        Self::with_defaults(model, None)
    }

    /// A new instance of `model` with default parameters at t = 0, its breaker a copy of `built`'s
    /// or of the process's build of the defaults when there is one ([`builds`]), built otherwise.
    fn with_defaults(
        model: Arc<ModelFile>,
        built: Option<&Arc<Built>>,
    ) -> Result<Self, CosimError> {
        let params = Params::default();
        let (breaker, built) = obtain(&model, &params, built)?;
        Ok(Self {
            model,
            params,
            breaker,
            dirty: false,
            built,
            phase: Phase::Instantiated,
            time: 0.0,
            stop_time: None,
            terminated: false,
            last_successful_time: 0.0,
        })
    }

    /// The mechanism model.
    #[must_use]
    pub fn model(&self) -> &Arc<ModelFile> {
        &self.model
    }

    /// The phase of the instance.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Enters initialization mode.
    pub fn enter_initialization(&mut self) {
        self.phase = Phase::Initialization;
    }

    /// Current time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Whether the model can no longer be stepped.
    #[must_use]
    pub fn terminated(&self) -> bool {
        self.terminated
    }

    /// Time up to which the last step succeeded, s.
    #[must_use]
    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// Takes the model's events since the last call (no allocation when there are none, the usual
    /// case of a step).
    pub fn drain_events(&mut self) -> Vec<Event> {
        if self.breaker.has_events() {
            self.breaker.drain_events().collect()
        } else {
            Vec::new()
        }
    }

    /// Takes over the integrator's workspaces of `other`, which is about to be replaced by this copy
    /// (fmi2SetFMUstate): the copy then does not allocate its own at its first step.
    pub fn adopt_workspace(&mut self, other: &mut Simulation) {
        self.breaker.adopt_workspace(&mut other.breaker);
    }

    /// The model (read-only).
    #[must_use]
    pub fn breaker(&self) -> &Breaker {
        &self.breaker
    }

    /// Start and stop time from setupExperiment.
    ///
    /// # Errors
    /// [`CosimError::BadStep`] for non-finite times or a stop time before the start time.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CosimError> {
        if !start.is_finite() || stop.is_some_and(|s| !s.is_finite() || s < start) {
            return Err(CosimError::BadStep(format!(
                "setupExperiment: invalid start time {} s / stop time {}",
                Num(start),
                stop.map_or("none".to_string(), |s| format!("{} s", Num(s)))
            )));
        }
        self.time = start;
        self.last_successful_time = start;
        self.stop_time = stop;
        Ok(())
    }

    /// Builds the model from the parameters if they changed (calculated parameters become readable).
    ///
    /// # Errors
    /// [`CosimError::Build`] when the parameters do not give a valid model.
    pub fn rebuild_if_dirty(&mut self) -> Result<(), CosimError> {
        if self.dirty {
            let (mut b, built) = obtain(&self.model, &self.params, Some(&self.built))?;
            self.built = built;
            // the inputs set before the build (the current, and its slope for the first step) carry over
            b.state.current = self.breaker.state.current;
            b.state.current_derivative = self.breaker.state.current_derivative;
            self.breaker = b;
            self.dirty = false;
        }
        Ok(())
    }

    /// Ends initialization: the model starts cold (all nodes at ambient) from the final parameters.
    ///
    /// # Errors
    /// [`CosimError::Build`] when the parameters do not give a valid model.
    pub fn exit_initialization(&mut self) -> Result<(), CosimError> {
        self.dirty = true;
        self.rebuild_if_dirty()?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    /// The operation check of the instantaneous release ([`Breaker::instantaneous_release_check`])
    /// on the breaker as built from the present parameters, before any step (whatever this instance
    /// did since): made once per build and kept with it (the module `cosim::builds`).
    ///
    /// # Errors
    /// [`CosimError::Build`] when the parameters changed since the last build and do not give a valid
    /// model; the inner result is the check's.
    pub fn release_check(&mut self) -> Result<Result<Option<f64>, AdvanceError>, CosimError> {
        self.rebuild_if_dirty()?;
        Ok(self.built.release_check())
    }

    /// Reads a variable.
    ///
    /// # Errors
    /// [`CosimError::UnknownVr`] when no variable of type `ty` has reference `vr`; [`CosimError::Build`]
    /// when a calculated parameter is asked for and the parameters are invalid.
    pub fn get(&mut self, vr: u32, ty: ValueType) -> Result<Value, CosimError> {
        let var = by_vr(vr)
            .filter(|v| v.ty == ty)
            .ok_or(CosimError::UnknownVr { vr, ty })?;
        Ok(match var.access {
            Access::Input => Value::Real(self.breaker.state.current),
            Access::Param { get, .. } => var.value_of(get(&self.params)),
            Access::Computed(get) => {
                self.rebuild_if_dirty()?;
                get(&self.breaker)
            }
        })
    }

    /// Writes a Real variable.
    ///
    /// # Errors
    /// [`CosimError`] for an unknown reference, a variable not settable in the present phase, or a bad
    /// value.
    pub fn set_real(&mut self, vr: u32, x: f64) -> Result<(), CosimError> {
        self.set_value(vr, ValueType::Real, x)
    }

    /// Writes a variable of type `ty` (Integer and Boolean values as 0/1 or the integer in `x`).
    ///
    /// # Errors
    /// [`CosimError`] for an unknown reference, a variable not settable in the present phase, or a bad
    /// value.
    pub fn set_value(&mut self, vr: u32, ty: ValueType, x: f64) -> Result<(), CosimError> {
        let phase = self.phase;
        let var = by_vr(vr)
            .filter(|v| v.ty == ty)
            .ok_or(CosimError::UnknownVr { vr, ty })?;
        let bad = |expected: &str| CosimError::BadValue {
            name: var.name,
            value: x,
            expected: expected.to_string(),
        };
        match var.access {
            Access::Input => {
                if !x.is_finite() {
                    return Err(bad("a finite current in A"));
                }
                self.breaker.state.current = x;
                Ok(())
            }
            Access::Computed(_) => Err(CosimError::NotSettable {
                name: var.name,
                reason: "it is an output or calculated parameter",
            }),
            Access::Param { set, range, .. } => {
                if phase == Phase::Stepping && !var.tunable() {
                    return Err(CosimError::NotSettable {
                        name: var.name,
                        reason: "it is a fixed parameter and initialization has ended",
                    });
                }
                match range {
                    Range::Finite if !x.is_finite() => return Err(bad("a finite number")),
                    Range::Positive if !(x.is_finite() && x > 0.0) => {
                        return Err(bad("a finite number > 0"));
                    }
                    Range::Closed(lo, hi) if !(lo..=hi).contains(&x) => {
                        return Err(bad(&format!("a value in [{}, {}]", Num(lo), Num(hi))));
                    }
                    _ => {}
                }
                set(&mut self.params, x);
                if phase == Phase::Stepping {
                    // tunable while stepping: only the ambient temperature is; apply it in place
                    self.breaker
                        .set_ambient_temperature(self.params.ambient_temperature);
                } else {
                    self.dirty = true;
                }
                Ok(())
            }
        }
    }

    /// Sets the first time derivative of the input current for the next step.
    ///
    /// # Errors
    /// [`CosimError`] for a reference other than `current`, an order other than 1, a non-finite value
    /// ([`Simulation::check_input_derivative`]); nothing changes then.
    pub fn set_input_derivative(&mut self, vr: u32, order: i32, x: f64) -> Result<(), CosimError> {
        Self::check_input_derivative(vr, order, x)?;
        self.breaker.state.current_derivative = x;
        Ok(())
    }

    /// Whether [`Simulation::set_input_derivative`] accepts (`vr`, `order`, `x`), without setting
    /// anything: a caller that sets several derivatives all or nothing checks them all first.
    ///
    /// # Errors
    /// [`CosimError`] for a reference other than `current`, an order other than 1, a non-finite value.
    pub fn check_input_derivative(vr: u32, order: i32, x: f64) -> Result<(), CosimError> {
        if vr != VR_CURRENT {
            return Err(CosimError::Unsupported(format!(
                "value reference {vr} is not a Real input; only 'current' (1) takes derivatives"
            )));
        }
        if order != 1 {
            return Err(CosimError::Unsupported(format!(
                "input derivative of order {order}: only order 1 is used (linear interpolation inside the step)"
            )));
        }
        if !x.is_finite() {
            return Err(CosimError::BadValue {
                name: "current",
                value: x,
                expected: "a finite derivative in A/s".into(),
            });
        }
        Ok(())
    }

    /// Performs one communication step from `t` over `h`.
    ///
    /// # Errors
    /// [`CosimError::BadStep`] for a wrong communication point, a non-positive or non-finite step or a
    /// step past the stop time (nothing changes); [`CosimError::Advance`] when the model left its
    /// validity (the instance is then terminated, valid at `last_successful_time`).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CosimError> {
        if self.terminated {
            return Err(CosimError::BadStep(format!(
                "the model terminated at t = {} s and cannot be stepped further; reset it",
                self.last_successful_time
            )));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(CosimError::BadStep(format!(
                "communicationStepSize = {}: must be finite and > 0",
                Num(h)
            )));
        }
        if !t.is_finite() || (t - self.time).abs() > TIME_TOLERANCE * self.time.abs().max(1.0) {
            return Err(CosimError::BadStep(format!(
                "currentCommunicationPoint = {} s does not match the FMU's time {} s",
                Num(t),
                self.time
            )));
        }
        let t1 = self.time + h;
        if let Some(stop) = self.stop_time
            && t1 > stop + TIME_TOLERANCE * stop.abs().max(1.0)
        {
            return Err(CosimError::BadStep(format!(
                "step from {t} s over {} s ends at {t1} s, past the stop time {stop} s",
                Num(h)
            )));
        }
        match self.breaker.advance(self.time, t1) {
            Ok(()) => {
                self.time = t1;
                self.last_successful_time = t1;
                Ok(())
            }
            Err(e) => {
                let (AdvanceError::Melting { time, .. } | AdvanceError::Mechanism { time, .. }) = e;
                self.time = time;
                self.last_successful_time = time;
                self.terminated = true;
                Err(CosimError::Advance(e))
            }
        }
    }

    /// d unknown / d current: the partial derivative of an output with respect to the input current at
    /// the present state (central differences of the output's algebraic law at the frozen state).
    ///
    /// # Errors
    /// [`CosimError`] when `unknown` is not a Real output or `known` is not the input `current`.
    pub fn directional_derivative(&mut self, unknown: u32, known: u32) -> Result<f64, CosimError> {
        if known != VR_CURRENT {
            return Err(CosimError::Unsupported(format!(
                "directional derivative with respect to value reference {known}: only the input 'current' (1) is a known"
            )));
        }
        let var = by_vr(unknown)
            .filter(|v| {
                v.ty == ValueType::Real
                    && matches!(v.causality, crate::breaker::variables::Causality::Output)
            })
            .ok_or_else(|| {
                CosimError::Unsupported(format!(
                    "directional derivative of value reference {unknown}: not a Real output"
                ))
            })?;
        self.rebuild_if_dirty()?;
        Ok(match var.name {
            "voltage" => self.breaker.dvoltage_dcurrent(),
            _ if !var.depends_on_current => 0.0,
            _ => {
                let Access::Computed(get) = var.access else {
                    return Ok(0.0);
                };
                let i = self.breaker.state.current;
                let d = 1e-6 * i.abs().max(1.0);
                let mut probe = self.breaker.clone();
                let eval = |b: &mut Breaker, x: f64| {
                    b.state.current = x;
                    match get(b) {
                        Value::Real(y) => y,
                        _ => 0.0,
                    }
                };
                (eval(&mut probe, i + d) - eval(&mut probe, i - d)) / (2.0 * d)
            }
        })
    }

    /// Back to the state right after instantiation (default parameters, t = 0).
    ///
    /// # Errors
    /// [`CosimError::Build`] never for a model that instantiated (the defaults built then).
    pub fn reset(&mut self) -> Result<(), CosimError> {
        *self = Self::with_defaults(self.model.clone(), Some(&self.built))?;
        Ok(())
    }

    /// All parameter values in table order (for serialization).
    fn parameter_values(&self) -> Vec<f64> {
        parameter_values(&self.params)
    }
}

/// A breaker of `model` at `params`, and the build it is a copy of: a copy of `own` (an instance's
/// last build) or of the process's build when either is of these parameters, else a new build, which
/// the process then keeps ([`builds`]).
///
/// # Errors
/// [`CosimError::Build`] when the parameters do not give a valid model.
fn obtain(
    model: &Arc<ModelFile>,
    params: &Params,
    own: Option<&Arc<Built>>,
) -> Result<(Breaker, Arc<Built>), CosimError> {
    let key = parameter_bits(params);
    for built in own.cloned().into_iter().chain(builds::find(model, &key)) {
        if let Some(b) = built.copy_for(model, &key) {
            return Ok((b, built));
        }
    }
    let b = Breaker::new(params.clone(), model).map_err(CosimError::Build)?;
    let built = Built::new(model.clone(), key, b.clone());
    builds::keep(&built);
    Ok((b, built))
}

/// The parameter values of `params` in table order.
fn parameter_values(params: &Params) -> Vec<f64> {
    VARIABLES
        .iter()
        .filter_map(|v| match v.access {
            Access::Param { get, .. } => Some(get(params)),
            _ => None,
        })
        .collect()
}

/// The bits of [`parameter_values`].
fn parameter_bits(params: &Params) -> Vec<u64> {
    parameter_values(params)
        .iter()
        .map(|x| x.to_bits())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sim() -> Simulation {
        Simulation::new(load_model(None).unwrap().0).unwrap()
    }

    /// Initialized at `thermal_setting` (None: the default) and 10 s at 400 A.
    fn run(s: &mut Simulation, thermal_setting: Option<f64>) {
        s.setup_experiment(0.0, None).unwrap();
        if let Some(x) = thermal_setting {
            s.set_real(1002, x).unwrap();
        }
        s.exit_initialization().unwrap();
        s.set_real(1, 400.0).unwrap();
        s.do_step(0.0, 10.0).unwrap();
    }

    #[test]
    fn a_reset_instance_is_a_new_one_bit_for_bit() {
        // reset after a run at the default parameters and after one at another setting (the
        // breaker a copy of the instance's or the process's build): the serialized state of a new
        // instance, and the same run afterwards
        let mut fresh = sim();
        let mut a = sim();
        run(&mut a, None);
        a.reset().unwrap();
        let mut b = sim();
        run(&mut b, Some(0.8));
        b.reset().unwrap();
        assert_eq!(a.serialize(), fresh.serialize());
        assert_eq!(b.serialize(), fresh.serialize());
        for s in [&mut fresh, &mut a, &mut b] {
            run(s, None);
        }
        assert_eq!(a.serialize(), fresh.serialize());
        assert_eq!(b.serialize(), fresh.serialize());
    }

    #[test]
    fn another_instance_at_parameters_built_before_copies_that_build_bit_for_bit() {
        // a setting no other test uses, so that this test's build is its own
        let setting = |s: &mut Simulation| s.set_real(1002, 0.8125).unwrap();
        let mut a = sim();
        setting(&mut a);
        a.exit_initialization().unwrap();
        // another instance, its model loaded anew: the same build, copied
        let mut b = sim();
        setting(&mut b);
        b.exit_initialization().unwrap();
        assert!(!Arc::ptr_eq(&a.model, &b.model));
        assert!(
            Arc::ptr_eq(&a.built, &b.built),
            "the second instance built anew"
        );
        // and a copy is what a new build gives: the same run from a breaker built for this test
        let mut c = sim();
        setting(&mut c);
        c.breaker = Breaker::new(c.params.clone(), &c.model).unwrap();
        c.dirty = false;
        c.phase = Phase::Stepping;
        for s in [&mut a, &mut b, &mut c] {
            s.set_real(1, 400.0).unwrap();
            s.do_step(0.0, 10.0).unwrap();
        }
        assert_eq!(a.serialize(), c.serialize());
        assert_eq!(b.serialize(), c.serialize());
    }

    #[test]
    fn the_kept_release_check_is_the_check_of_the_initialized_breaker() {
        let mut s = sim();
        s.set_real(1, 1234.0).unwrap();
        s.exit_initialization().unwrap();
        let kept = s.release_check().unwrap();
        assert!(matches!(kept, Ok(Some(t)) if t > 0.0), "{kept:?}");
        assert_eq!(kept, s.breaker().instantaneous_release_check());
    }

    #[test]
    fn builds_are_shared_only_between_equal_models_that_read_no_files() {
        let (model, _) = load_model(None).unwrap();
        let defaults = Params::default();
        let (_, first) = obtain(&model, &defaults, None).unwrap();
        // another model: the same file with another gravity
        let mut other = (*model).clone();
        other.gravity[1] = -9.80;
        let other = Arc::new(other);
        let (_, second) = obtain(&other, &defaults, None).unwrap();
        assert!(!Arc::ptr_eq(&first, &second));
        assert!(builds::find(&other, &parameter_bits(&defaults)).is_some());
        // a model with a superelement reads its matrices while it builds: never shared
        let mut se = (*model).clone();
        let spec = &mut se.flex_bodies[0].spec;
        spec.superelement = Some(crate::flex::SuperelementSpec {
            mass: "arm_m.mtx".into(),
            stiffness: "arm_k.mtx".into(),
            skew_mass: None,
            nodes: vec![[0.0, 0.0], [0.04, 0.0]],
        });
        assert!(!builds::shareable(&se));
        assert!(builds::find(&Arc::new(se), &parameter_bits(&defaults)).is_none());
    }

    #[test]
    fn default_parameters_build() {
        let s = sim();
        assert!(s.breaker().calibration().tripbar_gap > 0.0);
    }

    #[test]
    fn messages_show_extreme_numbers_in_exponent_notation() {
        let show = |x: f64| Num(x).to_string();
        assert_eq!(show(1e300), "1e300");
        assert_eq!(show(-1e-300), "-1e-300");
        assert_eq!(show(2.5e-5), "2.5e-5");
        assert_eq!(show(0.0001), "0.0001");
        assert_eq!(show(-0.04), "-0.04");
        assert_eq!(show(170e9), "1.7e11");
        assert_eq!(show(0.0), "0");
        assert_eq!(show(f64::NAN), "NaN");
        let mut s = sim();
        let e = s.set_real(1034, -1e300).unwrap_err().to_string();
        assert_eq!(
            e,
            "variable 'bimetal.youngs_modulus': value -1e300 rejected, expected a finite number > 0"
        );
    }

    #[test]
    fn bad_step_arguments_change_nothing() {
        let mut s = sim();
        s.setup_experiment(0.0, Some(1.0)).unwrap();
        s.exit_initialization().unwrap();
        assert!(s.do_step(0.0, 0.0).is_err());
        assert!(s.do_step(0.0, -1.0).is_err());
        assert!(s.do_step(0.5, 0.1).is_err());
        assert!(s.do_step(0.0, 2.0).is_err());
        assert_eq!(s.time(), 0.0);
        s.do_step(0.0, 0.5).unwrap();
        s.do_step(0.5, 0.5).unwrap();
        assert_eq!(s.time(), 1.0);
    }

    #[test]
    fn fixed_parameters_are_locked_after_initialization_but_ambient_is_tunable() {
        let mut s = sim();
        s.set_real(1002, 0.8).unwrap();
        assert!(s.set_real(1002, 0.5).is_err(), "out of range");
        s.exit_initialization().unwrap();
        assert!(matches!(
            s.set_real(1002, 0.9),
            Err(CosimError::NotSettable { .. })
        ));
        s.set_real(1004, 320.0).unwrap();
        assert_eq!(s.breaker().params().ambient_temperature, 320.0);
        assert!(s.set_real(201, 1.0).is_err(), "outputs are not settable");
        assert!(s.set_real(1, f64::NAN).is_err());
    }

    #[test]
    fn voltage_derivative_is_the_resistance_and_matches_finite_differences() {
        let mut s = sim();
        s.exit_initialization().unwrap();
        s.set_real(1, 500.0).unwrap();
        let dv = s.directional_derivative(201, 1).unwrap();
        let r = match s.get(202, ValueType::Real).unwrap() {
            Value::Real(r) => r,
            _ => unreachable!(),
        };
        // above R: the contact force falls with i, the constriction resistance rises
        assert!(dv > r && dv < 1.05 * r, "{dv} {r}");
        // against central differences of the outputs themselves: the Holm force exactly (the
        // probe differentiates the same function), the voltage up to the contact force's own
        // dependence on i, which dvoltage/di leaves out
        let at = |s: &mut Simulation, vr: u32, i: f64| {
            s.set_real(1, i).unwrap();
            match s.get(vr, ValueType::Real).unwrap() {
                Value::Real(x) => x,
                _ => unreachable!(),
            }
        };
        let d = 1e-2;
        let fd_v = (at(&mut s, 201, 500.0 + d) - at(&mut s, 201, 500.0 - d)) / (2.0 * d);
        let fd_h = (at(&mut s, 101, 500.0 + d) - at(&mut s, 101, 500.0 - d)) / (2.0 * d);
        s.set_real(1, 500.0).unwrap();
        let dholm = s.directional_derivative(101, 1).unwrap();
        assert!((dholm - fd_h).abs() < 1e-5 * dholm, "{dholm} {fd_h}");
        assert!((dv - fd_v).abs() < 1e-6 * dv, "{dv} {fd_v}");
    }
}
