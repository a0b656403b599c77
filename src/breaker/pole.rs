//! The electro-thermal pole: the conductor path with its resistances, the contact pair, the bimetal,
//! the magnetic circuit and the thermal network, evaluated for given temperatures and current.

use super::params::Params;
use crate::physics::thermal::{BIMETAL, CONDUCTOR, NODES, ThermalError, ThermalNetwork};

/// The built (validated, decomposed) physics of one pole.
#[derive(Clone, Debug)]
pub struct Pole {
    /// The thermal network with its modal decomposition.
    pub network: ThermalNetwork,
    /// Parameters the pole was built from.
    pub params: Params,
}

/// Resistances of the closed pole, Ohm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resistances {
    /// Conductor path without contacts and bimetal.
    pub path: f64,
    /// Holm constriction resistance of the closed contacts.
    pub contact: f64,
    /// Directly heated bimetal.
    pub bimetal: f64,
}

impl Resistances {
    /// Sum of the series resistances, Ohm.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.path + self.contact + self.bimetal
    }
}

impl Pole {
    /// Builds the pole physics from `params`.
    ///
    /// # Errors
    /// [`ThermalError`] when the thermal network is invalid.
    pub fn new(params: Params) -> Result<Self, ThermalError> {
        Ok(Self {
            network: ThermalNetwork::new(&params.thermal)?,
            params,
        })
    }

    /// Resistances at node temperatures `t` (K).
    #[must_use]
    pub fn resistances(&self, t: &[f64; NODES]) -> Resistances {
        let p = &self.params;
        let r = |r20: f64, temp: f64| r20 * (1.0 + p.resistance_tempco * (temp - 293.15)).max(0.05);
        Resistances {
            path: r(p.path_resistance, t[CONDUCTOR]),
            contact: p.contact.constriction_resistance(p.contact_force),
            bimetal: r(p.bimetal_resistance, t[BIMETAL]),
        }
    }

    /// Joule heat per node, W, for a mean squared current `i2` (A^2) at temperatures `t` (K): the path
    /// and, while they touch (`closed`), the contacts heat the conductor node, the strip its own node.
    /// The arc's energy is not put into the network: it goes mostly into the arc chute's gas and plates.
    #[must_use]
    pub fn joule_heat(&self, i2: f64, t: &[f64; NODES], closed: bool) -> [f64; NODES] {
        let r = self.resistances(t);
        let mut q = [0.0; NODES];
        let contact = if closed { r.contact } else { 0.0 };
        q[CONDUCTOR] = i2 * (r.path + contact);
        q[BIMETAL] = i2 * r.bimetal;
        q
    }
}
