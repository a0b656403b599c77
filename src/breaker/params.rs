//! The parameters of the default 160 A / 400 V single-pole thermal-magnetic MCCB (DESIGN 5.3-5.6), with
//! the rationale of every default. All SI.

use crate::physics::arc::ArcParams;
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

    /// Contact force F_K of the closed contacts, N. Not a free parameter: the breaker sets it from the
    /// static equilibrium of the closed mechanism (contact spring over-travel; paper: 19 N), and the
    /// calibration and the thermal network's contact resistance use it.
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
    /// Push of the bimetal on the trip bar at which the mechanism releases the latch in quasi-static
    /// creep, N. Not a free parameter: the breaker measures it on its mechanism (the limit point of the
    /// latched creep path, `Mechanism::release_point`) and the thermal calibration places the dial so
    /// that this push is reached at the calibration current.
    pub latch_release_force: f64,
    /// Travel of the bimetal tip from its first touch of the trip bar to the latch release, m. Not a
    /// free parameter: measured with [`Params::latch_release_force`].
    pub latch_release_travel: f64,
    /// Flexible bodies as in the model file (`true`, the paper's "considering structure flexibility") or
    /// every body rigid except the bimetal (`false`).
    pub flexible: bool,
    /// Retained fixed-interface modes per flexible body (DESIGN 4.3: default 4).
    pub flex_modes: u32,
    /// Relative tolerance of the mechanism integrator's error control (default 1e-6).
    pub solver_rtol: f64,
    /// Spectral radius at infinity of generalized-alpha (DESIGN 6: default 0.8).
    pub solver_rho_inf: f64,
    /// The arc between the opening contacts (DESIGN 5.6).
    pub arc: ArcParams,
    /// The arc's voltage law as the FMU parameter `arc.law` sets it: 0 the lagged law of DESIGN 5.6,
    /// 1 Modelica's `OpenerWithArc` with [`Params::opener`] (DESIGN 5.6: for comparison with that
    /// model). The breaker writes it into [`ArcParams::law`] when it is built.
    pub arc_law: u32,
    /// V0 (V), dVdt (V/s) and Vmax (V) of the `OpenerWithArc` law (Modelica's start values 30 V,
    /// 10e3 V/s, 60 V).
    pub opener: [f64; 3],
    /// The mechanism's main and contact springs (DESIGN 4.3 `spring.*`): they replace the values of
    /// the model file's `main_spring` and `contact_spring`, whose defaults these are.
    pub springs: Springs,

    /// The magnetic circuit of the instantaneous release.
    pub magnet: MagneticCircuit,
    /// Air gap of the armature at rest, each of the two gaps, m. Not a free parameter: the breaker sets
    /// it from the model geometry (|core - pole| of the armature at rest; default model 2.5 mm).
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
                // One asperity of 10 um radius (S0 >= 3.1e-10 m^2, the a-spot of F_K = 0.13 N).
                spot_radius_min: 1e-5,
                // Molten bridges of silver-alloy contacts rupture at gaps of a few to some tens of
                // micrometres, longer at higher currents (Slade, Electrical Contacts, ch. 10).
                bridge_length: 1e-5,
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
            // start values of the dial iteration in `Breaker::new` only, which replaces them with the
            // values measured on the mechanism it builds; these are the default flexible mechanism's
            // (5.4212 N after 0.4630 mm with the arc latch face, tests/breaker_creep.rs; 6.4289 N after
            // 0.4650 mm with the straight face before), so that its iteration ends after one
            // measurement (the earlier 3.19 N / 0.52 mm needed two: 0.23 s against 0.12 s, the same
            // dial to 0.1 nm). The FMI calculated parameters latch.release_force/travel report the
            // measured values.
            latch_release_force: 5.4212,
            latch_release_travel: 0.4630e-3,
            // DESIGN 4.3: the paper's "considering structure flexibility" is the default.
            flexible: true,
            flex_modes: 4,
            solver_rtol: 1e-6,
            solver_rho_inf: 0.8,
            arc: ArcParams::default(),
            arc_law: 0,
            opener: [30.0, 10e3, 60.0],
            springs: Springs::default(),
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

/// The mechanism's springs that the FMU exposes as parameters (DESIGN 4.3, 5.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Springs {
    /// Rate of the main spring J-B, N/m (paper: k_main = 14.4 N/mm).
    pub main_stiffness: f64,
    /// Initial tension of the main spring, N: its tension at the free length (default 0: the spring of
    /// `mccb.toml` is not close-wound; a close-wound spring has a positive one).
    pub main_initial_tension: f64,
    /// Damping of the main spring, N s/m (paper: 1.1e-4 N s/mm).
    pub main_damping: f64,
    /// Rate of the contact spring between shaft and arm, N m/rad.
    pub contact_stiffness: f64,
    /// Torque of the contact spring at the arm stop (its free angle), N m: with the 3 deg over-travel
    /// it sets the closed contact force F_K (calculated parameter `calibration.contact_force`).
    pub contact_preload: f64,
}

impl Default for Springs {
    /// The values of the default model file `fmu/resources/mccb.toml` (tests/breaker_mechanism.rs
    /// checks that they agree).
    fn default() -> Self {
        Self {
            main_stiffness: 14400.0,
            main_initial_tension: 0.0,
            main_damping: 0.11,
            contact_stiffness: 0.5,
            contact_preload: 0.31448,
        }
    }
}
