//! Dense linear algebra helpers on faer matrices: the symmetric generalized eigenproblem
//! K x = omega^2 M x solved through a Cholesky transform (faer has only a standard self-adjoint
//! eigensolver): with M = L L^T, C = L^-1 K L^-T is symmetric, C y = lambda y, x = L^-T y. The
//! eigenvectors come out M-orthonormal (X^T M X = I), which is what the orthogonalization of the
//! paper's Eqs. (4)-(5) needs.

use super::FlexError;
use crate::math::DMat;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Par, Side};

/// Eigenvalues and M-orthonormal eigenvectors of K x = lambda M x.
#[derive(Debug, Clone)]
pub struct GeneralizedEigen {
    /// Eigenvalues lambda = omega^2, ascending, (rad/s)^2.
    pub values: Vec<f64>,
    /// Eigenvectors as columns, normalised so that X^T M X = I.
    pub vectors: DMat,
}

impl GeneralizedEigen {
    /// Circular frequencies omega = sqrt(max(lambda, 0)), rad/s.
    #[must_use]
    pub fn omegas(&self) -> Vec<f64> {
        self.values.iter().map(|l| l.max(0.0).sqrt()).collect()
    }
}

/// (A + A^T) / 2.
#[must_use]
pub fn symmetrized(a: &DMat) -> DMat {
    DMat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}

/// The submatrix of `a` with the given rows and columns.
#[must_use]
pub fn select(a: &DMat, rows: &[usize], cols: &[usize]) -> DMat {
    DMat::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
}

/// Congruence transform P^T A P, symmetrized.
#[must_use]
pub fn congruence(a: &DMat, p: &DMat) -> DMat {
    let ap = a * p;
    symmetrized(&(p.transpose() * &ap))
}

/// Solves the symmetric-definite generalized eigenproblem K x = lambda M x (M positive definite).
///
/// # Errors
/// [`FlexError::NotPositiveDefinite`] when M has no Cholesky factor, [`FlexError::EigenFailed`] when
/// the eigensolver does not converge, [`FlexError::DimensionMismatch`] for unequal sizes.
pub fn generalized_eigen(
    k: &DMat,
    m: &DMat,
    what: &'static str,
) -> Result<GeneralizedEigen, FlexError> {
    let n = m.nrows();
    if k.nrows() != n || k.ncols() != n || m.ncols() != n {
        return Err(FlexError::DimensionMismatch {
            what: format!("{what}: K and M"),
            expected: n,
            found: k.nrows(),
        });
    }
    let llt = symmetrized(m)
        .llt(Side::Lower)
        .map_err(|_| FlexError::NotPositiveDefinite { what, dim: n })?;
    let l = llt.L();
    // C = L^-1 K L^-T: Y = L^-1 K, then C = L^-1 Y^T.
    let mut y = symmetrized(k);
    solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq);
    let mut c = y.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = symmetrized(&c);
    let evd = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| FlexError::EigenFailed { what, dim: n })?;
    let values: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
    let mut vectors = evd.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), vectors.as_mut(), Par::Seq);
    Ok(GeneralizedEigen { values, vectors })
}

/// Solves the symmetric positive definite system A X = B.
///
/// # Errors
/// [`FlexError::NotPositiveDefinite`] when A has no Cholesky factor.
pub fn spd_solve(a: &DMat, b: &DMat, what: &'static str) -> Result<DMat, FlexError> {
    let llt = symmetrized(a)
        .llt(Side::Lower)
        .map_err(|_| FlexError::NotPositiveDefinite {
            what,
            dim: a.nrows(),
        })?;
    let l = llt.L();
    let mut x = b.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    solve_upper_triangular_in_place(l.transpose(), x.as_mut(), Par::Seq);
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_by_two_generalized_problem_matches_hand_solution() {
        // K = diag(2, 8), M = diag(1, 2): lambda = 2, 4.
        let k = DMat::from_fn(2, 2, |i, j| if i == j { [2.0, 8.0][i] } else { 0.0 });
        let m = DMat::from_fn(2, 2, |i, j| if i == j { [1.0, 2.0][i] } else { 0.0 });
        let e = generalized_eigen(&k, &m, "test").unwrap();
        assert!((e.values[0] - 2.0).abs() < 1e-14 && (e.values[1] - 4.0).abs() < 1e-14);
        let xtmx = congruence(&m, &e.vectors);
        assert!((xtmx[(0, 0)] - 1.0).abs() < 1e-14 && xtmx[(0, 1)].abs() < 1e-14);
    }
}
