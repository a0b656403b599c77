//! From a beam model to a [`ReducedBody`]: supports, Craig-Bampton (Eqs. (1)-(3)), orthogonalization
//! and rigid-mode removal (Eqs. (4)-(5)), invariants, damping and geometric stiffness in one call.

use super::FlexError;
use super::body::ReducedBody;
use super::craig_bampton::{CraigBampton, ModalBasis, ModeSelection, fe_omegas};
use super::fe::{BeamModel, dofs_of_nodes};
use super::geometric::GeometricStiffness;
use super::space::ModalSpace;
use crate::math::Vec2;

/// Number of rigid-body modes of an unsupported planar body.
pub const PLANAR_RIGID_MODES: usize = 3;

/// How to reduce a beam model.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduction {
    /// FE nodes clamped to the body frame (the frame is attached there). Empty: a floating body,
    /// whose three rigid-body modes are removed.
    pub clamped_nodes: Vec<usize>,
    /// FE nodes whose 3 DOFs are Craig-Bampton boundary DOFs (joints, contacts, load points).
    pub boundary_nodes: Vec<usize>,
    /// Fixed-interface modes to keep.
    pub modes: ModeSelection,
    /// Damping ratios (empty: 2 %; one: all modes; else per mode).
    pub damping_ratios: Vec<f64>,
    /// Compute the geometric stiffness (centrifugal, frame acceleration and these node forces:
    /// FE node and direction in the body frame).
    pub geometric: Option<Vec<(usize, Vec2)>>,
}

impl Reduction {
    /// A reduction with `modes` fixed-interface modes, 2 % damping and the geometric stiffness of
    /// the centrifugal and frame-acceleration cases.
    #[must_use]
    pub fn new(clamped_nodes: &[usize], boundary_nodes: &[usize], modes: ModeSelection) -> Self {
        Reduction {
            clamped_nodes: clamped_nodes.to_vec(),
            boundary_nodes: boundary_nodes.to_vec(),
            modes,
            damping_ratios: Vec::new(),
            geometric: Some(Vec::new()),
        }
    }

    /// True for a floating (unsupported) body.
    #[must_use]
    pub fn is_floating(&self) -> bool {
        self.clamped_nodes.is_empty()
    }

    fn rigid_modes(&self) -> usize {
        if self.is_floating() {
            PLANAR_RIGID_MODES
        } else {
            0
        }
    }

    /// Supports of the static unit load cases: the clamps, or the first boundary node of a floating
    /// body.
    fn static_supports(&self) -> Vec<usize> {
        match (self.clamped_nodes.is_empty(), self.boundary_nodes.first()) {
            (false, _) => dofs_of_nodes(&self.clamped_nodes),
            (true, Some(&b)) => dofs_of_nodes(&[b]),
            (true, None) => Vec::new(),
        }
    }

    /// The Craig-Bampton basis of `fe` and its orthogonalized modes (FE DOFs).
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for node indices out of range or a clamped boundary node; the
    /// errors of [`CraigBampton::reduce`] and [`CraigBampton::orthogonalize`].
    pub fn modal_basis(
        &self,
        name: &str,
        fe: &BeamModel,
    ) -> Result<(CraigBampton, ModalBasis), FlexError> {
        fe.check_nodes(name, &self.clamped_nodes)?;
        fe.check_nodes(name, &self.boundary_nodes)?;
        if self.is_floating() && self.boundary_nodes.is_empty() {
            return Err(FlexError::spec(
                name,
                "a floating body needs at least one boundary node (its joints)",
            ));
        }
        if let Some(n) = self
            .boundary_nodes
            .iter()
            .find(|n| self.clamped_nodes.contains(n))
        {
            return Err(FlexError::spec(
                name,
                format!("node {n} is both clamped and boundary"),
            ));
        }
        let cb = CraigBampton::reduce(
            &fe.stiffness(),
            &fe.mass(),
            &dofs_of_nodes(&self.clamped_nodes),
            &dofs_of_nodes(&self.boundary_nodes),
            self.modes,
        )?;
        let basis = cb.orthogonalize(self.rigid_modes())?;
        Ok((cb, basis))
    }

    /// Reduces `fe` to a [`ReducedBody`] named `name`.
    ///
    /// # Errors
    /// As [`Reduction::modal_basis`], plus those of [`GeometricStiffness::new`].
    pub fn reduce(&self, name: &str, fe: &BeamModel) -> Result<ReducedBody, FlexError> {
        let (_, basis) = self.modal_basis(name, fe)?;
        let space = ModalSpace::from_fe(fe);
        let mut body = ReducedBody::new(name, &space, &basis, &self.damping_ratios)?;
        if let Some(forces) = &self.geometric {
            fe.check_nodes(name, &forces.iter().map(|f| f.0).collect::<Vec<_>>())?;
            body.geometric = Some(GeometricStiffness::new(
                fe,
                &self.static_supports(),
                &basis.shapes,
                forces,
            )?);
        }
        Ok(body)
    }

    /// Frequencies (rad/s) of the full FE model with the same supports, rigid-body modes dropped.
    ///
    /// # Errors
    /// As [`fe_omegas`].
    pub fn full_fe_omegas(&self, fe: &BeamModel) -> Result<Vec<f64>, FlexError> {
        let w = fe_omegas(
            &fe.stiffness(),
            &fe.mass(),
            &dofs_of_nodes(&self.clamped_nodes),
        )?;
        Ok(w[self.rigid_modes().min(w.len())..].to_vec())
    }
}
