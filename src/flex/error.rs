//! Errors of the flexible-body library: one enum, each variant carrying the context a caller needs to
//! log a useful message (which body, which matrix, which file and line).

use std::fmt;

/// Everything that can go wrong while building, reducing or importing a flexible body.
#[derive(Debug, Clone, PartialEq)]
pub enum FlexError {
    /// The body description is inconsistent (bad node count, negative section property, index out of
    /// range, ...).
    InvalidSpec {
        /// Name of the body (empty when not known).
        body: String,
        /// What is wrong, in words.
        reason: String,
    },
    /// A matrix that must be symmetric positive definite is not (Cholesky failed): typically an
    /// unrestrained interior in Craig-Bampton or a zero mass.
    NotPositiveDefinite {
        /// Which matrix, e.g. `"K_ii (interior stiffness)"`.
        what: &'static str,
        /// Its dimension.
        dim: usize,
    },
    /// The symmetric eigensolver did not converge.
    EigenFailed {
        /// Which eigenproblem.
        what: &'static str,
        /// Its dimension.
        dim: usize,
    },
    /// A floating body was expected to have `expected` rigid-body modes, but the lowest frequencies do
    /// not separate from the elastic ones.
    RigidModes {
        /// Number of rigid-body modes expected (3 for an unrestrained planar body).
        expected: usize,
        /// The lowest frequencies found, Hz.
        lowest_hz: Vec<f64>,
    },
    /// Reading or writing a file failed.
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A Matrix Market or model file could not be parsed.
    Parse {
        /// The file (or `"<string>"`).
        path: String,
        /// 1-based line number, 0 when not known.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Two sizes that must agree do not.
    DimensionMismatch {
        /// What was compared.
        what: String,
        /// The size required.
        expected: usize,
        /// The size found.
        found: usize,
    },
}

impl FlexError {
    /// Shorthand for [`FlexError::InvalidSpec`].
    pub(crate) fn spec(body: &str, reason: impl Into<String>) -> Self {
        FlexError::InvalidSpec {
            body: body.to_string(),
            reason: reason.into(),
        }
    }
}

impl fmt::Display for FlexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FlexError::InvalidSpec { body, reason } => {
                write!(f, "flexible body '{body}': {reason}")
            }
            FlexError::NotPositiveDefinite { what, dim } => {
                write!(f, "{what} ({dim}x{dim}) is not positive definite")
            }
            FlexError::EigenFailed { what, dim } => {
                write!(f, "eigensolver failed on {what} ({dim}x{dim})")
            }
            FlexError::RigidModes {
                expected,
                lowest_hz,
            } => write!(
                f,
                "expected {expected} rigid-body modes, lowest frequencies are {lowest_hz:?} Hz"
            ),
            FlexError::Io { path, message } => write!(f, "{path}: {message}"),
            FlexError::Parse {
                path,
                line,
                message,
            } => write!(f, "{path}:{line}: {message}"),
            FlexError::DimensionMismatch {
                what,
                expected,
                found,
            } => write!(f, "{what}: expected size {expected}, found {found}"),
        }
    }
}

impl std::error::Error for FlexError {}
