//! Flexible bodies: planar Euler-Bernoulli beam finite elements, Craig-Bampton reduction (paper
//! Eqs. (1)-(5)), floating-frame inertia invariants, geometric stiffening and superelement import.

mod craig_bampton;
mod eigen;
mod element;
mod error;
mod fe;
mod geometric;

pub use craig_bampton::{CraigBampton, ModalBasis, ModeSelection, fe_omegas, orthogonalize};
pub use eigen::{GeneralizedEigen, generalized_eigen};
pub use element::Section;
pub use error::FlexError;
pub use fe::{BeamElement, BeamModel, dofs_of_nodes};
pub use geometric::{GeometricStiffness, NodeForceStiffness, UnitLoad, unit_geometric_stiffness};
