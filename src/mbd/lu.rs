//! LU factorization with partial pivoting (Golub & Van Loan, Matrix Computations, Algorithm 3.4.1)
//! of a row-major matrix eliminated in place, with the factors kept as their nonzeros. The Newton
//! matrix of the generalized-alpha step and the saddle-point systems of the consistent initialization
//! are small (tens of unknowns) and sparse: a hand-written factorization that walks the nonzero
//! pattern is both the simplest and the fastest tool here. The factor and pattern buffers reach their
//! size at the first factorization and are reused (no allocation afterwards unless the fill grows).
//!
//! The Newton matrix keeps its nonzero pattern from one build to the next far more often than not,
//! and its values change little: [`Lu::refactor`] eliminates it again in the last factorization's
//! pivot order, on that factorization's structure, when the pattern fits and the kept pivots pass a
//! threshold test (the threshold partial pivoting of sparse LU codes; Duff, Erisman & Reid, Direct
//! Methods for Sparse Matrices), and factors it anew otherwise. A refactorization costs about half
//! a factorization: the scan of the dense matrix for its nonzeros and the multiply-adds remain, the
//! pivot search and the pattern's bookkeeping go (`docs/mbd-benchmarks.md`, Session 30).

use serde::{Deserialize, Serialize};

/// An n x n factorization P A = L U (unit lower triangle implied) kept row by row as the entries of
/// its structure. The matrices of the multibody engine are sparse (a body couples to a few joints and
/// force elements), so the solve costs nnz(L) + nnz(U) instead of n^2 and the elimination visits
/// only the nonzeros of the pivot rows and columns.
///
/// The structure of row i (the row of A at `piv[i]`) is the set of columns where the elimination can
/// make it nonzero: A's nonzeros and the fill of the pivots before it, closed under the elimination
/// in this pivot order. Left of the diagonal are the multipliers of L, then U's diagonal and the rest
/// of U's row. [`Lu::refactor`] eliminates a new matrix in the same order, on this structure, when
/// its nonzeros lie inside it and the kept pivots stay large enough.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lu {
    /// Dimension n (unknowns).
    pub n: usize,
    /// Row permutation: row k of the factors came from row `piv[k]` of A.
    pub piv: Vec<usize>,
    /// Row i of the factors is `cols`/`vals`[`start[i]..start[i + 1]]`.
    pub start: Vec<usize>,
    /// Column indices of the structure, ascending within each row.
    pub cols: Vec<usize>,
    /// Values: L's multipliers left of the diagonal (dimensionless ratios of entries of A), U's
    /// entries from the diagonal on (units of the entries of A); zero where the structure holds a
    /// fill the values did not need.
    pub vals: Vec<f64>,
    /// Index in `cols`/`vals` of row i's diagonal (U's pivot).
    pub dpos: Vec<usize>,
    /// Scratch of the factorizations.
    #[serde(skip)]
    pattern: Pattern,
}

/// A kept pivot `u_kk` must be at least this fraction of every entry below it in its column (threshold
/// partial pivoting; 0.1 is the customary value of sparse LU codes): it bounds the growth of an
/// elimination step in the kept order by 1 + 1 / 0.1 instead of 2. Below it the matrix is factored
/// anew with partial pivoting.
pub const REFACTOR_THRESHOLD: f64 = 0.1;

impl Lu {
    /// A zero factorization for an n x n system.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            n,
            piv: (0..n).collect(),
            start: vec![0; n + 1],
            cols: Vec::new(),
            vals: Vec::new(),
            dpos: vec![0; n],
            pattern: Pattern::default(),
        }
    }

    /// Number of stored entries of L and U (diagonal included, the structure's zeros too).
    #[must_use]
    pub fn nonzeros(&self) -> usize {
        self.vals.len()
    }

    /// Whether the factors are those of [`Lu::new`] (none yet) or hold a factorization
    /// ([`Lu::is_factored`]). A state read from outside is checked with this before it is used.
    #[must_use]
    pub fn is_well_formed(&self) -> bool {
        let fresh = self.start.len() == self.n + 1
            && self.start.iter().all(|&s| s == 0)
            && self.cols.is_empty()
            && self.vals.is_empty()
            && self.dpos.len() == self.n
            && self.piv.len() == self.n;
        fresh || self.is_factored()
    }

    /// Whether the factors hold a factorization: `piv` a permutation, every row's columns
    /// ascending and below n with its diagonal at `dpos`, the lengths consistent.
    #[must_use]
    pub fn is_factored(&self) -> bool {
        let n = self.n;
        if self.piv.len() != n
            || self.start.len() != n + 1
            || self.dpos.len() != n
            || self.start[0] != 0
            || self.start[n] != self.cols.len()
            || self.vals.len() != self.cols.len()
        {
            return false;
        }
        let mut seen = vec![false; n];
        for &p in &self.piv {
            if p >= n || seen[p] {
                return false;
            }
            seen[p] = true;
        }
        (0..n).all(|i| {
            let (s, e) = (self.start[i], self.start[i + 1]);
            s <= e
                && e <= self.cols.len()
                && (s..e).contains(&self.dpos[i])
                && self.cols[self.dpos[i]] == i
                && self.cols[s..e].windows(2).all(|w| w[0] < w[1])
                && self.cols[s..e].iter().all(|&c| c < n)
        })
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
    ///
    /// On failure the factors are those of [`Lu::new`] (no structure is kept for
    /// [`Lu::refactor`]).
    pub fn factor(&mut self, a: &mut [f64]) -> Result<(), usize> {
        let r = self.eliminate(a);
        if r.is_err() {
            self.start.fill(0);
            self.cols.clear();
            self.vals.clear();
            self.pattern.plan.ready = false;
        }
        r
    }

    /// [`Lu::factor`] up to its clean-up after a failure.
    fn eliminate(&mut self, a: &mut [f64]) -> Result<(), usize> {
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
            closed,
            plan,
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
                        pairs[len] = (c, x);
                        len += 1;
                        keep |= 1 << b;
                    }
                }
                ubits[wi] = keep;
            }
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
        // the structure of each position: its row's pattern (the nonzeros and the fill), closed
        // under the elimination (the fill of an update the values skipped, a zero multiplier or a
        // zero entry of U, is added: a refactorization in this order may need it)
        closed.clear();
        for &r in piv.iter() {
            closed.extend_from_slice(&bits[r * w..(r + 1) * w]);
        }
        // (row by row: row i's columns k < i in ascending order, each bringing row k's columns
        // above k, which are final; the columns brought in are above k and are visited in turn)
        for i in 1..n {
            let (done, rest) = closed.split_at_mut(i * w);
            let row = &mut rest[..w];
            let mut k = 0;
            while let Some(kk) = next_bit(row, k, i) {
                for (wi, c) in row.iter_mut().enumerate() {
                    *c |= done[kk * w + wi] & above(kk, wi);
                }
                k = kk + 1;
            }
        }
        // row i of the factors: the row at position i over its structure, in column order
        self.cols.clear();
        self.vals.clear();
        self.start[0] = 0;
        for (i, &r) in piv.iter().enumerate() {
            let row = &a[r * n..(r + 1) * n];
            // (the pivot is nonzero, so it is in the pattern; set for certain all the same)
            closed[i * w + i / 64] |= 1 << (i % 64);
            for (wi, &word) in closed[i * w..(i + 1) * w].iter().enumerate() {
                let mut m = word;
                while m != 0 {
                    let c = wi * 64 + m.trailing_zeros() as usize;
                    m &= m - 1;
                    if c == i {
                        self.dpos[i] = self.cols.len();
                    }
                    self.cols.push(c);
                    self.vals.push(row[c]);
                }
            }
            self.start[i + 1] = self.cols.len();
        }
        // the refactorization's plan at once: the structure's bits and the inverse permutation
        // are at hand (and closed by construction)
        std::mem::swap(&mut plan.bits, closed);
        plan.pos.clear();
        plan.pos.extend_from_slice(pos);
        plan.inv.resize(n, 0.0);
        plan.work.resize(n, 0.0);
        plan.ready = true;
        Ok(())
    }

    /// Factor the row-major matrix `a` (n*n) like [`Lu::factor`], in the pivot order and on the
    /// structure of the last factorization when that can be done: when every nonzero of `a` lies in
    /// the structure and every kept pivot is at least `REFACTOR_THRESHOLD` (0.1) times the entries
    /// below it in its column. Otherwise (or with no factorization yet) `a` is factored anew with
    /// [`Lu::factor`], which overwrites it; a refactorization only reads it.
    ///
    /// A refactorization does the same operations as the elimination in that order (the same
    /// multipliers, each entry's updates in the order of the pivots), row by row in a dense copy of
    /// the row: it needs neither the pivot search nor the pattern's bookkeeping, and the structure
    /// being closed keeps every update inside it. So when the kept order is the one partial pivoting
    /// would choose, the factors are those of [`Lu::factor`] bit for bit
    /// (`a_refactorization_in_the_same_order_gives_the_same_bits`).
    ///
    /// Returns whether it was a refactorization (`Ok(true)`) or a new factorization (`Ok(false)`);
    /// on failure the first column with a zero (or non-finite) pivot, as [`Lu::factor`].
    pub fn refactor(&mut self, a: &mut [f64]) -> Result<bool, usize> {
        if self.replay(&a[..self.n * self.n]) {
            Ok(true)
        } else {
            self.factor(a).map(|()| false)
        }
    }

    /// The refactorization of [`Lu::refactor`]; false (the factors then undefined) when it cannot be
    /// done.
    fn replay(&mut self, a: &[f64]) -> bool {
        let n = self.n;
        if n == 0 || self.cols.is_empty() || (!self.pattern.plan.ready && !self.compile()) {
            return false;
        }
        let w = n.div_ceil(64);
        let Plan {
            bits,
            pos,
            inv,
            work,
            ..
        } = &mut self.pattern.plan;
        let (start, cols, dpos) = (&self.start[..], &self.cols[..], &self.dpos[..]);
        let vals = &mut self.vals[..];
        // every nonzero inside the structure
        for (r, row) in a.chunks_exact(n).enumerate() {
            let have = &bits[pos[r] * w..(pos[r] + 1) * w];
            for (&word, seg) in have.iter().zip(row.chunks(64)) {
                if nonzero_bits(seg) & !word != 0 {
                    return false;
                }
            }
        }
        // row by row in a dense work row: its multipliers in column order, each subtracting its
        // multiple of U's row (final: the rows before are done). The structure is closed under the
        // elimination, so every update stays inside the row's structure, and only the structure's
        // columns of the work row are read or written.
        let work = &mut work[..n];
        for (i, &r) in self.piv.iter().enumerate() {
            let row = &a[r * n..(r + 1) * n];
            let (s, e) = (start[i], start[i + 1]);
            for &c in &cols[s..e] {
                work[c] = row[c];
            }
            for &k in &cols[s..dpos[i]] {
                let x = work[k];
                // the threshold test of column k, entry by entry (x is the value the right-looking
                // elimination finds below the pivot: every update of a pivot before k is done);
                // false for a NaN as well
                let passes = x.abs() * REFACTOR_THRESHOLD <= vals[dpos[k]].abs();
                if !passes {
                    return false;
                }
                if x == 0.0 {
                    continue;
                }
                let l = x * inv[k];
                work[k] = l;
                let u = dpos[k] + 1..start[k + 1];
                for (&c, &uv) in cols[u.clone()].iter().zip(&vals[u]) {
                    work[c] -= l * uv;
                }
            }
            for (v, &c) in vals[s..e].iter_mut().zip(&cols[s..e]) {
                *v = work[c];
            }
            let d = vals[dpos[i]];
            if d == 0.0 || !d.is_finite() {
                return false;
            }
            inv[i] = 1.0 / d;
        }
        true
    }

    /// Prepare the refactorization from the structure: each position's column set as bits, the
    /// inverse permutation. False if the structure is not closed under the elimination (a
    /// factorization always leaves it closed; a state read from outside might not be): the
    /// refactorization's updates must stay inside it.
    fn compile(&mut self) -> bool {
        let n = self.n;
        let w = n.div_ceil(64);
        let Plan {
            ready,
            bits,
            pos,
            inv,
            work,
        } = &mut self.pattern.plan;
        bits.clear();
        bits.resize(n * w, 0);
        pos.resize(n, 0);
        inv.resize(n, 0.0);
        work.resize(n, 0.0);
        for (i, &r) in self.piv.iter().enumerate() {
            pos[r] = i;
        }
        for i in 0..n {
            for &c in &self.cols[self.start[i]..self.start[i + 1]] {
                bits[i * w + c / 64] |= 1 << (c % 64);
            }
        }
        *ready = (0..n).all(|i| {
            self.cols[self.start[i]..self.dpos[i]]
                .iter()
                .all(|&k| (0..w).all(|wi| bits[k * w + wi] & above(k, wi) & !bits[i * w + wi] == 0))
        });
        *ready
    }

    /// Solve A x = b: `b` holds the right-hand side on entry, `tmp` is scratch of length n; x is
    /// written to `b`.
    pub fn solve(&self, b: &mut [f64], tmp: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            tmp[k] = b[self.piv[k]];
        }
        for i in 0..n {
            let r = self.start[i]..self.dpos[i];
            let s: f64 = self.cols[r.clone()]
                .iter()
                .zip(&self.vals[r])
                .map(|(c, l)| l * tmp[*c])
                .sum();
            tmp[i] -= s;
        }
        for i in (0..n).rev() {
            let r = self.dpos[i] + 1..self.start[i + 1];
            let s: f64 = self.cols[r.clone()]
                .iter()
                .zip(&self.vals[r])
                .map(|(c, u)| u * tmp[*c])
                .sum();
            tmp[i] = (tmp[i] - s) / self.vals[self.dpos[i]];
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

/// The first column in [from, to) of the column set `set` (w words), if any.
fn next_bit(set: &[u64], from: usize, to: usize) -> Option<usize> {
    let mut wi = from / 64;
    let mut m = set.get(wi)? & (!0 << (from % 64));
    loop {
        if m != 0 {
            let c = wi * 64 + m.trailing_zeros() as usize;
            return (c < to).then_some(c);
        }
        wi += 1;
        if wi * 64 >= to {
            return None;
        }
        m = *set.get(wi)?;
    }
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

/// The nonzero pattern of the matrix under elimination, rebuilt by every factorization, and the
/// refactorization's plan: scratch, not state. It is neither serialized nor compared, and a clone
/// starts empty (the buffers grow to their size again at its first factorization, the plan is
/// derived again from the structure), so saving an integrator state does not copy it.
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
    /// The structure of each position of the permuted order (w words each), closed under the
    /// elimination.
    closed: Vec<u64>,
    /// What [`Lu::refactor`] needs besides the structure.
    plan: Plan,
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

/// What [`Lu::refactor`] needs besides the structure, derived from it alone (`piv`, `start`,
/// `cols`, `dpos`): neither serialized nor compared, and a clone or a state read back derives it
/// again at its first refactorization, to the same values.
#[derive(Debug, Default)]
struct Plan {
    /// Whether the plan is that of the current structure.
    ready: bool,
    /// The structure of position i as bits: `bits[i * w..(i + 1) * w]`, w = ceil(n / 64).
    bits: Vec<u64>,
    /// Position of each row of A in the permuted order (the inverse of `Lu::piv`).
    pos: Vec<usize>,
    /// 1 / u_kk of the rows eliminated so far.
    inv: Vec<f64>,
    /// The row under elimination, dense (n).
    work: Vec<f64>,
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
        assert_eq!(lu.refactor(&mut a.clone()), Ok(true));
        // a failure leaves the factors of a new Lu: nothing is refactorized after it
        assert_eq!(lu.factor(&mut [0.0; 9]), Err(0));
        assert!(lu.is_well_formed() && !lu.is_factored());
        assert_eq!(lu.refactor(&mut a.clone()), Ok(false));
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
    /// searched, row k of U and the multipliers of column k found by reading every entry. Returns
    /// the permutation; `a` is left holding L's multipliers below the diagonal and U from it on.
    fn dense_sweeps(a: &mut [f64], n: usize) -> Result<Vec<usize>, usize> {
        let mut piv: Vec<usize> = (0..n).collect();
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
                piv.swap(k, p);
            }
            let d = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let x = a[i * n + k];
                if x != 0.0 {
                    let l = x * d;
                    a[i * n + k] = l;
                    for c in k + 1..n {
                        let u = a[k * n + c];
                        if u != 0.0 {
                            a[i * n + c] -= l * u;
                        }
                    }
                }
            }
        }
        Ok(piv)
    }

    /// The factors as a dense n x n matrix (L's multipliers below the diagonal, U from it on, zero
    /// outside the structure).
    fn dense_factors(lu: &Lu) -> Vec<f64> {
        let n = lu.n;
        let mut d = vec![0.0; n * n];
        for i in 0..n {
            for j in lu.start[i]..lu.start[i + 1] {
                d[i * n + lu.cols[j]] = lu.vals[j];
            }
        }
        d
    }

    /// A sparse saddle-point matrix like the Newton matrix (n = nq + nc), with entries from a short
    /// list so that pivot candidates tie and updates cancel exactly.
    fn saddle(rnd: &mut dyn FnMut() -> f64, nq: usize, nc: usize) -> Vec<f64> {
        let n = nq + nc;
        let values = [1.0, -1.0, 2.0, 0.5, -0.5, 3.0, 1e-3];
        let pick = |r: &mut dyn FnMut() -> f64| values[(r() * values.len() as f64) as usize];
        let mut a = vec![0.0; n * n];
        for i in 0..nq {
            if rnd() < 0.9 {
                a[i * n + i] = pick(rnd);
            }
            for _ in 0..3 {
                let j = (rnd() * nq as f64) as usize;
                a[i * n + j] = pick(rnd);
            }
        }
        for r in 0..nc {
            for _ in 0..3 {
                let c = (rnd() * nq as f64) as usize;
                let x = pick(rnd);
                a[(nq + r) * n + c] = x;
                a[c * n + nq + r] = x;
            }
        }
        a
    }

    /// Largest |A x - b| of a solve against eps n |A| |x| (ratio; <= 8 is round-off).
    fn residual_ratio(a: &[f64], n: usize, x: &[f64], b: &[f64]) -> f64 {
        let scale: f64 = (0..n)
            .map(|i| (0..n).map(|j| (a[i * n + j] * x[j]).abs()).sum::<f64>())
            .fold(f64::MIN_POSITIVE, f64::max);
        (0..n)
            .map(|i| ((0..n).map(|j| a[i * n + j] * x[j]).sum::<f64>() - b[i]).abs())
            .fold(0.0, f64::max)
            / (n as f64 * f64::EPSILON * scale)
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
        let (mut ok, mut failed, mut swaps) = (0, 0, 0);
        for trial in 0..240 {
            let (nq, nc) = [(5, 2), (20, 8), (50, 14), (61, 19), (100, 30)][trial % 5];
            let n = nq + nc;
            let mut a = saddle(&mut rnd, nq, nc);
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
            let mut fast = Lu::new(n);
            let rf = fast.factor(&mut a.clone());
            let mut dense = a.clone();
            let rd = dense_sweeps(&mut dense, n);
            assert_eq!(rf, rd.as_ref().map(|_| ()).map_err(|&k| k), "trial {trial}");
            if let Ok(piv) = rd {
                ok += 1;
                swaps += (0..n).filter(|&k| piv[k] != k).count();
                assert_eq!(fast.piv, piv, "trial {trial}");
                assert!(fast.is_factored(), "trial {trial}");
                // every entry of the dense factors, in the structure or (zero) outside it
                assert!(same_bits(&dense_factors(&fast), &dense), "trial {trial}");
                // the structure holds every nonzero of the factors and is closed
                assert!(fast.compile(), "trial {trial}");
            } else {
                failed += 1;
                assert!(
                    fast.is_well_formed() && !fast.is_factored(),
                    "trial {trial}"
                );
            }
        }
        assert!(
            ok > 100 && failed > 20 && swaps > 1000,
            "{ok} {failed} {swaps}"
        );
    }

    #[test]
    fn a_refactorization_in_the_same_order_gives_the_same_bits() {
        // the matrix factored again: partial pivoting would choose the kept pivots, so the kept
        // order is refactorized (no fallback) and the factors are the same bits; a copy (whose
        // plan starts empty) does the same
        let mut rnd = uniform(0x0123_4567_89ab_cdef);
        let mut kept = 0;
        for trial in 0..60 {
            let (nq, nc) = [(5, 2), (20, 8), (50, 14), (61, 19), (100, 30)][trial % 5];
            let n = nq + nc;
            let a = saddle(&mut rnd, nq, nc);
            let mut lu = Lu::new(n);
            if lu.factor(&mut a.clone()).is_err() {
                continue;
            }
            let first = lu.clone();
            let mut copy = lu.clone();
            assert_eq!(lu.refactor(&mut a.clone()), Ok(true), "trial {trial}");
            assert_eq!(lu.piv, first.piv);
            assert_eq!((&lu.start, &lu.cols), (&first.start, &first.cols));
            assert!(same_bits(&lu.vals, &first.vals), "trial {trial}");
            assert_eq!(copy.refactor(&mut a.clone()), Ok(true));
            assert!(same_bits(&copy.vals, &first.vals), "trial {trial}");
            kept += 1;
        }
        assert!(kept > 40, "{kept}");
    }

    #[test]
    fn a_refactorization_solves_new_values_and_falls_back_when_it_cannot() {
        let mut rnd = uniform(0x5851_f42d_4c95_7f2d);
        let (mut kept, mut anew) = (0, 0);
        for trial in 0..100 {
            let (nq, nc) = [(20, 8), (50, 14), (61, 19)][trial % 3];
            let n = nq + nc;
            let a = saddle(&mut rnd, nq, nc);
            let mut lu = Lu::new(n);
            if lu.factor(&mut a.clone()).is_err() {
                continue;
            }
            // the same pattern with values scaled by up to +-30 %: refactorized when the kept pivots
            // stay above the threshold, factored anew otherwise; either way a solve to round-off
            let mut b = a.clone();
            for x in b.iter_mut().filter(|x| **x != 0.0) {
                *x *= 0.7 + 0.6 * rnd();
            }
            let x_true: Vec<f64> = (0..n).map(|_| rnd() - 0.5).collect();
            let rhs: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| b[i * n + j] * x_true[j]).sum())
                .collect();
            let before = lu.piv.clone();
            match lu.refactor(&mut b.clone()) {
                Ok(true) => {
                    kept += 1;
                    assert_eq!(lu.piv, before);
                }
                Ok(false) => anew += 1,
                Err(_) => continue,
            }
            let mut x = rhs.clone();
            lu.solve(&mut x, &mut vec![0.0; n]);
            let ratio = residual_ratio(&b, n, &x, &rhs);
            assert!(ratio <= 64.0, "trial {trial}: {ratio}");
            // a nonzero outside the structure: factored anew, and the new structure holds it
            let mut c = b.clone();
            let (i, j) = (0..n * n)
                .map(|k| (k / n, k % n))
                .find(|&(i, j)| {
                    let p = lu.piv.iter().position(|&r| r == i).unwrap();
                    !lu.cols[lu.start[p]..lu.start[p + 1]].contains(&j)
                })
                .unwrap();
            c[i * n + j] = 0.25;
            if let Ok(kept) = lu.refactor(&mut c.clone()) {
                assert!(!kept, "trial {trial}: refactorized outside the structure");
                let p = lu.piv.iter().position(|&r| r == i).unwrap();
                assert!(lu.cols[lu.start[p]..lu.start[p + 1]].contains(&j));
                assert_eq!(lu.refactor(&mut c.clone()), Ok(true));
            }
            // a NaN or a zero column fails as in a new factorization
            let mut d = b.clone();
            d[(trial % n) * n + (trial * 3) % n] = f64::NAN;
            let mut fresh = Lu::new(n);
            assert_eq!(
                lu.refactor(&mut d.clone()).map(|_| ()),
                fresh.factor(&mut d.clone())
            );
            let mut z = b.clone();
            for r in 0..n {
                z[r * n + trial % n] = 0.0;
            }
            assert_eq!(lu.refactor(&mut z.clone()), Err(trial % n));
            assert!(lu.is_well_formed() && !lu.is_factored());
        }
        assert!(kept > 20 && anew > 5, "{kept} {anew}");
    }

    #[test]
    fn malformed_factors_are_refused() {
        let mut rnd = uniform(7);
        let a = saddle(&mut rnd, 20, 8);
        let mut lu = Lu::new(28);
        assert!(lu.is_well_formed() && !lu.is_factored());
        lu.factor(&mut a.clone()).unwrap();
        assert!(lu.is_well_formed() && lu.is_factored());
        let mut bad = lu.clone();
        bad.piv[0] = bad.piv[1];
        assert!(!bad.is_well_formed());
        let mut bad = lu.clone();
        bad.cols[bad.dpos[3]] = 27;
        assert!(!bad.is_well_formed());
        let mut bad = lu.clone();
        bad.vals.pop();
        assert!(!bad.is_well_formed());
        // a structure that is not closed is never refactorized (its updates would leave it): row
        // i loses the column c that its first multiplier's U row k brings
        let mut open = lu.clone();
        let has_update = |lu: &Lu, i: usize| {
            let k = lu.cols[lu.start[i]];
            lu.dpos[i] > lu.start[i] && lu.dpos[k] + 1 < lu.start[k + 1]
        };
        let i = (1..28).find(|&i| has_update(&open, i)).unwrap();
        let k = open.cols[open.start[i]];
        let c = open.cols[open.start[k + 1] - 1];
        let j = (open.start[i]..open.start[i + 1])
            .find(|&j| open.cols[j] == c)
            .unwrap();
        assert_ne!(j, open.dpos[i]);
        open.cols.remove(j);
        open.vals.remove(j);
        for s in &mut open.start[i + 1..] {
            *s -= 1;
        }
        for d in &mut open.dpos[i + 1..] {
            *d -= 1;
        }
        if j < open.dpos[i] {
            open.dpos[i] -= 1;
        }
        assert!(open.is_factored());
        assert!(!open.compile());
        assert_eq!(open.refactor(&mut a.clone()), Ok(false));
    }
}
