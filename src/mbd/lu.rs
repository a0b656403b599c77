//! Dense LU factorization with partial pivoting into preallocated buffers (Golub & Van Loan, Matrix
//! Computations, Algorithm 3.4.1). The Newton matrix of the generalized-alpha step and the saddle-point
//! systems of the consistent initialization are small (tens of unknowns) and dense, so a hand-written
//! row-major factorization that never allocates is both the simplest and the fastest tool here.

use serde::{Deserialize, Serialize};

/// An n x n LU factorization P A = L U stored row-major in one buffer; unit lower triangle implied.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lu {
    /// Dimension n (unknowns).
    pub n: usize,
    /// Row-major factors, n*n entries (dimensionless storage; the units are those of the matrix).
    pub lu: Vec<f64>,
    /// Row permutation: row k of the factors came from row `piv[k]` of A.
    pub piv: Vec<usize>,
}

impl Lu {
    /// A zero factorization for an n x n system; allocates once.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            piv: (0..n).collect(),
        }
    }

    /// Factor the row-major matrix `a` (n*n) in place of the stored factors.
    /// Returns the first column with a zero (or non-finite) pivot on failure.
    pub fn factor(&mut self, a: &[f64]) -> Result<(), usize> {
        let n = self.n;
        self.lu.copy_from_slice(&a[..n * n]);
        for (k, p) in self.piv.iter_mut().enumerate() {
            *p = k;
        }
        let lu = &mut self.lu;
        for k in 0..n {
            let mut p = k;
            let mut best = lu[k * n + k].abs();
            for i in k + 1..n {
                let v = lu[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(k);
            }
            if p != k {
                for c in 0..n {
                    lu.swap(k * n + c, p * n + c);
                }
                self.piv.swap(k, p);
            }
            let d = 1.0 / lu[k * n + k];
            for i in k + 1..n {
                let l = lu[i * n + k] * d;
                lu[i * n + k] = l;
                if l != 0.0 {
                    let (top, bottom) = lu.split_at_mut(i * n);
                    let rk = &top[k * n + k + 1..k * n + n];
                    let ri = &mut bottom[k + 1..n];
                    for (x, y) in ri.iter_mut().zip(rk) {
                        *x -= l * y;
                    }
                }
            }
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
            let row = &self.lu[i * n..i * n + i];
            let s: f64 = row.iter().zip(&tmp[..i]).map(|(a, x)| a * x).sum();
            tmp[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..i * n + n];
            let s: f64 = row.iter().zip(&tmp[i + 1..n]).map(|(a, x)| a * x).sum();
            tmp[i] = (tmp[i] - s) / self.lu[i * n + i];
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
        lu.factor(&a).unwrap();
        let mut tmp = [0.0; 3];
        lu.solve(&mut b, &mut tmp);
        for i in 0..3 {
            assert!((b[i] - x_true[i]).abs() < 3.0 * 3.0 * f64::EPSILON * 8.0);
        }
        assert_eq!(Lu::new(2).factor(&[1.0, 2.0, 2.0, 4.0]), Err(1));
    }
}
