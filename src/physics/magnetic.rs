//! The magnetic (instantaneous) release: a clapper armature on a U-core around the busbar, Eq. (10).
//!
//! Magnetic circuit (Ampere's law, flux continuity, no leakage or fringing): the flux crosses two air
//! gaps of length g between the core's pole faces and the armature and runs through an iron path of
//! length l_Fe and the same section S, so N i = 2 g B / mu0 + l_Fe H_Fe(B). The iron follows a smooth
//! saturating law B(H) = mu0 H + (2 B_s / pi) atan(pi mu0 (mu_r - 1) H / (2 B_s)): initial permeability
//! mu0 mu_r (paper: mu_r = 1000), saturation polarisation B_s. The pull on the armature is Maxwell's
//! B^2 S / (2 mu0) per pole face, Eq. (10), twice for the two faces.

use crate::math::MU0;
use std::f64::consts::PI;

/// The U-core, the armature and the winding of the magnetic release.
#[derive(Clone, Debug, PartialEq)]
pub struct MagneticCircuit {
    /// Number of turns N around the core (1: the busbar passes through the core once).
    pub turns: f64,
    /// Pole-face area S of each of the two pole faces, m^2 (default 12 mm x 10 mm).
    pub pole_area: f64,
    /// Mean length l_Fe of the iron path (core and armature), m (default 60 mm).
    pub iron_length: f64,
    /// Initial relative permeability mu_r of the iron (paper: 1000).
    pub mu_r: f64,
    /// Saturation polarisation B_s of the iron, T (default 1.8 T, low-carbon steel).
    pub saturation: f64,
}

impl MagneticCircuit {
    /// Flux density B in the iron for a field strength `h` (A/m), T.
    #[must_use]
    pub fn iron_b(&self, h: f64) -> f64 {
        let bs = self.saturation;
        MU0 * h + 2.0 * bs / PI * (PI * MU0 * (self.mu_r - 1.0) * h / (2.0 * bs)).atan()
    }

    /// Differential permeability dB/dH of the iron at `h` (A/m), H/m.
    fn iron_db_dh(&self, h: f64) -> f64 {
        let bs = self.saturation;
        let a = PI * MU0 * (self.mu_r - 1.0) / (2.0 * bs);
        MU0 + 2.0 * bs / PI * a / (1.0 + (a * h).powi(2))
    }

    /// Flux density B (T) in the air gaps for the current `i` (A, either sign; B has the sign of i) at the
    /// armature air gap `gap` (m, each of the two gaps). Solves Ampere's law by safeguarded Newton
    /// iteration on the iron field strength; the residual is monotone, so the root is unique.
    #[must_use]
    pub fn flux_density(&self, i: f64, gap: f64) -> f64 {
        self.solve_field(i, gap).0
    }

    /// [`MagneticCircuit::flux_density`] and the number of Newton iterations it took.
    fn solve_field(&self, i: f64, gap: f64) -> (f64, usize) {
        let mmf = self.turns * i.abs();
        if mmf == 0.0 {
            return (0.0, 0);
        }
        let gap = gap.max(0.0);
        let resid = |h: f64| 2.0 * gap * self.iron_b(h) / MU0 + self.iron_length * h - mmf;
        // H in [0, mmf / l_Fe]: at the upper end the iron alone takes all of the mmf.
        let (mut lo, mut hi) = (0.0, mmf / self.iron_length);
        let mut h = (mmf / (self.iron_length + 2.0 * gap * self.mu_r)).min(hi);
        let mut iterations = 0;
        for _ in 0..100 {
            iterations += 1;
            let r = resid(h);
            if r == 0.0 {
                break;
            }
            if r > 0.0 {
                hi = h;
            } else {
                lo = h;
            }
            let dr = 2.0 * gap * self.iron_db_dh(h) / MU0 + self.iron_length;
            let newton = h - r / dr;
            // converged when the Newton correction is below the tolerance, tested before the
            // bracket: a correction at round-off lands on the bracket's end just moved to h, and the
            // bisection that a step outside the bracket falls back to would then leave the root
            // (it took some 50 halvings to come back)
            if (newton - h).abs() <= 1e-14 * hi.max(1.0) {
                h = newton;
                break;
            }
            h = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        (self.iron_b(h).copysign(i), iterations)
    }

    /// Pull F_em on the armature, N, Eq. (10) for both pole faces: 2 B^2 S / (2 mu0).
    #[must_use]
    pub fn force(&self, i: f64, gap: f64) -> f64 {
        let b = self.flux_density(i, gap);
        b * b * self.pole_area / MU0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn core() -> MagneticCircuit {
        MagneticCircuit {
            turns: 1.0,
            pole_area: 1.2e-4,
            iron_length: 0.06,
            mu_r: 1000.0,
            saturation: 1.8,
        }
    }

    #[test]
    fn unsaturated_circuit_matches_the_hand_calculation() {
        // Hand calculation: B = mu0 N i / (2 g + l_Fe / mu_r) while the iron is far from saturation.
        let c = core();
        let (i, g) = (1000.0, 2.5e-3);
        let b_hand = MU0 * i / (2.0 * g + 0.06 / 1000.0);
        let b = c.flux_density(i, g);
        // the atan law is 1 + O((B/B_s)^2) off linear: at 0.25 T that is well below 1e-3
        assert!((b - b_hand).abs() < 1e-3 * b_hand, "{b} vs {b_hand}");
        let f_hand = b_hand * b_hand * 1.2e-4 / MU0;
        assert!((c.force(i, g) - f_hand).abs() < 3e-3 * f_hand);
        assert_eq!(c.flux_density(-i, g), -b);
    }

    #[test]
    fn saturation_caps_the_flux_density() {
        let c = core();
        // 20 kA through a closed armature (gap 0.05 mm) would give tens of tesla in linear iron
        let b = c.flux_density(20e3, 5e-5);
        assert!(b > 1.8 && b < 2.3, "{b}");
        // Ampere's law holds at the solution
        let h = (20e3 - 2.0 * 5e-5 * b / MU0) / 0.06;
        assert!((c.iron_b(h) - b).abs() < 1e-9);
    }

    #[test]
    fn the_field_converges_in_a_few_newton_iterations_over_the_working_range() {
        // currents up to 40 kA and gaps from closed to wide open; the residual is concave, so Newton
        // from the linear-iron estimate converges monotonically: a handful of iterations, not the
        // ~50 halvings of a bisection. Ampere's law must hold at every solution.
        let c = core();
        let mut worst = 0;
        for ki in 0..60 {
            let i = 10.0 * 1.15_f64.powi(ki);
            for kg in 0..40 {
                let g = 2e-5 * 1.15_f64.powi(kg);
                let (b, it) = c.solve_field(i, g);
                worst = worst.max(it);
                let h = (i - 2.0 * g * b / MU0) / 0.06;
                assert!(
                    (c.iron_b(h) - b).abs() <= 1e-9 * b.abs().max(1e-3),
                    "i {i} A, gap {g} m: B {b} T"
                );
            }
        }
        assert!(worst <= 10, "{worst} iterations");
    }

    #[test]
    fn force_grows_monotonically_with_current() {
        let c = core();
        let mut last = 0.0;
        for k in 1..200 {
            let f = c.force(100.0 * f64::from(k), 2.5e-3);
            assert!(f > last);
            last = f;
        }
    }
}
