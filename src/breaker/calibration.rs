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
    /// The bimetal's free tip deflection at the calibration point exceeds
    /// [`MAX_DEFLECTION_RATIO`] of its length: beyond the small-deflection beam it is modelled as.
    TooMuchDeflection {
        /// The free tip deflection at the calibration point, m.
        deflection: f64,
        /// The strip's free length, m.
        length: f64,
    },
}

/// Largest free tip deflection of the bimetal at the calibration point, as a fraction of its length.
/// The strip is a linear (small-deflection) beam, its thermal bending a curvature proportional to the
/// temperature rise; a quarter of the length is a tip rotation of about 0.5 rad, already at the edge of
/// that. The default breaker deflects 2.1 mm of its 40 mm. Without the bound a parameter fuzz found
/// specific deflections 1000 times the default (gaps of metres) that kept the static creep path busy
/// for minutes inside fmi2ExitInitializationMode.
pub const MAX_DEFLECTION_RATIO: f64 = 0.25;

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
            Self::TooMuchDeflection { deflection, length } => write!(
                f,
                "calibration: the bimetal's free tip deflection at the calibration point comes out as \
                 {:.3} mm, more than {:.3} mm ({} of its {:.1} mm length): beyond the small-deflection \
                 beam it is modelled as (check bimetal.specific_deflection, bimetal.thickness and the \
                 temperatures)",
                deflection * 1e3,
                MAX_DEFLECTION_RATIO * length * 1e3,
                MAX_DEFLECTION_RATIO,
                length * 1e3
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
/// [`CalibrationError`] when no steady state exists, the bimetal would bend beyond
/// [`MAX_DEFLECTION_RATIO`] of its length, or the gap would be negative.
pub fn calibrate(p: &Params, pole: &Pole) -> Result<Calibration, CalibrationError> {
    let i_cal = p.steady_trip_ratio * p.ir();
    let t = steady_temperatures(pole, i_cal, p.calibration_temperature)?;
    let t_trip = t[BIMETAL];
    let deflection = p.bimetal.free_deflection(t_trip);
    if deflection.is_nan() || deflection.abs() > MAX_DEFLECTION_RATIO * p.bimetal.length {
        return Err(CalibrationError::TooMuchDeflection {
            deflection,
            length: p.bimetal.length,
        });
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bimetal_bent_beyond_a_quarter_of_its_length_is_rejected() {
        let mut p = Params::default();
        let pole = Pole::new(p.clone()).unwrap();
        let ok = calibrate(&p, &pole).unwrap();
        let bent = p.bimetal.free_deflection(ok.bimetal_trip_temperature);
        assert!(bent > 0.0 && bent < 0.1 * p.bimetal.length, "{bent}");
        // five times the default bends it 5 x 2.1 mm, past the 10 mm bound
        p.bimetal.specific_deflection *= 5.0;
        let pole = Pole::new(p.clone()).unwrap();
        match calibrate(&p, &pole) {
            Err(CalibrationError::TooMuchDeflection { deflection, length }) => {
                assert!(deflection > MAX_DEFLECTION_RATIO * length);
                assert_eq!(length, p.bimetal.length);
            }
            other => panic!("expected TooMuchDeflection, got {other:?}"),
        }
    }
}
