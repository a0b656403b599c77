//! Craig-Bampton reduction, paper Eqs. (1)-(5).
//!
//! The free DOFs are split into boundary DOFs u_b (joint, contact and load nodes) and interior DOFs
//! u_i. Eq. (1): u = [I 0; Phi_ic Phi_in] [q_c; q_n] with the static constraint modes
//! Phi_ic = -K_ii^-1 K_ib and the k lowest fixed-interface normal modes Phi_in of (K_ii, M_ii).
//! Eqs. (2)-(3): K^ = Phi_s^T K Phi_s, M^ = Phi_s^T M Phi_s. Eqs. (4)-(5): the reduced eigenproblem
//! K^ x = omega^2 M^ x gives an equivalent M-orthonormal basis phi* = Phi_s x with diagonal stiffness;
//! for a floating body its rigid-body modes (zero frequency) are dropped, since the body frame carries
//! the rigid motion.

use super::FlexError;
use super::eigen::{congruence, generalized_eigen, select, spd_solve};
use crate::math::DMat;

/// How many fixed-interface normal modes to keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModeSelection {
    /// The `n` lowest fixed-interface modes.
    Count(usize),
    /// Every fixed-interface mode below this frequency, Hz.
    CutoffHz(f64),
}

/// The Craig-Bampton basis of Eq. (1) and the reduced matrices of Eqs. (2)-(3).
#[derive(Debug, Clone)]
pub struct CraigBampton {
    /// Phi_s: columns are the constraint modes (one per boundary DOF, in `boundary_dofs` order)
    /// followed by the fixed-interface modes; rows are all FE DOFs (fixed DOFs are zero rows).
    pub basis: DMat,
    /// Reduced stiffness K^ = Phi_s^T K Phi_s, Eq. (2), SI units of the coordinates.
    pub k_hat: DMat,
    /// Reduced mass M^ = Phi_s^T M Phi_s, Eq. (3).
    pub m_hat: DMat,
    /// The boundary DOFs, FE numbering.
    pub boundary_dofs: Vec<usize>,
    /// Circular frequencies of the retained fixed-interface modes, rad/s.
    pub fixed_interface_omegas: Vec<f64>,
}

/// An M-orthonormal modal basis after the orthogonalization of Eqs. (4)-(5).
#[derive(Debug, Clone)]
pub struct ModalBasis {
    /// phi*: one column per retained (elastic) mode, rows in the space of the original matrices.
    pub shapes: DMat,
    /// Circular frequency of each retained mode, rad/s, ascending.
    pub omegas: Vec<f64>,
}

/// Circular frequencies (rad/s) to frequencies (Hz).
#[must_use]
pub fn to_hz(omegas: &[f64]) -> Vec<f64> {
    omegas
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect()
}

impl ModalBasis {
    /// Frequencies of the retained modes, Hz.
    #[must_use]
    pub fn frequencies_hz(&self) -> Vec<f64> {
        to_hz(&self.omegas)
    }
}

/// The DOFs in `0..n` that are not in `fixed`.
fn complement(n: usize, fixed: &[usize]) -> Vec<usize> {
    (0..n).filter(|i| !fixed.contains(i)).collect()
}

impl CraigBampton {
    /// Builds the Craig-Bampton basis of the FE matrices `k`, `m` with the DOFs `fixed` held at zero
    /// (supports) and `boundary` as interface DOFs.
    ///
    /// # Errors
    /// [`FlexError::InvalidSpec`] for a boundary DOF that is fixed or out of range;
    /// [`FlexError::NotPositiveDefinite`] when the interior is not restrained by the boundary and the
    /// supports (K_ii singular).
    pub fn reduce(
        k: &DMat,
        m: &DMat,
        fixed: &[usize],
        boundary: &[usize],
        modes: ModeSelection,
    ) -> Result<Self, FlexError> {
        let n = k.nrows();
        if let Some(b) = boundary.iter().find(|b| **b >= n || fixed.contains(b)) {
            return Err(FlexError::spec(
                "",
                format!("boundary DOF {b} is fixed or out of range"),
            ));
        }
        let mut not_interior = fixed.to_vec();
        not_interior.extend_from_slice(boundary);
        let interior = complement(n, &not_interior);
        let nb = boundary.len();
        let k_ii = select(k, &interior, &interior);
        let m_ii = select(m, &interior, &interior);
        let k_ib = select(k, &interior, boundary);
        let phi_ic = -spd_solve(&k_ii, &k_ib, "K_ii (interior stiffness)")?;
        let fixed_modes = if interior.is_empty() {
            None
        } else {
            Some(generalized_eigen(
                &k_ii,
                &m_ii,
                "fixed-interface modes (K_ii, M_ii)",
            )?)
        };
        let all_omegas = fixed_modes.as_ref().map(|e| e.omegas()).unwrap_or_default();
        let kept = match modes {
            ModeSelection::Count(c) => c.min(all_omegas.len()),
            ModeSelection::CutoffHz(f) => all_omegas
                .iter()
                .take_while(|w| **w <= 2.0 * std::f64::consts::PI * f)
                .count(),
        };
        let mut basis = DMat::zeros(n, nb + kept);
        for (c, &b) in boundary.iter().enumerate() {
            basis[(b, c)] = 1.0;
            for (r, &i) in interior.iter().enumerate() {
                basis[(i, c)] = phi_ic[(r, c)];
            }
        }
        if let Some(e) = &fixed_modes {
            for c in 0..kept {
                for (r, &i) in interior.iter().enumerate() {
                    basis[(i, nb + c)] = e.vectors[(r, c)];
                }
            }
        }
        Ok(CraigBampton {
            k_hat: congruence(k, &basis),
            m_hat: congruence(m, &basis),
            basis,
            boundary_dofs: boundary.to_vec(),
            fixed_interface_omegas: all_omegas[..kept].to_vec(),
        })
    }

    /// Orthogonalizes the basis (Eqs. (4)-(5)) and drops `rigid_modes` zero-frequency modes (3 for an
    /// unsupported planar body, 0 for a supported one). Shapes are in FE DOFs.
    ///
    /// # Errors
    /// See [`orthogonalize`].
    pub fn orthogonalize(&self, rigid_modes: usize) -> Result<ModalBasis, FlexError> {
        let reduced = orthogonalize(&self.k_hat, &self.m_hat, rigid_modes)?;
        Ok(ModalBasis {
            shapes: &self.basis * &reduced.shapes,
            omegas: reduced.omegas,
        })
    }
}

/// Solves the reduced eigenproblem K^ x = omega^2 M^ x (Eq. (4)), drops the `rigid_modes` lowest
/// (zero-frequency) modes, and returns the M^-orthonormal eigenvectors x as columns of `shapes`.
///
/// # Errors
/// [`FlexError::NotPositiveDefinite`] for a singular M^; [`FlexError::RigidModes`] when the dropped
/// modes are not separated from the elastic ones (their frequency above 1e-3 times the first kept).
pub fn orthogonalize(
    k_hat: &DMat,
    m_hat: &DMat,
    rigid_modes: usize,
) -> Result<ModalBasis, FlexError> {
    let e = generalized_eigen(k_hat, m_hat, "reduced eigenproblem (K^, M^)")?;
    let omegas = e.omegas();
    let n = omegas.len();
    let first_elastic = omegas.get(rigid_modes).copied().unwrap_or(f64::INFINITY);
    let separated = rigid_modes <= n
        && omegas[..rigid_modes]
            .iter()
            .all(|w| *w <= 1e-3 * first_elastic);
    if !separated {
        return Err(FlexError::RigidModes {
            expected: rigid_modes,
            lowest_hz: to_hz(&omegas[..(rigid_modes + 1).min(n)]),
        });
    }
    let cols: Vec<usize> = (rigid_modes..n).collect();
    let rows: Vec<usize> = (0..n).collect();
    Ok(ModalBasis {
        shapes: select(&e.vectors, &rows, &cols),
        omegas: omegas[rigid_modes..].to_vec(),
    })
}

/// Circular frequencies (rad/s, ascending) of the full FE model with the DOFs `fixed` held at zero.
///
/// # Errors
/// As [`generalized_eigen`].
pub fn fe_omegas(k: &DMat, m: &DMat, fixed: &[usize]) -> Result<Vec<f64>, FlexError> {
    let free = complement(k.nrows(), fixed);
    let e = generalized_eigen(
        &select(k, &free, &free),
        &select(m, &free, &free),
        "full FE eigenproblem",
    )?;
    Ok(e.omegas())
}
