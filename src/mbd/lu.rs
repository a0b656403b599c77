//! LU factorization with partial pivoting (Golub & Van Loan, Matrix Computations, Algorithm 3.4.1)
//! of a row-major matrix eliminated in place, with the factors kept as their nonzeros. The Newton
//! matrix of the generalized-alpha step and the saddle-point systems of the consistent initialization
//! are small (tens of unknowns) and sparse: a hand-written factorization that walks the nonzero
//! pattern is both the simplest and the fastest tool here. The factor and pattern buffers reach their
//! size at the first factorization and are reused (no allocation afterwards unless the fill grows).

use serde::{Deserialize, Serialize};

/// An n x n factorization P A = L U (unit lower triangle implied) kept as the nonzeros of L and U,
/// row by row. The matrices of the multibody engine are sparse (a body couples to a few joints and
/// force elements), so the solve costs nnz(L) + nnz(U) instead of n^2 and the elimination visits
/// only the nonzeros of the pivot rows and columns.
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
    /// Scratch of the factorization.
    #[serde(skip)]
    pattern: Pattern,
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
            pattern: Pattern::default(),
        }
    }

    /// Number of stored nonzeros of L and U (diagonal included).
    #[must_use]
    pub fn nonzeros(&self) -> usize {
        self.l_val.len() + self.u_val.len() + self.n
    }

    /// Factor the row-major matrix `a` (n*n), which is overwritten (it serves as the elimination
    /// workspace). Returns the first column with a zero (or non-finite) pivot on failure.
    ///
    /// The elimination is the right-looking one of Algorithm 3.4.1 (the same pivots, ties to the
    /// first row in the permuted order, the same multipliers and updates in the same order), but it
    /// walks the nonzero pattern instead of sweeping the rows and columns: one scan of `a` builds each
    /// row's set of nonzero columns and each column's list of rows, the fill of each update is added to
    /// both, and rows are exchanged in the permutation only. So the factors are bit-identical to the
    /// dense sweeps' (`matches_the_dense_sweeps_bit_for_bit`), at the cost of the pattern and the
    /// updates instead of n^2 / 2 reads per sweep.
    pub fn factor(&mut self, a: &mut [f64]) -> Result<(), usize> {
        let n = self.n;
        let a = &mut a[..n * n];
        let w = n.div_ceil(64);
        self.pattern.reset(n, w);
        // the buffers as slices, once: their pointers and lengths then stay in registers instead of
        // being reloaded from the vectors at every access
        let Pattern {
            bits,
            col_rows,
            col_len,
            pos,
            ubits,
            pairs,
        } = &mut self.pattern;
        let (bits, col_rows, col_len) = (&mut bits[..], &mut col_rows[..], &mut col_len[..]);
        let (pos, ubits, pairs) = (&mut pos[..], &mut ubits[..], &mut pairs[..]);
        let piv = &mut self.piv[..];
        // (n = 0: no rows; `chunks_exact` only refuses a zero size)
        for (r, row) in a.chunks_exact(n.max(1)).enumerate() {
            let rbits = &mut bits[r * w..(r + 1) * w];
            for (word, seg) in rbits.iter_mut().zip(row.chunks(64)) {
                *word = nonzero_bits(seg);
            }
            for (wi, &word) in rbits.iter().enumerate() {
                let mut m = word;
                while m != 0 {
                    let c = wi * 64 + m.trailing_zeros() as usize;
                    m &= m - 1;
                    col_rows[c * n + col_len[c]] = r;
                    col_len[c] += 1;
                }
            }
        }
        for (k, p) in piv.iter_mut().enumerate() {
            *p = k;
        }
        self.u_col.clear();
        self.u_val.clear();
        self.u_start[0] = 0;
        for k in 0..n {
            // pivot: the largest |a_ik| of the rows at positions >= k, the first in position order
            // among equals (the row at position k wins ties, as in the sweep from k down)
            let rk = piv[k];
            let mut p = rk;
            let mut best = a[rk * n + k].abs();
            for &r in &col_rows[k * n..k * n + col_len[k]] {
                let pr = pos[r];
                if pr > k {
                    let v = a[r * n + k].abs();
                    if v > best || (v == best && pr < pos[p]) {
                        best = v;
                        p = r;
                    }
                }
            }
            if best == 0.0 || !best.is_finite() {
                return Err(k);
            }
            if p != rk {
                let pp = pos[p];
                piv.swap(k, pp);
                pos[rk] = pp;
                pos[p] = k;
            }
            // the pivot row is final: its nonzeros right of the diagonal are row k of U, in column
            // order; `ubits` is their set, the fill they bring to each updated row
            let mut len = 0;
            let prow = &a[p * n..(p + 1) * n];
            for (wi, &word) in bits[p * w..(p + 1) * w].iter().enumerate() {
                let mut m = word & above(k, wi);
                let mut keep = 0;
                while m != 0 {
                    let b = m.trailing_zeros();
                    m &= m - 1;
                    let c = wi * 64 + b as usize;
                    let x = prow[c];
                    if x != 0.0 {
                        self.u_col.push(c);
                        self.u_val.push(x);
                        pairs[len] = (c, x);
                        len += 1;
                        keep |= 1 << b;
                    }
                }
                ubits[wi] = keep;
            }
            self.u_start[k + 1] = self.u_col.len();
            self.diag[k] = prow[k];
            let d = 1.0 / prow[k];
            let upairs = &pairs[..len];
            for j in 0..col_len[k] {
                let r = col_rows[k * n + j];
                if pos[r] <= k {
                    continue;
                }
                let row = &mut a[r * n..(r + 1) * n];
                let x = row[k];
                if x == 0.0 {
                    continue;
                }
                let l = x * d;
                row[k] = l;
                for &(c, u) in upairs {
                    row[c] -= l * u;
                }
                for (wi, &ub) in ubits.iter().enumerate() {
                    let have = &mut bits[r * w + wi];
                    let mut fill = ub & !*have;
                    *have |= fill;
                    while fill != 0 {
                        let c = wi * 64 + fill.trailing_zeros() as usize;
                        fill &= fill - 1;
                        col_rows[c * n + col_len[c]] = r;
                        col_len[c] += 1;
                    }
                }
            }
        }
        // row i of L: the multipliers left of the diagonal of the row at position i, in column order
        self.l_col.clear();
        self.l_val.clear();
        self.l_start[0] = 0;
        for (i, &r) in piv.iter().enumerate() {
            let row = &a[r * n..(r + 1) * n];
            for (wi, &word) in bits[r * w..(r + 1) * w].iter().enumerate() {
                let mut m = word & below(i, wi);
                while m != 0 {
                    let c = wi * 64 + m.trailing_zeros() as usize;
                    m &= m - 1;
                    let x = row[c];
                    if x != 0.0 {
                        self.l_col.push(c);
                        self.l_val.push(x);
                    }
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

/// The nonzeros of up to 64 entries as the bits of a word (bit j: `seg[j] != 0`; NaN counts as
/// nonzero).
fn nonzero_bits(seg: &[f64]) -> u64 {
    let nz = |x: &f64| x.to_bits() << 1 != 0;
    let mut word = 0;
    let mut chunks = seg.chunks_exact(4);
    for (j, q) in chunks.by_ref().enumerate() {
        // most groups of four are zero: one test for the group
        let any = (q[0].to_bits() | q[1].to_bits() | q[2].to_bits() | q[3].to_bits()) << 1;
        if any != 0 {
            let b = u64::from(nz(&q[0]))
                | u64::from(nz(&q[1])) << 1
                | u64::from(nz(&q[2])) << 2
                | u64::from(nz(&q[3])) << 3;
            word |= b << (4 * j);
        }
    }
    let base = seg.len() - chunks.remainder().len();
    for (t, x) in chunks.remainder().iter().enumerate() {
        word |= u64::from(nz(x)) << (base + t);
    }
    word
}

/// The bits of word `wi` of a row's column set that stand for columns above `k` (c > k).
fn above(k: usize, wi: usize) -> u64 {
    let lo = wi * 64;
    if k < lo {
        !0
    } else if k - lo >= 63 {
        0
    } else {
        !0 << (k - lo + 1)
    }
}

/// The bits of word `wi` of a row's column set that stand for columns below `i` (c < i).
fn below(i: usize, wi: usize) -> u64 {
    let lo = wi * 64;
    if i <= lo {
        0
    } else if i - lo >= 64 {
        !0
    } else {
        (1 << (i - lo)) - 1
    }
}

/// The nonzero pattern of the matrix under elimination, rebuilt by every factorization: scratch,
/// not state. It is neither serialized nor compared, and a clone starts empty (the buffers grow to
/// their size again at its first factorization), so saving an integrator state does not copy it.
#[derive(Debug, Default)]
struct Pattern {
    /// Row r's columns that may be nonzero (the matrix's nonzeros and the fill so far), as bits:
    /// `bits[r * w..(r + 1) * w]`, w = ceil(n / 64) words per row.
    bits: Vec<u64>,
    /// Column c's rows that may be nonzero: `col_rows[c * n..c * n + col_len[c]]`, in no order.
    col_rows: Vec<usize>,
    /// Length of each column's row list.
    col_len: Vec<usize>,
    /// Position in the permuted order of each row of `a` (the inverse of `Lu::piv`).
    pos: Vec<usize>,
    /// Column set of the current row of U (w words).
    ubits: Vec<u64>,
    /// The current row of U as (column, value) pairs, in column order, for the updates.
    pairs: Vec<(usize, f64)>,
}

impl Pattern {
    /// Empty pattern for n x n with w words per row; the buffers are reused.
    fn reset(&mut self, n: usize, w: usize) {
        self.bits.clear();
        self.bits.resize(n * w, 0);
        self.col_rows.resize(n * n, 0);
        self.col_len.clear();
        self.col_len.resize(n, 0);
        self.pos.clear();
        self.pos.extend(0..n);
        self.ubits.resize(w, 0);
        self.pairs.resize(n, (0, 0.0));
    }
}

impl Clone for Pattern {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl PartialEq for Pattern {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform numbers in [0, 1) from a seeded linear congruential generator (Knuth's MMIX constants).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        }
    }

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
        let mut empty = Lu::new(0);
        assert_eq!(empty.factor(&mut []), Ok(()));
        assert_eq!(empty.nonzeros(), 0);
        empty.solve(&mut [], &mut []);
    }

    #[test]
    fn sparse_saddle_systems_solve_to_roundoff_and_refactoring_reuses_the_buffers() {
        // [M J^T; J 0] with a diagonal M and a sparse random J (seeded LCG), n = 24 + 10; the
        // residual |A x - b| is checked against eps * n * |A| |x|
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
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

    /// The dense sweeps of Algorithm 3.4.1 that `Lu::factor` replaced: rows exchanged in `a`, the pivot
    /// searched, row k of U and the multipliers of column k found by reading every entry.
    fn dense_sweeps(lu: &mut Lu, a: &mut [f64]) -> Result<(), usize> {
        let n = lu.n;
        for (k, p) in lu.piv.iter_mut().enumerate() {
            *p = k;
        }
        lu.u_col.clear();
        lu.u_val.clear();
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
                for c in 0..n {
                    a.swap(k * n + c, p * n + c);
                }
                lu.piv.swap(k, p);
            }
            let u0 = lu.u_col.len();
            for c in k + 1..n {
                if a[k * n + c] != 0.0 {
                    lu.u_col.push(c);
                    lu.u_val.push(a[k * n + c]);
                }
            }
            lu.u_start[k + 1] = lu.u_col.len();
            lu.diag[k] = a[k * n + k];
            let d = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let x = a[i * n + k];
                if x != 0.0 {
                    let l = x * d;
                    a[i * n + k] = l;
                    for j in u0..lu.u_col.len() {
                        a[i * n + lu.u_col[j]] -= l * lu.u_val[j];
                    }
                }
            }
        }
        lu.l_col.clear();
        lu.l_val.clear();
        for i in 0..n {
            for c in 0..i {
                if a[i * n + c] != 0.0 {
                    lu.l_col.push(c);
                    lu.l_val.push(a[i * n + c]);
                }
            }
            lu.l_start[i + 1] = lu.l_col.len();
        }
        Ok(())
    }

    fn same_bits(x: &[f64], y: &[f64]) -> bool {
        x.len() == y.len() && x.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits())
    }

    #[test]
    fn matches_the_dense_sweeps_bit_for_bit() {
        // sparse saddle-point matrices like the Newton matrix, below and above 64 unknowns (one and
        // several words per row of the pattern), with entries from a short list so that pivot
        // candidates tie (the first in the permuted order must win), exact cancellations, and every
        // failure (a zero column, a NaN or an infinite pivot) returning the same column
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        let values = [1.0, -1.0, 2.0, 0.5, -0.5, 3.0, 1e-3];
        let (mut ok, mut failed, mut swaps) = (0, 0, 0);
        for trial in 0..240 {
            let (nq, nc) = [(5, 2), (20, 8), (50, 14), (61, 19), (100, 30)][trial % 5];
            let n = nq + nc;
            let mut a = vec![0.0; n * n];
            let pick = |r: &mut dyn FnMut() -> f64| values[(r() * values.len() as f64) as usize];
            for i in 0..nq {
                if rnd() < 0.9 {
                    a[i * n + i] = pick(&mut rnd);
                }
                for _ in 0..3 {
                    let j = (rnd() * nq as f64) as usize;
                    a[i * n + j] = pick(&mut rnd);
                }
            }
            for r in 0..nc {
                for _ in 0..3 {
                    let c = (rnd() * nq as f64) as usize;
                    let x = pick(&mut rnd);
                    a[(nq + r) * n + c] = x;
                    a[c * n + nq + r] = x;
                }
            }
            match trial % 12 {
                3 => a[(trial * 7 % n) * n + trial % n] = f64::NAN,
                7 => a[(trial * 5 % n) * n + trial * 3 % n] = f64::INFINITY,
                11 => {
                    for i in 0..n {
                        a[i * n + trial % n] = 0.0;
                    }
                }
                _ => {}
            }
            let (mut fast, mut dense) = (Lu::new(n), Lu::new(n));
            let rf = fast.factor(&mut a.clone());
            let rd = dense_sweeps(&mut dense, &mut a.clone());
            assert_eq!(rf, rd, "trial {trial}");
            if rf.is_ok() {
                ok += 1;
                swaps += (0..n).filter(|&k| dense.piv[k] != k).count();
                assert_eq!(fast.piv, dense.piv, "trial {trial}");
                assert_eq!((&fast.l_start, &fast.l_col), (&dense.l_start, &dense.l_col));
                assert_eq!((&fast.u_start, &fast.u_col), (&dense.u_start, &dense.u_col));
                assert!(same_bits(&fast.l_val, &dense.l_val), "trial {trial}");
                assert!(same_bits(&fast.u_val, &dense.u_val), "trial {trial}");
                assert!(same_bits(&fast.diag, &dense.diag), "trial {trial}");
            } else {
                failed += 1;
            }
        }
        assert!(
            ok > 100 && failed > 20 && swaps > 1000,
            "{ok} {failed} {swaps}"
        );
    }
}
