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

/// Preallocated buffers.
pub(crate) struct Work {
    pub n: usize,
    pub nc: usize,
    pub nt: usize,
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
            g_base: z(ne),
            g_new: z(ne),
            g_step: z(ne),
            triggered: vec![false; ne],
            residual: 0.0,
        }
    }
}
