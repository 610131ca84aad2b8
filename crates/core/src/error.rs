//! Construction errors of the core types: every invalid parameter is caught here, once.

use thiserror::Error;

/// Why a contact, model, linearization or grasp could not be built.
///
/// Each variant names the offending parameter so that a caller (the scenario loader, the CLI) can
/// prefix it with the contact index and report it to the user as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// A number that must be finite is NaN or infinite.
    #[error("`{field}` must be finite, got {value}")]
    NonFinite {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A friction coefficient that must be positive is not.
    #[error("`{field}` must be positive, got {value}")]
    NonPositive {
        /// The parameter's name.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A direction vector is zero (or so small that it has no direction).
    #[error("`{field}` must be a non-zero vector")]
    ZeroVector {
        /// The parameter's name.
        field: &'static str,
    },
    /// The tangent given is parallel to the normal, so no tangent plane direction follows from it.
    #[error("`tangent` is parallel to `normal`")]
    ParallelTangent,
    /// `J` is below 3 (a ring of fewer than 3 points encloses no area).
    #[error("`j` must be at least 3, got {0}")]
    InvalidJ(usize),
    /// `K` is below 1.
    #[error("`k` must be at least 1, got {0}")]
    InvalidK(usize),
    /// The linearization would have more edges per contact than this library allows.
    #[error("`j` = {j}, `k` = {k} gives {edges} edges per contact, more than the limit {limit}")]
    TooManyEdges {
        /// `J`.
        j: usize,
        /// `K`.
        k: usize,
        /// Edges per contact that `(J, K)` would give.
        edges: usize,
        /// The limit.
        limit: usize,
    },
    /// A grasp needs at least one contact.
    #[error("a grasp needs at least one contact")]
    NoContacts,
}
