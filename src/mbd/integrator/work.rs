//! Workspaces allocated once per integrator: force, Jacobian and constraint buffers, the dense
//! saddle-point matrix, scratch LU, the start-of-step snapshot and event-function values. Nothing in
//! here survives a step: the state that does lives in [`super::State`].

use super::State;
use crate::mbd::lu::Lu;
use crate::mbd::problem::ConstraintEval;

/// The part of the state a step attempt writes: the start of a step (attempts and event location
/// restart from it), or the end of a converged step kept by the event location.
#[derive(Clone)]
pub(crate) struct Snapshot {
    pub t: f64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub a_aux: Vec<f64>,
    pub lambda: Vec<f64>,
    /// Scaled constraint residual of the converged step (end-of-step snapshots only).
    pub residual: f64,
}

impl Snapshot {
    fn new(n: usize, nc: usize) -> Self {
        Self {
            t: 0.0,
            q: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            a_aux: vec![0.0; n],
            lambda: vec![0.0; nc],
            residual: 0.0,
        }
    }

    /// Copy the step-written part of `st` (and the step's residual) into the snapshot.
    pub fn take(&mut self, st: &State, residual: f64) {
        self.t = st.t;
        self.q.copy_from_slice(&st.q);
        self.v.copy_from_slice(&st.v);
        self.a.copy_from_slice(&st.a);
        self.a_aux.copy_from_slice(&st.a_aux);
        self.lambda.copy_from_slice(&st.lambda);
        self.residual = residual;
    }

    /// The point at `tau` (s, in [0, h]) of the step of size h from `a` to `b` on its interpolant:
    /// positions cubic Hermite from both ends' positions and velocities, velocities its derivative,
    /// multipliers linear; `t` set, the accelerations left as they are (not read by the event
    /// functions).
    pub fn interpolate(&mut self, a: &Snapshot, b: &Snapshot, h: f64, tau: f64) {
        let s = tau / h;
        let (s2, s3) = (s * s, s * s * s);
        // Hermite basis of the positions (p0, h v0, p1, h v1) and its derivative in tau
        let (h00, h10, h01, h11) = (
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            3.0 * s2 - 2.0 * s3,
            s3 - s2,
        );
        let (d00, d10, d11) = (
            6.0 * (s2 - s) / h,
            3.0 * s2 - 4.0 * s + 1.0,
            3.0 * s2 - 2.0 * s,
        );
        self.t = a.t + tau;
        for (k, (q, v)) in self.q.iter_mut().zip(&mut self.v).enumerate() {
            let (q0, v0, q1, v1) = (a.q[k], a.v[k], b.q[k], b.v[k]);
            *q = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1;
            *v = d00 * (q0 - q1) + d10 * v0 + d11 * v1;
        }
        for (l, (l0, l1)) in self.lambda.iter_mut().zip(a.lambda.iter().zip(&b.lambda)) {
            *l = (1.0 - s) * l0 + s * l1;
        }
    }

    /// Copy the snapshot back into `st`; returns the residual it was taken with.
    pub fn put(&self, st: &mut State) -> f64 {
        st.t = self.t;
        st.q.copy_from_slice(&self.q);
        st.v.copy_from_slice(&self.v);
        st.a.copy_from_slice(&self.a);
        st.a_aux.copy_from_slice(&self.a_aux);
        st.lambda.copy_from_slice(&self.lambda);
        self.residual
    }
}

/// Preallocated buffers: allocated by [`Work::new`], or left empty by [`Work::empty`] (a copy of an
/// integrator, e.g. a saved FMU state, that may never step) until [`Work::ensure`] allocates them.
pub(crate) struct Work {
    pub n: usize,
    pub nc: usize,
    pub nt: usize,
    /// Event functions.
    pub ne: usize,
    /// Whether the buffers are allocated (false from [`Work::empty`] until [`Work::ensure`]).
    allocated: bool,
    pub mass: Vec<f64>,
    pub k: Vec<f64>,
    pub c: Vec<f64>,
    pub f: Vec<f64>,
    pub ce: ConstraintEval,
    pub mat: Vec<f64>,
    pub rhs: Vec<f64>,
    pub tmp: Vec<f64>,
    pub lu: Lu,
    pub base: Snapshot,
    /// The end of the step in which events triggered.
    pub step_end: Snapshot,
    /// The end of the last converged step that crosses the event being located (initially the
    /// step that triggered it).
    pub cross: Snapshot,
    /// `cross` of the earliest event located so far in this step.
    pub best: Snapshot,
    /// A point of the step's interpolant (event location on the interpolant).
    pub interp: Snapshot,
    /// The event functions there.
    pub g_interp: Vec<f64>,
    pub g_base: Vec<f64>,
    pub g_new: Vec<f64>,
    pub g_step: Vec<f64>,
    pub triggered: Vec<bool>,
    pub residual: f64,
}

impl Work {
    pub fn new(n: usize, nc: usize, ne: usize) -> Self {
        let nt = n + nc;
        let z = |k: usize| vec![0.0; k];
        Self {
            n,
            nc,
            nt,
            ne,
            allocated: true,
            mass: z(n * n),
            k: z(n * n),
            c: z(n * n),
            f: z(n),
            ce: ConstraintEval::new(n, nc),
            mat: z(nt * nt),
            rhs: z(nt),
            tmp: z(nt),
            lu: Lu::new(nt),
            base: Snapshot::new(n, nc),
            step_end: Snapshot::new(n, nc),
            cross: Snapshot::new(n, nc),
            best: Snapshot::new(n, nc),
            interp: Snapshot::new(n, nc),
            g_interp: z(ne),
            g_base: z(ne),
            g_new: z(ne),
            g_step: z(ne),
            triggered: vec![false; ne],
            residual: 0.0,
        }
    }

    /// The workspace of an n-coordinate, nc-row, ne-event problem with no buffer allocated yet
    /// ([`Work::ensure`] allocates them): building and zeroing the dense ones took a copy of the
    /// breaker's integrator about 7 us, most of an FMU state's copy that is never stepped.
    pub fn empty(n: usize, nc: usize, ne: usize) -> Self {
        let none = || Snapshot::new(0, 0);
        Self {
            n,
            nc,
            nt: n + nc,
            ne,
            allocated: false,
            mass: Vec::new(),
            k: Vec::new(),
            c: Vec::new(),
            f: Vec::new(),
            ce: ConstraintEval::new(0, 0),
            mat: Vec::new(),
            rhs: Vec::new(),
            tmp: Vec::new(),
            lu: Lu::new(0),
            base: none(),
            step_end: none(),
            cross: none(),
            best: none(),
            interp: none(),
            g_interp: Vec::new(),
            g_base: Vec::new(),
            g_new: Vec::new(),
            g_step: Vec::new(),
            triggered: Vec::new(),
            residual: 0.0,
        }
    }

    /// Whether the buffers are allocated.
    pub fn is_allocated(&self) -> bool {
        self.allocated
    }

    /// Allocates the buffers of a workspace made by [`Work::empty`] (nothing for one made by
    /// [`Work::new`]).
    pub fn ensure(&mut self) {
        if !self.allocated {
            *self = Self::new(self.n, self.nc, self.ne);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interpolant reproduces a cubic in time and its derivative, and linear multipliers, to
    /// round-off (and fails when a basis function or its derivative is wrong: tried with h01's and
    /// d11's signs flipped).
    #[test]
    fn the_interpolant_is_exact_for_cubic_positions() {
        // q_k(t) = c0 + c1 t + c2 t^2 + c3 t^3, one cubic per coordinate; lambda linear
        let c = [
            [0.3, -1.2, 4.0, 25.0],
            [-0.01, 0.5, -3.0, 7.5],
            [1.0, 0.0, 0.0, -40.0],
        ];
        let q = |k: usize, t: f64| c[k][0] + t * (c[k][1] + t * (c[k][2] + t * c[k][3]));
        let dq = |k: usize, t: f64| c[k][1] + t * (2.0 * c[k][2] + t * 3.0 * c[k][3]);
        let lam = |t: f64| [2.0 - 5.0 * t, 0.25 + t];
        let (t0, h) = (0.02, 0.015);
        let at = |t: f64| {
            let mut s = Snapshot::new(3, 2);
            s.t = t;
            for k in 0..3 {
                s.q[k] = q(k, t);
                s.v[k] = dq(k, t);
            }
            s.lambda.copy_from_slice(&lam(t));
            s
        };
        let (a, b) = (at(t0), at(t0 + h));
        let mut x = Snapshot::new(3, 2);
        for tau in [0.0, 0.1 * h, 0.37 * h, 0.5 * h, 0.93 * h, h] {
            x.interpolate(&a, &b, h, tau);
            let t = t0 + tau;
            assert_eq!(x.t, t);
            for k in 0..3 {
                let (eq, ev) = ((x.q[k] - q(k, t)).abs(), (x.v[k] - dq(k, t)).abs());
                assert!(
                    eq < 1e-14 && ev < 1e-12,
                    "coordinate {k} at tau {tau}: {eq:e} {ev:e}"
                );
            }
            for (l, e) in x.lambda.iter().zip(lam(t)) {
                assert!((l - e).abs() < 1e-14);
            }
        }
    }
}
