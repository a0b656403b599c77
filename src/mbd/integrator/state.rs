//! The complete integrator state: one value that clones, compares and serializes (the FMU saves,
//! restores and serializes it; continuing from a restored copy is bit-identical because the reused
//! Newton factorization is part of it).

use crate::mbd::lu::Lu;
use crate::mbd::problem::Topology;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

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
    /// Of the Newton-matrix evaluations, those assembled for a longer step from the parts of the
    /// last one built from evaluated Jacobians, without evaluating them again
    /// ([`crate::mbd::Settings::jacobian_rescale`]).
    #[serde(default)]
    pub rescaled_builds: u64,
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
    /// The parts of the last matrix built from evaluated Jacobians, kept for a rebuild at another
    /// step size ([`crate::mbd::Settings::jacobian_rescale`]); empty before the first such build
    /// (and in a state saved before they existed).
    #[serde(default)]
    pub parts: MatrixParts,
}

/// The step-size independent parts of a Newton matrix's n x n block, M + (gamma'/beta') C +
/// (K + (Psi_q^T lambda)_q)/beta' (newton.rs), as they were evaluated for its last build from
/// Jacobians: row-major n x n arrays, or empty before the first such build. They are the
/// evaluation's own buffers, exchanged with the integrator's workspace at each build (no copy),
/// and shared by the copies of a state (a saved FMU state copies 70 kB less for the breaker): the
/// integrator takes them back for its next build only where no copy holds them, and gives new
/// ones to its parts otherwise. Serialized as their nonzeros (`SparseParts`): the breaker's 54 x 54
/// block holds a few hundred.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(into = "SparseParts", try_from = "SparseParts")]
pub struct MatrixParts {
    data: Arc<PartsData>,
}

/// The arrays of [`MatrixParts`].
#[derive(Debug, Default, PartialEq)]
pub(crate) struct PartsData {
    /// Mass matrix M, kg (or kg m, kg m^2).
    pub mass: Vec<f64>,
    /// Damping Jacobian C = -dQ/dv, N s/m (or the units of its coordinates).
    pub damping: Vec<f64>,
    /// Stiffness K = -dQ/dq, with the multipliers' term where the matrix keeps it, N/m (or the
    /// units of its coordinates).
    pub stiffness: Vec<f64>,
}

impl MatrixParts {
    /// Parts from their row-major arrays: mass M, damping C = -dQ/dv and stiffness K = -dQ/dq
    /// (with the multipliers' term where the matrix keeps it).
    #[must_use]
    pub fn new(mass: Vec<f64>, damping: Vec<f64>, stiffness: Vec<f64>) -> Self {
        Self {
            data: Arc::new(PartsData {
                mass,
                damping,
                stiffness,
            }),
        }
    }

    /// The mass matrix M, row-major.
    #[must_use]
    pub fn mass(&self) -> &[f64] {
        &self.data.mass
    }

    /// The damping Jacobian C, row-major.
    #[must_use]
    pub fn damping(&self) -> &[f64] {
        &self.data.damping
    }

    /// The stiffness K, row-major.
    #[must_use]
    pub fn stiffness(&self) -> &[f64] {
        &self.data.stiffness
    }

    /// Whether the parts fit an n x n block (empty, or three n x n arrays): a state read from
    /// outside is checked with this before it is used.
    #[must_use]
    pub fn fits(&self, n: usize) -> bool {
        let d = &self.data;
        let m = d.mass.len();
        (m == 0 || m == n * n) && d.damping.len() == m && d.stiffness.len() == m
    }

    /// Whether the parts hold a build.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.data.mass.is_empty()
    }

    /// The arrays, if no copy of these parts shares them.
    pub(crate) fn unshared(&mut self) -> Option<&mut PartsData> {
        Arc::get_mut(&mut self.data)
    }
}

/// The serialized form of [`MatrixParts`]: the length of its arrays and the entries where any of
/// the three is not +0.0 (bit for bit: a -0.0 is kept, so that the parts read back are the ones
/// written).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct SparseParts {
    /// Length of each dense array (n x n, or 0).
    len: usize,
    /// Positions of the entries kept, ascending.
    idx: Vec<u32>,
    /// M, C and K at those positions, one triple per position.
    values: Vec<[f64; 3]>,
}

impl From<MatrixParts> for SparseParts {
    fn from(p: MatrixParts) -> Self {
        let p = &*p.data;
        // parts with a NaN or an infinity (JSON has neither) are written as none: the build that
        // evaluated them could not factor them (a non-finite pivot) and left the matrix invalid,
        // so the next build evaluates the Jacobians again either way
        if !p
            .mass
            .iter()
            .chain(&p.damping)
            .chain(&p.stiffness)
            .all(|x| x.is_finite())
        {
            return Self {
                len: 0,
                idx: Vec::new(),
                values: Vec::new(),
            };
        }
        let mut idx = Vec::new();
        let mut values = Vec::new();
        for (i, ((&m, &c), &k)) in p.mass.iter().zip(&p.damping).zip(&p.stiffness).enumerate() {
            if m.to_bits() | c.to_bits() | k.to_bits() != 0 {
                // a Newton matrix's block has far fewer than 2^32 entries
                idx.push(u32::try_from(i).unwrap_or(u32::MAX));
                values.push([m, c, k]);
            }
        }
        Self {
            len: p.mass.len(),
            idx,
            values,
        }
    }
}

impl TryFrom<SparseParts> for MatrixParts {
    type Error = String;

    fn try_from(s: SparseParts) -> Result<Self, String> {
        if s.idx.len() != s.values.len() {
            return Err(format!(
                "Newton matrix parts: {} positions for {} values",
                s.idx.len(),
                s.values.len()
            ));
        }
        if s.len > MAX_PARTS_LEN {
            return Err(format!(
                "Newton matrix parts: {} entries, more than the {MAX_PARTS_LEN} allowed (a \
                 1000-coordinate system)",
                s.len
            ));
        }
        let mut p = PartsData {
            mass: vec![0.0; s.len],
            damping: vec![0.0; s.len],
            stiffness: vec![0.0; s.len],
        };
        for (&i, &[m, c, k]) in s.idx.iter().zip(&s.values) {
            let i = i as usize;
            if i >= s.len {
                return Err(format!(
                    "Newton matrix parts: position {i} outside the {} entries",
                    s.len
                ));
            }
            p.mass[i] = m;
            p.damping[i] = c;
            p.stiffness[i] = k;
        }
        Ok(MatrixParts { data: Arc::new(p) })
    }
}

/// Largest length of the dense arrays a serialized [`MatrixParts`] may ask for (a state read from
/// outside must not make the reader allocate without bound): a 1000-coordinate system, 24 MB for
/// the three arrays (the breaker has 54 coordinates).
const MAX_PARTS_LEN: usize = 1000 * 1000;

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
