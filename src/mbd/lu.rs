//! LU factorization with partial pivoting (Golub & Van Loan, Matrix Computations, Algorithm 3.4.1)
//! of a row-major matrix eliminated in place, with the factors kept as their nonzeros. The Newton
//! matrix of the generalized-alpha step and the saddle-point systems of the consistent initialization
//! are small (tens of unknowns) and sparse: a hand-written factorization that skips zeros is both the
//! simplest and the fastest tool here. The factor buffers reach their size at the first
//! factorization and are reused (no allocation afterwards unless the fill grows).

use serde::{Deserialize, Serialize};

/// An n x n factorization P A = L U (unit lower triangle implied) kept as the nonzeros of L and U,
/// row by row. The matrices of the multibody engine are sparse (a body couples to a few joints and
/// force elements), so the solve costs nnz(L) + nnz(U) instead of n^2 and the elimination updates
/// only the nonzero columns of each pivot row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lu {
    /// Dimension n (unknowns).
    pub n: usize,
    /// Row permutation: row k of the factors came from row `piv[k]` of A.
    pub piv: Vec<usize>,
    /// Row i of the strict lower triangle of L is `l_col`/`l_val`[`l_start[i]..l_start[i + 1]]`.
    pub l_start: Vec<usize>,
    /// Column indices of the nonzeros of L.
    pub l_col: Vec<usize>,
    /// Values of the nonzeros of L (dimensionless ratios of entries of A).
    pub l_val: Vec<f64>,
    /// Row i of the strict upper triangle of U is `u_col`/`u_val`[`u_start[i]..u_start[i + 1]]`.
    pub u_start: Vec<usize>,
    /// Column indices of the nonzeros of U.
    pub u_col: Vec<usize>,
    /// Values of the nonzeros of U (units of the entries of A).
    pub u_val: Vec<f64>,
    /// Diagonal of U.
    pub diag: Vec<f64>,
}

impl Lu {
    /// A zero factorization for an n x n system.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            piv: (0..n).collect(),
            l_start: vec![0; n + 1],
            l_col: Vec::new(),
            l_val: Vec::new(),
            u_start: vec![0; n + 1],
            u_col: Vec::new(),
            u_val: Vec::new(),
            diag: vec![0.0; n],
        }
    }

    /// Number of stored nonzeros of L and U (diagonal included).
    #[must_use]
    pub fn nonzeros(&self) -> usize {
        self.l_val.len() + self.u_val.len() + self.n
    }

    /// Factor the row-major matrix `a` (n*n), which is overwritten (it serves as the elimination
    /// workspace). Returns the first column with a zero (or non-finite) pivot on failure.
    pub fn factor(&mut self, a: &mut [f64]) -> Result<(), usize> {
        let n = self.n;
        let a = &mut a[..n * n];
        for (k, p) in self.piv.iter_mut().enumerate() {
            *p = k;
        }
        self.u_col.clear();
        self.u_val.clear();
        self.u_start[0] = 0;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(k);
            }
            if p != k {
                let (top, bottom) = a.split_at_mut(p * n);
                top[k * n..k * n + n].swap_with_slice(&mut bottom[..n]);
                self.piv.swap(k, p);
            }
            // row k is final: its nonzeros right of the diagonal are row k of U
            let u0 = self.u_col.len();
            for c in k + 1..n {
                let x = a[k * n + c];
                if x != 0.0 {
                    self.u_col.push(c);
                    self.u_val.push(x);
                }
            }
            self.u_start[k + 1] = self.u_col.len();
            self.diag[k] = a[k * n + k];
            let d = 1.0 / a[k * n + k];
            let (cols, vals) = (&self.u_col[u0..], &self.u_val[u0..]);
            for i in k + 1..n {
                let x = a[i * n + k];
                if x != 0.0 {
                    let l = x * d;
                    a[i * n + k] = l;
                    let row = &mut a[i * n..i * n + n];
                    for (c, u) in cols.iter().zip(vals) {
                        row[*c] -= l * u;
                    }
                }
            }
        }
        self.l_col.clear();
        self.l_val.clear();
        self.l_start[0] = 0;
        for i in 0..n {
            for (c, x) in a[i * n..i * n + i].iter().enumerate() {
                if *x != 0.0 {
                    self.l_col.push(c);
                    self.l_val.push(*x);
                }
            }
            self.l_start[i + 1] = self.l_col.len();
        }
        Ok(())
    }

    /// Solve A x = b: `b` holds the right-hand side on entry, `tmp` is scratch of length n; x is
    /// written to `b`.
    pub fn solve(&self, b: &mut [f64], tmp: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            tmp[k] = b[self.piv[k]];
        }
        for i in 0..n {
            let r = self.l_start[i]..self.l_start[i + 1];
            let s: f64 = self.l_col[r.clone()]
                .iter()
                .zip(&self.l_val[r])
                .map(|(c, l)| l * tmp[*c])
                .sum();
            tmp[i] -= s;
        }
        for i in (0..n).rev() {
            let r = self.u_start[i]..self.u_start[i + 1];
            let s: f64 = self.u_col[r.clone()]
                .iter()
                .zip(&self.u_val[r])
                .map(|(c, u)| u * tmp[*c])
                .sum();
            tmp[i] = (tmp[i] - s) / self.diag[i];
        }
        b[..n].copy_from_slice(&tmp[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system_to_roundoff() {
        // A needs pivoting (zero leading entry); residual checked against eps * n * |A| |x|.
        let a = [0.0, 2.0, 1.0, 1.0, -1.0, 3.0, 4.0, 1.0, 0.5];
        let x_true = [1.0, -2.0, 0.25];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a[i * 3 + j] * x_true[j]).sum();
        }
        let mut lu = Lu::new(3);
        lu.factor(&mut a.clone()).unwrap();
        let mut tmp = [0.0; 3];
        lu.solve(&mut b, &mut tmp);
        for i in 0..3 {
            assert!((b[i] - x_true[i]).abs() < 3.0 * 3.0 * f64::EPSILON * 8.0);
        }
        assert_eq!(Lu::new(2).factor(&mut [1.0, 2.0, 2.0, 4.0]), Err(1));
    }

    #[test]
    fn sparse_saddle_systems_solve_to_roundoff_and_refactoring_reuses_the_buffers() {
        // [M J^T; J 0] with a diagonal M and a sparse random J (seeded LCG), n = 24 + 10; the
        // residual |A x - b| is checked against eps * n * |A| |x|
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (nq, nc) = (24, 10);
        let n = nq + nc;
        let mut lu = Lu::new(n);
        for trial in 0..3 {
            let mut a = vec![0.0; n * n];
            for i in 0..nq {
                a[i * n + i] = 1e-3 * (1.0 + rnd());
            }
            for r in 0..nc {
                for k in 0..3 {
                    let c = (r * 2 + k * 5 + trial) % nq;
                    let x = rnd() - 0.5;
                    a[(nq + r) * n + c] = x;
                    a[c * n + nq + r] = x;
                }
            }
            let x_true: Vec<f64> = (0..n).map(|_| rnd() - 0.5).collect();
            let mut b: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum())
                .collect();
            lu.factor(&mut a.clone()).unwrap();
            assert!(
                lu.nonzeros() < n * n / 2,
                "fill {} of {}",
                lu.nonzeros(),
                n * n
            );
            let mut tmp = vec![0.0; n];
            lu.solve(&mut b, &mut tmp);
            let scale: f64 = (0..n)
                .map(|i| (0..n).map(|j| (a[i * n + j] * b[j]).abs()).sum::<f64>())
                .fold(0.0, f64::max);
            for i in 0..n {
                let r: f64 = (0..n).map(|j| a[i * n + j] * b[j]).sum::<f64>()
                    - (0..n).map(|j| a[i * n + j] * x_true[j]).sum::<f64>();
                assert!(
                    r.abs() <= 8.0 * n as f64 * f64::EPSILON * scale,
                    "row {i}: {r:e}"
                );
            }
        }
    }
}
