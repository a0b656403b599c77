//! The complete integrator state: one value that clones, compares and serializes (the FMU saves,
//! restores and serializes it; continuing from a restored copy is bit-identical because the reused
//! Newton factorization is part of it).

use crate::mbd::lu::Lu;
use crate::mbd::problem::Topology;
use serde::{Deserialize, Serialize};

/// Solver statistics, counted since the start.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error test or Newton failure).
    pub rejected_steps: u64,
    /// Newton iterations (linear solves).
    pub newton_iterations: u64,
    /// Newton-matrix evaluations (assembly + factorization).
    pub jacobian_evaluations: u64,
    /// Of these, the factorizations done in the kept pivot order on the kept structure
    /// ([`crate::mbd::Lu::refactor`]); the others were factored anew with partial pivoting.
    #[serde(default)]
    pub refactorizations: u64,
    /// Located and handled events.
    pub events: u64,
    /// Of these, the smooth ones ([`crate::mbd::EventResponse::smooth`]) after which the
    /// integrator went on without a restart.
    #[serde(default)]
    pub smooth_events: u64,
    /// Located events whose step, taken again from the start of the step, did not converge again:
    /// the converged step of the location was kept instead.
    #[serde(default)]
    pub event_step_fallbacks: u64,
    /// Impacts on a free stop located on the interpolant whose step ended farther than `event_tol`
    /// from the crossing (past it or short of it), located again with steps
    /// ([`crate::mbd::Settings::interpolant_location`]).
    #[serde(default)]
    pub stop_refinements: u64,
    /// Inactive stops found below zero although their gap never crossed it from the free side (let
    /// go at the round-off level and pushed straight back in), handled as crossings.
    #[serde(default)]
    pub penetrations: u64,
    /// Largest scaled constraint residual max |Psi_i| / scale_i at an accepted step (dimensionless).
    pub max_constraint_residual: f64,
}

/// The reused, factorized Newton matrix and the step size it was built for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NewtonMatrix {
    /// LU factors of the scaled iteration matrix.
    pub lu: Lu,
    /// Whether the factors may be used.
    pub valid: bool,
    /// Step size they were built with, s.
    pub h: f64,
    /// Convergence-rate estimate eta = theta / (1 - theta) of the last converged Newton iteration
    /// (theta: contraction of successive corrections), dimensionless; 1 when unknown.
    #[serde(default = "one")]
    pub eta: f64,
    /// Step size at which `eta` was measured, s (0: none).
    #[serde(default)]
    pub eta_h: f64,
}

fn one() -> f64 {
    1.0
}

/// Everything the integrator carries from one step to the next.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Time t, s.
    pub t: f64,
    /// Positions q (m, rad).
    pub q: Vec<f64>,
    /// Velocities v (m/s, rad/s).
    pub v: Vec<f64>,
    /// Accelerations a (m/s^2, rad/s^2).
    pub a: Vec<f64>,
    /// Generalized-alpha auxiliary acceleration-like variables (m/s^2, rad/s^2).
    pub a_aux: Vec<f64>,
    /// Lagrange multipliers lambda (N or N m per row).
    pub lambda: Vec<f64>,
    /// Proposed next step size, s.
    pub h: f64,
    /// Size of the last accepted step, s (0 before the first and after a restart).
    pub h_last: f64,
    /// Velocities at the start of the last accepted step (error-estimate history), m/s, rad/s.
    pub v_prev: Vec<f64>,
    /// Accelerations at the start of the last accepted step (predictor history), m/s^2, rad/s^2.
    pub a_prev: Vec<f64>,
    /// Multipliers at the start of the last accepted step (predictor history), N or N m per row
    /// (empty in a state saved before it existed: no history).
    #[serde(default)]
    pub lambda_prev: Vec<f64>,
    /// Active topology.
    pub topology: Topology,
    /// Sign (+1 / -1) of each event function at t (0: not known yet, just after an impact on it).
    pub event_sign: Vec<i8>,
    /// Statistics.
    pub stats: Stats,
    /// Reused Newton matrix.
    pub newton: NewtonMatrix,
}
