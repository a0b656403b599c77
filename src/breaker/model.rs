//! The breaker model: the state of one pole, how it advances over an interval with a linearly varying
//! current, and its outputs. The thermal network (DESIGN 5.5) is advanced by exact exponential
//! sub-steps; the trip mechanism ([`super::mechanism`]) is driven by the current and the bimetal
//! temperature and decides the latch release, the contact opening and the contact force; the arc
//! ([`crate::physics::arc`]) follows the contact gap and gives the pole voltage while the contacts part.

use super::calibration::{Calibration, CalibrationError, calibrate};
use super::mechanism::{self, LoadParams, MechEvent, MechState, Mechanism, MechanismError, Mode};
use super::params::Params;
use super::pole::Pole;
use crate::mbd::model_file::ModelFile;
use crate::physics::arc::{ArcEvent, ArcEvents, ArcLaw, ArcPhase, ArcState, ArcStep};
use crate::physics::thermal::{BIMETAL, CONDUCTOR, NODES, ThermalError};

/// Largest temperature change of any node in one accepted thermal sub-step, K. Bounds the error of
/// treating the temperature-dependent resistances as linear in time over the sub-step.
const MAX_STEP_DELTA_T: f64 = 5.0;
/// Smallest thermal sub-step, s.
const MIN_SUBSTEP: f64 = 1e-9;
/// Longest piece of a dynamic advance, s: the arc follows the gap linearly over a piece.
const ARC_PIECE: f64 = 10e-6;

/// Why the latch released.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TripCause {
    /// Not released.
    None = 0,
    /// Magnetic (instantaneous) release.
    Magnetic = 1,
    /// Thermal (overload) release.
    Thermal = 2,
    /// The contacts were blown open by the electrodynamic force with the latch holding.
    Electrodynamic = 3,
}

impl TripCause {
    /// The cause for its integer code (`trip.cause`).
    #[must_use]
    pub fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(Self::None),
            1 => Some(Self::Magnetic),
            2 => Some(Self::Thermal),
            3 => Some(Self::Electrodynamic),
            _ => None,
        }
    }

    /// A word for log messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Magnetic => "magnetic",
            Self::Thermal => "thermal",
            Self::Electrodynamic => "electrodynamic",
        }
    }
}

/// The complete dynamic state of the model except the mechanism's (see [`Breaker::mechanism_state`]):
/// a plain value, cloned for FMU state snapshots.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Node temperatures, K (conductor, bimetal, case, handle).
    pub temperatures: [f64; NODES],
    /// Joule integral of the current since the start, A^2 s.
    pub i2t: f64,
    /// The latch has released.
    pub tripped: bool,
    /// Time of the release, s; -1 before.
    pub trip_time: f64,
    /// Why the latch released (or 3 when the contacts were blown open with the latch holding).
    pub trip_cause: TripCause,
    /// What woke the mechanism last (magnetic: the armature pull; thermal: the bimetal creep;
    /// electrodynamic: the blow-open force).
    pub wake_cause: TripCause,
    /// Pole current at the current time, A.
    pub current: f64,
    /// Time derivative of the current to use during the next step, A/s.
    pub current_derivative: f64,
    /// Accepted internal thermal steps.
    pub steps: u64,
    /// Rejected internal thermal steps.
    pub rejected: u64,
    /// The arc.
    pub arc: ArcState,
    /// A re-strike has been logged (it is logged once).
    pub restrike_logged: bool,
}

/// Something that happened during an advance, for the `logEvents` category.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// The latch released.
    LatchReleased {
        /// Time of release, s.
        time: f64,
        /// Why.
        cause: TripCause,
        /// Current at that instant, A.
        current: f64,
    },
    /// The mechanism left its static equilibrium.
    MechanismMoving {
        /// Time, s.
        time: f64,
        /// What drove it.
        cause: TripCause,
        /// Current at that instant, A.
        current: f64,
    },
    /// The contacts parted.
    ContactSeparated {
        /// Time, s.
        time: f64,
        /// Current at that instant, A.
        current: f64,
        /// Blown open: |i| at separation above the calibrated blow-open current (the electrodynamic
        /// force did most of the parting), whether or not the latch had let go.
        blow_open: bool,
    },
    /// The contacts touched again.
    ContactsTouched {
        /// Time, s.
        time: f64,
    },
    /// The contact arm reached its open stop.
    OpenStop {
        /// Time, s.
        time: f64,
        /// Speed of the contact point, m/s.
        speed: f64,
    },
    /// The mechanism came to rest after the trip.
    AtRest {
        /// Time, s.
        time: f64,
    },
    /// An arc ignited at contact separation.
    ArcIgnited {
        /// Time, s.
        time: f64,
        /// Current, A.
        current: f64,
    },
    /// The contacts parted without an arc (current below the minimum arc current).
    OpenedWithoutArc {
        /// Time, s.
        time: f64,
    },
    /// The arc went out at a current zero.
    ArcExtinguished {
        /// Time, s.
        time: f64,
        /// Contact gap, m.
        gap: f64,
    },
    /// Current through the open pole: the arc burns again.
    Restrike {
        /// Time, s.
        time: f64,
        /// Current, A.
        current: f64,
    },
}

/// Why an advance stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum AdvanceError {
    /// The mechanism's integrator failed (a defect or an extreme input); the state is left valid at
    /// `time`.
    Mechanism {
        /// Last time at which the state is valid, s.
        time: f64,
        /// What failed.
        reason: String,
    },
    /// The conductor reached the melting point of copper: the model is outside its validity.
    /// The state is left valid at `time`, the start of the advance.
    Melting {
        /// Last time at which the state is valid, s (the start of the advance).
        time: f64,
        /// Start of the thermal sub-step in which the conductor would melt, s.
        from: f64,
        /// Conductor temperature the next sub-step would have reached, K.
        temperature: f64,
    },
}

impl std::fmt::Display for AdvanceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Mechanism { time, reason } => write!(
                f,
                "at t = {time} s the mechanism could not be advanced: {reason}"
            ),
            Self::Melting {
                time,
                from,
                temperature,
            } => write!(
                f,
                "in the thermal sub-step from t = {from} s the conductor would reach {temperature:.1} K, \
                 above the melting point of copper: the pole is destroyed and the model cannot \
                 continue (its state is kept at t = {time} s, the start of the step)"
            ),
        }
    }
}

/// Why a breaker cannot be built from its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildError {
    /// The thermal network is invalid.
    Thermal(ThermalError),
    /// The settings cannot be calibrated.
    Calibration(CalibrationError),
    /// The mechanism cannot be built.
    Mechanism(MechanismError),
    /// The arc parameters are invalid.
    Arc(String),
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Thermal(e) => e.fmt(f),
            Self::Calibration(e) => e.fmt(f),
            Self::Mechanism(e) => e.fmt(f),
            Self::Arc(e) if e.starts_with("arc") => f.write_str(e),
            Self::Arc(e) => write!(f, "arc: {e}"),
        }
    }
}

/// The breaker: built physics, calibration, mechanism and state.
#[derive(Clone)]
pub struct Breaker {
    pole: Pole,
    calibration: Calibration,
    mech: Mechanism,
    /// |i| at which the electrodynamic force reaches the Static threshold of the mechanism, A.
    blow_open_current: f64,
    /// The dynamic state.
    pub state: State,
    events: Vec<Event>,
    mech_events: Vec<MechEvent>,
    pieces: Vec<(f64, f64)>,
}

impl std::fmt::Debug for Breaker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Breaker")
            .field("calibration", &self.calibration)
            .field("state", &self.state)
            .finish_non_exhaustive()
    }
}

/// Fraction of the magnetic threshold current at which the mechanism's dynamics start (the armature
/// pull is then about 0.9 of its preload).
const WAKE_MARGIN: f64 = 0.95;

/// The operation check of the instantaneous release ([`Breaker::instantaneous_release_check`]): the
/// multiple of Ii and the span (s) of IEC 60947-2 8.3.3.1.2 (at 1.2 Ii the release operates within
/// 0.2 s), the communication step (s, as scenario (b)), and the span of the first current loops (one
/// 50 Hz cycle, s) after which a release is reported as late.
pub const RELEASE_CHECK_MULTIPLE: f64 = 1.2;
/// See [`RELEASE_CHECK_MULTIPLE`].
pub const RELEASE_CHECK_SPAN: f64 = 0.2;
/// See [`RELEASE_CHECK_MULTIPLE`].
pub const RELEASE_CHECK_FIRST_CYCLE: f64 = 0.02;
/// See [`RELEASE_CHECK_MULTIPLE`].
pub const RELEASE_CHECK_STEP: f64 = 1e-5;

impl Breaker {
    /// Builds the mechanism of `model`, calibrates the settings, and starts cold (every node at the
    /// ambient temperature), closed and latched, with zero current.
    ///
    /// # Errors
    /// [`BuildError`] when the network is invalid, the settings cannot be calibrated or the mechanism
    /// cannot be built.
    pub fn new(params: Params, model: &ModelFile) -> Result<Self, BuildError> {
        let mut params = params;
        params.arc.law = if params.arc_law == 1 {
            let [v0, dvdt, vmax] = params.opener;
            if vmax < v0 {
                return Err(BuildError::Arc(format!(
                    "arc.opener.vmax = {vmax} V is below arc.opener.v0 = {v0} V"
                )));
            }
            ArcLaw::Opener { v0, dvdt, vmax }
        } else {
            ArcLaw::Lagged
        };
        params
            .arc
            .validate()
            .map_err(|e| BuildError::Arc(e.to_string()))?;
        let opts = mechanism::Options {
            flexible: params.flexible,
            modes: Some(params.flex_modes as usize),
            rtol: params.solver_rtol,
            rho_inf: params.solver_rho_inf,
            springs: Some(params.springs),
        };
        let lp = LoadParams {
            contact: params.contact.clone(),
            magnet: params.magnet.clone(),
            armature_gap: params.armature_gap,
        };
        let mut mech =
            Mechanism::new(model, &opts, lp, &params.bimetal).map_err(BuildError::Mechanism)?;
        params.contact_force = mech.closed_contact_force();
        params.armature_gap = mech.armature_rest_gap();
        params.bimetal.length = mech.bimetal_length();
        // the thermal release point of this mechanism (its creep path's limit point, measured at the
        // calibrated dial below): push on the trip bar and the bimetal tip's travel from first touch
        let release = |mech: &Mechanism, p: &mut Params| -> Result<(), BuildError> {
            let (f_release, push) = mech.release_point().map_err(BuildError::Mechanism)?;
            p.latch_release_force = push;
            p.latch_release_travel = f_release - push / p.bimetal.tip_stiffness();
            Ok(())
        };
        let mut pole = Pole::new(params).map_err(BuildError::Thermal)?;
        let mut calibration = calibrate(&pole.params, &pole).map_err(BuildError::Calibration)?;
        mech.calibrate(calibration.armature_preload, calibration.tripbar_gap)
            .map_err(BuildError::Mechanism)?;
        // the dial placed with the start values first, then with the release point measured at the dial
        // (the bimetal touches the trip bar already bent: the contact geometry, and so the release
        // point, depend a little on the dial: measured 0.7 % of push over the 1.33 mm dial), until the
        // dial moves by less than 5 um (a release push 2e-4 N off): two measurements
        for _ in 0..4 {
            release(&mech, &mut pole.params)?;
            let next = calibrate(&pole.params, &pole).map_err(BuildError::Calibration)?;
            let moved = (next.tripbar_gap - calibration.tripbar_gap).abs();
            calibration = next;
            mech.calibrate(calibration.armature_preload, calibration.tripbar_gap)
                .map_err(BuildError::Mechanism)?;
            if moved < 5e-6 {
                break;
            }
        }
        let fk0 = mech.closed_contact_force();
        // |i| at which the electrodynamic force reaches the wake fraction of F_K (monotone in |i|)
        let target = mechanism::BLOW_OPEN_WAKE * fk0;
        let (mut lo, mut hi) = (0.0_f64, 1e7_f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mech.electrodynamic_force(mid, fk0) >= target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let t_amb = pole.params.ambient_temperature;
        Ok(Self {
            pole,
            calibration,
            mech,
            blow_open_current: hi,
            state: State {
                temperatures: [t_amb; NODES],
                i2t: 0.0,
                tripped: false,
                trip_time: -1.0,
                trip_cause: TripCause::None,
                wake_cause: TripCause::None,
                current: 0.0,
                current_derivative: 0.0,
                steps: 0,
                rejected: 0,
                arc: ArcState::new(),
                restrike_logged: false,
            },
            events: Vec::with_capacity(8),
            mech_events: Vec::with_capacity(8),
            pieces: Vec::with_capacity(64),
        })
    }

    /// The operation check of the calibrated instantaneous release: a copy of this breaker carries
    /// [`RELEASE_CHECK_MULTIPLE`] Ii (rms, 50 Hz, from a current zero, in steps of
    /// [`RELEASE_CHECK_STEP`]) for at most [`RELEASE_CHECK_SPAN`]. Returns the time of the magnetic
    /// latch release after the current zero (s), or `None` when the latch held. The calibration sets
    /// the armature preload from Ii at the rest gap (DESIGN 5.4) and does not by itself make the
    /// release operate: with a core of `magnet.mu_r` 1 to 3 the armature leaves its rest stop but does
    /// not drive the trip bar and the latch through. `self` is not changed. About 400 steps, 95 of them
    /// with the mechanism moving, when the release operates (4.07 ms at the defaults, 0.02 s of wall
    /// time flexible); the whole 0.2 s with the mechanism moving from 3.1 ms when it does not (0.3 to
    /// 1.0 s of wall time, measured for `magnet.mu_r` 1 and 3 and `magnet.saturation` 0.18 T).
    ///
    /// # Errors
    /// The [`AdvanceError`] of the copy when its advance fails.
    pub fn instantaneous_release_check(&self) -> Result<Option<f64>, AdvanceError> {
        let mut b = self.clone();
        b.events.clear();
        let amp = RELEASE_CHECK_MULTIPLE * std::f64::consts::SQRT_2 * self.params().ii();
        let w = std::f64::consts::TAU * 50.0;
        let steps = (RELEASE_CHECK_SPAN / RELEASE_CHECK_STEP).round() as usize;
        for k in 0..steps {
            #[allow(clippy::cast_precision_loss)]
            let (t0, t1) = (
                k as f64 * RELEASE_CHECK_STEP,
                (k + 1) as f64 * RELEASE_CHECK_STEP,
            );
            let (i0, i1) = (amp * (w * t0).sin(), amp * (w * t1).sin());
            b.state.current = i0;
            b.state.current_derivative = (i1 - i0) / RELEASE_CHECK_STEP;
            b.advance(t0, t1)?;
            let released = b.drain_events().find_map(|e| match e {
                Event::LatchReleased {
                    time,
                    cause: TripCause::Magnetic,
                    ..
                } => Some(time),
                _ => None,
            });
            if released.is_some() {
                return Ok(released);
            }
        }
        Ok(None)
    }

    /// The parameters (with the values the mechanism fixes: contact force, armature gap, bimetal
    /// length).
    #[must_use]
    pub fn params(&self) -> &Params {
        &self.pole.params
    }

    /// Changes the ambient temperature (a tunable parameter), K.
    pub fn set_ambient_temperature(&mut self, t: f64) {
        self.pole.params.ambient_temperature = t;
    }

    /// The calculated parameters.
    #[must_use]
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// Takes over the mechanism's workspaces of `other` ([`Mechanism::adopt_workspace`]).
    pub fn adopt_workspace(&mut self, other: &mut Breaker) {
        self.mech.adopt_workspace(&mut other.mech);
    }

    /// The mechanism (read-only).
    #[must_use]
    pub fn mechanism(&self) -> &Mechanism {
        &self.mech
    }

    /// The mechanism's complete state, for snapshots and serialization.
    #[must_use]
    pub fn mechanism_state(&self) -> MechState {
        self.mech.snapshot()
    }

    /// Restores the mechanism's state.
    ///
    /// # Errors
    /// [`MechanismError`] when the state does not fit this mechanism.
    pub fn restore_mechanism(&mut self, s: MechState) -> Result<(), MechanismError> {
        self.mech.restore(s)
    }

    /// |i| above which the mechanism integrates the electrodynamic load, A.
    #[must_use]
    pub fn blow_open_current(&self) -> f64 {
        self.blow_open_current
    }

    /// Whether events were recorded since the last [`Breaker::drain_events`].
    #[must_use]
    pub fn has_events(&self) -> bool {
        !self.events.is_empty()
    }

    /// Takes the events recorded since the last call.
    pub fn drain_events(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    /// Contact force F_K at K now, N (0 when apart).
    #[must_use]
    pub fn contact_force(&self) -> f64 {
        self.mech.contact_force_at(self.state.current)
    }

    /// Resistance of the closed pole now, Ohm: path, bimetal and the Holm constriction at F_K.
    fn closed_resistance(&self) -> f64 {
        self.closed_resistance_at(self.state.current)
    }

    /// Resistance of the closed pole at current `i` (A), Ohm: F_K falls with the electrodynamic force.
    fn closed_resistance_at(&self, i: f64) -> f64 {
        let r = self.pole.resistances(&self.state.temperatures);
        let fk = self.mech.contact_force_at(i).max(1e-3);
        r.path + r.bimetal + self.params().contact.constriction_resistance(fk)
    }

    /// Equivalent pole resistance u/i now, Ohm.
    #[must_use]
    pub fn resistance(&self) -> f64 {
        let arc = &self.state.arc;
        let p = &self.params().arc;
        let i = self.state.current;
        match arc.phase {
            ArcPhase::Closed => self.closed_resistance(),
            ArcPhase::Arcing => {
                let r = self.pole.resistances(&self.state.temperatures);
                r.path + r.bimetal + arc.resistance(p, i)
            }
            ArcPhase::Open => arc.resistance(p, i),
        }
    }

    /// Voltage across the pole now, V: i R while closed, the arc voltage plus the path drop while
    /// arcing, i R_open when open.
    #[must_use]
    pub fn voltage(&self) -> f64 {
        let arc = &self.state.arc;
        let p = &self.params().arc;
        let i = self.state.current;
        match arc.phase {
            ArcPhase::Closed => i * self.closed_resistance(),
            ArcPhase::Arcing => {
                let r = self.pole.resistances(&self.state.temperatures);
                i * (r.path + r.bimetal) + arc.voltage(p, i)
            }
            ArcPhase::Open => arc.voltage(p, i),
        }
    }

    /// d voltage / d current at the present state, Ohm.
    #[must_use]
    pub fn dvoltage_dcurrent(&self) -> f64 {
        let arc = &self.state.arc;
        match arc.phase {
            ArcPhase::Closed => {
                // d(i R(F_K(i)))/di: R plus the constriction's change with the contact force, by a
                // central difference of the closed-pole law (no state changes)
                let i = self.state.current;
                let d = 1e-6 * i.abs().max(1.0);
                ((i + d) * self.closed_resistance_at(i + d)
                    - (i - d) * self.closed_resistance_at(i - d))
                    / (2.0 * d)
            }
            ArcPhase::Arcing => {
                let r = self.pole.resistances(&self.state.temperatures);
                r.path + r.bimetal
            }
            ArcPhase::Open => arc.dvoltage_dcurrent(&self.params().arc),
        }
    }

    /// Holm constriction repulsion now, N, Eq. (15) (through the molten bridge; 0 when apart by more
    /// than the bridge length).
    #[must_use]
    pub fn holm_force(&self) -> f64 {
        self.mech
            .holm_force(self.state.current, self.contact_force())
    }

    /// Loop force now, referred to K (torque about the pivot / r_K), N, Eq. (16).
    #[must_use]
    pub fn lorentz_force(&self) -> f64 {
        self.mech.lorentz_force(self.state.current)
    }

    /// Electrodynamic force F_ed = F_Holm + F_Lorentz now, N, Eq. (14).
    #[must_use]
    pub fn electrodynamic_force(&self) -> f64 {
        self.holm_force() + self.lorentz_force()
    }

    /// Torque M_K of the electrodynamic force on the moving contact about its pivot now, N m.
    #[must_use]
    pub fn contact_torque(&self) -> f64 {
        self.electrodynamic_force() * self.mech.contact_radius()
    }

    /// Armature pull at its present air gap now, N, Eq. (10).
    #[must_use]
    pub fn electromagnet_force(&self) -> f64 {
        let gap = self.mech.st.kin.armature_gap.max(1e-5);
        self.params().magnet.force(self.state.current, gap)
    }

    /// Push of the bimetal on the trip bar now, N (from the mechanism: the contact force at the bimetal
    /// tip).
    #[must_use]
    pub fn bimetal_force(&self) -> f64 {
        self.mech.st.kin.bimetal_push
    }

    /// Advances the state from `t0` to `t1` (s) with the current varying linearly from
    /// `state.current` at slope `state.current_derivative`. Afterwards `state.current` holds the
    /// extrapolated value at `t1` and the derivative is reset to zero.
    ///
    /// # Errors
    /// [`AdvanceError::Melting`] when the conductor would melt, [`AdvanceError::Mechanism`] when the
    /// mechanism's integrator fails; the state is then valid at the time the error carries.
    pub fn advance(&mut self, t0: f64, t1: f64) -> Result<(), AdvanceError> {
        let (i0, di) = (self.state.current, self.state.current_derivative);
        // a master that ends its step at a current zero passes the slope (0 - i0) / h, and
        // i0 + di (t1 - t0) then comes out at the round-off of i0 and of the times (t1 - t0 is not
        // the master's h to the last bit), of either sign, instead of zero: the arc saw the zero at
        // the end of this step or only at the start of the next one by chance (the interruption in
        // scenario (c) moved by a communication step with the last bits of a run)
        let i_end = {
            let x = i0 + di * (t1 - t0);
            let roundoff = 4.0 * f64::EPSILON * (i0.abs() + di.abs() * (t1 - t0 + t1.abs()));
            if x.abs() <= roundoff { 0.0 } else { x }
        };
        let current_at = |t: f64| if t == t1 { i_end } else { i0 + di * (t - t0) };
        let tb0 = self.state.temperatures[BIMETAL];
        let saved = self.state.clone();
        let gap0 = self.mech.st.kin.gap;
        self.mech.checkpoint();
        // thermal network: exact exponential sub-steps
        let mut t = t0;
        let mut h = t1 - t0;
        let mut i2t = 0.0;
        while t < t1 {
            let remaining = t1 - t;
            h = h.min(remaining);
            let next = loop {
                let trial = self.thermal_trial(
                    &self.state.temperatures,
                    current_at(t),
                    current_at(t + h),
                    h,
                );
                let change = trial
                    .iter()
                    .zip(&self.state.temperatures)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                if change > MAX_STEP_DELTA_T && h > MIN_SUBSTEP {
                    self.state.rejected += 1;
                    h = (h * 0.8 * MAX_STEP_DELTA_T / change).max(MIN_SUBSTEP);
                    continue;
                }
                break trial;
            };
            if next[CONDUCTOR] >= self.params().conductor_melting_temperature {
                // the whole state back at t0 (temperatures, i2t, current and the mechanism, which
                // has not moved yet): the state is consistent only there
                let temperature = next[CONDUCTOR];
                self.state = saved;
                self.mech.rollback();
                return Err(AdvanceError::Melting {
                    time: t0,
                    from: t,
                    temperature,
                });
            }
            let t_end = if h >= remaining { t1 } else { t + h };
            let (ia, ib) = (current_at(t), current_at(t_end));
            i2t += (t_end - t) * (ia * ia + ia * ib + ib * ib) / 3.0;
            self.state.temperatures = next;
            self.state.steps += 1;
            t = t_end;
            // let the next sub-step grow again
            h *= 2.0;
        }
        // mechanism, driven by the current and the bimetal's free deflection
        let bim = &self.params().bimetal;
        let (f0, f1) = (
            bim.free_deflection(tb0),
            bim.free_deflection(self.state.temperatures[BIMETAL]),
        );
        let was_static = self.mech.st.mode == Mode::Static;
        let wake = if was_static {
            self.wake_time(t0, t1, i0, di)
        } else {
            None
        };
        // the thermal release, if any, is the limit point of the mechanism's creep path: the dynamics
        // may start inside the interval whenever the bimetal pushes the trip bar
        let creeping = self.mech.bimetal_touches(f0.max(f1));
        let max_piece = if was_static && wake.is_none() && !creeping {
            t1 - t0
        } else {
            ARC_PIECE
        };
        let mut mev = std::mem::take(&mut self.mech_events);
        let mut pieces = std::mem::take(&mut self.pieces);
        mev.clear();
        pieces.clear();
        let r = self.mech.advance(
            t0,
            t1,
            i0,
            di,
            f0,
            f1,
            wake.map(|w| w.0),
            max_piece,
            &mut mev,
            &mut pieces,
        );
        if let Err(e) = r {
            return Err(self.abandon(saved, mev, pieces, t0, e.to_string()));
        }
        if was_static && self.mech.st.mode != Mode::Static {
            let (time, cause) = match wake {
                Some((tw, c)) if pieces.first().is_some_and(|p| p.0 <= tw) => (tw, c),
                _ => (pieces.first().map_or(t0, |p| p.0), TripCause::Thermal),
            };
            self.state.wake_cause = cause;
            // a magnetic wake starts the dynamics below the armature's preload; the armature's own
            // departure from its rest stop is the "mechanism moving" event then
            if cause != TripCause::Magnetic {
                self.events.push(Event::MechanismMoving {
                    time,
                    cause,
                    current: current_at(time),
                });
            }
        }
        for e in &mev {
            match *e {
                MechEvent::LatchReleased(time) => {
                    if !self.state.tripped {
                        let cause = match self.state.wake_cause {
                            TripCause::Thermal => TripCause::Thermal,
                            _ => TripCause::Magnetic,
                        };
                        self.state.tripped = true;
                        self.state.trip_time = time;
                        self.state.trip_cause = cause;
                        self.events.push(Event::LatchReleased {
                            time,
                            cause,
                            current: current_at(time),
                        });
                    }
                }
                MechEvent::Separated(time) => {
                    // blown open: the electrodynamic force on the closed contacts exceeded half the
                    // closed contact force (|i| above the calibrated blow-open current), it did most
                    // of the parting, whether or not the latch had let go by then (the mechanism
                    // needs 1-3 ms from the release to part the contacts); below it the contacts
                    // were parted by the shaft taking the spring force off, the electrodynamic force
                    // only made it earlier
                    let blow_open = current_at(time).abs() >= self.blow_open_current;
                    if blow_open && !self.state.tripped {
                        self.state.trip_cause = TripCause::Electrodynamic;
                    }
                    self.events.push(Event::ContactSeparated {
                        time,
                        current: current_at(time),
                        blow_open,
                    });
                }
                MechEvent::Touched(time) => self.events.push(Event::ContactsTouched { time }),
                MechEvent::OpenStop(time, speed) => {
                    self.events.push(Event::OpenStop { time, speed });
                }
                MechEvent::AtRest(time) => self.events.push(Event::AtRest { time }),
                MechEvent::ArmatureMoving(time) => self.events.push(Event::MechanismMoving {
                    time,
                    cause: TripCause::Magnetic,
                    current: current_at(time),
                }),
            }
        }
        // the arc follows the gap piece by piece
        let mut ta = t0;
        let mut gap_a = gap0;
        let mut aev = ArcEvents::new();
        for &(tb, gap_b) in &pieces {
            if tb <= ta {
                gap_a = gap_b;
                continue;
            }
            // a piece that ends at a located separation ends closed: the gap there is round-off on
            // the open side, and the arc would ignite at the start of that piece instead of at the
            // separation (up to a communication step early)
            let parted = |e: &MechEvent| matches!(*e, MechEvent::Separated(ts) if ts == tb);
            let gap_b = if mev.iter().any(parted) { 0.0 } else { gap_b };
            let step = ArcStep {
                t0: ta,
                h: tb - ta,
                i0: current_at(ta),
                i1: current_at(tb),
                gap0: gap_a,
                gap1: gap_b,
            };
            let p = self.pole.params.arc.clone();
            if let Err(e) = self.state.arc.advance(&p, &step, &mut aev) {
                return Err(self.abandon(saved, mev, pieces, t0, format!("arc: {e:?}")));
            }
            for ev in aev.iter() {
                match *ev {
                    ArcEvent::Ignition(time, current) => {
                        self.events.push(Event::ArcIgnited { time, current });
                    }
                    ArcEvent::OpenedWithoutArc(time) => {
                        self.events.push(Event::OpenedWithoutArc { time });
                    }
                    ArcEvent::Extinction(time, gap) => {
                        self.events.push(Event::ArcExtinguished { time, gap });
                    }
                    ArcEvent::Restrike(time, current, _) => {
                        if !self.state.restrike_logged {
                            self.state.restrike_logged = true;
                            self.events.push(Event::Restrike { time, current });
                        }
                    }
                    ArcEvent::PlatesEntered(_) | ArcEvent::Reclosed(_) => {}
                }
            }
            ta = tb;
            gap_a = gap_b;
        }
        self.mech_events = mev;
        self.pieces = pieces;
        self.state.i2t += i2t;
        self.state.current = current_at(t1);
        self.state.current_derivative = 0.0;
        Ok(())
    }

    /// Gives up an advance: back to the state at `t0` (the breaker's `saved` state, the mechanism's
    /// checkpoint), the event and piece buffers returned for reuse; the error to report.
    fn abandon(
        &mut self,
        saved: State,
        mev: Vec<MechEvent>,
        pieces: Vec<(f64, f64)>,
        t0: f64,
        reason: String,
    ) -> AdvanceError {
        self.state = saved;
        self.mech.rollback();
        self.mech_events = mev;
        self.pieces = pieces;
        AdvanceError::Mechanism { time: t0, reason }
    }

    /// First time in [`t0`, `t1`] at which the current-driven loads exceed the mechanism's Static
    /// thresholds, and which: |i| reaches [`WAKE_MARGIN`] of the magnetic threshold (the armature pull
    /// is monotone in |i|), or the electrodynamic force its wake fraction of F_K.
    fn wake_time(&self, t0: f64, t1: f64, i0: f64, di: f64) -> Option<(f64, TripCause)> {
        // the dynamics start a little below the preload, so that the armature's rest stop still
        // carries a clear force there and its release is an event of the integration (at the
        // preload itself that force is zero and its sign round-off)
        let mag = WAKE_MARGIN * self.calibration.magnetic_threshold;
        let ed = self.blow_open_current;
        let (thr, cause) = if mag <= ed {
            (mag, TripCause::Magnetic)
        } else {
            (ed, TripCause::Electrodynamic)
        };
        let at = if i0.abs() >= thr {
            Some(t0)
        } else if di != 0.0 {
            let target = thr.copysign(di);
            let s = (target - i0) / di;
            (s >= 0.0 && t0 + s <= t1).then_some(t0 + s)
        } else {
            None
        };
        at.map(|t| (t, cause))
    }

    /// Temperatures after `h` (s) from `t` (K), the current going linearly from `ia` to `ib` (A):
    /// exact exponential for the network, trapezoidal in the temperature dependence of the Joule heat.
    /// The contact resistance heats only while the contacts touch.
    fn thermal_trial(&self, t: &[f64; NODES], ia: f64, ib: f64, h: f64) -> [f64; NODES] {
        let t_amb = self.params().ambient_temperature;
        let i2 = (ia * ia + ia * ib + ib * ib) / 3.0;
        let closed = self.state.arc.phase == ArcPhase::Closed;
        let q0 = self.pole.joule_heat(i2, t, closed);
        let mut pred = *t;
        self.pole.network.advance(&mut pred, &q0, t_amb, h);
        let q1 = self.pole.joule_heat(i2, &pred, closed);
        let mut q = [0.0; NODES];
        for k in 0..NODES {
            q[k] = 0.5 * (q0[k] + q1[k]);
        }
        let mut out = *t;
        self.pole.network.advance(&mut out, &q, t_amb, h);
        out
    }
}
