//! The coordinate space a body's modes live in: the full FE DOFs of a beam model, or the
//! Craig-Bampton coordinates of an imported superelement. It holds the mass and stiffness in that
//! space and where the nodes' (x, y, rotation) DOFs are, which is all the inertia invariants need.

use super::fe::BeamModel;
use crate::math::{DMat, Vec2};

/// A node whose three DOFs (x, y displacement, m; rotation, rad) are coordinates of the space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceNode {
    /// Undeformed position in the body frame, m.
    pub position: Vec2,
    /// Indices of its x, y and rotation DOFs in the space.
    pub dofs: [usize; 3],
}

/// Mass, stiffness and node map of the space the modes are expressed in.
#[derive(Debug, Clone)]
pub struct ModalSpace {
    /// Mass matrix, kg (translations), kg.m, kg.m^2.
    pub mass: DMat,
    /// Stiffness matrix, N/m, N, N.m.
    pub stiffness: DMat,
    /// Skew mass ∫ rho N^T S N dV, kg, when known (None for a superelement without it: the Coriolis
    /// invariant is then taken as zero).
    pub skew_mass: Option<DMat>,
    /// Nodes with physical DOFs in this space (all FE nodes, or the superelement's boundary nodes).
    pub nodes: Vec<SpaceNode>,
}

impl ModalSpace {
    /// The full FE space of a beam model.
    #[must_use]
    pub fn from_fe(fe: &BeamModel) -> Self {
        ModalSpace {
            mass: fe.mass(),
            stiffness: fe.stiffness(),
            skew_mass: Some(fe.skew_mass()),
            nodes: fe
                .nodes
                .iter()
                .enumerate()
                .map(|(n, &position)| SpaceNode {
                    position,
                    dofs: BeamModel::node_dofs(n),
                })
                .collect(),
        }
    }

    /// Dimension of the space.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.mass.nrows()
    }

    /// A nodal field: `f(position)` gives the (x, y, rotation) values at each node, zero elsewhere.
    pub(crate) fn field(&self, f: impl Fn(Vec2) -> [f64; 3]) -> Vec<f64> {
        let mut v = vec![0.0; self.dim()];
        for n in &self.nodes {
            for (d, val) in n.dofs.iter().zip(f(n.position)) {
                v[*d] = val;
            }
        }
        v
    }
}
