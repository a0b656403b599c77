//! The problem trait the integrator knows: the index-3 DAE of Eq. (6) in the form
//!
//! ```text
//! M(q) a - Q(t, q, v) + Psi_q(q, t)^T lambda = 0,     Psi(q, t) = 0   (active rows only)
//! ```
//!
//! with the split of Eq. (7) into always-active and event-switched rows, and event functions whose sign
//! changes (Eq. (8)) are located by the integrator. The integrator never sees bodies or joints.

use std::ops::Range;

use serde::{Deserialize, Serialize};

/// The variable part of the model: which constraint elements are active and the memory of contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Topology {
    /// Activity of each constraint element (joints, drivers, stops), in model order.
    pub active: Vec<bool>,
    /// Approach speed v- recorded when each compliant contact began, m/s (Hunt-Crossley damping).
    pub impact_speed: Vec<f64>,
    /// Compliant contacts whose point lies behind their face: it came onto the face from one of its
    /// ends deeper than the face's edge radius, so it met the end of the part, not the face
    /// ([`crate::mbd::Contact::behind_face`]). A blocked contact carries no force until its point
    /// crosses the gap level or a face end again at a shallower depth. Entries missing (a state
    /// saved before this field existed) read as not blocked.
    #[serde(default)]
    pub blocked: Vec<bool>,
}

impl Topology {
    /// Whether compliant contact `c` is blocked (its point behind the face).
    #[must_use]
    pub fn is_blocked(&self, c: usize) -> bool {
        self.blocked.get(c).copied().unwrap_or(false)
    }
}

/// Constraint quantities at one configuration, written by [`MbsProblem::constraints`] into buffers the
/// integrator allocated once (n_q coordinates, n_c rows; matrices row-major).
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintEval {
    /// Psi, m or rad (evaluated on every row unless `active_only`; `active` tells which rows are
    /// enforced).
    pub phi: Vec<f64>,
    /// Psi_q, n_c x n_q (every row unless `active_only`, so that impacts can use the rows of
    /// inactive stops).
    pub jac: Vec<f64>,
    /// Partial time derivative Psi_t (m/s or rad/s).
    pub phi_t: Vec<f64>,
    /// Right-hand side of the acceleration constraints Psi_q a = gamma.
    pub gamma: Vec<f64>,
    /// Row activity.
    pub active: Vec<bool>,
    /// Row scale (m for length rows, 1 for angle rows): the scaled residual is |Psi_i| / scale_i.
    pub scale: Vec<f64>,
    /// d(Psi_q^T lambda)/dq, n_q x n_q, for the lambda passed in (zero when none).
    pub hess_lambda: Vec<f64>,
    /// Whether [`MbsProblem::constraints`] is to fill `gamma` (default true). The Newton
    /// iteration of a step needs only Psi and Psi_q and clears it for its evaluations; a problem
    /// may then leave `gamma` as it is.
    pub with_gamma: bool,
    /// Whether only `phi`, `active` and `scale` are needed (default false): the Newton iteration
    /// sets it for the evaluation that tests the convergence of a step once its corrections have
    /// converged, which needs only the residual. A problem may then leave `jac`, `phi_t`, `gamma`
    /// and `hess_lambda` as they are (and ignore `lambda`); one that fills them anyway is correct.
    pub values_only: bool,
    /// Whether the rows of inactive constraints may be skipped (default false): the Newton
    /// iteration of a step sets it, as it reads neither the values nor the gradients of a row it
    /// does not enforce. A problem may then leave every buffer of an inactive row as it is except
    /// `active`, which it must still write; one that fills them anyway is correct.
    pub active_only: bool,
    /// Per row, two column ranges of `jac` outside which its entries are zero (a row of a planar
    /// pair of markers touches the coordinates of their two bodies only): products with the rows,
    /// such as Psi_q^T lambda, may skip the other columns. Every row's first range is all of them
    /// until a problem writes narrower ones; a problem that does not is correct.
    pub cols: Vec<[std::ops::Range<usize>; 2]>,
}

impl ConstraintEval {
    /// Buffers for n_q coordinates and n_c rows.
    #[must_use]
    pub fn new(nq: usize, nc: usize) -> Self {
        Self {
            phi: vec![0.0; nc],
            jac: vec![0.0; nc * nq],
            phi_t: vec![0.0; nc],
            gamma: vec![0.0; nc],
            active: vec![false; nc],
            scale: vec![1.0; nc],
            hess_lambda: vec![0.0; nq * nq],
            with_gamma: true,
            values_only: false,
            active_only: false,
            cols: vec![[0..nq, 0..0]; nc],
        }
    }

    /// Largest scaled residual max |Psi_i| / scale_i over active rows (dimensionless).
    #[must_use]
    pub fn scaled_residual(&self) -> f64 {
        self.phi
            .iter()
            .zip(&self.scale)
            .zip(&self.active)
            .filter(|(_, a)| **a)
            .map(|((p, s), _)| (p / s).abs())
            .fold(0.0, f64::max)
    }
}

/// Which sign changes of an event function trigger it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
    /// Either way.
    #[default]
    Both,
}

impl Direction {
    /// Whether a change from sign `old` to sign `new` (+1 / -1) triggers.
    #[must_use]
    pub fn triggers(self, old: i8, new: i8) -> bool {
        old != new
            && match self {
                Direction::Rising => new > 0,
                Direction::Falling => new < 0,
                Direction::Both => true,
            }
    }
}

/// What the problem asks the integrator to do after handling an event.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EventResponse {
    /// The topology changed: re-project positions and velocities, re-solve accelerations and multipliers.
    pub topology_changed: bool,
    /// An impact: constraint row `.0` must get velocity `Psi_q v = .1` (m/s) in a momentum-consistent jump.
    pub impact: Option<(usize, f64)>,
    /// The handled event function is back on the side it came from: a stop after an impact, whose gap
    /// is zero up to round-off at the located point (on the crossed side) but opens at the rebound
    /// speed; read from its sign, a micro-bounce that ends within the next step would hide the next
    /// approach. `false` for a genuine crossing (contact gaps, switches, stop activation and release).
    pub rearm: bool,
    /// Nothing jumps at the event: with the topology unchanged and no impact, the forces are
    /// continuous functions of the state across it (a compliant contact's gap: its force
    /// k delta^e (1 + chi d(delta)/dt) is zero where the gap closes or opens, whatever the recorded
    /// approach speed in chi). The integrator then goes on with its step history, accelerations
    /// and Newton matrix, as after any other step, instead of restarting (consistent
    /// accelerations, a~ = a, no step history, h <= h_init). A problem that adds forces of its own
    /// may claim it only where those are continuous at the event too.
    pub smooth: bool,
}

/// The sum over `cols` of `term(j)`, the products of a row of length `n` with a vector whose other
/// products are zero, in the order of the dense dot product of [`MbsProblem::mass_times`]: four
/// partial sums by column index mod 4 up to the last full group of four (a sequential sum is bound
/// by the latency of the additions), the remaining columns in order, combined as
/// ((s0 + s1) + (s2 + s3)) + rest. Over a block of the row it gives the dense row's value bit for
/// bit: the zero products add nothing.
pub fn row_dot(n: usize, cols: Range<usize>, mut term: impl FnMut(usize) -> f64) -> f64 {
    let full = n - n % 4;
    let mut acc = [0.0; 4];
    let mut rest = 0.0;
    for j in cols {
        if j < full {
            acc[j % 4] += term(j);
        } else {
            rest += term(j);
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + rest
}

/// The product of a diagonal block of an n x n matrix with `a`: `out[r]` = [`row_dot`] of row
/// `first + r` over the block's columns `first..first + nb`, bit for bit, for the block given by its
/// columns (`col(c)`: column c, nb entries). The block is read column by column, once (for blocks of
/// up to 16 rows; larger ones go row by row through [`row_dot`]).
pub fn block_times<'a>(
    n: usize,
    first: usize,
    nb: usize,
    col: impl Fn(usize) -> &'a [f64],
    a: &[f64],
    out: &mut [f64],
) {
    const MAX: usize = 16;
    if nb > MAX {
        for (r, o) in out[..nb].iter_mut().enumerate() {
            *o = row_dot(n, first..first + nb, |j| col(j - first)[r] * a[j]);
        }
        return;
    }
    // the partial sums of row_dot, row by row: by column index mod 4 up to the last full group of
    // four, the rest in order
    let full = n - n % 4;
    let mut acc = [[0.0; 4]; MAX];
    let mut rest = [0.0; MAX];
    for c in 0..nb {
        let j = first + c;
        let (m, aj) = (&col(c)[..nb], a[j]);
        if j < full {
            for (s, x) in acc.iter_mut().zip(m) {
                s[j % 4] += x * aj;
            }
        } else {
            for (s, x) in rest.iter_mut().zip(m) {
                *s += x * aj;
            }
        }
    }
    for (r, o) in out[..nb].iter_mut().enumerate() {
        *o = (acc[r][0] + acc[r][1]) + (acc[r][2] + acc[r][3]) + rest[r];
    }
}

/// [`block_times`] for a block of NB columns held as arrays (`cols[c][r]`: row r of column c), the
/// same partial sums bit for bit. They are kept slot by slot (the four residues of the column index,
/// then the columns past the last full group of four), so that each column adds into one slot with a
/// loop of constant length, which the compiler unrolls.
pub fn block_times_fixed<const NB: usize>(
    n: usize,
    first: usize,
    cols: &[[f64; NB]; NB],
    a: &[f64],
    out: &mut [f64],
) {
    let full = n - n % 4;
    let mut acc = [[0.0; NB]; 5];
    for (c, col) in cols.iter().enumerate() {
        let j = first + c;
        let slot = if j < full { j % 4 } else { 4 };
        let aj = a[j];
        for (s, x) in acc[slot].iter_mut().zip(col) {
            *s += x * aj;
        }
    }
    for (r, o) in out[..NB].iter_mut().enumerate() {
        *o = (acc[0][r] + acc[1][r]) + (acc[2][r] + acc[3][r]) + acc[4][r];
    }
}

/// A planar multibody problem in the form of Eq. (6)-(8).
pub trait MbsProblem {
    /// Number of generalized coordinates n_q.
    fn n_q(&self) -> usize;
    /// Number of constraint rows n_c (active or not).
    fn n_c(&self) -> usize;
    /// Number of event functions.
    fn n_events(&self) -> usize;
    /// Topology at t = 0.
    fn initial_topology(&self) -> Topology;
    /// Initial positions and velocities (may violate the constraints; they are projected).
    fn initial_state(&self) -> (Vec<f64>, Vec<f64>);
    /// Mass matrix M(q), row-major n_q x n_q (overwrite), kg and kg m^2.
    fn mass(&self, q: &[f64], m: &mut [f64]);
    /// The product M(q) a (overwrite `out`, n_q entries), N and N m: every Newton iteration needs
    /// it, the matrix itself only when the Newton matrix is rebuilt. The default forms the dense
    /// matrix (allocating); a problem with block structure should multiply block by block, summing
    /// with [`row_dot`] (then both give the same value bit for bit).
    fn mass_times(&self, q: &[f64], a: &[f64], out: &mut [f64]) {
        let n = a.len();
        let mut m = vec![0.0; n * n];
        self.mass(q, &mut m);
        for (i, o) in out.iter_mut().enumerate().take(n) {
            *o = row_dot(n, 0..n, |j| m[i * n + j] * a[j]);
        }
    }
    /// Applied forces Q(t, q, v) (overwrite), N and N m.
    fn forces(&mut self, t: f64, q: &[f64], v: &[f64], topo: &Topology, f: &mut [f64]);
    /// Tangent matrices K = -dQ/dq and C = -dQ/dv (overwrite), row-major n_q x n_q.
    fn force_jacobians(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        topo: &Topology,
        k: &mut [f64],
        c: &mut [f64],
    );
    /// Constraint quantities at (t, q, v); `hess_lambda` is filled for `lambda` when given. `out`
    /// comes from [`ConstraintEval::new`] for this problem and is written only by this function:
    /// entries of `jac` and `hess_lambda` that no constraint touches may be left as they are.
    fn constraints(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: Option<&[f64]>,
        topo: &Topology,
        out: &mut ConstraintEval,
    );
    /// Event function values (overwrite), continuous in time along a solution.
    fn events(&self, t: f64, q: &[f64], v: &[f64], lambda: &[f64], topo: &Topology, g: &mut [f64]);
    /// Which sign changes trigger event i.
    fn event_direction(&self, i: usize) -> Direction;
    /// Handle triggered event i at the located time: switch the topology, ask for an impact.
    fn handle_event(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        topo: &mut Topology,
    ) -> EventResponse;
    /// After an event, with the consistent multipliers `lambda` of the new state: release the active
    /// unilateral constraints whose multiplier pulls (a stop made active by a slow impact, or kept
    /// active through a topology change, while the forces already draw the bodies apart; its
    /// lift-off event cannot fire, since its function starts on the far side). Returns the indices of
    /// the events of the released constraints; the default has no unilateral constraints.
    fn release_pulling(&mut self, _lambda: &[f64], _topo: &mut Topology) -> Vec<usize> {
        Vec::new()
    }
    /// Whether event i's function is, in topology `topo`, the gap of an inactive unilateral
    /// constraint, which the motion must never take below zero. The integrator then treats a negative
    /// value as a crossing even where the event's recorded sign is not on the free side: a stop that
    /// lets go with its gap at the round-off level and is pushed straight back in (the gap never
    /// positive, so no falling crossing) is caught again instead of passing through. The default has
    /// no unilateral constraints.
    fn is_inactive_gap(&self, _i: usize, _topo: &Topology) -> bool {
        false
    }
    /// Whether event function i, in topology `topo`, is a function of the positions and velocities
    /// that the step's interpolant follows (a gap, a face coordinate), so that the integrator may
    /// locate it there ([`crate::mbd::Settings::interpolant_location`]); false (the default) has it
    /// located with steps, as a function of the multipliers must be (a resting stop's normal force:
    /// the interpolant takes the multipliers linear over the step, and they are not).
    fn event_on_interpolant(&self, _i: usize, _topo: &Topology) -> bool {
        false
    }
    /// The named parts that own the coordinates (a body and the range of its coordinates), for
    /// messages that say where something happens; the default names none.
    fn coordinate_owners(&self) -> Vec<(String, Range<usize>)> {
        Vec::new()
    }
    /// Per coordinate, the radius (m) of a body whose rotation angle the coordinate is, 0 for every
    /// other coordinate (lengths, modal coordinates): with [`Settings::scaled_angles`] the error
    /// weight of an angle is then that of the displacement it causes at this radius. The default
    /// (empty) marks no coordinate as an angle.
    ///
    /// [`Settings::scaled_angles`]: crate::mbd::Settings::scaled_angles
    fn angle_radii(&self) -> Vec<f64> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_times_is_row_dot_bit_for_bit() {
        // (and block_times_fixed is block_times for the 7 x 7 blocks of four-mode bodies)
        // random blocks (seeded LCG) of 1 to 20 rows at every offset of n = 13 and n = 54: the
        // block read by columns gives each row's row_dot exactly, also where the block straddles
        // the last full group of four and above the 16 rows of the column-wise path
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [13, 54] {
            let a: Vec<f64> = (0..n).map(|_| rnd() * 1e3).collect();
            for nb in 1..=20.min(n) {
                for first in 0..=n - nb {
                    let cols: Vec<Vec<f64>> =
                        (0..nb).map(|_| (0..nb).map(|_| rnd()).collect()).collect();
                    let mut out = vec![0.0; nb];
                    block_times(n, first, nb, |c| &cols[c], &a, &mut out);
                    if nb == 7 {
                        let fixed: [[f64; 7]; 7] =
                            std::array::from_fn(|c| std::array::from_fn(|r| cols[c][r]));
                        let mut o = [0.0; 7];
                        block_times_fixed(n, first, &fixed, &a, &mut o);
                        assert!(
                            o.iter().zip(&out).all(|(x, y)| x.to_bits() == y.to_bits()),
                            "fixed, n {n} first {first}"
                        );
                    }
                    for (r, x) in out.iter().enumerate() {
                        let want = row_dot(n, first..first + nb, |j| cols[j - first][r] * a[j]);
                        assert_eq!(
                            x.to_bits(),
                            want.to_bits(),
                            "n {n} nb {nb} first {first} row {r}"
                        );
                    }
                }
            }
        }
    }
}
