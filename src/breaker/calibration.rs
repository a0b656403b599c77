//! Settings calibration (DESIGN 5.4, 5.5): the thermal setting Ir becomes the dial gap between the
//! bimetal tip and the trip bar, the instantaneous setting Ii becomes the preload of the armature's
//! return spring. Both are calculated once at initialization from the physics, so that the IEC 60947-2
//! tolerance bands are properties the tests check rather than knobs.

use super::params::Params;
use super::pole::Pole;
use crate::physics::thermal::{BIMETAL, NODES};

/// The calculated parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// Gap between the unloaded bimetal tip at its flat temperature and the trip bar, m.
    pub tripbar_gap: f64,
    /// Preload of the armature return spring at the rest gap, N.
    pub armature_preload: f64,
    /// Peak current at which the armature pull reaches the preload, A (sqrt(2) Ii).
    pub magnetic_threshold: f64,
    /// Steady-state bimetal temperature at the calibration point, K.
    pub bimetal_trip_temperature: f64,
}

/// Why the settings cannot be calibrated.
#[derive(Clone, Debug, PartialEq)]
pub enum CalibrationError {
    /// The steady state at the calibration current does not exist (thermal runaway of R(T)).
    NoSteadyState {
        /// The calibration current, A.
        current: f64,
    },
    /// The gap comes out negative: the bimetal would push with the release force already at the
    /// calibration temperature without current.
    NegativeGap {
        /// The computed gap, m.
        gap: f64,
    },
}

impl std::fmt::Display for CalibrationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NoSteadyState { current } => write!(
                f,
                "calibration: no thermal steady state at {current} A (resistance runaway)"
            ),
            Self::NegativeGap { gap } => write!(
                f,
                "calibration: the trip-bar gap comes out as {gap} m (< 0): the bimetal cannot be set to this Ir"
            ),
        }
    }
}

/// Steady-state temperatures (K) of the pole at a constant rms current `i` (A) and ambient `t_amb` (K),
/// with the temperature-dependent resistances, by fixed-point iteration.
///
/// # Errors
/// [`CalibrationError::NoSteadyState`] when the iteration does not converge.
pub fn steady_temperatures(
    pole: &Pole,
    i: f64,
    t_amb: f64,
) -> Result<[f64; NODES], CalibrationError> {
    let mut t = [t_amb; NODES];
    for _ in 0..500 {
        let next = pole
            .network
            .steady_state(&pole.joule_heat(i * i, &t, true), t_amb);
        let change = next
            .iter()
            .zip(&t)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        t = next;
        if !t.iter().all(|x| x.is_finite()) {
            break;
        }
        if change < 1e-10 {
            return Ok(t);
        }
    }
    Err(CalibrationError::NoSteadyState { current: i })
}

/// Calibrates the settings of `p` on the pole physics `pole`.
///
/// # Errors
/// [`CalibrationError`] when no steady state exists or the gap would be negative.
pub fn calibrate(p: &Params, pole: &Pole) -> Result<Calibration, CalibrationError> {
    let i_cal = p.steady_trip_ratio * p.ir();
    let t = steady_temperatures(pole, i_cal, p.calibration_temperature)?;
    let t_trip = t[BIMETAL];
    // the push that releases the latch is reached after the tip has travelled with the trip bar
    let tripbar_gap =
        p.bimetal.gap_for_force(t_trip, p.latch_release_force) - p.latch_release_travel;
    if tripbar_gap < 0.0 {
        return Err(CalibrationError::NegativeGap { gap: tripbar_gap });
    }
    let magnetic_threshold = std::f64::consts::SQRT_2 * p.ii();
    let armature_preload = p.magnet.force(magnetic_threshold, p.armature_gap);
    Ok(Calibration {
        tripbar_gap,
        armature_preload,
        magnetic_threshold,
        bimetal_trip_temperature: t_trip,
    })
}
