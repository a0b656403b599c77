//! Closed-contact physics at the contact point K: the Holm constriction repulsion, Eq. (15), and the Holm
//! constriction resistance of the same a-spot.
//!
//! The effective (load-bearing) contact area is S0 = F_K / (xi H_B) (plastic deformation of the asperities,
//! xi the contact coefficient of Eq. (15), written c_K there); the apparent area S is geometric. The current
//! constricts from S into S0, which repels the contacts with
//! F_Holm = mu0 i^2 / (4 pi) ln sqrt(S / S0) and adds the resistance R = rho / (2 a), a = sqrt(S0 / pi)
//! (Holm, Electric Contacts, 4th ed., 1967, Section 4: one circular a-spot between two half-spaces of the
//! same resistivity rho).
//!
//! Two limits of that law matter once the contacts are driven apart by the current:
//! - As F_K goes to zero, S0 = F_K / (xi H_B) goes to zero and the repulsion grows without bound
//!   (logarithmically), with an unbounded negative stiffness dF_Holm/dF_K. A real a-spot does not shrink
//!   below the last asperity; S0 is floored at the area of a spot of radius `spot_radius_min`.
//! - The contacts do not part into an open gap at once: the current is carried by a molten metal bridge
//!   that is drawn out over some micrometres before it ruptures (Slade, Electrical Contacts, 2nd ed.,
//!   2014, ch. 10). The constriction force acts through the bridge; it fades smoothly (a smoothstep over
//!   `bridge_length`) from its value at the last touch to zero at rupture. Without that, the Holm force
//!   jumps from its largest value to zero at separation, and a mechanism whose closing force lies in
//!   that jump chatters at the contacts with ever shorter bounces (a Zeno sequence no integrator gets
//!   through), where the physical contacts float on the bridge.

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
    /// Smallest a-spot radius, m: the load-bearing area never shrinks below pi a_min^2 (one asperity).
    pub spot_radius_min: f64,
    /// Length over which the molten bridge is drawn out before it ruptures, m: the constriction force
    /// fades to zero over this separation.
    pub bridge_length: f64,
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

    /// F_Holm / i^2, N/A^2: the Holm force per squared ampere at contact force `f_k` (N), Eq. (15)
    /// as written (no floor on the a-spot).
    #[must_use]
    pub fn holm_coefficient(&self, f_k: f64) -> f64 {
        self.coefficient_of_area(self.effective_area(f_k))
    }

    fn coefficient_of_area(&self, s0: f64) -> f64 {
        if s0 <= 0.0 || s0 >= self.apparent_area {
            return 0.0;
        }
        self.holm_factor * MU0 / (4.0 * PI) * (self.apparent_area / s0).sqrt().ln()
    }

    /// Smallest load-bearing area, m^2: pi `spot_radius_min`^2.
    #[must_use]
    pub fn spot_area_min(&self) -> f64 {
        PI * self.spot_radius_min * self.spot_radius_min
    }

    /// Constriction repulsion of the contact pair, N, for the current `i` (A), the contact force `f_k`
    /// (N) and the separation of the contact surfaces `separation` (m, 0 or negative while they touch):
    /// Eq. (15) with the a-spot floored at `spot_radius_min`, carried on through the molten bridge and
    /// faded to zero at `bridge_length` (see the module documentation). Continuous in the separation.
    #[must_use]
    pub fn repulsion(&self, i: f64, f_k: f64, separation: f64) -> f64 {
        let fade = if separation <= 0.0 {
            1.0
        } else if separation >= self.bridge_length {
            return 0.0;
        } else {
            let s = separation / self.bridge_length;
            1.0 - s * s * (3.0 - 2.0 * s)
        };
        let s0 = self.effective_area(if separation > 0.0 { 0.0 } else { f_k });
        i * i * fade * self.coefficient_of_area(s0.max(self.spot_area_min()))
    }

    /// Holm constriction resistance R = rho / (2 a) of the closed contacts, Ohm, with the a-spot radius
    /// a = sqrt(S0 / pi) at contact force `f_k` (N), floored at `spot_radius_min` like the repulsion
    /// (the resistance of touching contacts stays finite as F_K goes to zero).
    #[must_use]
    pub fn constriction_resistance(&self, f_k: f64) -> f64 {
        let s0 = self
            .effective_area(f_k)
            .max(self.spot_area_min())
            .min(self.apparent_area);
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
            spot_radius_min: 1e-5,
            bridge_length: 1e-5,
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
        // no force: one asperity of spot_radius_min
        let floor = 3e-7 / (2.0 * c.spot_radius_min);
        assert!((c.constriction_resistance(0.0) - floor).abs() < 1e-12 * floor);
    }

    #[test]
    fn repulsion_is_eq_15_while_touching_and_continuous_through_the_bridge() {
        let c = paper();
        let i = 5e3;
        // a force well above the floor: Eq. (15) as written
        assert_eq!(c.repulsion(i, 19.0, -1e-6), c.holm_force(i, 19.0));
        // the floor: spot radius 10 um, S0 = 3.14e-10 m^2, i.e. F_K = 0.13 N
        let floor = c.holm_force(i, c.spot_area_min() * c.xi * c.hardness);
        assert!((c.repulsion(i, 1e-6, 0.0) - floor).abs() < 1e-9 * floor);
        assert!(c.repulsion(i, 1e-6, 0.0) < c.holm_force(i, 1e-6));
        // continuous at the touch and at rupture, monotone in between
        let mut last = c.repulsion(i, 0.0, 0.0);
        assert!((c.repulsion(i, 0.0, 1e-12) - last).abs() < 1e-6 * last);
        for k in 1..=100 {
            let f = c.repulsion(i, 0.0, c.bridge_length * k as f64 / 100.0);
            assert!(f <= last, "fades monotonically");
            last = f;
        }
        assert!(last.abs() < 1e-12);
        assert_eq!(c.repulsion(i, 0.0, 2.0 * c.bridge_length), 0.0);
    }
}
