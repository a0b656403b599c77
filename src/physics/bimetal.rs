//! The cantilevered thermobimetal, Eq. (11) (paper Fig. 3).
//!
//! A strip of length l, width b and thickness delta, clamped at the thermopretightening regulator, bends
//! with the specific thermal deflection k (1/K): the free tip deflection is f = k dT l^2 / delta (the
//! usual definition of the specific deflection, DIN 1715 / ASTM B388), dT measured from the flat
//! temperature. Its tip stiffness is k_c = 3 E I / l^3 = E b delta^3 / (4 l^3), Eq. (12) for I, so
//! a fully blocked tip pushes with k_c f = k b delta^2 E dT / (4 l): exactly Eq. (11). Against a trip
//! bar at the dial gap g the push is k_c (f - g) once the gap is closed, zero before.

/// Geometry and material of the bimetal strip.
#[derive(Clone, Debug, PartialEq)]
pub struct Bimetal {
    /// Free length l from the clamp to the contact with the trip bar, m (default 40 mm).
    pub length: f64,
    /// Width b, m (default 10 mm).
    pub width: f64,
    /// Thickness delta, m (default 1.5 mm).
    pub thickness: f64,
    /// Specific thermal deflection k, 1/K (about 2e-5 /K for common alloys, DESIGN 5.5).
    pub specific_deflection: f64,
    /// Young's modulus E of the composite strip, Pa (default 1.7e11).
    pub youngs_modulus: f64,
    /// Temperature at which the strip is flat, K (default 293.15 = 20 degC).
    pub flat_temperature: f64,
}

impl Bimetal {
    /// Free (unloaded) tip deflection f, m, at strip temperature `t` (K); negative below the flat
    /// temperature.
    #[must_use]
    pub fn free_deflection(&self, t: f64) -> f64 {
        self.specific_deflection * (t - self.flat_temperature) * self.length.powi(2)
            / self.thickness
    }

    /// Tip stiffness k_c = E b delta^3 / (4 l^3) of the cantilever, N/m.
    #[must_use]
    pub fn tip_stiffness(&self) -> f64 {
        self.youngs_modulus * self.width * self.thickness.powi(3) / (4.0 * self.length.powi(3))
    }

    /// Blocked tip force of Eq. (11), N: k b delta^2 E (T - T_flat) / (4 l).
    #[must_use]
    pub fn blocked_force(&self, t: f64) -> f64 {
        self.specific_deflection
            * self.width
            * self.thickness.powi(2)
            * self.youngs_modulus
            * (t - self.flat_temperature)
            / (4.0 * self.length)
    }

    /// Push on a trip bar that sits at `gap` (m) from the unloaded tip position at the flat temperature,
    /// N: k_c (f(t) - gap) once the gap has closed, otherwise zero.
    #[must_use]
    pub fn force_on_trip_bar(&self, t: f64, gap: f64) -> f64 {
        (self.tip_stiffness() * (self.free_deflection(t) - gap)).max(0.0)
    }

    /// The gap (m) at which the push reaches `force` (N) at strip temperature `t` (K): the inverse of
    /// [`Bimetal::force_on_trip_bar`], used to calibrate the thermal dial.
    #[must_use]
    pub fn gap_for_force(&self, t: f64, force: f64) -> f64 {
        self.free_deflection(t) - force / self.tip_stiffness()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strip() -> Bimetal {
        Bimetal {
            length: 0.04,
            width: 0.01,
            thickness: 1.5e-3,
            specific_deflection: 2e-5,
            youngs_modulus: 1.7e11,
            flat_temperature: 293.15,
        }
    }

    #[test]
    fn blocked_force_is_eq_11_and_consistent_with_stiffness_times_deflection() {
        let b = strip();
        let t = 393.15;
        let eq11 = 2e-5 * 0.01 * 1.5e-3f64.powi(2) * 1.7e11 * 100.0 / (4.0 * 0.04);
        assert!((b.blocked_force(t) - eq11).abs() < 1e-12 * eq11);
        let ks = b.tip_stiffness() * b.free_deflection(t);
        assert!((ks - eq11).abs() < 1e-12 * eq11);
        assert!((b.force_on_trip_bar(t, 0.0) - eq11).abs() < 1e-12 * eq11);
    }

    #[test]
    fn gap_calibration_inverts_the_push() {
        let b = strip();
        let g = b.gap_for_force(380.0, 2.5);
        assert!((b.force_on_trip_bar(380.0, g) - 2.5).abs() < 1e-12);
        assert_eq!(b.force_on_trip_bar(370.0, g), 0.0);
    }
}
