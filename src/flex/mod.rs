//! Flexible bodies: planar Euler-Bernoulli beam finite elements, Craig-Bampton reduction (paper
//! Eqs. (1)-(5)), floating-frame inertia invariants, geometric stiffening and superelement import.

mod body;
mod craig_bampton;
mod eigen;
mod element;
mod error;
mod fe;
mod geometric;
mod invariants;
mod loads;
mod matrix_market;
mod nodes;
mod reduce;
mod report;
mod space;
mod spec;
mod superelement;

pub use body::{DEFAULT_DAMPING_RATIO, NodeShape, ReducedBody};
pub use craig_bampton::{CraigBampton, ModalBasis, ModeSelection, fe_omegas, orthogonalize};
pub use eigen::{GeneralizedEigen, generalized_eigen};
pub use element::Section;
pub use error::FlexError;
pub use fe::{BeamElement, BeamModel, dofs_of_nodes};
pub use geometric::{GeometricStiffness, NodeForceStiffness, UnitLoad, unit_geometric_stiffness};
pub use invariants::Invariants;
pub use loads::ProjectedLoad;
pub use matrix_market::{
    Symmetry, format_matrix_market, parse_matrix_market, read_matrix_market, write_matrix_market,
};
pub use reduce::{PLANAR_RIGID_MODES, Reduction};
pub use report::{body_modes_report, modes_report};
pub use space::{ModalSpace, SpaceNode};
pub use spec::{
    DEFAULT_MODES, FlexBodySpec, PreloadSpec, SuperelementSpec, parse_flex_bodies, read_flex_bodies,
};
pub use superelement::Superelement;
