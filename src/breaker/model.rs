//! The breaker model: the state of one pole, how it advances over an interval with a linearly varying
//! current, and its outputs. Until the mechanism lands, the latch release is decided quasi-statically
//! (DESIGN 5.4, 5.5): the thermal release acts when the bimetal's push on the trip bar reaches the latch
//! release load; the magnetic release acts when the armature pull at its rest gap reaches the calibrated
//! spring preload. The contacts then stay closed (the mechanism that opens them is not modelled yet),
//! so `voltage` and `resistance` remain those of the closed pole.

use super::calibration::{Calibration, CalibrationError, calibrate};
use super::params::Params;
use super::pole::Pole;
use crate::physics::thermal::{BIMETAL, CONDUCTOR, NODES, ThermalError};

/// Largest temperature change of any node in one accepted thermal sub-step, K. Bounds the error of
/// treating the temperature-dependent resistances as linear in time over the sub-step.
const MAX_STEP_DELTA_T: f64 = 5.0;
/// Smallest thermal sub-step, s.
const MIN_SUBSTEP: f64 = 1e-9;
/// Time resolution of the located release instant, s.
const EVENT_TOLERANCE: f64 = 1e-9;

/// Why the latch released.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TripCause {
    /// Not released.
    None = 0,
    /// Magnetic (instantaneous) release.
    Magnetic = 1,
    /// Thermal (overload) release.
    Thermal = 2,
    /// Electrodynamic blow-open only (comes with the mechanism).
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

/// The complete dynamic state of the model: a plain value, cloned for FMU state snapshots.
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
    /// Why the latch released.
    pub trip_cause: TripCause,
    /// Pole current at the current time, A.
    pub current: f64,
    /// Time derivative of the current to use during the next step, A/s.
    pub current_derivative: f64,
    /// Accepted internal steps.
    pub steps: u64,
    /// Rejected internal steps.
    pub rejected: u64,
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
        /// The force that released it (bimetal push or armature pull), N.
        force: f64,
        /// The load it overcame (latch release load or armature preload), N.
        threshold: f64,
    },
}

/// Why an advance stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum AdvanceError {
    /// The conductor reached the melting point of copper: the model is outside its validity.
    /// The state is left valid at `time`.
    Melting {
        /// Last time at which the state is valid, s.
        time: f64,
        /// Conductor temperature the next sub-step would have reached, K.
        temperature: f64,
    },
}

impl std::fmt::Display for AdvanceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Melting { time, temperature } => write!(
                f,
                "at t = {time} s the conductor would reach {temperature:.1} K, above the melting point of \
                 copper: the pole is destroyed and the model cannot continue"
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
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Thermal(e) => e.fmt(f),
            Self::Calibration(e) => e.fmt(f),
        }
    }
}

/// The breaker: built physics, calibration and state.
#[derive(Clone, Debug)]
pub struct Breaker {
    pole: Pole,
    calibration: Calibration,
    /// The dynamic state.
    pub state: State,
    events: Vec<Event>,
}

impl Breaker {
    /// Builds and calibrates the breaker, starting cold (every node at the ambient temperature), closed
    /// and latched, with zero current.
    ///
    /// # Errors
    /// [`BuildError`] when the network is invalid or the settings cannot be calibrated.
    pub fn new(params: Params) -> Result<Self, BuildError> {
        let pole = Pole::new(params).map_err(BuildError::Thermal)?;
        let calibration = calibrate(&pole.params, &pole).map_err(BuildError::Calibration)?;
        let t_amb = pole.params.ambient_temperature;
        Ok(Self {
            pole,
            calibration,
            state: State {
                temperatures: [t_amb; NODES],
                i2t: 0.0,
                tripped: false,
                trip_time: -1.0,
                trip_cause: TripCause::None,
                current: 0.0,
                current_derivative: 0.0,
                steps: 0,
                rejected: 0,
            },
            events: Vec::with_capacity(4),
        })
    }

    /// The parameters.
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

    /// Whether events were recorded since the last [`Breaker::drain_events`].
    #[must_use]
    pub fn has_events(&self) -> bool {
        !self.events.is_empty()
    }

    /// Takes the events recorded since the last call.
    pub fn drain_events(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    /// Series resistance of the closed pole now, Ohm.
    #[must_use]
    pub fn resistance(&self) -> f64 {
        self.pole.resistances(&self.state.temperatures).total()
    }

    /// Voltage across the pole now, V: i (R_path + R_contact + R_bimetal).
    #[must_use]
    pub fn voltage(&self) -> f64 {
        self.state.current * self.resistance()
    }

    /// Holm constriction repulsion now, N, Eq. (15).
    #[must_use]
    pub fn holm_force(&self) -> f64 {
        let p = self.params();
        p.contact.holm_force(self.state.current, p.contact_force)
    }

    /// Armature pull at its rest gap now, N, Eq. (10).
    #[must_use]
    pub fn electromagnet_force(&self) -> f64 {
        let p = self.params();
        p.magnet.force(self.state.current, p.armature_gap)
    }

    /// Push of the bimetal on the trip bar now, N, Eq. (11) against the calibrated gap.
    #[must_use]
    pub fn bimetal_force(&self) -> f64 {
        self.bimetal_force_at(&self.state.temperatures)
    }

    fn bimetal_force_at(&self, t: &[f64; NODES]) -> f64 {
        self.params()
            .bimetal
            .force_on_trip_bar(t[BIMETAL], self.calibration.tripbar_gap)
    }

    /// Advances the state from `t0` to `t1` (s) with the current varying linearly from
    /// `state.current` at slope `state.current_derivative`. Afterwards `state.current` holds the
    /// extrapolated value at `t1` and the derivative is reset to zero.
    ///
    /// # Errors
    /// [`AdvanceError::Melting`] when the conductor would melt; the state is then valid at the time the
    /// error carries.
    pub fn advance(&mut self, t0: f64, t1: f64) -> Result<(), AdvanceError> {
        let (i0, di) = (self.state.current, self.state.current_derivative);
        let current_at = |t: f64| i0 + di * (t - t0);
        self.magnetic_check(t0, t1, i0, di);
        let mut t = t0;
        let mut h = t1 - t0;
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
                self.state.current = current_at(t);
                self.state.current_derivative = 0.0;
                return Err(AdvanceError::Melting {
                    time: t,
                    temperature: next[CONDUCTOR],
                });
            }
            let t_end = if h >= remaining { t1 } else { t + h };
            let earlier_release_possible = !self.state.tripped || self.state.trip_time > t;
            if earlier_release_possible
                && self.bimetal_force_at(&next) >= self.params().latch_release_force
            {
                self.locate_thermal_release(t, t_end, &current_at);
            }
            let (ia, ib) = (current_at(t), current_at(t_end));
            self.state.i2t += (t_end - t) * (ia * ia + ia * ib + ib * ib) / 3.0;
            self.state.temperatures = next;
            self.state.steps += 1;
            t = t_end;
            // let the next sub-step grow again
            h *= 2.0;
        }
        self.state.current = current_at(t1);
        self.state.current_derivative = 0.0;
        Ok(())
    }

    /// Temperatures after `h` (s) from `t` (K), the current going linearly from `ia` to `ib` (A):
    /// exact exponential for the network, trapezoidal in the temperature dependence of the Joule heat.
    fn thermal_trial(&self, t: &[f64; NODES], ia: f64, ib: f64, h: f64) -> [f64; NODES] {
        let t_amb = self.params().ambient_temperature;
        let i2 = (ia * ia + ia * ib + ib * ib) / 3.0;
        let q0 = self.pole.joule_heat(i2, t);
        let mut pred = *t;
        self.pole.network.advance(&mut pred, &q0, t_amb, h);
        let q1 = self.pole.joule_heat(i2, &pred);
        let mut q = [0.0; NODES];
        for k in 0..NODES {
            q[k] = 0.5 * (q0[k] + q1[k]);
        }
        let mut out = *t;
        self.pole.network.advance(&mut out, &q, t_amb, h);
        out
    }

    /// Bisection for the instant in (`ta`, `tb`] at which the bimetal push reaches the release load.
    fn locate_thermal_release(&mut self, ta: f64, tb: f64, current_at: &dyn Fn(f64) -> f64) {
        let release = self.params().latch_release_force;
        let (mut lo, mut hi) = (ta, tb);
        while hi - lo > EVENT_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            let temps = self.thermal_trial(
                &self.state.temperatures,
                current_at(ta),
                current_at(mid),
                mid - ta,
            );
            if self.bimetal_force_at(&temps) >= release {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let temps = self.thermal_trial(
            &self.state.temperatures,
            current_at(ta),
            current_at(hi),
            hi - ta,
        );
        self.release(
            hi,
            TripCause::Thermal,
            current_at(hi),
            self.bimetal_force_at(&temps),
            release,
        );
    }

    /// The magnetic release acts at the first instant in [`t0`, `t1`] at which |i| reaches the
    /// calibrated threshold (the armature pull is monotone in |i|, so this is where it meets the preload).
    fn magnetic_check(&mut self, t0: f64, t1: f64, i0: f64, di: f64) {
        if self.state.tripped {
            return;
        }
        let thr = self.calibration.magnetic_threshold;
        let at = if i0.abs() >= thr {
            Some(t0)
        } else if di != 0.0 {
            // i0 + di s = +-thr; the sign the current is moving towards
            let target = thr.copysign(di);
            let s = (target - i0) / di;
            (s >= 0.0 && t0 + s <= t1).then_some(t0 + s)
        } else {
            None
        };
        if let Some(t) = at {
            let i = i0 + di * (t - t0);
            let p = self.params();
            let f = p.magnet.force(i, p.armature_gap);
            self.release(
                t,
                TripCause::Magnetic,
                i,
                f,
                self.calibration.armature_preload,
            );
        }
    }

    fn release(&mut self, time: f64, cause: TripCause, current: f64, force: f64, threshold: f64) {
        if self.state.tripped && self.state.trip_time <= time {
            return;
        }
        self.state.tripped = true;
        self.state.trip_time = time;
        self.state.trip_cause = cause;
        self.events
            .retain(|e| !matches!(e, Event::LatchReleased { .. }));
        self.events.push(Event::LatchReleased {
            time,
            cause,
            current,
            force,
            threshold,
        });
    }
}
