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
    /// The gap comes out negative: even touching the trip bar without a gap, the bimetal at its trip
    /// temperature would not push the trip bar through the latch's release travel with the push the
    /// latch needs.
    NegativeGap {
        /// The computed gap, m.
        gap: f64,
        /// The push on the trip bar that releases the latch (`latch.release_force`), N.
        push: f64,
        /// The bimetal tip's travel with the trip bar up to the release (`latch.release_travel`), m.
        travel: f64,
        /// The push the bimetal reaches at the end of that travel from zero gap, at its trip
        /// temperature, N.
        available: f64,
        /// The bimetal's trip temperature (the steady state at the calibration current), K.
        temperature: f64,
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
            Self::NegativeGap {
                gap,
                push,
                travel,
                available,
                temperature,
            } => {
                write!(
                    f,
                    "calibration: the trip-bar gap comes out as {gap:.4e} m (< 0): the bimetal cannot \
                     be set to this Ir. The latch needs a push of {push:.3} N on the trip bar \
                     (latch.release_force) after {:.4} mm of travel with it (latch.release_travel); \
                     at its trip temperature of {temperature:.1} K \
                     (calibration.bimetal_trip_temperature) the bimetal, touching the trip bar \
                     without a gap, ",
                    travel * 1e3
                )?;
                if *available > 0.0 {
                    write!(f, "pushes {available:.3} N there")?;
                } else {
                    f.write_str("does not bend as far as that travel")?;
                }
                f.write_str(
                    ". The push grows with the main spring's force; the bend grows with \
                     bimetal.specific_deflection and with the trip temperature above \
                     bimetal.flat_temperature",
                )
            }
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
        return Err(CalibrationError::NegativeGap {
            gap: tripbar_gap,
            push: p.latch_release_force,
            travel: p.latch_release_travel,
            available: p.bimetal.tip_stiffness() * (deflection - p.latch_release_travel),
            temperature: t_trip,
        });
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

    /// A latch that needs more push than the bimetal reaches at its trip temperature from zero gap is
    /// refused with both pushes, and the gap is their difference over the tip stiffness.
    #[test]
    fn a_latch_the_bimetal_cannot_push_off_is_refused_with_both_pushes() {
        let mut p = Params::default();
        let pole = Pole::new(p.clone()).unwrap();
        let ok = calibrate(&p, &pole).unwrap();
        let k = p.bimetal.tip_stiffness();
        let reach =
            k * (p.bimetal.free_deflection(ok.bimetal_trip_temperature) - p.latch_release_travel);
        assert!(reach > p.latch_release_force);
        p.latch_release_force = reach + 1.0;
        let pole = Pole::new(p.clone()).unwrap();
        let err = calibrate(&p, &pole).unwrap_err();
        match err {
            CalibrationError::NegativeGap {
                gap,
                push,
                available,
                ..
            } => {
                assert_eq!(push, reach + 1.0);
                assert!((available - reach).abs() < 1e-9 * reach);
                assert!((gap - (available - push) / k).abs() < 1e-12, "{gap}");
            }
            other => panic!("expected NegativeGap, got {other:?}"),
        }
        let msg = err.to_string();
        assert!(
            msg.contains("latch.release_force") && msg.contains("pushes"),
            "{msg}"
        );
    }
}
