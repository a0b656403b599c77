//! Flexible bodies: planar Euler-Bernoulli beam finite elements, Craig-Bampton reduction (paper
//! Eqs. (1)-(5)), floating-frame inertia invariants, geometric stiffening and superelement import.
//!
//! # How to use
//!
//! 1. Describe the body: a [`FlexBodySpec`] from the model file's `[[flex_bodies]]` tables
//!    ([`read_flex_bodies`]), or directly a [`BeamModel`] (nodes along a polyline, one [`Section`]
//!    per element) and a [`Reduction`] (clamped nodes or floating, Craig-Bampton boundary nodes,
//!    modes by count or cut-off, damping ratios, axial end-load cases).
//! 2. Reduce: [`FlexBodySpec::build`] or [`Reduction::reduce`] returns a [`ReducedBody`]; an
//!    external superelement goes through [`Superelement::read`] and [`Superelement::reduce`].
//!    Lower-level steps are public too: [`CraigBampton::reduce`] (Eqs. (1)-(3)),
//!    [`CraigBampton::orthogonalize`] (Eqs. (4)-(5)), [`fe_omegas`] for the full-FE reference.
//! 3. Evaluate per step, allocation-free, with generalized coordinates (x, y, theta, q_1..q_k):
//!    [`ReducedBody::mass_matrix`] M(q), [`ReducedBody::quadratic_velocity_forces`],
//!    [`ReducedBody::elastic_forces`] (stiffness and modal damping), node kinematics
//!    ([`ReducedBody::node_position`], [`ReducedBody::node_slope`], [`ReducedBody::node_jacobian`],
//!    [`ReducedBody::node_acceleration_bias`]) and loads ([`ReducedBody::add_node_force`] for a
//!    ground-frame point force, [`ProjectedLoad::add_generalized_force`] for body-fixed patterns
//!    precomputed by [`ReducedBody::project_nodal_load`] from [`BeamModel::point_load`],
//!    [`BeamModel::distributed_load`] or [`BeamModel::thermal_curvature_load`]).
//!    [`FlatBody`] gives the mass matrix, quadratic-velocity and elastic forces again, bit for bit,
//!    at a coordinate count fixed at compile time ([`FIXED_SIZES`]): the multibody engine's form.
//! 4. Geometric stiffening: add `K_geo q` to the modal stiffness forces, with `K_geo` from
//!    [`GeometricStiffness::assemble`] (`body.geometric`) for the current spin rate, frame
//!    acceleration and end forces.
//!
//! The precomputed [`Invariants`] are public for engines that assemble their own equations.
//!
//! ```
//! use flextrip::flex::{BeamModel, ModeSelection, Reduction, Section};
//! use flextrip::math::{DMat, Vec2};
//!
//! // A steel cantilever, 0.1 m, 2 mm x 8 mm strip bent flat, clamped at node 0, tip as interface.
//! let fe = BeamModel::straight(0.1, 10, Section::rectangle(2.1e11, 7850.0, 0.008, 0.002))?;
//! let body = Reduction::new(&[0], &[10], ModeSelection::Count(4)).reduce("arm", &fe)?;
//! let n = body.coordinate_count(); // 3 + (3 boundary DOFs + 4 modes)
//! let q = vec![0.0; body.mode_count()];
//! let mut m = DMat::zeros(n, n);
//! body.mass_matrix(0.0, &q, &mut m);
//! assert!((m[(0, 0)] - 7850.0 * 0.008 * 0.002 * 0.1).abs() < 1e-12);
//! let tip = body.node_position(10, Vec2::zeros(), 0.0, &q);
//! assert_eq!(tip, Vec2::new(0.1, 0.0));
//! # Ok::<(), flextrip::flex::FlexError>(())
//! ```

mod body;
mod craig_bampton;
mod eigen;
mod element;
mod error;
mod fe;
mod fixed;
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
pub use craig_bampton::{CraigBampton, ModalBasis, ModeSelection, fe_omegas, orthogonalize, to_hz};
pub use eigen::{GeneralizedEigen, generalized_eigen};
pub use element::Section;
pub use error::FlexError;
pub use fe::{BeamElement, BeamModel, dofs_of_nodes};
pub use fixed::{FIXED_SIZES, FlatBody};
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
