//! External superelements: reduced mass and stiffness (Craig-Bampton form, Eqs. (1)-(3)) read from
//! Matrix Market files, for parts reduced in a commercial FE code, plus our own reduced matrices
//! written out the same way.
//!
//! Coordinate order: the 3 DOFs (x, y, rotation; body frame) of each boundary node in node order,
//! then the modal coordinates. The orthogonalization (Eqs. (4)-(5)) and rigid-mode removal are then
//! the same as for our own beams. Invariants come from the reduced mass with the rigid fields at the
//! boundary DOFs (exact for m, s0, J0 and everything rigid); the first-order polar moment uses the
//! boundary-interpolated position field, and the Coriolis matrix needs the optional reduced skew mass
//! (taken as zero without it). No geometric stiffness is available for a superelement.

use super::FlexError;
use super::body::ReducedBody;
use super::craig_bampton::{CraigBampton, ModalBasis, orthogonalize};
use super::eigen::select;
use super::matrix_market::{Symmetry, read_matrix_market, write_matrix_market};
use super::reduce::PLANAR_RIGID_MODES;
use super::space::{ModalSpace, SpaceNode};
use crate::math::{DMat, Vec2};
use std::path::Path;

/// A reduced body given by its matrices in Craig-Bampton coordinates.
#[derive(Debug, Clone)]
pub struct Superelement {
    /// Reduced mass M^, kg (boundary translations), kg.m, kg.m^2, modal units.
    pub mass: DMat,
    /// Reduced stiffness K^, N/m, N, N.m, modal units.
    pub stiffness: DMat,
    /// Reduced skew mass Phi_s^T M_S Phi_s, kg (optional; Coriolis invariant zero without it).
    pub skew_mass: Option<DMat>,
    /// Boundary node positions in the body frame, m.
    pub boundary_nodes: Vec<Vec2>,
}

impl Superelement {
    /// Checks sizes: square matrices of equal size, at least 3 DOFs per boundary node.
    ///
    /// # Errors
    /// [`FlexError::DimensionMismatch`] naming the offending matrix.
    pub fn new(
        mass: DMat,
        stiffness: DMat,
        skew_mass: Option<DMat>,
        boundary_nodes: Vec<Vec2>,
    ) -> Result<Self, FlexError> {
        let n = mass.nrows();
        let check = |what: &str, m: &DMat| {
            if m.nrows() != n || m.ncols() != n {
                Err(FlexError::DimensionMismatch {
                    what: format!("superelement {what} matrix"),
                    expected: n,
                    found: if m.nrows() != n { m.nrows() } else { m.ncols() },
                })
            } else {
                Ok(())
            }
        };
        check("mass", &mass)?;
        check("stiffness", &stiffness)?;
        if let Some(s) = &skew_mass {
            check("skew mass", s)?;
        }
        if 3 * boundary_nodes.len() > n {
            return Err(FlexError::DimensionMismatch {
                what: "superelement boundary DOFs (3 per node)".into(),
                expected: n,
                found: 3 * boundary_nodes.len(),
            });
        }
        Ok(Superelement {
            mass,
            stiffness,
            skew_mass,
            boundary_nodes,
        })
    }

    /// Reads the matrices from Matrix Market files.
    ///
    /// # Errors
    /// As [`read_matrix_market`] and [`Superelement::new`].
    pub fn read(
        mass: &Path,
        stiffness: &Path,
        skew_mass: Option<&Path>,
        boundary_nodes: Vec<Vec2>,
    ) -> Result<Self, FlexError> {
        Self::new(
            read_matrix_market(mass)?,
            read_matrix_market(stiffness)?,
            skew_mass.map(read_matrix_market).transpose()?,
            boundary_nodes,
        )
    }

    /// Writes mass, stiffness (symmetric storage) and, when present, skew mass (general storage).
    ///
    /// # Errors
    /// As [`write_matrix_market`].
    pub fn write(
        &self,
        mass: &Path,
        stiffness: &Path,
        skew_mass: Option<&Path>,
    ) -> Result<(), FlexError> {
        write_matrix_market(mass, &self.mass, Symmetry::Symmetric)?;
        write_matrix_market(stiffness, &self.stiffness, Symmetry::Symmetric)?;
        if let (Some(p), Some(s)) = (skew_mass, &self.skew_mass) {
            write_matrix_market(p, s, Symmetry::General)?;
        }
        Ok(())
    }

    /// Our own Craig-Bampton reduction as a superelement; `boundary_positions` are the positions of
    /// the boundary nodes whose DOFs (node-major, as from [`super::dofs_of_nodes`]) lead the basis.
    #[must_use]
    pub fn from_craig_bampton(
        cb: &CraigBampton,
        skew_mass_fe: Option<&DMat>,
        boundary_positions: Vec<Vec2>,
    ) -> Self {
        Superelement {
            mass: cb.m_hat.clone(),
            stiffness: cb.k_hat.clone(),
            skew_mass: skew_mass_fe.map(|ms| {
                let g = cb.basis.transpose() * (ms * &cb.basis);
                DMat::from_fn(g.nrows(), g.ncols(), |i, j| 0.5 * (g[(i, j)] - g[(j, i)]))
            }),
            boundary_nodes: boundary_positions,
        }
    }

    /// The Craig-Bampton coordinate space with the boundary nodes as physical nodes.
    #[must_use]
    pub fn space(&self) -> ModalSpace {
        ModalSpace {
            mass: self.mass.clone(),
            stiffness: self.stiffness.clone(),
            skew_mass: self.skew_mass.clone(),
            nodes: self
                .boundary_nodes
                .iter()
                .enumerate()
                .map(|(i, &position)| SpaceNode {
                    position,
                    dofs: [3 * i, 3 * i + 1, 3 * i + 2],
                })
                .collect(),
        }
    }

    /// Orthogonal modes (Eqs. (4)-(5)) with the boundary nodes `clamped` (indices into
    /// `boundary_nodes`) held; floating (3 rigid modes removed) when `clamped` is empty. Shapes are
    /// in the full Craig-Bampton coordinates (zero rows at the clamped DOFs).
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for a clamp index out of range, and those of [`orthogonalize`].
    pub fn modal_basis(&self, clamped: &[usize]) -> Result<ModalBasis, FlexError> {
        if let Some(c) = clamped.iter().find(|c| **c >= self.boundary_nodes.len()) {
            return Err(FlexError::spec(
                "",
                format!("clamped boundary node {c} out of range"),
            ));
        }
        let fixed: Vec<usize> = clamped.iter().flat_map(|c| 3 * c..3 * c + 3).collect();
        let n = self.mass.nrows();
        let free: Vec<usize> = (0..n).filter(|i| !fixed.contains(i)).collect();
        let rigid = if clamped.is_empty() {
            PLANAR_RIGID_MODES
        } else {
            0
        };
        let reduced = orthogonalize(
            &select(&self.stiffness, &free, &free),
            &select(&self.mass, &free, &free),
            rigid,
        )?;
        let mut shapes = DMat::zeros(n, reduced.shapes.ncols());
        for (r, &i) in free.iter().enumerate() {
            for c in 0..shapes.ncols() {
                shapes[(i, c)] = reduced.shapes[(r, c)];
            }
        }
        Ok(ModalBasis {
            shapes,
            omegas: reduced.omegas,
        })
    }

    /// The reduced body; nodes are the boundary nodes.
    ///
    /// # Errors
    /// As [`Superelement::modal_basis`] and [`ReducedBody::new`].
    pub fn reduce(
        &self,
        name: &str,
        clamped: &[usize],
        damping_ratios: &[f64],
    ) -> Result<ReducedBody, FlexError> {
        let basis = self.modal_basis(clamped)?;
        ReducedBody::new(name, &self.space(), &basis, damping_ratios)
    }
}
