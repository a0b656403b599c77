//! Errors of the multibody engine; each carries the context (time, counts, field) that the caller
//! (ultimately the FMI layer) needs to log it.

use std::fmt;

/// Everything that can go wrong while building or integrating a mechanism.
#[derive(Clone, Debug, PartialEq)]
pub enum MbdError {
    /// A model-file field is missing, malformed or inconsistent.
    Model {
        /// Dotted path of the field, e.g. `joints[2].i`.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A file could not be read or written.
    Io {
        /// Path.
        path: String,
        /// Operating-system message.
        reason: String,
    },
    /// The initial positions could not be projected onto the constraints.
    Inconsistent {
        /// Time, s.
        t: f64,
        /// Scaled residual reached.
        residual: f64,
        /// Newton iterations spent.
        iterations: usize,
    },
    /// No static equilibrium was found ([`crate::mbd::static_equilibrium`]).
    NoEquilibrium {
        /// Time, s.
        t: f64,
        /// Largest force residual reached, relative to max(1, largest applied force).
        residual: f64,
        /// Scaled constraint residual reached.
        constraint_residual: f64,
        /// Newton iterations spent.
        iterations: usize,
        /// The iteration stopped because no damped Newton step reduced the residual (otherwise it
        /// ran out of iterations).
        stalled: bool,
    },
    /// A saddle-point or Newton matrix was singular (redundant or conflicting constraints).
    Singular {
        /// Time, s.
        t: f64,
        /// First column without a pivot.
        column: usize,
    },
    /// The step size fell below `h_min`.
    StepSizeTooSmall {
        /// Time, s.
        t: f64,
        /// Step size tried, s.
        h: f64,
        /// Rejected steps so far.
        rejected: u64,
    },
    /// A restored state does not fit the problem.
    StateMismatch {
        /// What was expected.
        reason: String,
    },
}

impl fmt::Display for MbdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MbdError::Model { field, reason } => write!(f, "model field `{field}`: {reason}"),
            MbdError::Io { path, reason } => write!(f, "{path}: {reason}"),
            MbdError::Inconsistent {
                t,
                residual,
                iterations,
            } => write!(
                f,
                "t = {t} s: positions could not be projected onto the constraints (scaled residual {residual:e} after {iterations} iterations)"
            ),
            MbdError::NoEquilibrium {
                t,
                residual,
                constraint_residual,
                iterations,
                stalled,
            } => write!(
                f,
                "t = {t} s: no static equilibrium found (Newton iterations: {iterations}, force \
                 residual {residual:.3e} of the largest applied force, scaled constraint residual \
                 {constraint_residual:.3e}): {}",
                if *stalled {
                    "no damped Newton step reduced the residual further"
                } else {
                    "the iteration limit was reached"
                }
            ),
            MbdError::Singular { t, column } => {
                write!(
                    f,
                    "t = {t} s: singular matrix at column {column} (redundant or conflicting constraints?)"
                )
            }
            MbdError::StepSizeTooSmall { t, h, rejected } => {
                write!(
                    f,
                    "t = {t} s: step size {h:e} s below h_min after {rejected} rejected steps"
                )
            }
            MbdError::StateMismatch { reason } => {
                write!(f, "restored state does not fit the problem: {reason}")
            }
        }
    }
}

impl std::error::Error for MbdError {}
