//! Closed-contact physics at the contact point K: the Holm constriction repulsion, Eq. (15), and the Holm
//! constriction resistance of the same a-spot.
//!
//! The effective (load-bearing) contact area is S0 = F_K / (xi H_B) (plastic deformation of the asperities,
//! xi the contact coefficient of Eq. (15), written c_K there); the apparent area S is geometric. The current
//! constricts from S into S0, which repels the contacts with
//! F_Holm = mu0 i^2 / (4 pi) ln sqrt(S / S0) and adds the resistance R = rho / (2 a), a = sqrt(S0 / pi)
//! (Holm, Electric Contacts, 4th ed., 1967, Section 4: one circular a-spot between two half-spaces of the
//! same resistivity rho).

use crate::math::MU0;
use std::f64::consts::PI;

/// Material and geometry of the main contact pair.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactPair {
    /// Contact coefficient xi (c_K in Eq. (15)), dimensionless, 0.3...1; paper: 0.46.
    pub xi: f64,
    /// Brinell hardness H_B of the contact material, Pa; paper: 900 N/mm^2 = 9e8 Pa.
    pub hardness: f64,
    /// Apparent contact area S at point K, m^2 (an 8 mm x 8 mm button face: 6.4e-5 m^2).
    pub apparent_area: f64,
    /// Electrical resistivity rho of the contact material, Ohm m; paper: 3e-7 Ohm m.
    pub resistivity: f64,
    /// Calibration factor on the Holm force (DESIGN 5.3), dimensionless, default 1.
    pub holm_factor: f64,
}

impl ContactPair {
    /// Effective (load-bearing) contact area S0 = F_K / (xi H_B), m^2, for a contact force `f_k` in N.
    #[must_use]
    pub fn effective_area(&self, f_k: f64) -> f64 {
        f_k.max(0.0) / (self.xi * self.hardness)
    }

    /// Holm constriction repulsion F_Holm of Eq. (15), N, for the instantaneous current `i` (A) and the
    /// contact force `f_k` (N). Zero when the contacts carry no force (apart) or when the load-bearing
    /// area reaches the apparent area (no constriction left).
    #[must_use]
    pub fn holm_force(&self, i: f64, f_k: f64) -> f64 {
        i * i * self.holm_coefficient(f_k)
    }

    /// F_Holm / i^2, N/A^2: the Holm force per squared ampere at contact force `f_k` (N).
    #[must_use]
    pub fn holm_coefficient(&self, f_k: f64) -> f64 {
        let s0 = self.effective_area(f_k);
        if s0 <= 0.0 || s0 >= self.apparent_area {
            return 0.0;
        }
        self.holm_factor * MU0 / (4.0 * PI) * (self.apparent_area / s0).sqrt().ln()
    }

    /// Holm constriction resistance R = rho / (2 a) of the closed contacts, Ohm, with the a-spot radius
    /// a = sqrt(S0 / pi) at contact force `f_k` (N). Infinite when the contact carries no force.
    #[must_use]
    pub fn constriction_resistance(&self, f_k: f64) -> f64 {
        let s0 = self.effective_area(f_k).min(self.apparent_area);
        if s0 <= 0.0 {
            return f64::INFINITY;
        }
        self.resistivity / (2.0 * (s0 / PI).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> ContactPair {
        ContactPair {
            xi: 0.46,
            hardness: 9e8,
            apparent_area: 6.4e-5,
            resistivity: 3e-7,
            holm_factor: 1.0,
        }
    }

    #[test]
    fn holm_force_matches_hand_calculation_with_paper_values() {
        // S0 = 19 / (0.46 * 9e8) = 4.5894e-8 m^2; ln sqrt(6.4e-5 / S0) = 0.5 ln(1394.5) = 3.6201
        let c = paper();
        let s0 = 19.0 / (0.46 * 9e8);
        assert!((c.effective_area(19.0) - s0).abs() < 1e-20);
        let expect = 1e-7 * 1.000_000_000_55 * 20e3_f64.powi(2) * (6.4e-5 / s0).ln() / 2.0;
        let got = c.holm_force(20e3, 19.0);
        assert!((got - expect).abs() < 1e-9 * expect, "{got} vs {expect}");
        assert!((got - 144.8).abs() < 0.1, "about 145 N at 20 kA: {got}");
        // even in the current: sign does not matter
        assert_eq!(c.holm_force(-20e3, 19.0), got);
    }

    #[test]
    fn holm_force_vanishes_without_constriction_or_force() {
        let c = paper();
        assert_eq!(c.holm_force(1e4, 0.0), 0.0);
        // a force so large that S0 exceeds S: no constriction
        assert_eq!(c.holm_force(1e4, 1e6), 0.0);
    }

    #[test]
    fn constriction_resistance_is_rho_over_2a_and_falls_with_force() {
        let c = paper();
        let a = (19.0 / (0.46 * 9e8) / PI).sqrt();
        let r = c.constriction_resistance(19.0);
        assert!((r - 3e-7 / (2.0 * a)).abs() < 1e-15);
        // R ~ F^-1/2
        let r4 = c.constriction_resistance(4.0 * 19.0);
        assert!((r / r4 - 2.0).abs() < 1e-12);
        assert!(c.constriction_resistance(0.0).is_infinite());
    }
}
