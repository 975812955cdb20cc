use thiserror::Error;

/// A model that no plant can simulate, with the element and the problem.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A number that must be finite and positive is not.
    #[error("{element}: {quantity} must be finite and positive, got {value}")]
    NotPositive {
        element: String,
        quantity: &'static str,
        value: f64,
    },
    /// An inertia matrix that is not symmetric positive definite or breaks the triangle
    /// inequality of principal moments.
    #[error("{element}: inertia {problem}")]
    BadInertia { element: String, problem: String },
    /// Anything else, with its explanation.
    #[error("{element}: {problem}")]
    Invalid { element: String, problem: String },
}
