//! The lumped thermal network of the pole (paper Eq. (11), first line, generalised to four nodes;
//! DESIGN 5.5): conductor path (terminals, busbars, heater, contacts), thermobimetal, moulded case and
//! handle, exchanging heat through conductances and with the ambient.
//!
//! C dT/dt = -L T + g_amb T_amb + P, with C the heat capacities, L the conductance Laplacian plus the
//! conductances to ambient on its diagonal, and P the Joule heat of the current. For a step in which P
//! is constant the solution is exact: T(h) = T_ss + exp(-C^-1 L h) (T(0) - T_ss) with the steady state
//! T_ss = L^-1 (g_amb T_amb + P). The matrix exponential comes from one symmetric eigen-decomposition
//! of C^-1/2 L C^-1/2, computed once when the network is built, so that a step costs a few 4x4
//! products whatever its length: a 2 h overload is not forced into small steps, and a stiff node does
//! not limit the step.

use nalgebra::{Matrix4, SymmetricEigen, Vector4};

/// Number of nodes of the network.
pub const NODES: usize = 4;
/// Index of the conductor-path node (terminals, busbars, heater, contacts).
pub const CONDUCTOR: usize = 0;
/// Index of the thermobimetal node.
pub const BIMETAL: usize = 1;
/// Index of the moulded-case node.
pub const CASE: usize = 2;
/// Index of the handle node.
pub const HANDLE: usize = 3;

/// Heat capacities and conductances of the network.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermalParams {
    /// Heat capacity of each node, J/K, in node order.
    pub capacity: [f64; NODES],
    /// Conductance between node pairs `(a, b, g)`, W/K.
    pub links: Vec<(usize, usize, f64)>,
    /// Conductance of each node to the ambient, W/K.
    pub to_ambient: [f64; NODES],
}

/// The network with its precomputed modal decomposition.
#[derive(Clone, Debug)]
pub struct ThermalNetwork {
    /// sqrt of the heat capacities, sqrt(J/K).
    sqrt_c: Vector4<f64>,
    /// Eigenvalues lambda_k of C^-1/2 L C^-1/2, 1/s (all positive: every node reaches ambient).
    lambda: Vector4<f64>,
    /// Orthonormal eigenvectors of C^-1/2 L C^-1/2 (columns).
    v: Matrix4<f64>,
    /// Conductances to ambient, W/K.
    g_amb: Vector4<f64>,
}

/// Why a thermal network cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum ThermalError {
    /// A capacity or conductance is not a positive finite number (field, value).
    BadValue(&'static str, f64),
    /// Some node has no path to the ambient: its temperature would grow without bound.
    Floating,
}

impl std::fmt::Display for ThermalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadValue(what, v) => write!(
                f,
                "thermal network: {what} = {v} is not positive and finite"
            ),
            Self::Floating => write!(f, "thermal network: a node has no heat path to the ambient"),
        }
    }
}

impl ThermalNetwork {
    /// Builds the network and its modal decomposition.
    ///
    /// # Errors
    /// [`ThermalError`] when a value is not positive and finite or a node has no path to ambient.
    pub fn new(p: &ThermalParams) -> Result<Self, ThermalError> {
        let mut l = Matrix4::<f64>::zeros();
        for (k, &c) in p.capacity.iter().enumerate() {
            if !(c.is_finite() && c > 0.0) {
                return Err(ThermalError::BadValue("heat capacity", c));
            }
            let g = p.to_ambient[k];
            if !(g.is_finite() && g >= 0.0) {
                return Err(ThermalError::BadValue("conductance to ambient", g));
            }
            l[(k, k)] += g;
        }
        for &(a, b, g) in &p.links {
            if !(g.is_finite() && g > 0.0) || a >= NODES || b >= NODES || a == b {
                return Err(ThermalError::BadValue("link conductance", g));
            }
            l[(a, a)] += g;
            l[(b, b)] += g;
            l[(a, b)] -= g;
            l[(b, a)] -= g;
        }
        let sqrt_c = Vector4::from_iterator(p.capacity.iter().map(|c| c.sqrt()));
        let mut a = l;
        for r in 0..NODES {
            for c in 0..NODES {
                a[(r, c)] /= sqrt_c[r] * sqrt_c[c];
            }
        }
        let eig = SymmetricEigen::new(a);
        if eig
            .eigenvalues
            .iter()
            .any(|&x| x <= 1e-12 * eig.eigenvalues.amax())
        {
            return Err(ThermalError::Floating);
        }
        Ok(Self {
            sqrt_c,
            lambda: eig.eigenvalues,
            v: eig.eigenvectors,
            g_amb: Vector4::from(p.to_ambient),
        })
    }

    /// The time constants 1/lambda_k of the network, s, in the order of the decomposition.
    #[must_use]
    pub fn time_constants(&self) -> [f64; NODES] {
        let mut t = [0.0; NODES];
        for (k, l) in self.lambda.iter().enumerate() {
            t[k] = 1.0 / l;
        }
        t
    }

    /// Steady-state temperatures T_ss = L^-1 (g_amb T_amb + P), K, for heat inputs `p` (W) at
    /// ambient `t_amb` (K).
    #[must_use]
    pub fn steady_state(&self, p: &[f64; NODES], t_amb: f64) -> [f64; NODES] {
        let rhs = self.g_amb * t_amb + Vector4::from(*p);
        // L^-1 = C^-1/2 V diag(1/lambda) V^T C^-1/2
        let y = self.v.transpose() * rhs.component_div(&self.sqrt_c);
        let y = y.component_div(&self.lambda);
        let t = (self.v * y).component_div(&self.sqrt_c);
        t.into()
    }

    /// Advances the temperatures `t` (K) exactly over `h` (s) with constant heat inputs `p` (W) and
    /// ambient `t_amb` (K).
    pub fn advance(&self, t: &mut [f64; NODES], p: &[f64; NODES], t_amb: f64, h: f64) {
        let tss = Vector4::from(self.steady_state(p, t_amb));
        let x0 = (Vector4::from(*t) - tss).component_mul(&self.sqrt_c);
        let mut y = self.v.transpose() * x0;
        for k in 0..NODES {
            y[k] *= (-self.lambda[k] * h).exp();
        }
        let x = (self.v * y).component_div(&self.sqrt_c);
        *t = (tss + x).into();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_node_step_response_is_the_analytic_exponential() {
        // one node with capacity 10 J/K and 0.5 W/K to ambient; the others tied to it and to ambient
        // very weakly do not matter for the check of node 0 alone, so use decoupled nodes.
        let p = ThermalParams {
            capacity: [10.0, 1.0, 1.0, 1.0],
            links: vec![],
            to_ambient: [0.5, 1.0, 1.0, 1.0],
        };
        let net = ThermalNetwork::new(&p).unwrap();
        let mut t = [300.0; NODES];
        let q = [20.0, 0.0, 0.0, 0.0];
        net.advance(&mut t, &q, 300.0, 7.0);
        // T(t) = T_amb + P/G (1 - exp(-G t / C))
        let exact = 300.0 + 40.0 * (1.0 - (-0.5 * 7.0f64 / 10.0).exp());
        assert!((t[0] - exact).abs() < 1e-12, "{} vs {exact}", t[0]);
        assert!((t[1] - 300.0).abs() < 1e-12);
    }

    #[test]
    fn steps_compose_and_energy_balance_holds_in_steady_state() {
        let p = ThermalParams {
            capacity: [280.0, 3.0, 600.0, 15.0],
            links: vec![(0, 1, 0.6), (0, 2, 0.3), (1, 2, 0.005), (2, 3, 0.04)],
            to_ambient: [0.45, 0.0, 0.9, 0.04],
        };
        let net = ThermalNetwork::new(&p).unwrap();
        let q = [35.0, 1.0, 0.0, 0.0];
        let (mut a, mut b) = ([313.15; NODES], [313.15; NODES]);
        net.advance(&mut a, &q, 313.15, 100.0);
        for _ in 0..4 {
            net.advance(&mut b, &q, 313.15, 25.0);
        }
        for k in 0..NODES {
            assert!((a[k] - b[k]).abs() < 1e-9, "node {k}");
        }
        // all heat leaves through the ambient conductances in steady state
        let ss = net.steady_state(&q, 313.15);
        let out: f64 = (0..NODES).map(|k| p.to_ambient[k] * (ss[k] - 313.15)).sum();
        assert!((out - 36.0).abs() < 1e-9, "{out}");
    }

    #[test]
    fn a_node_without_path_to_ambient_is_rejected() {
        let p = ThermalParams {
            capacity: [1.0; NODES],
            links: vec![(0, 1, 1.0)],
            to_ambient: [1.0, 0.0, 1.0, 0.0],
        };
        assert_eq!(ThermalNetwork::new(&p).unwrap_err(), ThermalError::Floating);
    }
}
