//! The parameters of the default 160 A / 400 V single-pole thermal-magnetic MCCB (DESIGN 5.3-5.6), with
//! the rationale of every default. All SI.

use crate::physics::bimetal::Bimetal;
use crate::physics::contact::ContactPair;
use crate::physics::magnetic::MagneticCircuit;
use crate::physics::thermal::{BIMETAL, CASE, CONDUCTOR, HANDLE, NODES, ThermalParams};

/// Every parameter of the breaker model. The FMI variable table exposes each field under a dotted name.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Rated current In, A (default 160).
    pub rated_current: f64,
    /// Thermal setting Ir as a fraction of In, 0.7...1.0 (default 1.0). Ir is an rms value.
    pub setting_thermal: f64,
    /// Instantaneous setting Ii as a multiple of In (default 10). Ii is an rms value at 50 Hz.
    pub setting_instantaneous: f64,
    /// Ambient temperature around the breaker, K (default 313.15 = 40 degC, the calibration
    /// temperature of IEC 60947-2).
    pub ambient_temperature: f64,
    /// Temperature at which the settings are calibrated, K (40 degC, IEC 60947-2 reference ambient).
    pub calibration_temperature: f64,
    /// Multiple of Ir at which the bimetal releases in steady state at the calibration temperature
    /// (DESIGN 5.5: about 1.15-1.2; default 1.175, the middle of the band between the conventional
    /// non-tripping 1.05 Ir and tripping 1.30 Ir currents).
    pub steady_trip_ratio: f64,

    /// Contact force F_K of the closed contacts, N (paper: 19 N). With the mechanism this comes from the
    /// contact spring; until then it is this parameter.
    pub contact_force: f64,
    /// The main contact pair (Holm force and constriction resistance).
    pub contact: ContactPair,

    /// Resistance of the conductor path without contacts and bimetal (terminals, busbars, flexible
    /// braid) at 20 degC, Ohm (default 0.12 mOhm: about 0.3 m of 40 mm^2 copper).
    pub path_resistance: f64,
    /// Resistance of the directly heated bimetal strip at 20 degC, Ohm (default 0.03 mOhm: a
    /// low-resistivity grade, most of the bimetal's heat reaches it from the heater through the clamp).
    pub bimetal_resistance: f64,
    /// Temperature coefficient of the path and bimetal resistances, 1/K (copper: 0.0039 /K).
    pub resistance_tempco: f64,

    /// The bimetal strip.
    pub bimetal: Bimetal,
    /// Load at the trip bar that releases the latch, N (DESIGN 5.1: unlatching force 1-5 N; default
    /// 2.5 N).
    pub latch_release_force: f64,

    /// The magnetic circuit of the instantaneous release.
    pub magnet: MagneticCircuit,
    /// Air gap of the armature at rest (breaker closed, armature not attracted), each of the two gaps,
    /// m (default 2.5 mm).
    pub armature_gap: f64,

    /// The thermal network.
    pub thermal: ThermalParams,
    /// Copper melting point, K: the conductor node above it leaves the model's validity (1357.77 K).
    pub conductor_melting_temperature: f64,
}

impl Default for Params {
    fn default() -> Self {
        let mut capacity = [0.0; NODES];
        // Conductor path: 0.73 kg of copper (c = 385 J/(kg K)) in terminals, busbars, heater, contact
        // arm and the part of the test cables that follows the pole. This heat capacity sets the time
        // scale of the thermal trip curve; it was chosen so that the trip times at 2, 3 and 6 Ir land in
        // the bands of catalogue curves of 160 A thermal-magnetic MCCBs (about 60-200 s, 25-110 s,
        // 5-20 s). This is a design choice made with the curve in mind, and is said so here.
        capacity[CONDUCTOR] = 280.0;
        // Bimetal 40 x 10 x 1.5 mm, 8 g/cm^3, 480 J/(kg K), plus its clamp: 3 J/K.
        capacity[BIMETAL] = 3.0;
        // Moulded case: 0.5 kg of glass-filled polyester, 1200 J/(kg K).
        capacity[CASE] = 600.0;
        // Handle: 12 g of polyamide plus its lever.
        capacity[HANDLE] = 15.0;
        let mut to_ambient = [0.0; NODES];
        // Conductor to ambient through the connected cables (IEC 60947-1 test cables, 70 mm^2, 1 m each).
        to_ambient[CONDUCTOR] = 0.45;
        // Case surface about 0.09 m^2 at 10 W/(m^2 K).
        to_ambient[CASE] = 0.9;
        to_ambient[HANDLE] = 0.04;
        Self {
            rated_current: 160.0,
            setting_thermal: 1.0,
            setting_instantaneous: 10.0,
            ambient_temperature: 313.15,
            calibration_temperature: 313.15,
            steady_trip_ratio: 1.175,
            contact_force: 19.0,
            contact: ContactPair {
                xi: 0.46,
                hardness: 9e8,
                apparent_area: 6.4e-5,
                resistivity: 3e-7,
                holm_factor: 1.0,
            },
            path_resistance: 0.12e-3,
            bimetal_resistance: 0.03e-3,
            resistance_tempco: 0.0039,
            bimetal: Bimetal {
                length: 0.04,
                width: 0.01,
                thickness: 1.5e-3,
                specific_deflection: 2e-5,
                youngs_modulus: 1.7e11,
                flat_temperature: 293.15,
            },
            latch_release_force: 2.5,
            magnet: MagneticCircuit {
                turns: 1.0,
                pole_area: 1.2e-4,
                iron_length: 0.06,
                mu_r: 1000.0,
                saturation: 1.8,
            },
            armature_gap: 2.5e-3,
            thermal: ThermalParams {
                capacity,
                // heater/busbar to bimetal through the brazed clamp; conductor to case; bimetal to case
                // by air; case to handle
                links: vec![
                    (CONDUCTOR, BIMETAL, 0.6),
                    (CONDUCTOR, CASE, 0.3),
                    (BIMETAL, CASE, 0.005),
                    (CASE, HANDLE, 0.04),
                ],
                to_ambient,
            },
            conductor_melting_temperature: 1357.77,
        }
    }
}

impl Params {
    /// Thermal setting Ir in amperes (rms).
    #[must_use]
    pub fn ir(&self) -> f64 {
        self.setting_thermal * self.rated_current
    }

    /// Instantaneous setting Ii in amperes (rms).
    #[must_use]
    pub fn ii(&self) -> f64 {
        self.setting_instantaneous * self.rated_current
    }
}
