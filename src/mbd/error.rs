//! Errors of the multibody engine; each carries the context (time, counts, field) that the caller
//! (ultimately the FMI layer) needs to log it.

use std::fmt;

/// The softest mode of a mechanism's static stiffness on its constraints at one configuration
/// ([`crate::mbd::static_equilibrium`] reports it with [`MbdError::NoEquilibrium`]): the lowest
/// eigenvalue omega^2 of the symmetric part of K + H (K = -dQ/dq, H the constraint Hessian times the
/// multipliers) on the null space of the active constraint Jacobian, relative to the mass matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct SoftestMode {
    /// Eigenvalue omega^2, 1/s^2; negative when the configuration is statically unstable in this
    /// mode (a load beyond a limit point, where the mechanism buckles or snaps through).
    pub omega2: f64,
    /// The largest |omega^2| of the same eigenproblem, 1/s^2: |omega2| below 1e-12 of it (well
    /// above the eigenvalues' round-off, about 1e-16 of it) counts as zero.
    pub scale: f64,
    /// The bodies that carry the mode, with their share of its kinetic energy x^T M x (0 to 1),
    /// largest first; shares below 5 % are left out.
    pub parts: Vec<(String, f64)>,
}

impl fmt::Display for SoftestMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts = self
            .parts
            .iter()
            .map(|(name, s)| format!("`{name}` {:.0} %", 100.0 * s))
            .collect::<Vec<_>>()
            .join(", ");
        let parts = if parts.is_empty() {
            String::new()
        } else {
            format!(", a mode of {parts}")
        };
        let zero = 1e-12 * self.scale;
        if self.omega2.abs() <= zero {
            write!(
                f,
                "the static stiffness on the constraints is singular there (softest mode omega^2 = \
                 {:.3e} 1/s^2 against {:.3e} for the stiffest{parts}): nothing holds the mechanism \
                 in that mode",
                self.omega2, self.scale
            )
        } else if self.omega2 < 0.0 {
            write!(
                f,
                "the static stiffness on the constraints has a negative eigenvalue there (omega^2 = \
                 {:.3e} 1/s^2{parts}): the configuration reached is statically unstable in that \
                 mode, so the loads are past a limit point of the mechanism (it buckles or snaps \
                 through) or the equilibrium nearby is an unstable one",
                self.omega2
            )
        } else {
            write!(
                f,
                "the static stiffness on the constraints is positive definite there (softest mode \
                 omega^2 = {:.3e} 1/s^2, f = {:.3e} Hz{parts})",
                self.omega2,
                self.omega2.sqrt() / std::f64::consts::TAU
            )
        }
    }
}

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
        /// The softest mode of the static stiffness at the configuration reached (`None` when it
        /// could not be computed): a negative eigenvalue says the mechanism is statically unstable
        /// there, past a limit point of its loads.
        softest: Option<SoftestMode>,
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
                softest,
            } => {
                write!(
                    f,
                    "t = {t} s: no static equilibrium found (Newton iterations: {iterations}, force \
                     residual {residual:.3e} of the largest applied force, scaled constraint \
                     residual {constraint_residual:.3e}): {}",
                    if *stalled {
                        "no damped Newton step reduced the residual further"
                    } else {
                        "the iteration limit was reached"
                    }
                )?;
                match softest {
                    Some(m) => write!(f, "; {m}"),
                    None => Ok(()),
                }
            }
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
