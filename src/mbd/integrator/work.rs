//! Workspaces allocated once per integrator: force, Jacobian and constraint buffers, the dense
//! saddle-point matrix, scratch LU, the start-of-step snapshot and event-function values. Nothing in
//! here survives a step: the state that does lives in [`super::State`].

use crate::mbd::lu::Lu;
use crate::mbd::problem::ConstraintEval;

/// The state at the start of a step (step attempts and event location restart from it).
pub(crate) struct Snapshot {
    pub t: f64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub a_aux: Vec<f64>,
    pub lambda: Vec<f64>,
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
            base: Snapshot {
                t: 0.0,
                q: z(n),
                v: z(n),
                a: z(n),
                a_aux: z(n),
                lambda: z(nc),
            },
            g_base: z(ne),
            g_new: z(ne),
            g_step: z(ne),
            triggered: vec![false; ne],
            residual: 0.0,
        }
    }
}
